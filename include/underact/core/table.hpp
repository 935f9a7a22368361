#pragma once
/// \file core/table.hpp
/// A table produced row by row (a run's time series, a closed-form table): whoever wants its
/// rows receives them as they are computed, so that a run that stops early has handed on all it
/// computed (the CLI writes them to CSV, the Python module keeps them as arrays).

#include <string>
#include <vector>

#include "underact/core/status.hpp"

namespace underact {

/// Receives a table: the column names once, then one row per instant with the status of that
/// instant (the CLI's CSV has it as its last column, `status`).
class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void begin(const std::vector<std::string>& columns) = 0;
  virtual void row(const std::vector<double>& values, Status status) = 0;
};

}  // namespace underact
