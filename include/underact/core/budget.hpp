#pragma once
/// \file core/budget.hpp
/// One budget for the work a command may do and the rows it may write, checked before it starts:
/// rows x work per row. Every run, sweep, gain design, grid and Python call respects it, so that
/// no input the documented limits allow asks for hours of work or gigabytes of output unless the
/// user raises the budget (the CLI's --max-rows and --max-work, Python's underact.set_budget).

#include <string>

#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"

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

  /// Throws BudgetExceeded naming `field` when `tables` tables of `rows` rows each, each row
  /// costing `work_per_row` units, exceed the budget; `what` says what would be run ("the run",
  /// "the sweep"). Rows and work are doubles: products of user numbers may not fit a long.
  void check(double rows, double work_per_row, const std::string& what, const std::string& field,
             double tables = 1.0) const;
  /// Throws underact::Error (field `budget.rows` or `budget.work`) unless both bounds are whole,
  /// positive and at most 1e12 rows and 1e15 units.
  void validate() const;
};

}  // namespace underact
