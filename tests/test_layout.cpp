// An inverse that does not depend on where a body's points sit (docs/control.md, "Servo
// constraints without a choice of coordinates"). One robot, its spatial body written in five
// layouts (four points on its axes; four other points; those in reverse order under other
// names; a point and three unit vectors; two points and two vectors), the same task: the
// projected servo constraints give the same inputs.
// - A body hoisted on a cable from a swinging connector, its attitude held by fans and torques,
//   turned by more than 45 degrees about two axes while it moves: the same inputs to 1e-8 of
//   each input's peak, at 10 ms and 1 ms, backward Euler and BDF2.
// - A quadrotor carrying a load on a rigid link (after Sreenath, Lee & Kumar 2013), flown round
//   a circle that tilts it by 51 degrees about every horizontal axis: the same inputs to their
//   round-off floor (its torques are fourth differences of the positions).
// - The spatial ACROBOTER with its swinging unit's points moved: the shipped inputs.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "helpers.hpp"
#include "underact/control/controller.hpp"
#include "underact/model/builder.hpp"
#include "underact/scenario/control_scenario.hpp"
#include "underact/studies/feedforward.hpp"

using namespace underact;
using test::vec;

namespace {

constexpr double kPi = 3.14159265358979323846;

SpatialVector sv(const Eigen::Vector3d& v) {
  return vec({v.x(), v.y(), v.z()});
}

enum class Layout { Axes, Frame, FrameReversed, PointAndVectors, TwoAndTwo };
const Layout kLayouts[] = {Layout::Axes, Layout::Frame, Layout::FrameReversed,
                           Layout::PointAndVectors, Layout::TwoAndTwo};
const char* name_of_layout(Layout l) {
  switch (l) {
    case Layout::Axes:
      return "four points on its axes";
    case Layout::Frame:
      return "four points of its frame";
    case Layout::FrameReversed:
      return "the four in reverse order, other names";
    case Layout::PointAndVectors:
      return "a point and three vectors";
    case Layout::TwoAndTwo:
      return "two points and two vectors";
  }
  return "";
}

// The body `name` in `layout` (body frame: `frame` the four points of the Frame layouts, the
// others about the origin), its frame at `at` unrotated at the start, with mass, CG and inertia.
void add_body(ModelBuilder& b, const std::string& name, Layout layout,
              const std::vector<Eigen::Vector3d>& frame, const Eigen::Vector3d& at, double mass,
              const Eigen::Vector3d& cg, const Eigen::Vector3d& inertia) {
  RigidBody3DSpec s;
  s.name = name;
  auto point = [&](const std::string& p, const Eigen::Vector3d& rho) {
    b.add_point(p, {p + "x", p + "y", p + "z"});
    b.set_initial_position(p + "x", at.x() + rho.x())
        .set_initial_position(p + "y", at.y() + rho.y())
        .set_initial_position(p + "z", at.z() + rho.z());
    s.points.push_back(p);
    s.positions.push_back(sv(rho));
  };
  auto vector = [&](const std::string& v, const Eigen::Vector3d& d) {
    b.add_vector(v, {v + "x", v + "y", v + "z"}, sv(d));
    s.vectors.push_back({v});
    s.directions.push_back(sv(d));
  };
  const double a = 0.2;
  switch (layout) {
    case Layout::Axes:
      point(name + "_O", {0, 0, 0});
      point(name + "_X", {a, 0, 0});
      point(name + "_Y", {0, a, 0});
      point(name + "_Z", {0, 0, a});
      break;
    case Layout::Frame:
      for (int k = 0; k < 4; ++k) point(name + "_P" + std::to_string(k + 1), frame[k]);
      break;
    case Layout::FrameReversed:
      for (int k = 3; k >= 0; --k) point("corner_" + name + std::to_string(9 - k), frame[k]);
      break;
    case Layout::PointAndVectors:
      point(name + "_O", {0, 0, 0});
      vector(name + "_ex", {1, 0, 0});
      vector(name + "_ey", {0, 1, 0});
      vector(name + "_ez", {0, 0, 1});
      break;
    case Layout::TwoAndTwo:
      point(name + "_T", {0, 0, 0.1});
      point(name + "_B", {0.05, 0, -0.1});
      vector(name + "_u", Eigen::Vector3d(1, 1, 0).normalized());
      vector(name + "_w", Eigen::Vector3d(-1, 1, 0.2).normalized());
      break;
  }
  s.mass = mass;
  s.cg = sv(cg);
  s.inertia = inertia.asDiagonal();
  b.add_rigid_body_3d(s);
}

// The largest relative difference of each input between two runs, against its peak in `ref`.
Eigen::VectorXd input_differences(const FeedforwardRun& ref, const FeedforwardRun& run) {
  const Eigen::VectorXd peak = ref.u.cwiseAbs().colwise().maxCoeff();
  return (run.u - ref.u).cwiseAbs().colwise().maxCoeff().transpose().cwiseQuotient(peak);
}

FeedforwardRun feedforward(const Model& m, const Task& task, double dt, DiscretisationKind d,
                           double t_end) {
  ControllerSettings cs;
  cs.formulation = Formulation::Full;
  cs.servo_constraints = ServoConstraints::Projected;
  cs.discretisation = Discretisation::of(d);
  // Newton to a relative error of 1e-11 left in z (the last update, or its estimate after it):
  // the layouts' iterates differ (their scaling does), their limits do not
  cs.newton.step_tolerance = 1e-11;
  const auto c = make_controller(m, task, zero_gains(m), dt, cs);
  return run_feedforward(*c, 0.0, t_end);
}

// ---- the hoisted body --------------------------------------------------------------------------

// A 5 kg body (its frame at the plate's centre O, the CG 0.1 m below) hangs by a cable from a
// 0.5 kg connector that hangs by a cable from an anchor; two fans in its plate and three torques
// hold its attitude. Outputs: the CG, the plate normal's horizontal components, the yaw measure
// and the connector's height above the CG; the connector's swing is what the dynamics decide.
Model hoisted(Layout layout) {
  ModelBuilder b(3, "hoisted");
  b.add_anchor("A", vec({0, 0, 0}));
  b.add_point("C", {"xC", "yC", "zC"}, 0.5);
  b.set_initial_position("zC", -1.0);
  b.add_cable("T0", "A", "C");
  const double R = 0.25;
  const std::vector<Eigen::Vector3d> outlets{{R, 0, 0},
                                             {-R / 2, R * std::sqrt(3) / 2, 0},
                                             {-R / 2, -R * std::sqrt(3) / 2, 0},
                                             {0, 0, -0.2}};
  add_body(b, "SU", layout, outlets, {0, 0, -1.45}, 5.0, {0, 0, -0.1}, {0.129, 0.129, 0.225});
  b.add_body_vector("n", "SU", vec({0, 0, 1}));
  b.add_body_vector("e1", "SU", vec({1, 0, 0}));
  b.add_body_point("hook", "SU", vec({0, 0, -0.1}));
  b.add_cable("T1", "C", "hook");
  b.add_body_force("F_xi", "SU", vec({0, 0, 0}), vec({1, 0, 0}));
  b.add_body_force("F_eta", "SU", vec({0, 0, 0}), vec({0, 1, 0}));
  b.add_body_torque("M_xi", "SU", vec({1, 0, 0}));
  b.add_body_torque("M_eta", "SU", vec({0, 1, 0}));
  b.add_body_torque("M_zeta", "SU", vec({0, 0, 1}));
  b.add_output("x", "SU.cg.x");
  b.add_output("y", "SU.cg.y");
  b.add_output("z", "SU.cg.z");
  b.add_output("n_x", "n.x");
  b.add_output("n_y", "n.y");
  b.add_output("yaw", "e1.y");
  b.add_output("h_cc", "zC - SU.cg.z");
  return b.build();
}

// Out 0.3 m along x and back, 0.2 m along y and back, the plate tilted until its normal has
// n_x = 0.8 (53 degrees about y) and then n_y = 0.5 (the tilt about x 56 degrees), yawed by
// e1 . y = 0.3 and back to 0.
Task hoisted_task() {
  auto moves = [](double from, std::vector<std::array<double, 3>> m) {
    std::vector<double> starts{0.0};
    std::vector<TrajectoryPtr> pieces{constant(from)};
    double at = from;
    for (const auto& [t0, t1, to] : m) {
      starts.push_back(t0);
      pieces.push_back(rest_to_rest(t0, t1, at, to, 6));
      at = to;
    }
    return std::make_shared<Piecewise>(starts, pieces);
  };
  Task t;
  t.outputs = {moves(0, {{1, 3, 0.3}, {4, 6, 0}}),
               moves(0, {{2, 4, 0.2}, {4.5, 6.5, 0}}),
               constant(-1.55),
               moves(0, {{1, 3, 0.8}}),
               moves(0, {{4, 6, 0.5}}),
               moves(0, {{2, 5, 0.3}}),
               constant(0.5)};
  return t;
}

}  // namespace

TEST(Layout, AHoistedBodysInputsDoNotDependOnItsLayout) {
  // the tilts the task asks: asin(0.8) about y, atan2(0.5, n_z) about x
  const double nz = std::sqrt(1.0 - 0.8 * 0.8 - 0.5 * 0.5);
  EXPECT_GT(std::asin(0.8), kPi / 4);
  EXPECT_GT(std::atan2(0.5, nz), kPi / 4);
  for (const double dt : {0.01, 0.001}) {
    for (const DiscretisationKind d :
         {DiscretisationKind::BackwardEuler, DiscretisationKind::Bdf2}) {
      const Model ref_model = hoisted(Layout::Frame);
      const FeedforwardRun ref = feedforward(ref_model, hoisted_task(), dt, d, 7.0);
      ASSERT_EQ(ref.status, Status::Ok) << "dt " << dt << " " << name_of(d);
      for (const Layout layout : kLayouts) {
        if (layout == Layout::Frame) continue;
        const Model m = hoisted(layout);
        const FeedforwardRun run = feedforward(m, hoisted_task(), dt, d, 7.0);
        ASSERT_EQ(run.status, Status::Ok) << name_of_layout(layout) << ", dt " << dt;
        const Eigen::VectorXd rel = input_differences(ref, run);
        for (int k = 0; k < m.l(); ++k)
          EXPECT_LT(rel[k], 1e-8) << name_of_layout(layout) << ", dt " << dt << " " << name_of(d)
                                  << ", " << m.input_names()[k];
      }
    }
  }
}

namespace {

// ---- the quadrotor with a slung load -----------------------------------------------------------

// sin and cos of a series u: s' = c u', c' = -s u', coefficient by coefficient.
std::pair<Taylor, Taylor> sin_cos(const Taylor& u) {
  Taylor sn, cs;
  sn.c[0] = std::sin(u.c[0]);
  cs.c[0] = std::cos(u.c[0]);
  for (int k = 1; k <= kMaxDerivative; ++k) {
    double a = 0.0, b = 0.0;
    for (int i = 1; i <= k; ++i) {
      a += i * u.c[i] * cs.c[k - i];
      b -= i * u.c[i] * sn.c[k - i];
    }
    sn.c[k] = a / k;
    cs.c[k] = b / k;
  }
  return {sn, cs};
}

// The angle round a circle flown at the rate omega, spun up from rest over [t0, t0 + T] and
// down again over [t1, t1 + T] with the c6 rest-to-rest shape of the rate.
class CircleAngle final : public Trajectory {
 public:
  CircleAngle(double omega, double t0, double t1, double T) : w_(omega), t0_(t0), t1_(t1), T_(T) {
    // P(s) = int_0^s sigma, sigma the rest-to-rest polynomial of order 6
    const std::vector<double> a = rest_to_rest_coefficients(6);
    for (size_t k = 0; k < a.size(); ++k) p_.push_back(a[k] / static_cast<double>(k + 1));
  }
  Taylor expand(double t) const override {
    const Taylor x = Taylor::variable(t);
    const double up = T_ * P(Taylor::constant(1.0)).c[0];  // the angle / omega of the spin-up
    Taylor th;
    if (t <= t0_)
      th = Taylor::constant(0.0);
    else if (t <= t0_ + T_)
      th = T_ * P((x - t0_) / T_);
    else if (t <= t1_)
      th = up + (x - (t0_ + T_));
    else if (t <= t1_ + T_)
      th = up + (t1_ - t0_ - T_) + (x - t1_) - T_ * P((x - t1_) / T_);
    else
      th = Taylor::constant(t1_ - t0_);
    return th * w_;
  }

 private:
  // P(s) = s (p_0 + s (p_1 + ...)) by Horner's rule on the series
  Taylor P(const Taylor& s) const {
    Taylor r = Taylor::constant(p_.back());
    for (int k = static_cast<int>(p_.size()) - 2; k >= 0; --k)
      r = r * s + p_[static_cast<size_t>(k)];
    return r * s;
  }
  double w_, t0_, t1_, T_;
  std::vector<double> p_;
};

// R sin(theta) or R (1 - cos(theta)) along the circle's angle.
class OnCircle final : public Trajectory {
 public:
  OnCircle(TrajectoryPtr theta, double radius, bool y) : th_(std::move(theta)), R_(radius), y_(y) {}
  Taylor expand(double t) const override {
    const auto [sn, cs] = sin_cos(th_->expand(t));
    return y_ ? R_ * (1.0 - cs) : R_ * sn;
  }

 private:
  TrajectoryPtr th_;
  double R_;
  bool y_;
};

// The quadrotor (0.5 kg, inertia diag(2.32e-3, 2.32e-3, 4e-3) kg m^2 about its centre) with a
// 0.087 kg load on a 1 m link, the load below it at the start. Inputs: the thrust along the
// body's z axis and the torques about its three axes; outputs: the load's position and the
// yaw measure e1 . y.
Model quadrotor(Layout layout) {
  ModelBuilder b(3, "quadrotor");
  const double a = 0.2;
  const std::vector<Eigen::Vector3d> x_frame{
      {a, a, 0.02}, {-a, a, -0.02}, {-a, -a, 0.02}, {0.03, -0.01, -0.1}};
  add_body(b, "Q", layout, x_frame, {0, 0, 0}, 0.5, {0, 0, 0}, {2.32e-3, 2.32e-3, 4.0e-3});
  b.add_body_point("centre", "Q", vec({0, 0, 0}));
  b.add_body_vector("e1", "Q", vec({1, 0, 0}));
  b.add_body_force("thrust", "Q", vec({0, 0, 0}), vec({0, 0, 1}));
  b.add_body_torque("M_x", "Q", vec({1, 0, 0}));
  b.add_body_torque("M_y", "Q", vec({0, 1, 0}));
  b.add_body_torque("M_z", "Q", vec({0, 0, 1}));
  b.add_point("L", {"xL", "yL", "zL"}, 0.087);
  b.set_initial_position("zL", -1.0);
  b.add_distance("link", "centre", "L", 1.0);
  b.add_output("x_L", "L.x");
  b.add_output("y_L", "L.y");
  b.add_output("z_L", "L.z");
  b.add_output("yaw", "e1.y");
  return b.build();
}

// The load round a circle of radius 2 m at 6.3 m/s (its acceleration 2 g), spun up over
// [0.5, 2.5] s and down over [5.5, 7.5] s, from hover to hover, the heading fixed.
Task circle() {
  const double R = 2.0, v = 6.3;
  const auto theta = std::make_shared<CircleAngle>(v / R, 0.5, 5.5, 2.0);
  Task t;
  t.outputs = {std::make_shared<OnCircle>(theta, R, false),
               std::make_shared<OnCircle>(theta, R, true), constant(-1.0), constant(0.0)};
  return t;
}

// The largest tilts of the Frame layout's body z axis towards x and towards y along a run, rad:
// its rotation R = W B^-1 from the basic points' differences W and their body-frame ones B.
std::pair<double, double> tilts(const FeedforwardRun& run) {
  const double a = 0.2;
  const std::vector<Eigen::Vector3d> b{
      {a, a, 0.02}, {-a, a, -0.02}, {-a, -a, 0.02}, {0.03, -0.01, -0.1}};
  Eigen::Matrix3d B;
  for (int k = 0; k < 3; ++k) B.col(k) = b[k + 1] - b[0];
  double tx = 0.0, ty = 0.0;
  for (Eigen::Index i = 0; i < run.q.rows(); ++i) {
    Eigen::Matrix3d W;
    for (int k = 0; k < 3; ++k)
      W.col(k) =
          run.q.row(i).segment<3>(3 * (k + 1)).transpose() - run.q.row(i).segment<3>(0).transpose();
    const Eigen::Vector3d up = W * B.inverse() * Eigen::Vector3d::UnitZ();
    tx = std::max(tx, std::abs(std::atan2(up.x(), up.z())));
    ty = std::max(ty, std::abs(std::atan2(up.y(), up.z())));
  }
  return {tx, ty};
}

}  // namespace

TEST(Layout, TheQuadrotorsInputsAgreeForEveryLayoutToTheirRoundOffFloor) {
  // Its attitude follows the load's fourth derivative through two differenced chains (the
  // quadrotor's position on the link's sphere, then its attitude): the torques carry round-off
  // eps/h^4 of the positions, relative 1e-8 to 1e-7 at 10 ms (measured), which the layouts' runs
  // carry each their own of. The thrust agrees to 1e-12.
  for (const DiscretisationKind d : {DiscretisationKind::BackwardEuler, DiscretisationKind::Bdf2}) {
    const FeedforwardRun ref = feedforward(quadrotor(Layout::Frame), circle(), 0.01, d, 8.0);
    ASSERT_EQ(ref.status, Status::Ok) << name_of(d);
    const auto [tx, ty] = tilts(ref);
    EXPECT_GT(tx, 50 * kPi / 180) << "tilt about y";
    EXPECT_GT(ty, 50 * kPi / 180) << "tilt about x";
    EXPECT_LT(std::max(tx, ty), kPi / 2);  // and never upside down
    for (const Layout layout : kLayouts) {
      if (layout == Layout::Frame) continue;
      const Model m = quadrotor(layout);
      const FeedforwardRun run = feedforward(m, circle(), 0.01, d, 8.0);
      ASSERT_EQ(run.status, Status::Ok) << name_of_layout(layout) << " " << name_of(d);
      const Eigen::VectorXd rel = input_differences(ref, run);
      EXPECT_LT(rel[0], 1e-11) << name_of_layout(layout) << " " << name_of(d) << ", thrust";
      for (int k = 1; k < m.l(); ++k)
        EXPECT_LT(rel[k], 1e-6) << name_of_layout(layout) << " " << name_of(d) << ", "
                                << m.input_names()[k];
    }
  }
}

namespace {

// ---- the spatial ACROBOTER ---------------------------------------------------------------------

// The feedforward of a shipped spatial scenario with the projected servo constraints, its model
// file replaced by `model` (tests/data/layouts/: the same robot, the swinging unit on other
// basic elements; empty: the shipped one).
FeedforwardRun acroboter(const std::string& scenario, const std::string& model, double dt) {
  std::ifstream in(test::example(scenario));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str(), source = test::example(scenario);
  if (!model.empty()) {
    // the model reference, `model: acroboter_spatial.yaml` or `file: acroboter_spatial.yaml`
    const std::string shipped = " acroboter_spatial.yaml";
    size_t at = yaml.find("model:" + shipped);
    if (at == std::string::npos) at = yaml.find("file:" + shipped);
    EXPECT_NE(at, std::string::npos) << scenario;
    at = yaml.find(shipped, at);
    yaml.replace(at + 1, shipped.size() - 1, model);
    source = test::data("layouts/" + scenario);
  }
  scenario::ControlScenario s = scenario::load_control_scenario_text(yaml, source);
  s.controller.servo_constraints = ServoConstraints::Projected;
  s.controller.newton.step_tolerance = 1e-11;  // Newton's limit, not its iterates
  const Gains zero = zero_gains(*s.model);
  auto c = scenario::make_controller(s, s.task, zero, dt);
  return run_feedforward(*c, s.t_start, s.loop.t_end);
}

}  // namespace

TEST(Layout, TheSpatialAcroboterWithItsSwingingUnitsPointsMovedGivesTheShippedInputs) {
  // the swinging unit on four points on its axes, and on its centre and three unit vectors,
  // against its four points at the cable outlets and the tool point
  for (const std::string scenario :
       {"acroboter_spatial_section6.yaml", "acroboter_spatial_rectangle.yaml"}) {
    const FeedforwardRun ref = acroboter(scenario, "", 0.01);
    ASSERT_EQ(ref.status, Status::Ok) << scenario;
    for (const std::string model :
         {"acroboter_spatial_axes.yaml", "acroboter_spatial_vectors.yaml"}) {
      const FeedforwardRun run = acroboter(scenario, model, 0.01);
      ASSERT_EQ(run.status, Status::Ok) << scenario << " " << model;
      const Eigen::VectorXd peak = ref.u.cwiseAbs().colwise().maxCoeff();
      const Eigen::VectorXd diff = (run.u - ref.u).cwiseAbs().colwise().maxCoeff();
      // each input against its own peak; one that is zero but for round-off (the yaw torque
      // M_zeta, 1e-15 .. 1e-6 N m) against 1e-3 of its unit. Measured: 9.4e-10 of the climber's
      // inputs' peaks (section 6), 1.7e-9 of F_eta's (the rectangle), 1e-14 of the tensions'.
      for (Eigen::Index k = 0; k < ref.u.cols(); ++k)
        EXPECT_LT(diff[k], 1e-8 * std::max(peak[k], 1e-3))
            << scenario << " " << model << ", input " << k;
    }
  }
}

TEST(Layout, AScenarioCanFixTheExtensionsChoiceOfCoordinates) {
  // controller.prescribed: the full extension's own choice given back runs the same steps to the
  // bit; a set whose block of [Phi_q; A_h] is singular (the climber's and the connector's
  // coordinates, which no output and no constraint fixes) is refused, naming the field
  scenario::ControlScenario s =
      scenario::load_control_scenario(test::example("acroboter_spatial_section6.yaml"));
  const Gains zero = zero_gains(*s.model);
  auto chosen = scenario::make_controller(s, s.task, zero, s.dt);
  const std::vector<int> ic = chosen->prescribed();
  ASSERT_EQ(ic.size(), static_cast<size_t>(s.model->m() + s.model->l()));
  const FeedforwardRun a = run_feedforward(*chosen, s.t_start, 2.0);
  s.controller.prescribed = ic;
  auto fixed = scenario::make_controller(s, s.task, zero, s.dt);
  EXPECT_EQ(fixed->prescribed(), ic);
  const FeedforwardRun b = run_feedforward(*fixed, s.t_start, 2.0);
  ASSERT_EQ(a.status, Status::Ok);
  EXPECT_EQ((a.u - b.u).cwiseAbs().maxCoeff(), 0.0);
  std::vector<int> bad;
  for (const char* c : {"xE", "yE", "xC", "yC"}) bad.push_back(s.model->coordinate_index(c));
  for (int i = 0; static_cast<int>(bad.size()) < s.model->m() + s.model->l(); ++i)
    if (std::find(bad.begin(), bad.end(), ic[static_cast<size_t>(i)]) == bad.end())
      bad.push_back(ic[static_cast<size_t>(i)]);
  s.controller.prescribed = bad;
  try {
    scenario::make_controller(s, s.task, zero, s.dt);
    ADD_FAILURE() << "a singular choice was accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.description().find("singular"), std::string::npos) << e.what();
  }
}
