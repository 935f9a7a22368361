// PYBIND11_MODULE(_underact): the error type, the models, the scenarios, controllers, plants
// and runs (bind_*.cpp).
#include "bindings.hpp"
#include "underact/core/error.hpp"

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
  underact::python::bind_model(m);
  underact::python::bind_control(m);
}
