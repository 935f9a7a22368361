// The feedforward's own recursion (control/feedforward_recursion.hpp), what `underact check`
// reports on a control scenario: servo outputs the method can serve and those it cannot, on the
// cart-pole, and every shipped control scenario served at its own period.
#include <gtest/gtest.h>

#include <string>

#include "helpers.hpp"
#include "rows.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

// A shipped scenario, its text edited (`from` -> `to`), at another period and scheme.
scenario::ControlScenario edited(const char* file, const std::string& from, const std::string& to,
                                 double dt, DiscretisationKind kind) {
  std::string text = io::read_text_file(test::example(file));
  if (!from.empty()) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  scenario::ControlScenario s = io::read_control_scenario_text(text, test::example(file));
  s.gains_source = io::GainsSource::Given;  // the feedforward: no gains needed
  scenario::RunOptions o;
  o.dt = dt;
  o.discretisation = kind;
  return scenario::with_options(s, o);
}

double amplification(const scenario::ControlScenario& s) {
  const FeedforwardRecursion r =
      scenario::feedforward_recursion(s, std::max(1, static_cast<int>(std::lround(0.05 / s.dt))));
  return r.amplification();
}

constexpr auto BE = DiscretisationKind::BackwardEuler;
constexpr auto BDF2 = DiscretisationKind::Bdf2;

}  // namespace

TEST(FeedforwardRecursion, TheCartPoleIsServedWhereItsRunsAreRight) {
  // Hanging, the bob moved 0.3 m in 2 s: served at 10 ms with backward Euler (the run vouched
  // for, peak |F| 0.82 N), not with BDF2 at 2 ms (its run's F reaches 6 N and the error estimate
  // flags it). The inverted file's small move: served at 10 ms, not at 1 ms. The hanging task
  // inverted: served at no period.
  struct Case {
    const char* file;
    std::string from, to;
    double dt;
    DiscretisationKind kind;
    bool served;
  };
  const std::string big = "t1: 4.5, from: 0, to: 0.05", hanging_task = "t1: 2.5, from: 0, to: 0.3";
  for (const Case& k : {Case{"cart_pole_hanging.yaml", "", "", 0.01, BE, true},
                        Case{"cart_pole_hanging.yaml", "", "", 0.002, BDF2, false},
                        Case{"cart_pole_inverted.yaml", "", "", 0.01, BE, true},
                        Case{"cart_pole_inverted.yaml", "", "", 0.01, BDF2, true},
                        Case{"cart_pole_inverted.yaml", "", "", 0.001, BE, false},
                        Case{"cart_pole_inverted.yaml", big, hanging_task, 0.01, BE, false},
                        Case{"cart_pole_inverted.yaml", big, hanging_task, 0.005, BE, false},
                        Case{"cart_pole_inverted.yaml", big, hanging_task, 0.002, BDF2, false}}) {
    const scenario::ControlScenario s = edited(k.file, k.from, k.to, k.dt, k.kind);
    const double a = amplification(s);
    SCOPED_TRACE(std::string(k.file) + (k.from.empty() ? "" : " (0.3 m in 2 s)") + " " +
                 name_of(k.kind) + " dt " + std::to_string(k.dt));
    std::cout << "[ figures  ] " << k.file << (k.from.empty() ? "" : " (0.3 m in 2 s)") << " "
              << name_of(k.kind) << " dt " << k.dt << ": amplification " << a << "\n";
    if (k.served) {
      EXPECT_LE(a, 10.0);
      // and the run says the same: every row vouched for
      const RunSummary r = scenario::run_inverse(s).summary;
      EXPECT_EQ(r.status, Status::Ok) << r.reason;
    } else {
      EXPECT_GT(a, 10.0);
      const RunSummary r = scenario::run_inverse(s).summary;
      EXPECT_NE(r.status, Status::Ok);  // inaccurate, or a failed step
    }
  }
}

TEST(FeedforwardRecursion, EveryShippedControlScenarioIsServedAtItsPeriod) {
  for (const char* file : {"acroboter_planar.yaml", "acroboter_spatial_section6.yaml",
                           "acroboter_spatial_rectangle.yaml", "overhead_crane.yaml",
                           "cart_pole_hanging.yaml", "cart_pole_inverted.yaml"}) {
    scenario::ControlScenario s = io::read_control_scenario(test::example(file));
    s.gains_source = io::GainsSource::Given;
    const FeedforwardRecursion r =
        scenario::feedforward_recursion(s, std::max(1, static_cast<int>(std::lround(0.05 / s.dt))));
    ASSERT_EQ(r.status, Status::Ok) << file << ": " << r.reason;
    ASSERT_NE(r.worst(), nullptr);
    std::cout << "[ figures  ] " << file << ": largest radius " << r.worst()->radius << " at "
              << r.worst()->t << " s, amplification " << r.amplification() << "\n";
    EXPECT_LE(r.amplification(), 10.0) << file;
  }
}
