#pragma once
// Private: what the runs (runs.cpp, bounded_runs.cpp) share to build their rows and figures.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "underact/control/actuator_limits.hpp"
#include "underact/control/error_estimate.hpp"
#include "underact/control/runs.hpp"
#include "underact/core/error.hpp"
#include "underact/model/model.hpp"

namespace underact::detail {

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}
inline double largest(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

inline void append(std::vector<std::string>& a, const char* prefix,
                   const std::vector<std::string>& b) {
  for (const auto& s : b) a.push_back(prefix + s);
}
inline void append(std::vector<double>& a, const Eigen::VectorXd& b) {
  a.insert(a.end(), b.data(), b.data() + b.size());
}

// The force elements' forces (`f:<name>`, ForceElement::force) at (q, v), appended to a row.
inline void append_forces(std::vector<double>& row, const Model& model, const VecIn& q,
                          const VecIn& v) {
  for (const auto& f : model.forces()) row.push_back(f->force(q, v));
}

// The feedforward's first columns: t, qd:*, vd:*, u:*, lambda:*, p:*, f:*.
inline std::vector<std::string> inverse_columns(const Model& model) {
  std::vector<std::string> c{"t"};
  append(c, "qd:", model.coordinate_names());
  append(c, "vd:", model.coordinate_names());
  append(c, "u:", model.input_names());
  append(c, "lambda:", model.constraint_names());
  append(c, "p:", model.output_names());
  append(c, "f:", model.force_names());
  return c;
}

// The closed loop's first columns: t, q:*, v:*, qd:*, vd:*, u:*, lambda:*, phi:*, h:*, p:*, and
// the plant model's forces f:* (its cables may stretch).
inline std::vector<std::string> loop_columns(const Model& model, const Model& plant_model) {
  const auto& cn = model.coordinate_names();
  std::vector<std::string> c{"t"};
  for (const char* prefix : {"q:", "v:", "qd:", "vd:"}) append(c, prefix, cn);
  append(c, "u:", model.input_names());
  append(c, "lambda:", model.constraint_names());
  append(c, "phi:", model.constraint_names());
  append(c, "h:", model.output_names());
  append(c, "p:", model.output_names());
  append(c, "f:", plant_model.force_names());
  return c;
}

// Why a feedforward that reached its end is not vouched for, in words.
inline std::string describe_inaccuracy(const ErrorEstimateReport& e, const Model& model) {
  std::string r = std::to_string(e.rows_over) + " of " + std::to_string(e.rows) +
                  " rows are not vouched for by the error estimate (the same run at half the "
                  "step), the first at t = " +
                  number_text(e.first_over_t) + " s";
  if (e.worst_input >= 0)
    r += "; the largest estimate is " + number_text(e.worst_ratio) + " times the size of '" +
         model.input_names()[size_t(e.worst_input)] + "' at t = " + number_text(e.worst_t) +
         " s (tolerance " + number_text(e.tolerance) + ")";
  if (e.half_step_status != Status::Ok)
    r += "; the half-step run failed at t = " + number_text(e.half_step_failed_t) +
         " s: " + e.half_step_reason;
  return r;
}

// The statistics every run keeps: input peaks, least tension, input limits.
struct InputStatistics {
  InputStatistics(const Model& m, const std::vector<InputLimit>& limits)
      : model(m), u_max(Eigen::VectorXd::Zero(m.l())), monitor(limits) {}
  void observe(double t, const Eigen::VectorXd& u) {
    monitor.observe(t, u);
    for (int k = 0; k < model.l(); ++k) {
      u_max[k] = std::max(u_max[k], std::abs(u[k]));
      if (model.inputs()[k]->tension_only()) tension_min = std::min(tension_min, u[k]);
    }
  }
  void into(RunSummary& s) const {
    s.input_abs_max = u_max;
    s.cable_tension_min =
        std::isfinite(tension_min) ? tension_min : std::numeric_limits<double>::quiet_NaN();
    s.input_limits = monitor.reports();
  }
  const Model& model;
  Eigen::VectorXd u_max;
  double tension_min = INFINITY;
  InputLimitMonitor monitor;
};

}  // namespace underact::detail
