#pragma once
// A row sink that keeps a table in memory, for the tests to read a run's rows back.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "underact/core/table.hpp"

namespace test {

struct Rows final : underact::RowSink {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::vector<underact::Status> status;
  void begin(const std::vector<std::string>& c) override { columns = c; }
  void row(const std::vector<double>& v, underact::Status s) override {
    EXPECT_EQ(v.size(), columns.size());
    rows.push_back(v);
    status.push_back(s);
  }
  size_t col(const std::string& name) const {
    for (size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double at(size_t r, const std::string& name) const { return rows[r][col(name)]; }
};

}  // namespace test
