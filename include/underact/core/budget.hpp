#pragma once
/// \file core/budget.hpp
/// One budget for the work a command may do and the rows it may write, checked before it starts:
/// rows x work per row. Every run, sweep, gain design, grid and Python call respects it, so that
/// no input the documented limits allow asks for hours of work or gigabytes of output unless the
/// user raises the budget (the CLI's --max-rows and --max-work, Python's underact.set_budget).

#include <string>
#include <utility>
#include <vector>

#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/core/table.hpp"

namespace underact {

/// A budget was exceeded: an underact::Error of its own kind, so that a front end can say how
/// to raise the budget.
class BudgetExceeded : public Error {
 public:
  using Error::Error;
  /// The same error elsewhere (located in a file, renamed to an option).
  explicit BudgetExceeded(const Error& e) : Error(e) {}
};

struct Budget {
  long rows = limits::kDefaultMaxRows;    ///< most rows of one table
  double work = limits::kDefaultMaxWork;  ///< most work units (core/resource_limits.hpp)
  double values = limits::kDefaultMaxValues;  ///< most values (rows x columns) of one table

  /// Throws BudgetExceeded naming `field` when `tables` tables of `rows` rows each, each row
  /// costing `work_per_row` units, exceed the budget; `what` says what would be run ("the run",
  /// "the sweep"). Rows and work are doubles: products of user numbers may not fit a long.
  void check(double rows, double work_per_row, const std::string& what, const std::string& field,
             double tables = 1.0) const;
  /// Throws BudgetExceeded naming `field` when a table of `rows` rows of `columns` values
  /// exceeds the budget's values.
  void check_values(double rows, double columns, const std::string& what,
                    const std::string& field) const;
  /// Throws underact::Error (field `budget.rows`, `budget.work` or `budget.values`) unless the
  /// bounds are whole, positive and at most 1e12 rows, 1e15 units and 1e13 values.
  void validate() const;
};

/// A table handed on to `sink` once its width is known to fit the budget: begin() throws
/// BudgetExceeded, before any row is written, when `rows` rows of its columns exceed the
/// budget's values.
class BudgetedRows final : public RowSink {
 public:
  BudgetedRows(RowSink& sink, const Budget& budget, double rows, std::string what,
               std::string field)
      : sink_(sink), budget_(budget), rows_(rows), what_(std::move(what)),
        field_(std::move(field)) {}
  void begin(const std::vector<std::string>& columns) override {
    budget_.check_values(rows_, static_cast<double>(columns.size()), what_, field_);
    sink_.begin(columns);
  }
  void row(const std::vector<double>& values, Status status) override {
    sink_.row(values, status);
  }

 private:
  RowSink& sink_;
  const Budget& budget_;
  double rows_;
  std::string what_, field_;
};

}  // namespace underact
