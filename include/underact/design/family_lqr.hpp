#pragma once
/// \file design/family_lqr.hpp
/// The LQR over a family of plants (docs/control.md, "Robust LQR over a family of plants"): one
/// feedback for several sampled plants (the model's, plants with other masses or lengths, with
/// or without an input delay), the sum of their LQR costs minimised with every member's loop
/// inside the spectral radius bound. For one member it is the LQR (lqr.hpp).

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "underact/design/lqr.hpp"

namespace underact {

/// One plant of the family as the design sees it: its LQR problem (A, B, Q, R in its own
/// tangent coordinates), the map C that turns the designed feedback F (in the model's
/// coordinates) into the member's own, F C, and the input delay (0 or 1 sample) it runs with.
/// With delay 1 the member's state is [x, du_prev]: the input computed from x is applied a
/// period later.
struct LqrMember {
  Eigen::MatrixXd A, B, Q, R, C;
  int delay = 0;
  std::string label;
};

/// The member of the plant whose sampled plant at its own rest is `plant` (Px, Pu, N, q_ref)
/// for the controller of the model whose problem is `model` (its loop `model_loop`): C maps the
/// controller's A, B, K_I of F, read in the plant's tangent coordinates (identity when the
/// plant's N is the model's).
LqrMember lqr_member(const SampledLoop& model_loop, const LqrProblem& model,
                     const SampledLoop& plant, const Eigen::MatrixXd& A_h, const LqrWeights& w,
                     int delay, std::string label);

/// The family's cost of the feedback F: sum over members of trace(P_i S0) for the loops scaled
/// by 1/rho (the LQR's prescribed degree of stability), P_i = Phi_i^T P_i Phi_i + Q_i + (F C_i)^T
/// R (F C_i), S0 the initial state covariance (zero on a delayed member's previous input).
/// Infinite when a member's scaled loop is not stable (a mode outside rho). `gradient`, if
/// given, gets dJ/dF (its closed form: docs/control.md).
double family_lqr_cost(const std::vector<LqrMember>& members, const Eigen::MatrixXd& S0, double rho,
                       const Eigen::MatrixXd& F, Eigen::MatrixXd* gradient = nullptr);

/// The spectral radius of each member's loop (unscaled) under the feedback F.
std::vector<double> family_radii(const std::vector<LqrMember>& members, const Eigen::MatrixXd& F);

/// The initial covariance S0 the design uses for a problem of `d` tangent coordinates and
/// `outputs` integrated errors (none: 0): unit errors, rates of 1/T (T = max(rate_time, dt)),
/// integrals of T_I.
Eigen::MatrixXd family_initial_covariance(int d, int outputs, const LqrWeights& w, double dt);

struct FamilyLqr {
  Eigen::MatrixXd F;
  double cost_start = 0.0, cost = 0.0;     ///< the family's cost at the start F0 and at F
  std::vector<double> radii_start, radii;  ///< each member's radius at F0 and at F
  int iterations = 0;
  /// true when F0 left a member outside the bound: the bound was approached in stages first
  bool staged = false;
};

/// Minimises family_lqr_cost from F0 by BFGS with a backtracking line search, its first inverse
/// Hessian the step of Hewer's iteration (Newton's method on the Riccati equation, for one
/// member), until a step decreases the cost by less than `tolerance` relative (1e-4: the
/// converged cost is within about 1 % on the shipped family, a fraction of the figures'
/// spread over the family). When F0 leaves a member outside rho, the bound is first
/// approached from above, each stage scaled just beyond the worst member's radius. Throws
/// underact::Error (field "design.robust") when no feedback holding every member inside rho is
/// found; max_iterations bounds the steps of all stages together. `progress`, if set, gets
/// (iteration, cost, worst radius).
FamilyLqr family_lqr(const std::vector<LqrMember>& members, const Eigen::MatrixXd& S0, double rho,
                     const Eigen::MatrixXd& F0, int max_iterations = 400, double tolerance = 1e-4,
                     const std::function<void(int, double, double)>& progress = {});

/// The LQR design of the controller's A, B (and K_I with integral action): lqr_structure on the
/// sampled plant `loop` when `family` is empty, else family_lqr over it from the plant's LQR
/// gain, mapped by feedback_structure; `report` gets the family's figures.
void lqr_design(const SampledLoop& loop, const Eigen::MatrixXd& A_h, const LqrWeights& w,
                double rho, const std::vector<LqrMember>& family, Eigen::MatrixXd& A,
                Eigen::MatrixXd& B, Eigen::MatrixXd& K_I, FamilyLqr* report = nullptr);

}  // namespace underact
