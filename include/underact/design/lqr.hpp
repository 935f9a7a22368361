#pragma once
/// \file design/lqr.hpp
/// The discrete-time linear-quadratic regulator on the sampled plant (docs/control.md, "LQR on
/// the sampled plant"): the Riccati equation by the structure-preserving doubling algorithm,
/// and the gain mapped onto the controller's structure K_P = H0 A, K_D = H0 B.

#include <Eigen/Core>

namespace underact {

struct SampledLoop;

/// Solves the discrete algebraic Riccati equation
///   P = Q + A^T P A - A^T P B (R + B^T P B)^-1 B^T P A
/// for its stabilising solution (Q symmetric positive semidefinite, R positive definite, (A, B)
/// stabilisable, (A, Q) detectable) by the structure-preserving doubling algorithm of Chu, Fan
/// and Lin (2005), which converges quadratically. Returns false if it does not converge in 64
/// doublings or the result is not finite; `iterations` gets the doublings used.
bool solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                const Eigen::MatrixXd& R, Eigen::MatrixXd& P, int* iterations = nullptr);

/// The optimal state feedback du = -F x of the LQR problem (A, B, Q, R) with a prescribed
/// degree of stability: the problem is solved for (A / rho, B / rho), so every eigenvalue of
/// A - B F lies inside the circle of radius rho (Anderson and Moore, Optimal Control, 1990,
/// Section 3.5). F is l x dim(x). Throws underact::Error (field "design") when the Riccati
/// equation has no stabilising solution (a mode the inputs cannot reach outside rho).
Eigen::MatrixXd lqr_feedback(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R, double rho);

/// What the LQR on the sampled plant weighs (docs/control.md): the servo outputs' errors
/// e = A_h N eta with W_y, their rates A_h N zeta with W_y T^2, every tangent coordinate and
/// velocity with `regularisation` times the largest W_y (times T^2 for velocities), and the
/// inputs with W_u.
struct LqrWeights {
  Eigen::VectorXd outputs;       ///< W_y per servo output, 1/m^2
  Eigen::VectorXd inputs;        ///< W_u per input, 1/N^2
  double rate_time = 0.1;        ///< T, s
  double regularisation = 1e-4;  ///< relative weight of the internal coordinates
  /// T_I, s: when positive, the design has integral action and weighs the outputs' integrated
  /// errors with W_y / T_I^2 (lqr_structure with K_I).
  double integral_time = 0.0;
};

/// The LQR problem of the sampled plant `loop` (docs/control.md): x+ = A x + B du with the
/// stage cost x^T Q x + du^T R du, x = [eta, zeta] (d each), or [eta, zeta, iota] with the
/// outputs' integrated errors iota (`outputs` of them) when w.integral_time > 0. `A_h` is the
/// model's output matrix (outputs x n). Throws underact::Error (field "design") when the
/// weights do not fit.
struct LqrProblem {
  Eigen::MatrixXd A, B, Q, R;
  int d = 0, outputs = 0;
  bool integral = false;
  Eigen::MatrixXd E;  ///< A_h N: the output errors per tangent coordinate
};
LqrProblem lqr_problem(const SampledLoop& loop, const Eigen::MatrixXd& A_h, const LqrWeights& w);

/// The controller's A, B (and K_I, when the problem has integral action) of the feedback
/// du = -F x of `problem`, the problem of `loop` (the mappings below).
void feedback_structure(const SampledLoop& loop, const LqrProblem& problem,
                        const Eigen::MatrixXd& F, Eigen::MatrixXd& A, Eigen::MatrixXd& B,
                        Eigen::MatrixXd& K_I);

/// The LQR gain of the sampled plant `loop` (its Px, Pu and N) for the weights, with every
/// closed-loop eigenvalue inside `rho`, mapped onto the controller's structure: the feedback
/// du = -F_eta eta - F_zeta zeta equals du = A (q^d - q) + B (y^d - q') at rest when
/// A N = F_eta and B N = F_zeta, whose least-norm solutions are A = F_eta N^T, B = F_zeta N^T
/// (N orthonormal). `A_h` is the model's output matrix (outputs x n).
void lqr_structure(const SampledLoop& loop, const Eigen::MatrixXd& A_h, const LqrWeights& w,
                   double rho, Eigen::MatrixXd& A, Eigen::MatrixXd& B);

/// The same with integral action (docs/control.md, "Integral action"): the sampled plant
/// augmented with the outputs' integrated errors iota_(k-1), which the controller advances by
/// iota_k = iota_(k-1) - h A_h N eta_k before it applies u_k. The LQR gain
/// du = -F_eta eta - F_zeta zeta - F_I iota_(k-1) of the augmented plant is the controller's
/// u = A e + B e' + K_I iota_k at rest for K_I = -F_I, A = (F_eta + h F_I A_h N) N^T,
/// B = F_zeta N^T. Requires w.integral_time > 0; K_I is l x outputs.
void lqr_structure(const SampledLoop& loop, const Eigen::MatrixXd& A_h, const LqrWeights& w,
                   double rho, Eigen::MatrixXd& A, Eigen::MatrixXd& B, Eigen::MatrixXd& K_I);

}  // namespace underact
