#include "underact/core/budget.hpp"

#include <cmath>
#include <cstdio>

namespace underact {

void Budget::check(double n_rows, double work_per_row, const std::string& what,
                   const std::string& field, double tables) const {
  char b[256];
  if (!(n_rows <= static_cast<double>(rows))) {
    std::snprintf(b, sizeof b, "%s would write %.3g rows; the budget allows %ld rows a table",
                  what.c_str(), n_rows, rows);
    throw BudgetExceeded(b, field);
  }
  const double total = n_rows * work_per_row * tables;
  if (!(total <= work)) {
    std::snprintf(b, sizeof b,
                  "%s would take about %.3g work units (%.3g rows x %.3g per row%s); the budget "
                  "allows %.3g (one unit is about a microsecond)",
                  what.c_str(), total, n_rows, work_per_row,
                  tables > 1.0 ? (" x " + std::to_string(static_cast<long>(tables))).c_str() : "",
                  work);
    throw BudgetExceeded(b, field);
  }
}

void Budget::check_values(double n_rows, double columns, const std::string& what,
                          const std::string& field) const {
  if (n_rows * columns <= values) return;
  char b[256];
  std::snprintf(b, sizeof b,
                "%s would hold %.3g values (%.3g rows x %.0f columns, some %.0f MB of CSV); the "
                "budget allows %.3g values a table",
                what.c_str(), n_rows * columns, n_rows, columns, n_rows * columns * 20e-6,
                values);
  throw BudgetExceeded(b, field);
}

void Budget::validate() const {
  if (!(rows >= 1 && rows <= 1000000000000L))
    throw Error("must be a whole number in [1, 1e12]", "budget.rows");
  if (!(work >= 1.0 && work <= 1e15) || work != std::floor(work))
    throw Error("must be a whole number in [1, 1e15]", "budget.work");
  if (!(values >= 1.0 && values <= 1e13) || values != std::floor(values))
    throw Error("must be a whole number in [1, 1e13]", "budget.values");
}

}  // namespace underact
