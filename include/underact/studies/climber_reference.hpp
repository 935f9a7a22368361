#pragma once
/// \file studies/climber_reference.hpp
/// The climber's closed-form reference (paper Fig. 5a): the single and double pendulum models
/// (closed_form.hpp) evaluated along the task's swinging-unit outputs, beside a run of the
/// controller. A spatial model's climber has two coordinates (x and y) and its task a y output.

#include <limits>
#include <string>
#include <vector>

#include "underact/control/runs.hpp"
#include "underact/control/task.hpp"
#include "underact/studies/closed_form.hpp"

namespace underact {

/// Which coordinates are the climber's and which servo outputs describe the swinging unit's
/// path, and the pendulum models' masses (a scenario's `reference:` section).
struct ClimberReference {
  bool enabled = false;
  int climber = -1;               ///< coordinate index (x)
  int climber_y = -1;             ///< coordinate index of the climber's y (-1: planar)
  int x = -1, z = -1, h_cc = -1;  ///< output indices
  int y = -1;                     ///< output index of y (-1: planar)
  double m_su = 0.0, m_cc = 0.0, g = 9.81;
};

/// The climber positions of both closed forms at t (NaN where a model has no solution: a
/// slack cable, an impossible geometry).
struct ClimberClosedForm {
  double single_x = std::numeric_limits<double>::quiet_NaN(), double_x = single_x,
         single_y = single_x, double_y = single_x;
};

/// The swinging unit's path along the task's outputs x, y, z, h_cc (indices; y < 0: planar,
/// y = 0) at t, as the pendulum closed forms take it.
PendulumPath climber_path(const Task& task, int x, int y, int z, int h_cc, double t);

/// Evaluates both closed forms of `r` along `task` at t; false (and NaNs) where either has none.
bool climber_closed_form(const ClimberReference& r, const Task& task, double t,
                         ClimberClosedForm& out);

/// Both closed forms beside a run (RunReference): the columns cf:<climber>_single and
/// cf:<climber>_double (and those of the climber's y), and, for the feedforward, the climber's
/// largest distance from each closed form (in the ceiling plane if spatial) with the instants
/// where they were not defined. It copies the task.
class ClimberClosedForms final : public RunReference {
 public:
  ClimberClosedForms(const ClimberReference& reference, const Task& task, const Model& model);
  std::vector<std::string> columns() const override { return columns_; }
  void begin() override;
  void observe(double t, const Eigen::VectorXd& q_desired, bool compare, double* values) override;
  void add_figures(Record& figures) const override;

  /// The largest distance from each closed form over the compared instants, m (NaN if the
  /// closed forms were defined at none of them).
  double vs_single() const;
  double vs_double() const;
  /// Compared instants at which the closed forms had no solution.
  long undefined_rows() const { return undefined_; }

 private:
  ClimberReference r_;
  Task task_;
  std::vector<std::string> columns_;
  double single_ = 0.0, double_ = 0.0;
  long compared_ = 0, undefined_ = 0;
};

}  // namespace underact
