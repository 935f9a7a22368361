#include "underact/studies/climber_reference.hpp"

#include <cmath>

namespace underact {

PendulumPath climber_path(const Task& task, int x, int y, int z, int h_cc, double t) {
  return {task.outputs[x]->expand(t), y >= 0 ? task.outputs[y]->expand(t) : Taylor::constant(0.0),
          task.outputs[z]->expand(t), task.outputs[h_cc]->expand(t)};
}

bool climber_closed_form(const ClimberReference& r, const Task& task, double t,
                         ClimberClosedForm& c) {
  c = ClimberClosedForm{};
  const PendulumPath p = climber_path(task, r.x, r.y, r.z, r.h_cc, t);
  SinglePendulumSolution a;
  DoublePendulumSolution d;
  if (solve_single_pendulum(p, r.m_su, r.g, a) != Status::Ok ||
      solve_double_pendulum(p, r.m_su, r.m_cc, r.g, d) != Status::Ok)
    return false;
  c = {a.x_cu.c[0], d.x_cu.c[0], a.y_cu.c[0], d.y_cu.c[0]};
  return true;
}

ClimberClosedForms::ClimberClosedForms(const ClimberReference& reference, const Task& task,
                                       const Model& model)
    : r_(reference), task_(task) {
  const auto& cn = model.coordinate_names();
  columns_ = {"cf:" + cn[r_.climber] + "_single", "cf:" + cn[r_.climber] + "_double"};
  if (r_.climber_y >= 0) {
    columns_.push_back("cf:" + cn[r_.climber_y] + "_single");
    columns_.push_back("cf:" + cn[r_.climber_y] + "_double");
  }
}

void ClimberClosedForms::begin() {
  single_ = double_ = 0.0;
  compared_ = undefined_ = 0;
}

void ClimberClosedForms::observe(double t, const Eigen::VectorXd& qd, bool compare,
                                 double* values) {
  ClimberClosedForm c;
  const bool defined = climber_closed_form(r_, task_, t, c);
  if (compare) {
    ++compared_;
    if (defined) {
      const double ey_s = r_.climber_y >= 0 ? qd[r_.climber_y] - c.single_y : 0.0;
      const double ey_d = r_.climber_y >= 0 ? qd[r_.climber_y] - c.double_y : 0.0;
      single_ = std::max(single_, std::hypot(qd[r_.climber] - c.single_x, ey_s));
      double_ = std::max(double_, std::hypot(qd[r_.climber] - c.double_x, ey_d));
    } else {
      ++undefined_;
    }
  }
  if (!values) return;
  values[0] = c.single_x;
  values[1] = c.double_x;
  if (r_.climber_y >= 0) {
    values[2] = c.single_y;
    values[3] = c.double_y;
  }
}

double ClimberClosedForms::vs_single() const {
  return undefined_ < compared_ ? single_ : std::numeric_limits<double>::quiet_NaN();
}

double ClimberClosedForms::vs_double() const {
  return undefined_ < compared_ ? double_ : std::numeric_limits<double>::quiet_NaN();
}

void ClimberClosedForms::add_figures(Record& f) const {
  f.number("climber_vs_single_pendulum_closed_form_abs_max", vs_single());
  f.number("climber_vs_double_pendulum_closed_form_abs_max", vs_double());
  f.integer("climber_closed_form_undefined_rows", undefined_);
}

}  // namespace underact
