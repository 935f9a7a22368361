// Stability along the path (control/path_stability.hpp): the sampled closed loop linearised at
// instants of the task, on the spatial ACROBOTER whose loop fails at 5 ms while the rest is
// stable.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "underact/control/path_stability.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

TEST(PathStability, PredictsTheSpatialFailureAtFiveMilliseconds) {
  // The spatial Section 6 closed loop with `gains: lqr` designed at 5 ms and fixed at H0
  // (K_P = H0 A, the paper's mapping) loses a cable (T1 at 5.775 s) after its climber inputs
  // alternate in sign and grow by about 1.65 a step; at rest the loop is stable (radius 0.979).
  // Linearised along the task the frozen loop must show it before the run: a radius above 1 (a
  // negative real eigenvalue, frequency pi/dt) between 5.5 and 5.9 s, of the climber's end
  // point. With the gains scheduled (K_P = H(q^d) A, as shipped), and with the fixed gains at
  // 10 ms, none; and the closed loop then runs through. (From t = 5 s to 6 s, every 5th
  // instant: the start settles there as anywhere.)
  struct Case {
    double dt;
    GainSchedule schedule;
  };
  double tau2_peak[3] = {0, 0, 0};
  int i = 0;
  for (const Case& k : {Case{0.005, GainSchedule::Fixed}, Case{0.005, GainSchedule::Desired},
                        Case{0.01, GainSchedule::Fixed}}) {
    scenario::ControlScenario s =
        scenario::load_control_scenario(test::example("acroboter_spatial_section6.yaml"));
    s.gain_schedule = k.schedule;
    s.design.along_path = false;  // the gains of the start rest, mapped by the schedule
    // weighed 1/(1 unit)^2 per input, as before Bryson's rule (whose softer cable gains hold
    // here even mapped with H0: radius 0.986 at 5 ms)
    s.design.input_weights = Eigen::VectorXd::Ones(s.model->l());
    scenario::RunOptions o;
    o.dt = k.dt;
    s = scenario::with_options(s, o);  // the gains designed again for dt and the schedule
    scenario::ControlScenario path = s;
    path.t_start = 5.0;
    path.loop.t_end = 6.0;
    const PathStability r = scenario::stability_along_path(path, 5);
    ASSERT_EQ(r.status, Status::Ok) << r.reason;
    ASSERT_NE(r.worst(), nullptr);
    const PathStabilityPoint& worst = *r.worst();
    s.loop.t_end = 6.5;
    const RunSummary run = scenario::run_simulate(s).summary;
    tau2_peak[i++] = run.input_abs_max[s.model->input_index("tau2")];
    std::cout << "[ figures  ] spatial Section 6 at " << k.dt << " s, gains " << name_of(k.schedule)
              << ": largest radius along the path " << worst.spectral_radius
              << " at t = " << worst.t << " s; the closed loop to 6.5 s: " << name_of(run.status)
              << " at " << run.t_end << " s, peak |tau2| " << tau2_peak[i - 1] << " N m\n";
    if (k.dt == 0.01 || k.schedule == GainSchedule::Desired) {
      EXPECT_LT(worst.spectral_radius, 1.0);
      EXPECT_EQ(run.status, Status::Ok) << run.reason;
      continue;
    }
    EXPECT_GT(worst.spectral_radius, 1.3);
    EXPECT_GT(worst.t, 5.5);
    EXPECT_LT(worst.t, 5.9);
    EXPECT_NEAR(worst.frequency, M_PI / k.dt, 1e-6 / k.dt);  // sign-alternating
    EXPECT_EQ(worst.dominant_mode.rfind("xE", 0), 0u) << worst.dominant_mode;
    // before the motion the frozen loop is the rest's
    EXPECT_LT(r.points.front().spectral_radius, 1.0);
  }
  // The growth the fixed gains' radius predicts: the climber's torque swings by an order of
  // magnitude and more beyond the feedforward's few N m, to which the scheduled gains keep it.
  // How far depends on what seeds the sign-alternating mode (at 2.5 ms and with BDF2 a cable
  // goes slack first): 300 N m (55 times) with Newton's stop taking theta at least
  // reuse_contraction, thousands of N m and a divergence at 6.4 s before.
  EXPECT_GT(tau2_peak[0], 10.0 * tau2_peak[1]);
  EXPECT_LT(tau2_peak[1], 2.0 * tau2_peak[2]);
}

TEST(PathStability, TheGainsMappedAtTheMovingConfigurationHoldThere) {
  // The cause of the 5 ms growth: the gains K_P = H0 A, K_D = H0 B are mapped with H0 = H(q) at
  // the initial configuration, and the climber's links turn away from it during the
  // transition. Mapped with H at the configuration the feedforward has at 5.75 s (the same
  // LQR A, B), the frozen loop there is the rest's again (radius below 1), where with the
  // initial H0 it is 1.60.
  scenario::ControlScenario s =
      scenario::load_control_scenario(test::example("acroboter_spatial_section6.yaml"));
  s.gain_schedule = GainSchedule::Fixed;  // the mapping whose configuration is in question
  s.design.along_path = false;            // of the gains of one rest
  s.design.input_weights = Eigen::VectorXd::Ones(s.model->l());  // 1/(1 unit)^2, as before
  scenario::RunOptions o;
  o.dt = 0.005;
  s = scenario::with_options(s, o);
  auto ff = scenario::make_controller(s, s.task, zero_gains(*s.model), s.dt);
  ff->initialise(s.t_start);
  while (ff->t() < 5.75 - 1e-9) {
    const Eigen::VectorXd q = ff->q_desired(), v = ff->v_desired();
    ASSERT_EQ(ff->step(q, v), Status::Ok);
  }
  s.t_start = 5.745;
  s.loop.t_end = 5.755;
  const PathStability initial = scenario::stability_along_path(s, 1);
  s.gain_configuration = ff->q_desired();
  s.gains = scenario::lqr_gains(s);
  const PathStability moving = scenario::stability_along_path(s, 1);
  ASSERT_EQ(initial.status, Status::Ok) << initial.reason;
  ASSERT_EQ(moving.status, Status::Ok) << moving.reason;
  ASSERT_TRUE(initial.worst() && moving.worst());
  std::cout << "[ figures  ] frozen radius over [5.745, 5.755] s at 5 ms: H0 initial "
            << initial.worst()->spectral_radius << ", H0 at the 5.75 s configuration "
            << moving.worst()->spectral_radius << "\n";
  EXPECT_GT(initial.worst()->spectral_radius, 1.3);
  EXPECT_LT(moving.worst()->spectral_radius, 1.0);
}

// With integral action (the robust example: K_I on every output) the analysis along the path
// carries the integral's states, zero along the nominal motion. About a task held at the rest
// the frozen loop at every instant is the resting one: the same state dimension, and the same
// radius as `stability` to the differencing's error (both linearise the plant by central
// differences of step 1e-6: truncation O(1e-12) and round-off O(1e-10) in the map, which a simple
// eigenvalue's modulus follows linearly; 1e-8 leaves a hundredfold margin).
TEST(PathStability, WithIntegralActionAboutTheRestItIsTheRestsLoop) {
  scenario::ControlScenario s =
      scenario::load_control_scenario(test::example("acroboter_planar_robust.yaml"));
  ASSERT_TRUE(s.gains.integral());
  s.task = scenario::resting_task(s);
  s.loop.t_end = s.t_start + 0.5;
  const StabilityResult rest = scenario::stability(s);
  const PathStability path = scenario::stability_along_path(s, 10);
  ASSERT_EQ(path.status, Status::Ok) << path.reason;
  ASSERT_EQ(path.points.size(), 5u);
  EXPECT_EQ(path.state_dimension, rest.state_dimension);
  for (const PathStabilityPoint& p : path.points)
    EXPECT_NEAR(p.spectral_radius, rest.spectral_radius, 1e-8) << "t = " << p.t;
}
