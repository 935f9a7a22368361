#pragma once
/// \file model/derivative_check.hpp
/// Central finite-difference check of every analytic derivative a Model supplies; usable on
/// any user model (tests call it for each element kind at seeded random configurations).

#include "underact/model/model.hpp"

namespace underact {

/// Max absolute deviation between analytic and finite-difference values, and the largest
/// magnitude of the analytic value (for relative comparison), per quantity.
struct DerivativeErrors {
  double step = 0.0;                      ///< finite-difference step used
  double phi_q = 0.0, phi_q_scale = 0.0;  ///< Phi_q vs d phi/dq
  double phi_t = 0.0, phi_t_scale = 0.0;  ///< phi_t vs d phi/dt
  double gamma = 0.0, gamma_scale = 0.0;  ///< gamma vs d/de [Phi_q v + phi_t](q + e v, t + e)
  double dPhiT_lambda = 0.0, dPhiT_lambda_scale = 0.0;  ///< vs d(Phi_q^T lambda)/dq
  double dHu = 0.0, dHu_scale = 0.0;                    ///< vs d(H u)/dq
  double dQe_dq = 0.0, dQe_dq_scale = 0.0;  ///< the force elements' dQ_e/dq vs differences
  double dQe_dv = 0.0, dQe_dv_scale = 0.0;  ///< dQ_e/dv vs differences
  /// Largest of the errors, each divided by max(1, its scale).
  double worst_relative() const;
};

/// Compares each analytic derivative with a central difference of step `step` (truncation
/// error O(step^2), round-off O(eps/step)). q, v (n), lambda (m), u (l).
DerivativeErrors check_derivatives(const Model& model, const VecIn& q, const VecIn& v,
                                   const VecIn& lambda, const VecIn& u, double t = 0.0,
                                   double step = 1e-6);

}  // namespace underact
