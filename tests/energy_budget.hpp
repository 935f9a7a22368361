#pragma once
// The energy budget of a model in motion: the kinetic and potential energy (gravity and the
// springs) less the work of the non-conservative forces, the inputs and the constraint forces
// stays constant, to the integrator's accuracy, for any model the elements make.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "underact/dynamics/simulator.hpp"

namespace test {

// E(t) - E(0) - the work of the non-conservative forces, the inputs and the constraint forces,
// the work integrated by Simpson's rule over the samples (fourth order, as RK4): the budget's
// largest miss over `seconds` with `samples` per second. `least` receives the least force of the
// elastic cables (the budget's order holds while none is slack).
inline double budget_miss(const underact::Model& m, const Eigen::VectorXd& q0,
                          const Eigen::VectorXd& v0, const Eigen::VectorXd& u, double seconds,
                          int samples, double* least = nullptr) {
  using namespace underact;
  SimulatorSettings s;
  s.substeps = 4;
  s.alpha = s.beta = 0.0;  // no Baumgarte terms: the constraint forces do no work but round-off
  Simulator sim(m, s);
  sim.reset(q0, v0, 0.0, true);
  const double h = 1.0 / samples;
  const int steps = static_cast<int>(std::lround(seconds * samples));
  Eigen::MatrixXd H(m.n(), m.l()), Pq(m.m(), m.n());
  auto power = [&]() {
    m.input_matrix(sim.q(), H);
    m.constraint_jacobian(sim.q(), sim.t(), Pq);
    return m.nonconservative_power(sim.q(), sim.v()) + u.dot(H.transpose() * sim.v()) -
           sim.lambda().dot(Pq * sim.v());
  };
  const double e0 = m.energy(sim.q(), sim.v());
  double work = 0.0, worst = 0.0, p0 = power();
  for (int k = 0; k + 1 < steps; k += 2) {
    EXPECT_EQ(sim.advance(u, h), Status::Ok);
    const double p1 = power();
    EXPECT_EQ(sim.advance(u, h), Status::Ok);
    const double p2 = power();
    work += h / 3.0 * (p0 + 4.0 * p1 + p2);
    p0 = p2;
    worst = std::max(worst, std::abs(m.energy(sim.q(), sim.v()) - e0 - work));
    if (least)
      for (const auto& f : m.forces())
        if (const auto* e = dynamic_cast<const MeasureForce*>(f.get()); e && e->law().tension_only)
          *least = std::min(*least, f->force(sim.q(), sim.v()));
  }
  return worst;
}

}  // namespace test
