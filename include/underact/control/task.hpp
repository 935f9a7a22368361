#pragma once
/// \file control/task.hpp
/// The task: desired servo outputs p(t) (8)-(9) and, for the partitioned formulation, the
/// controlled coordinates q_c as affine functions of p, with the selector matrices S_c, S_u.

#include <string>
#include <vector>

#include "underact/model/model.hpp"
#include "underact/model/trajectory.hpp"

namespace underact {

/// Servo constraints phi_s = h(q) - p(t) and the coordinate partition q = S_c q_c + S_u q_u.
struct Task {
  /// p(t): one trajectory per servo output of the model, in the model's output order.
  std::vector<TrajectoryPtr> outputs;
  /// Indices (into q) of the controlled coordinates q_c, in the order of `C`'s rows.
  std::vector<int> controlled;
  /// q_c^d = C p + c0 (n_c x outputs), c0 (n_c): the closed-form solution of the servo
  /// constraints (and a subset of the geometric ones) for q_c, e.g. for the planar ACROBOTER
  /// z2 = z + h_cc, x3 = x - L34/2, z3 = z4 = z.
  Eigen::MatrixXd C;
  Eigen::VectorXd c0;

  /// Indices of the uncontrolled coordinates q_u (all others, in q's order).
  std::vector<int> uncontrolled(int n) const;
  /// p^(k)(t) for every output, k = 0..6.
  void desired_outputs(double t, int k, Eigen::VectorXd& out) const;
  /// p(t) (and, when given, p' and p'') from one expansion of each output: the values of
  /// desired_outputs(t, k) for k = 0, 1, 2 to the bit, for a third of the work.
  void desired_outputs(double t, Eigen::VectorXd& p, Eigen::VectorXd* pd,
                       Eigen::VectorXd* pdd) const;
  /// k-th time derivative of q_c^d at t (k = 0: positions; the offset only enters k = 0).
  void controlled_coordinates(double t, int k, Eigen::VectorXd& out) const;
  /// q_c^d, its first and second derivatives at t from one expansion of each output; with
  /// `p`, also the outputs p(t) themselves.
  void controlled_state(double t, Eigen::VectorXd& q, Eigen::VectorXd& v, Eigen::VectorXd& a,
                        Eigen::VectorXd* p = nullptr) const;
  /// The same along a governed path (control/path_governor.hpp): each output followed through
  /// the path time s(t) whose coefficients about t are `s` (Trajectory::along).
  /// p (and, when given, p' and p'') from one expansion of each output along s.
  void desired_outputs_along(const Taylor& s, Eigen::VectorXd& p, Eigen::VectorXd* pd = nullptr,
                             Eigen::VectorXd* pdd = nullptr) const;
  void controlled_state_along(const Taylor& s, Eigen::VectorXd& q, Eigen::VectorXd& v,
                              Eigen::VectorXd& a, Eigen::VectorXd* p = nullptr) const;
  /// Checks dimensions against the model (throws underact::Error): one trajectory per output,
  /// as many outputs as inputs, independent outputs (check_outputs_independent), n_c = l
  /// distinct coordinates.
  void validate(const Model& model, bool partitioned) const;
};

/// The task played `speed` times as fast from t0 (time_scaled on each output; the controlled
/// coordinates' map is the same): the same path, its timing uniformly scaled.
Task time_scaled(const Task& task, double speed, double t0);

/// Throws underact::Error (field `outputs.<name>`) unless the servo outputs are independent of
/// each other and of the geometric constraints at the model's initial configuration,
/// rank [Phi_q(q0); A_h] = m + outputs: an output that is constant, or that the constraints and
/// the other outputs already fix, could never be steered and would be met or missed silently.
void check_outputs_independent(const Model& model);

}  // namespace underact
