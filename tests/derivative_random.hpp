#pragma once
// check_random: every analytic derivative of a model against central differences at seeded
// random states, shared by the element tests of every dimension.
#include <gtest/gtest.h>

#include <random>

#include "helpers.hpp"
#include "underact/control/constraint_rates.hpp"
#include "underact/model/derivative_check.hpp"

namespace test {

// Central differences with step h = 1e-6: the truncation error h^2 |f'''| / 6 is below 1e-11
// for these elements on configurations whose point distances stay >= 0.3 m, and the round-off
// error eps |f| / h is about 1e-9 for |f| <= 10. A tolerance of 1e-7, relative to
// max(1, |analytic|), sits 100x above both; a wrong derivative (a missing factor 2, a sign, a
// transposed index) gives errors of order 1.
inline constexpr double kStep = 1e-6;
inline constexpr double kTol = 1e-7;

// The largest entry of a vector, 0 for an empty one (a model without constraints or inputs).
inline double largest(const Eigen::VectorXd& x) {
  return x.size() ? x.maxCoeff() : 0.0;
}

inline void check_random(const underact::Model& m, unsigned seed, int trials = 25,
                         double spread = 0.3) {
  std::mt19937 rng(seed);
  for (int k = 0; k < trials; ++k) {
    const Eigen::VectorXd q = m.initial_positions() + test::random_vector(rng, m.n(), spread);
    const Eigen::VectorXd v = test::random_vector(rng, m.n(), 2.0);
    const Eigen::VectorXd lambda = test::random_vector(rng, m.m(), 20.0);
    const Eigen::VectorXd u = test::random_vector(rng, m.l(), 50.0);
    const underact::DerivativeErrors e = check_derivatives(m, q, v, lambda, u, 0.3, kStep);
    EXPECT_LT(e.worst_relative(), kTol)
        << "trial " << k << ": Phi_q " << e.phi_q << ", phi_t " << e.phi_t << ", gamma " << e.gamma
        << ", dPhiT_lambda " << e.dPhiT_lambda << ", dHu " << e.dHu << ", dQe/dq " << e.dQe_dq
        << ", dQe/dv " << e.dQe_dv;
    EXPECT_EQ(e.step, kStep);
    // The matrix-free products equal the products with the assembled matrices: the same sums
    // in another order, so they agree to round-off (1e-12 relative to the largest term).
    Eigen::MatrixXd Pq(m.m(), m.n()), H(m.n(), m.l());
    Eigen::VectorXd fc(m.n()), fu(m.n());
    m.constraint_jacobian(q, 0.3, Pq);
    m.input_matrix(q, H);
    m.constraint_forces(q, 0.3, lambda, fc);
    m.input_forces(q, u, fu);
    Eigen::VectorXd pv(m.m());
    m.constraint_jacobian_times(q, 0.3, v, pv);
    const Eigen::VectorXd pv_ref = Pq * v;
    EXPECT_LE((pv - pv_ref).lpNorm<Eigen::Infinity>(),
              1e-12 * std::max(1.0, largest(Pq.cwiseAbs() * v.cwiseAbs())))
        << "trial " << k;
    // the full extension's terms at once: each the value of its own call, to the bit
    {
      const Eigen::VectorXd a = test::random_vector(rng, m.n(), 5.0);
      Eigen::VectorXd ph(m.m()), jv(m.m()), ja(m.m()), g(m.m()), f(m.n());
      Eigen::VectorXd ph1(m.m()), jv1(m.m()), ja1(m.m()), g1(m.m()), f1(m.n());
      m.constraint_residual_terms(q, 0.3, v, a, lambda, ph, jv, ja, g, f);
      m.phi(q, 0.3, ph1);
      m.constraint_jacobian_times(q, 0.3, v, jv1);
      m.constraint_jacobian_times(q, 0.3, a, ja1);
      m.gamma(q, v, 0.3, g1);
      m.constraint_forces(q, 0.3, lambda, f1);
      for (Eigen::Index i = 0; i < m.m(); ++i) {
        EXPECT_EQ(ph[i], ph1[i]) << "trial " << k;
        EXPECT_EQ(jv[i], jv1[i]) << "trial " << k;
        EXPECT_EQ(ja[i], ja1[i]) << "trial " << k;
        EXPECT_EQ(g[i], g1[i]) << "trial " << k;
      }
      for (Eigen::Index i = 0; i < m.n(); ++i) EXPECT_EQ(f[i], f1[i]) << "trial " << k;
    }
    // the constraints' rate derivatives (the full extension's and the projected servo
    // constraints' Newton matrix blocks: closed forms, or the element's differenced rows)
    // against central differences of the model's rows, at the step and tolerance above
    {
      const double t = 0.3;
      const Eigen::VectorXd a = test::random_vector(rng, m.n(), 5.0);
      const int mm = m.m(), n = m.n();
      Eigen::MatrixXd Vq(mm, n), Aq(mm, n), Gv(mm, n);
      underact::ConstraintRateWorkspace w;
      w.resize(n, mm);
      underact::constraint_rate_derivatives(m, t, q, v, a, Vq, Aq, Gv, w);
      Eigen::MatrixXd Vd(mm, n), Ad(mm, n), Gd(mm, n);
      Eigen::VectorXd pt(mm), g(mm), jv(mm), ja(mm), plus_v(mm), plus_a(mm), plus_g(mm);
      const auto rows = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv,
                            Eigen::VectorXd& ov, Eigen::VectorXd& oa, Eigen::VectorXd& og) {
        m.phi_t(qq, t, pt);
        m.gamma(qq, vv, t, g);
        m.constraint_jacobian_times(qq, t, vv, jv);
        m.constraint_jacobian_times(qq, t, a, ja);
        ov = jv + pt;
        oa = ja + g;
        og = g;
      };
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd qp = q, qm = q, vp = v, vm = v;
        qp[j] += kStep;
        qm[j] -= kStep;
        vp[j] += kStep;
        vm[j] -= kStep;
        Eigen::VectorXd ov, oa, og, ov2, oa2, og2;
        rows(qp, v, ov, oa, og);
        rows(qm, v, ov2, oa2, og2);
        Vd.col(j) = (ov - ov2) / (2 * kStep);
        Ad.col(j) = (oa - oa2) / (2 * kStep);
        rows(q, vp, ov, oa, og);
        rows(q, vm, ov2, oa2, og2);
        Gd.col(j) = (og - og2) / (2 * kStep);
      }
      const auto rel = [](const Eigen::MatrixXd& x, const Eigen::MatrixXd& ref) {
        double worst = 0.0;
        for (Eigen::Index i = 0; i < x.size(); ++i)
          worst = std::max(worst, std::abs(x(i) - ref(i)) / std::max(1.0, std::abs(x(i))));
        return worst;
      };
      EXPECT_LT(rel(Vq, Vd), kTol) << "trial " << k << ": d(Phi_q v + phi_t)/dq";
      EXPECT_LT(rel(Aq, Ad), kTol) << "trial " << k << ": d(Phi_q a + gamma)/dq";
      EXPECT_LT(rel(Gv, Gd), kTol) << "trial " << k << ": d gamma/dv";
    }
    const Eigen::VectorXd fc_ref = Pq.transpose() * lambda, fu_ref = H * u;
    EXPECT_LE((fc - fc_ref).lpNorm<Eigen::Infinity>(),
              1e-12 * std::max(1.0, largest(Pq.cwiseAbs().transpose() * lambda.cwiseAbs())))
        << "trial " << k;
    EXPECT_LE((fu - fu_ref).lpNorm<Eigen::Infinity>(),
              1e-12 * std::max(1.0, largest(H.cwiseAbs() * u.cwiseAbs())))
        << "trial " << k;
  }
}

}  // namespace test
