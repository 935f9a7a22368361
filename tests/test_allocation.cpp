// The controller step and the plant step allocate nothing: a whole default closed-loop run is
// fenced (a) by a global allocation counter interposed on malloc/calloc/realloc/memalign
// (builds without sanitizers, which bring their own allocator) and (b) by Eigen's
// EIGEN_RUNTIME_NO_MALLOC (effective where eigen_assert is, i.e. the Debug/asan build).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "helpers.hpp"
#include "underact/closed_loop.hpp"
#include "underact/io/scenario.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "the allocation test needs EIGEN_RUNTIME_NO_MALLOC (UNDERACT_EIGEN_MALLOC_CHECK)"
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
    Eigen::internal::set_is_malloc_allowed(false);
    g_counting = true;
  }
  ~Fence() {
    g_counting = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
};

long fenced_run(const char* file, const std::string& formulation, bool fd_jacobian,
                bool reuse = true, LinearSolver solver = LinearSolver::Dense) {
  io::ControlScenario s = io::load_control_scenario(test::example(file));
  if (!formulation.empty()) s.formulation = formulation;
  s.newton.finite_difference_jacobian = fd_jacobian;
  s.newton.reuse_jacobian = reuse;
  s.newton.linear_solver = solver;
  auto ctrl = io::make_solver(s, s.task, s.gains, s.dt);
  ctrl->initialise(s.t_start);
  Simulator plant(*s.plant_model, s.plant);
  plant.reset(ctrl->q_desired() + s.initial_offset, ctrl->v_desired(), s.t_start, true);
  long samples = 0;
  const std::function<void(const ClosedLoopSample&)> sink = [&](const ClosedLoopSample&) {
    ++samples;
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
  return allocations;
}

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
}

TEST(Allocation, FullFormulationAndFiniteDifferenceBaselineAllocateNothing) {
  EXPECT_EQ(fenced_run("acroboter_planar.yaml", "full", false), 0);
  EXPECT_EQ(fenced_run("acroboter_planar.yaml", "", true), 0);
}

TEST(Allocation, FullNewtonAllocatesNothing) {
  // a new Newton matrix, its scaling and LU every iteration (the reused path factorises
  // only about once in ten steps)
  EXPECT_EQ(fenced_run("acroboter_planar.yaml", "", false, false), 0);
  EXPECT_EQ(fenced_run("acroboter_planar.yaml", "full", false, false), 0);
}
