#pragma once
// The Python module _underact (wrapped by the package underact, underact/__init__.py): the
// pieces each binding file registers, and the row sink that turns a run's table into numpy.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "calls.hpp"
#include "underact/control/runs.hpp"
#include "underact/core/budget.hpp"

namespace underact::python {

namespace py = pybind11;

/// A run's table kept in memory: column names, a row-major block of values, a status per row.
class TableSink final : public RowSink {
 public:
  void begin(const std::vector<std::string>& columns) override { columns_ = columns; }
  void row(const std::vector<double>& values, Status status) override;
  /// {"columns": [...], "data": float64 array (rows x columns), "status": [...]}
  py::dict to_python() const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;
  std::vector<std::string> status_;
};

/// A figure that may be undefined: None for NaN.
py::object number_or_none(double v);
/// A record (core/record.hpp) as a dict: NaN as None, nested records as dicts, lists of records
/// as lists of dicts.
py::dict to_dict(const Record& r);
/// A vector as {name: value}.
py::dict by_name(const Eigen::VectorXd& v, const std::vector<std::string>& names);

/// The module's budget (core/budget.hpp), set by underact.set_budget: every run, sweep, design
/// and study called from Python is held to it, as the CLI's commands are to --max-rows and
/// --max-work.
Budget& budget();

void bind_errors(py::module_& m);
void bind_model(py::module_& m);
void bind_control(py::module_& m);

}  // namespace underact::python
