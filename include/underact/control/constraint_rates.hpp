#pragma once
/// \file control/constraint_rates.hpp
/// The derivatives of the constraints' velocity and acceleration rows, for the formulations that
/// impose them (the full extension, the projected servo constraints). In closed form for the
/// elements that have one (distances, dot products, linear drives: Phi_q affine in q and gamma
/// free of q, docs/control.md, "The rate derivatives in closed form"); by central differences of
/// the element's own rows for the others (ropes, length drives).
#include <Eigen/Core>

#include "underact/model/model.hpp"

namespace underact {

/// Scratch of constraint_rate_derivatives (m and n values), sized once.
struct ConstraintRateWorkspace {
  Eigen::VectorXd pt, gam, vm, vp, qd, yd;
  void resize(int n, int m) {
    pt = gam = vm = vp = Eigen::VectorXd::Zero(m);
    qd = yd = Eigen::VectorXd::Zero(n);
  }
};

/// Vq = d(Phi_q y + phi_t)/dq and Aq = d(Phi_q a + gamma(q, y))/dq at fixed y, a, and
/// Gy = d gamma/dy (m x n each): each element's rows in closed form
/// (ConstraintElement::add_rate_derivatives) or else by central differences with the step
/// 1e-3 max(1, |x|) of each coordinate. No allocation.
void constraint_rate_derivatives(const Model& model, double t, const VecIn& q, const VecIn& y,
                                 const VecIn& a, MatOut Vq, MatOut Aq, MatOut Gy,
                                 ConstraintRateWorkspace& w);

}  // namespace underact
