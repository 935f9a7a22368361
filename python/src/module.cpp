// PYBIND11_MODULE(_underact): the error type, the models, the scenarios, controllers, plants
// and runs (bind_*.cpp).
#include "bindings.hpp"
#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"

namespace underact::python {

void TableSink::row(const std::vector<double>& values, Status status) {
  values_.insert(values_.end(), values.begin(), values.end());
  status_.push_back(name_of(status));
}

py::dict TableSink::to_python() const {
  const auto cols = static_cast<py::ssize_t>(columns_.size());
  const auto rows = static_cast<py::ssize_t>(status_.size());
  py::array_t<double> data({rows, cols});
  std::copy(values_.begin(), values_.end(), data.mutable_data());
  py::dict d;
  d["columns"] = columns_;
  d["data"] = data;
  d["status"] = status_;
  return d;
}

py::object number_or_none(double v) {
  return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
}

py::dict to_dict(const Record& r) {
  using Kind = Record::Kind;
  auto numbers = [](const std::vector<double>& v) {
    py::list l;
    for (double x : v) l.append(number_or_none(x));
    return l;
  };
  py::dict d;
  for (const Record::Entry& e : r.entries()) {
    const py::str key(e.name);
    switch (e.kind) {
      case Kind::Number:
        d[key] = number_or_none(e.value);
        break;
      case Kind::Integer:
        d[key] = e.count;
        break;
      case Kind::Flag:
        d[key] = e.flag;
        break;
      case Kind::Text:
        d[key] = e.text;
        break;
      case Kind::Numbers:
        d[key] = numbers(e.values);
        break;
      case Kind::Integers:
        d[key] = e.counts;
        break;
      case Kind::Texts:
        d[key] = e.texts;
        break;
      case Kind::Rows: {
        py::list l;
        for (const auto& row : e.rows) l.append(numbers(row));
        d[key] = l;
        break;
      }
      case Kind::Nested:
        d[key] = to_dict(e.records.front());
        break;
      case Kind::List: {
        py::list l;
        for (const Record& x : e.records) l.append(to_dict(x));
        d[key] = l;
        break;
      }
    }
  }
  return d;
}

py::dict by_name(const Eigen::VectorXd& v, const std::vector<std::string>& names) {
  py::dict d;
  for (Eigen::Index k = 0; k < v.size(); ++k) d[py::str(names[size_t(k)])] = v[k];
  return d;
}

Budget& budget() {
  static Budget b;
  return b;
}

void bind_errors(py::module_& m) {
  // underact.Error (a ValueError) with the file, line and field of the message.
  static py::exception<Error> type(m, "Error", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      py::object err = py::reinterpret_borrow<py::object>(type.ptr())(e.what());
      err.attr("file") = e.file();
      err.attr("line") = e.line();
      err.attr("field") = e.field();
      err.attr("description") = e.description();
      PyErr_SetObject(type.ptr(), err.ptr());
    }
  });
}

}  // namespace underact::python

PYBIND11_MODULE(_underact, m) {
  m.doc() =
      "underact: inverse dynamics and computed-torque control of under-actuated multibody "
      "systems in natural coordinates (the compiled core; use the package `underact`)";
  underact::python::bind_errors(m);
  m.def(
      "set_budget",
      [](std::optional<double> rows, std::optional<double> work, std::optional<double> values) {
        underact::Budget b = underact::python::budget();
        if (rows) {
          if (!(*rows >= 1.0 && *rows <= 1e12) || *rows != std::floor(*rows))
            throw underact::Error("must be a whole number in [1, 1e12]", "rows");
          b.rows = static_cast<long>(*rows);
        }
        if (work) b.work = *work;
        if (values) b.values = *values;
        try {
          b.validate();
        } catch (const underact::Error& e) {
          throw underact::Error(e.description(), e.field().substr(e.field().find('.') + 1));
        }
        underact::python::budget() = b;
      },
      pybind11::arg("rows") = pybind11::none(), pybind11::arg("work") = pybind11::none(),
      pybind11::arg("values") = pybind11::none(),
      "The budget of every later call: the most rows of one table, the most work units (one "
      "evaluation of the dynamics or one controller step, about a microsecond) and the most "
      "values (rows x columns) of one table; each unset is kept (the defaults are the CLI's: "
      "1e6 rows, 2e9 units, 5e6 values)");
  m.def(
      "budget",
      [] {
        pybind11::dict d;
        d["rows"] = underact::python::budget().rows;
        d["work"] = underact::python::budget().work;
        d["values"] = underact::python::budget().values;
        return d;
      },
      "The budget as {rows, work}");
  underact::python::bind_model(m);
  underact::python::bind_control(m);
}
