// The controller step and the plant step allocate nothing: a whole default closed-loop run is
// fenced (a) by a global allocation counter interposed on malloc/calloc/realloc/memalign
// (builds without sanitizers, which bring their own allocator) and (b) by Eigen's
// EIGEN_RUNTIME_NO_MALLOC (effective where eigen_assert is, i.e. the Debug/asan build).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <functional>
#include <limits>
#include <optional>

#include "helpers.hpp"
#include "underact/control/bounded_runs.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/io/scenario.hpp"
#include "underact/scenario/control_scenario.hpp"

#if !defined(EIGEN_RUNTIME_NO_MALLOC) && !defined(UNDERACT_COUNT_MALLOC)
#error "the allocation test needs the malloc counter or EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
bool g_trap = false;  // UNDERACT_ALLOC_TRAP=1: abort at the first fenced allocation (run in gdb)
inline void count() {
  if (g_counting.load(std::memory_order_relaxed)) {
    ++g_allocations;
    if (g_trap) __builtin_trap();
  }
}
}  // namespace

#ifdef UNDERACT_COUNT_MALLOC
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void* malloc(size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(size_t a, size_t b) {
  count();
  return __libc_calloc(a, b);
}
void* realloc(void* p, size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* aligned_alloc(size_t a, size_t n) {
  count();
  return __libc_memalign(a, n);
}
int posix_memalign(void** p, size_t a, size_t n) {
  count();
  *p = __libc_memalign(a, n);
  return *p ? 0 : 12;
}
}
#endif

using namespace underact;

namespace {

struct Fence {
  Fence() {
    const char* trap = std::getenv("UNDERACT_ALLOC_TRAP");
    g_trap = trap && trap[0] == '1';
    g_allocations = 0;
#ifdef EIGEN_RUNTIME_NO_MALLOC
    Eigen::internal::set_is_malloc_allowed(false);
#endif
    g_counting = true;
  }
  ~Fence() {
    g_counting = false;
#ifdef EIGEN_RUNTIME_NO_MALLOC
    Eigen::internal::set_is_malloc_allowed(true);
#endif
  }
};

// Runs the default closed loop (optionally changed by `edit`) inside the fence; returns the
// allocations the counter saw and, in `svd_steps`, the steps that used the SVD fallback.
long fenced_run(const char* file, const std::string& formulation, bool fd_jacobian,
                bool reuse = true, double svd_rcond = -1.0, long* svd_steps = nullptr,
                const char* discretisation = "backward_euler",
                const std::function<void(scenario::ControlScenario&)>& edit = {},
                std::optional<ServoConstraints> servo = std::nullopt) {
  scenario::ControlScenario s = scenario::load_control_scenario(test::example(file));
  if (edit) edit(s);
  if (!formulation.empty())
    s.controller.formulation = parse_name<Formulation>(formulation, "formulation");
  s.controller.discretisation =
      Discretisation::of(parse_name<DiscretisationKind>(discretisation, "test"));
  s.controller.servo_constraints =
      s.controller.formulation == Formulation::Full
          ? default_servo_constraints(s.controller.newton.linear_solver)
          : ServoConstraints::Position;
  if (servo) s.controller.servo_constraints = *servo;
  s.controller.newton.finite_difference_jacobian = fd_jacobian;
  s.controller.newton.reuse_jacobian = reuse;
  if (svd_rcond >= 0.0) s.controller.newton.svd_rcond = svd_rcond;
  auto ctrl = scenario::make_controller(s, s.task, s.gains, s.dt);
  const std::unique_ptr<Plant> made = scenario::closed_loop_problem(s).make_plant(*s.plant_model);
  Plant& plant = *made;  // the scenario's: the library's Simulator, or MuJoCo
  start_closed_loop(*ctrl, plant, s.t_start, s.initial_offset);
  long samples = 0, svd = 0;
  const std::function<void(const ClosedLoopSample&)> sink = [&](const ClosedLoopSample&) {
    ++samples;
    svd += ctrl->report().used_svd ? 1 : 0;
  };
  ClosedLoop loop(*ctrl, plant, s.task, s.dt, s.loop);  // sizes its workspace
  ClosedLoopOutcome out;
  long allocations = 0;
  {
    Fence f;
    out = loop.run(sink);
    allocations = g_allocations;
  }
  EXPECT_EQ(out.status, Status::Ok) << out.reason;
  EXPECT_EQ(samples, out.steps + 1);
  if (svd_steps) *svd_steps = svd;
  return allocations;
}

// Without the malloc counter (sanitizer builds bring their own allocator) a fenced run is
// checked by Eigen's EIGEN_RUNTIME_NO_MALLOC assertion alone: the test says so.
#ifdef UNDERACT_COUNT_MALLOC
#define UNDERACT_COUNTER_OR_SKIP()
#else
#define UNDERACT_COUNTER_OR_SKIP()                                                            \
  GTEST_SKIP() << "the malloc counter is compiled out under the sanitizers: only Eigen's "    \
                  "EIGEN_RUNTIME_NO_MALLOC assertion fenced this run (other allocations are " \
                  "counted in the dev build)"
#endif

}  // namespace

TEST(Allocation, CounterSeesAnAllocation) {
#ifdef UNDERACT_COUNT_MALLOC
  // the counter works: a deliberate allocation inside a fence is counted
  g_allocations = 0;
  g_counting = true;
  void* p = std::malloc(64);
  g_counting = false;
  std::free(p);
  EXPECT_EQ(g_allocations, 1);
#else
  GTEST_SKIP() << "allocation counter not available in sanitizer builds";
#endif
}

TEST(Allocation, DefaultClosedLoopRunAllocatesNothing) {
  EXPECT_EQ(fenced_run("acroboter_planar.yaml", "", false), 0);
  UNDERACT_COUNTER_OR_SKIP();
}

TEST(Allocation, FullFormulationAndFiniteDifferenceBaselineAllocateNothing) {
  EXPECT_EQ(fenced_run("acroboter_planar.yaml", "full", false), 0);
  EXPECT_EQ(fenced_run("acroboter_planar.yaml", "", true), 0);
  UNDERACT_COUNTER_OR_SKIP();
}

TEST(Allocation, Bdf2AndBdf3AllocateNothing) {
  // their deeper memory shifts in place; the full formulation with the minimal extension
  for (const char* d : {"bdf2", "bdf3"})
    for (const char* f : {"partitioned", "full"})
      EXPECT_EQ(fenced_run("acroboter_planar.yaml", f, false, true, -1.0, nullptr, d), 0)
          << d << " " << f;
  UNDERACT_COUNTER_OR_SKIP();
}

TEST(Allocation, FullNewtonAllocatesNothing) {
  // a new Newton matrix, its scaling and LU every iteration (the reused path factorises
  // only about once in ten steps)
  EXPECT_EQ(fenced_run("acroboter_planar.yaml", "", false, false), 0);
  EXPECT_EQ(fenced_run("acroboter_planar.yaml", "full", false, false), 0);
  UNDERACT_COUNTER_OR_SKIP();
}

TEST(Allocation, SvdFallbackAllocatesNothing) {
  // svd_rcond = 1 sends every factorisation to the SVD fallback (its reciprocal pivot ratio is
  // always below 1): the fenced run must take that path, and allocate nothing on it.
  for (const char* f : {"partitioned", "full"}) {
    long svd_steps = 0;
    EXPECT_EQ(fenced_run("acroboter_planar.yaml", f, false, true, 1.0, &svd_steps), 0) << f;
    EXPECT_GT(svd_steps, 1000) << f << ": the SVD path was not taken";
  }
  UNDERACT_COUNTER_OR_SKIP();
}

// The spatial robot's controller and plant (bodies on four points, body-fixed fan forces and
// torques, joint torques, plane points) in closed loop with their LQR gains: Section 6 in space
// (backward Euler; with BDF2 these gains slacken cable T3 at 6.28 s) and the rectangle with the
// fans (backward Euler and BDF2 with the minimal extension).
// Integral action (its state, the output errors, K_I iota) adds nothing to the step's
// allocations: the robust planar and spatial scenarios; and the MuJoCo plant's period none.
TEST(Allocation, IntegralActionAndTheMujocoPlantAllocateNothing) {
  EXPECT_EQ(fenced_run("acroboter_planar_robust.yaml", "", false), 0);
  // the inputs held within bounds that bind (F_L within 10 N: the start from the offset asks
  // for 19.6 N), the integral frozen while they do
  const auto bounded = [](scenario::ControlScenario& s) {
    const double inf = std::numeric_limits<double>::infinity();
    s.controller.input_lower = Eigen::VectorXd::Constant(s.model->l(), -inf);
    s.controller.input_upper = Eigen::VectorXd::Constant(s.model->l(), inf);
    s.controller.input_lower[0] = -10.0;
    s.controller.input_upper[0] = 10.0;
  };
  EXPECT_EQ(fenced_run("acroboter_planar_robust.yaml", "", false, true, -1.0, nullptr,
                       "backward_euler", bounded),
            0);
  EXPECT_EQ(fenced_run("acroboter_spatial_section6_robust.yaml", "", false), 0);
#ifdef UNDERACT_HAVE_MUJOCO
  EXPECT_EQ(fenced_run("acroboter_planar_mujoco.yaml", "", false), 0);
#endif
  UNDERACT_COUNTER_OR_SKIP();
}

TEST(Allocation, SpatialClosedLoopsAllocateNothing) {
  EXPECT_EQ(fenced_run("acroboter_spatial_section6.yaml", "", false), 0);
  for (const char* d : {"backward_euler", "bdf2"})
    EXPECT_EQ(fenced_run("acroboter_spatial_rectangle.yaml", "", false, true, -1.0, nullptr, d), 0)
        << d;
  UNDERACT_COUNTER_OR_SKIP();
}

// The sparse LU of linear_solver: ordered (its searches, refactorisations, pattern extensions
// and the dense eliminations of dense patterns), on the tower crane and the spatial robot.
TEST(Allocation, TheOrderedLinearSolverAllocatesNothing) {
  const auto ordered = [](scenario::ControlScenario& s) {
    s.controller.newton.linear_solver = LinearSolver::Ordered;
  };
  EXPECT_EQ(fenced_run("tower_crane.yaml", "", false, true, -1.0, nullptr, "backward_euler",
                       ordered, ServoConstraints::Projected),
            0);
  EXPECT_EQ(fenced_run("acroboter_spatial_section6.yaml", "", false, true, -1.0, nullptr, "bdf2",
                       ordered),
            0);
  UNDERACT_COUNTER_OR_SKIP();
}

// The force elements (the chain's springs, a damped chain's friction), the projected servo
// constraints (the tower crane's), a plant with hidden states (the elastic ropes' drums).
TEST(Allocation, ForceElementsProjectionAndHiddenStatesAllocateNothing) {
  for (const char* d : {"backward_euler", "bdf2"}) {
    EXPECT_EQ(fenced_run("tower_crane.yaml", "", false, true, -1.0, nullptr, d, {},
                         ServoConstraints::Projected),
              0)
        << d;
    EXPECT_EQ(fenced_run("mass_spring_chain.yaml", "", false, true, -1.0, nullptr, d, {},
                         ServoConstraints::Projected),
              0)
        << d;
  }
  EXPECT_EQ(fenced_run("acroboter_planar_elastic.yaml", "", false), 0);
  UNDERACT_COUNTER_OR_SKIP();
}

// A governed path: the governor's step (its lags, the look-ahead table) and the task followed
// along its clock, in both formulations.
TEST(Allocation, GovernedPathsAllocateNothing) {
  EXPECT_EQ(fenced_run("acroboter_planar_fast.yaml", "", false), 0);
  EXPECT_EQ(fenced_run("acroboter_spatial_rectangle_fast.yaml", "", false), 0);
  UNDERACT_COUNTER_OR_SKIP();
}

// The step of the closed loop on a bounded inverse (TrackingController::inputs: the mean
// feedforward of the period and the gains on the errors from the precomputed trajectory) does
// not allocate either: the inverted cart-pole with its cart as output, its LQR gains.
TEST(Allocation, TheBoundedInversesTrackingStepAllocatesNothing) {
  const scenario::ControlScenario s =
      scenario::load_control_scenario(test::example("cart_pole_cart_output.yaml"));
  const BoundedInverse b = scenario::bounded_inverse(s);
  TrackingController ctrl(*s.model, b, s.gains);
  Eigen::VectorXd q(s.model->n()), v(s.model->n()), u(s.model->l());
  double sum = 0.0;
  long allocations = 0;
  {
    Fence f;
    for (long k = 0; k + 1 < ctrl.instants(); ++k) {
      q = b.q.row(k).transpose();
      q[0] += 1e-3;  // measured off the trajectory, so that the gains act
      v = b.v.row(k).transpose();
      ctrl.inputs(k, q, v, u);
      sum += u[0];
    }
    allocations = g_allocations;
  }
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(allocations, 0);
  UNDERACT_COUNTER_OR_SKIP();
}

// The LQR along the path: the step takes the products of its two neighbouring instants' gains
// in place (the tower crane's slew), with integral action too.
TEST(Allocation, ThePathGainsStepAllocatesNothing) {
  const auto along = [](scenario::ControlScenario& s) { ASSERT_TRUE(s.gains.along_path()); };
  EXPECT_EQ(fenced_run("tower_crane.yaml", "", false, true, -1.0, nullptr, "bdf2", along), 0);
  const auto integral = [](scenario::ControlScenario& s) {
    s.design.integral_time = 1.0;
    s.gains = scenario::lqr_gains(s);
    ASSERT_TRUE(s.gains.along_path() && s.gains.integral());
  };
  EXPECT_EQ(fenced_run("tower_crane.yaml", "", false, true, -1.0, nullptr, "bdf2", integral), 0);
  UNDERACT_COUNTER_OR_SKIP();
}
