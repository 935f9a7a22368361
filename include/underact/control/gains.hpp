#pragma once
/// \file control/gains.hpp
/// The PD gains of the control law (33): K_P and K_D, fixed, or scheduled with the desired
/// configuration, K_P = H(q^d) A, K_D = H(q^d) B (docs/control.md, "Gains scheduled with the
/// configuration"); and the paper's way of making them from the input matrix at a configuration.

#include "underact/core/names.hpp"
#include "underact/model/model.hpp"

namespace underact {

/// How the gains' structure A, B (l x n, input per coordinate error) becomes the law's K_P, K_D.
enum class GainSchedule {
  /// K_P = H0 A, K_D = H0 B with H0 = H at one configuration (the paper, after (51)).
  Fixed,
  /// K_P = H(q^d) A, K_D = H(q^d) B at each step's desired configuration: the inputs are then
  /// the feedforward's plus A (q^d - q) + B (q'^d - q').
  Desired
};

template <>
struct NameTable<GainSchedule> {
  static constexpr std::pair<GainSchedule, const char*> entries[] = {
      {GainSchedule::Fixed, "fixed"}, {GainSchedule::Desired, "desired"}};
};

/// Gains along the task: the structure A_j, B_j (l x n) and, with integral action, K_I_j
/// (l x outputs) designed at the instants times[j] of the task (the LQR along the path,
/// design/path_lqr.hpp), side by side: sample j's A is A.middleCols(j n, n). Between two
/// instants the law takes their linear interpolation, before the first and after the last it
/// holds the end's (docs/control.md, "LQR along the path").
struct GainPath {
  Eigen::VectorXd times;  ///< s, increasing
  Eigen::MatrixXd A, B;   ///< l x (n samples)
  Eigen::MatrixXd K_I;    ///< l x (outputs samples), or empty
  int samples() const { return static_cast<int>(times.size()); }
  /// The sample j and the weight a of sample j + 1 at time t (a = 0 at and beyond the ends).
  std::pair<int, double> locate(double t) const;
};

/// Which of the gains' structure matrices a product takes.
enum class GainTerm { A, B, K_I };

/// PD gains of (33): fixed K_P, K_D (n x n each; units N/m and N s/m on position
/// coordinates), plus, when scheduled, A and B (l x n each, input units per m and per m/s):
/// the law -K_P e - K_D e' + H(q^d) (A e + B e'), e = q^d - q. Scheduled gains leave K_P and
/// K_D zero; fixed ones leave A and B empty.
///
/// Integral action (docs/control.md, "Integral action"), either schedule: K_I (l x outputs,
/// input units per m s) on the servo outputs' integrated errors, iota_k = iota_(k-1) +
/// h (p(t_k) - h(q_k)) at each step's measurement, each held within +-integral_limit (m s;
/// the anti-windup), adds K_I iota_k to the step's inputs. Empty K_I: none, the paper's law.
struct Gains {
  Eigen::MatrixXd K_P, K_D;
  Eigen::MatrixXd A, B;
  Eigen::MatrixXd K_I;
  Eigen::VectorXd integral_limit;  ///< per output, m s; empty: no bound
  /// Gains along the task (scheduled with time as well as with H(q^d)); A, B and K_I above
  /// are then its first sample's.
  GainPath path;
  bool scheduled() const { return A.size() > 0; }
  bool integral() const { return K_I.size() > 0; }
  bool along_path() const { return path.samples() > 0; }
  /// out += M(t) x for M the structure's `term` at time t (along the path, interpolated; else
  /// the fixed matrix), with `tmp` of out's size as workspace: allocates nothing.
  void add_product(GainTerm term, double t, const Eigen::VectorXd& x, Eigen::VectorXd& out,
                   Eigen::VectorXd& tmp) const;
  /// The structure at time t (allocates; for the analyses): A, B and K_I there.
  void structure_at(double t, Eigen::MatrixXd& A_t, Eigen::MatrixXd& B_t,
                    Eigen::MatrixXd& K_I_t) const;
};

/// Fixed gains K_P, K_D without integral action.
Gains fixed_gains(const Eigen::MatrixXd& K_P, const Eigen::MatrixXd& K_D);

/// The gains of the structure A, B (l x n): K_P = H(q0) A, K_D = H(q0) B when fixed, A and B
/// themselves (K_P = K_D = 0) when scheduled. Throws underact::Error on wrong sizes.
Gains gains_of_structure(const Model& model, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         GainSchedule schedule, const VecIn& q0);

/// The paper's structure: A = diag(P) Ktilde, B = diag(D) Ktilde; P, D have l entries (a single
/// entry is broadcast), Ktilde is l x n. Throws underact::Error naming the field.
void ktilde_structure(const Model& model, const Eigen::VectorXd& P, const Eigen::VectorXd& D,
                      const Eigen::MatrixXd& Ktilde, Eigen::MatrixXd& A, Eigen::MatrixXd& B);

/// K_P = H0 diag(P) Ktilde, K_D = H0 diag(D) Ktilde (the paper, after (51)), H0 the
/// input matrix at the configuration q0.
Gains gains_from_ktilde(const Model& model, const VecIn& q0, const Eigen::VectorXd& P,
                        const Eigen::VectorXd& D, const Eigen::MatrixXd& Ktilde);

/// Zero gains (n x n): the feedforward alone, where the PD terms of (33) vanish anyway.
Gains zero_gains(const Model& model);

}  // namespace underact
