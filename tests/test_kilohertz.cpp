// The spatial ACROBOTER from 10 ms down to 1 ms (docs/control.md, "From 10 ms to 1 ms"): both
// shipped spatial scenarios, closed loop and feedforward, backward Euler and BDF2, with what
// they ship (the full extension of the constraints, gains scheduled with the configuration and
// designed again for each period at the scenario's decay rate). A binary of its own, labelled
// slow: 16 closed loops, 16 feedforwards with their error estimates and 16 analyses along the
// path.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "helpers.hpp"
#include "rows.hpp"
#include "underact/control/path_stability.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

const double kPeriods[] = {0.01, 0.005, 0.0025, 0.001};
const DiscretisationKind kSchemes[] = {DiscretisationKind::BackwardEuler, DiscretisationKind::Bdf2};

scenario::ControlScenario at(const char* file, double dt, DiscretisationKind kind) {
  scenario::RunOptions o;
  o.dt = dt;
  o.discretisation = kind;
  return scenario::with_options(scenario::load_control_scenario(test::example(file)), o);
}

double figure(const Record& r, const std::string& name) {
  const Record::Entry* e = r.find(name);
  if (!e) ADD_FAILURE() << "no figure " << name;
  return e ? e->value : NAN;
}

// max |phi(q)| over the rows from t = 1 s on, q the columns with `prefix` (q: or qd:)
double phi_after_1s(const test::Rows& rows, const Model& model, const std::string& prefix) {
  Eigen::VectorXd q(model.n()), phi(model.m());
  double worst = 0.0;
  for (size_t r = 0; r < rows.rows.size(); ++r) {
    if (rows.rows[r][0] < 1.0) continue;
    for (int i = 0; i < model.n(); ++i) q[i] = rows.at(r, prefix + model.coordinate_names()[i]);
    model.phi(q, rows.rows[r][0], phi);
    worst = std::max(worst, phi.cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace

TEST(Kilohertz, TheSpatialClosedLoopsHoldFromTenMillisecondsToOne) {
  // Every run reaches its end, its cables pull throughout, the plant's |phi| <= 1e-10 after
  // 1 s; Section 6: every output's error over the last second <= 1e-4; the rectangle: the
  // SU's CG within 1 mm of its path throughout; and the frozen loop along the path (every 50 ms)
  // inside the unit circle (the part disturbances reach: with scheduled gains the feedforward's
  // own recursion is decoupled, and its radius is printed beside).
  for (const char* file : {"acroboter_spatial_section6.yaml", "acroboter_spatial_rectangle.yaml"})
    for (DiscretisationKind kind : kSchemes)
      for (double dt : kPeriods) {
        const std::string label =
            std::string(file) + " " + name_of(kind) + " dt " + std::to_string(dt);
        SCOPED_TRACE(label);
        const scenario::ControlScenario s = at(file, dt, kind);
        const Model& model = *s.model;
        test::Rows rows;
        const RunSummary r = scenario::run_simulate(s, &rows).summary;
        EXPECT_EQ(r.status, Status::Ok) << r.reason;
        EXPECT_NEAR(r.t_end, s.loop.t_end, 1e-9);
        EXPECT_GT(r.cable_tension_min, 0.0);
        EXPECT_LE(r.constraint_violation_max, 1e-10);
        EXPECT_LE(phi_after_1s(rows, *s.plant_model, "q:"), 1e-10);
        const bool section6 = std::string(file) == "acroboter_spatial_section6.yaml";
        double cg = 0.0, last = 0.0;
        for (int k = 0; k < model.output_count(); ++k) {
          last = std::max(last, r.output_error_abs_max_last_1s[k]);
          if (k < 3) cg = std::max(cg, r.output_error_abs_max[k]);  // x, y, z: the SU's CG
        }
        if (section6)
          EXPECT_LE(last, 1e-4);
        else
          EXPECT_LE(cg, 1e-3);
        const int every = static_cast<int>(std::lround(0.05 / dt));
        const PathStability p = scenario::stability_along_path(s, every);
        ASSERT_EQ(p.status, Status::Ok) << p.reason;
        ASSERT_NE(p.worst(), nullptr);
        EXPECT_LT(p.worst()->spectral_radius, 1.0) << "at t = " << p.worst()->t;
        // the feedforward's own recursion (decoupled: scheduled gains), reported beside it
        double ff = 0.0;
        for (const PathStabilityPoint& x : p.points) ff = std::max(ff, x.feedforward_radius);
        std::cout << "[ figures  ] " << label << ": closed loop " << name_of(r.status)
                  << ", least tension " << r.cable_tension_min << " N, max |phi| after 1 s "
                  << r.constraint_violation_max << ", last-second error " << last << ", CG error "
                  << cg << " m, largest radius along the path " << p.worst()->spectral_radius
                  << " at " << p.worst()->t << " s, the feedforward's own recursion " << ff << "\n";
      }
}

TEST(Kilohertz, TheSpatialFeedforwardsHoldFromTenMillisecondsToOne) {
  // Every feedforward reaches its end with every row vouched for by its error estimate, its
  // cables pulling and |phi(q^d)| <= 1e-10 after 1 s; and Section 6's climber converges to the
  // spatial double pendulum's closed form at the scheme's order from 10 ms down to 1 ms with no
  // floor: each ratio of errors within 20 % of (h/h')^p (p = 1, 2; the leading term dominates,
  // the next one is O(h) smaller).
  for (const char* file : {"acroboter_spatial_section6.yaml", "acroboter_spatial_rectangle.yaml"})
    for (DiscretisationKind kind : kSchemes) {
      double err[4];
      for (int i = 0; i < 4; ++i) {
        const double dt = kPeriods[i];
        const std::string label =
            std::string(file) + " " + name_of(kind) + " dt " + std::to_string(dt);
        SCOPED_TRACE(label);
        const scenario::ControlScenario s = at(file, dt, kind);
        test::Rows rows;
        const RunSummary r = scenario::run_inverse(s, &rows).summary;
        EXPECT_EQ(r.status, Status::Ok) << r.reason;
        EXPECT_NEAR(r.t_end, s.loop.t_end, 1e-9);
        EXPECT_EQ(r.error_estimate.rows_over, 0);
        EXPECT_GT(r.cable_tension_min, 0.0);
        const double phi = phi_after_1s(rows, *s.model, "qd:");
        EXPECT_LE(phi, 1e-10);
        err[i] = s.reference.enabled
                     ? figure(r.reference_figures, "climber_vs_double_pendulum_closed_form_abs_max")
                     : NAN;
        std::cout << "[ figures  ] " << label << ": feedforward " << name_of(r.status)
                  << ", worst estimate ratio " << r.error_estimate.worst_ratio << ", least tension "
                  << r.cable_tension_min << " N, max |phi(q^d)| after 1 s " << phi
                  << ", climber vs the double pendulum " << err[i] << " m\n";
      }
      if (std::string(file) != "acroboter_spatial_section6.yaml") continue;
      const double p = kind == DiscretisationKind::BackwardEuler ? 1.0 : 2.0;
      for (int i = 0; i < 3; ++i) {
        const double expected = std::pow(kPeriods[i] / kPeriods[i + 1], p);
        EXPECT_NEAR(err[i] / err[i + 1], expected, 0.2 * expected)
            << name_of(kind) << " from " << kPeriods[i] << " to " << kPeriods[i + 1];
      }
    }
}

TEST(Kilohertz, TheBdf2StepAt1msDoesNotRefreshItsMatrixForNoise) {
  // At 1 ms the spatial robot's scaled Newton matrices reach a condition of 1e11 with BDF2, and
  // the updates made from residuals at round-off are noise of about the step tolerance (1e-6).
  // Judged as contractions, they refreshed the matrix 1.5 times a step; an update from a
  // residual at round-off that leaves it there is not judged so, and two that do not shrink end
  // the step (docs/control.md, "Newton"). Over the first 3 s, with the simplified Newton's
  // stop on its error estimate and a new matrix's first update not judged against the old
  // matrix's, 0.079 matrices a step (measured; 0.132 with noise judged as contraction again,
  // mutation 104; 0.84 without the two rules, 1.44 without the noise rule as well): fewer than
  // 0.1, every step converged.
  scenario::ControlScenario s =
      at("acroboter_spatial_section6.yaml", 0.001, DiscretisationKind::Bdf2);
  s.loop.t_end = 3.0;
  const RunSummary r = scenario::run_simulate(s, nullptr).summary;
  ASSERT_EQ(r.status, Status::Ok) << r.reason;
  EXPECT_LT(r.newton_matrices_per_step, 0.1);
  std::cout << "[ figures  ] spatial Section 6, BDF2 at 1 ms, first 3 s: "
            << r.newton_matrices_per_step << " Newton matrices per step, "
            << r.round_off_floor_steps << " of " << r.steps << " steps at the round-off floor\n";
}
