// The control cycle does not allocate: every heap allocation made on the control thread while
// the executor cycles through the middle of a gait period is counted (malloc itself is
// interposed, so Eigen's, the standard library's and operator new's all show), and there must
// be none. Stepped (`--sim --fast`, no DDS, no log), so the simulated drives and body run in
// the same thread and are held to the same rule. Period boundaries are left out: a new period
// takes its solved gait (a plan, timeline segments), once per 6.3 s.
#include <execinfo.h>
#include <malloc.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>

#include <gtest/gtest.h>

#include "runtime/app/run_session.h"
#include "tests/support/sim_session.h"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

namespace {
thread_local bool t_counting = false;
thread_local std::size_t t_allocations = 0;
// ANGUILLA_TRACE_ALLOCATIONS=N prints the stacks of the first N counted allocations (to find
// them: backtrace_symbols_fd does not allocate; addr2line or c++filt make them readable).
std::size_t g_trace = 0;
void count() {
  if (!t_counting) return;
  if (t_allocations++ < g_trace) {
    t_counting = false;
    void* frames[24];
    const int n = backtrace(frames, 24);
    (void)!write(2, "-- allocation\n", 14);
    backtrace_symbols_fd(frames, n, 2);
    t_counting = true;
  }
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  count();
  *out = __libc_memalign(alignment, n);
  return *out ? 0 : 12;  // ENOMEM
}
}

namespace anguilla {
namespace {

// Counts the allocations of `fn` on this thread.
template <typename Fn>
std::size_t allocations_of(Fn&& fn) {
  if (const char* v = std::getenv("ANGUILLA_TRACE_ALLOCATIONS")) {
    g_trace = std::strtoul(v, nullptr, 10);
    void* frames[2];
    backtrace(frames, 2);  // loads libgcc's unwinder now, not while counting
  }
  t_allocations = 0;
  t_counting = true;
  fn();
  t_counting = false;
  return t_allocations;
}

TEST(ControlCycle, TheCounterSeesAllocations) {
  // The interposition works: an Eigen vector and a std::string both count.
  EXPECT_GE(allocations_of([] {
              Eigen::VectorXd v(100);
              v.setZero();
              ASSERT_EQ(v.size(), 100);
            }),
            1u);
  EXPECT_GE(allocations_of([] {
              std::string s(100, 'x');
              ASSERT_EQ(s.size(), 100u);
            }),
            1u);
}

TEST(ControlCycle, MidPeriodCyclesDoNotAllocate) {
  app::RunSessionOptions o = testing::fast_sim_options();
  // The estimate's x variance each cycle (a fix lowers it): storage reserved up front.
  std::vector<double> x_variance;
  x_variance.reserve(100000);
  app::RunSessionHooks hooks;
  hooks.on_cycle = [&](const control::CycleSample& c) {
    if (x_variance.size() < x_variance.capacity()) x_variance.push_back(c.covariance(0, 0));
  };
  std::vector<double> period_starts;
  period_starts.reserve(16);
  hooks.on_period = [&](const control::PeriodEvent& p) { period_starts.push_back(p.t); };
  app::RunSession session(o, hooks);
  control::Executor& x = session.executor();
  const double period = session.config().gait.period_s;
  control::StepRequest r;
  r.kind = control::StepKind::kForward;
  r.amount = 3.0;
  r.periods = 2;
  r.label = "forward";
  x.start_step(r);
  // Into the second period (the estimator's 2 s history has filled: it no longer grows),
  // with fixes arriving (5 Hz, 100 ms late) and the state being estimated; then the cycles
  // from 0.1 T to 0.45 T of it (the next period is planned at 0.5 T).
  while (period_starts.size() < 2) x.cycle();
  const double second = period_starts[1];
  while (x.now() < second + 0.1 * period) x.cycle();
  const std::size_t before = x_variance.size();
  ASSERT_EQ(period_starts.size(), 2u) << "the step's second period must be playing";
  std::size_t cycles = 0;
  const std::size_t n = allocations_of([&] {
    while (x.now() < second + 0.45 * period) {
      x.cycle();
      ++cycles;
    }
  });
  EXPECT_GT(cycles, 200u);
  EXPECT_EQ(n, 0u) << n << " allocations in " << cycles << " control cycles";
  int fixes = 0;  // cycles whose x variance fell: a pose fix was applied
  for (std::size_t k = before + 1; k < x_variance.size(); ++k)
    if (x_variance[k] < x_variance[k - 1]) ++fixes;
  EXPECT_GE(fixes, 5) << "the fixes (5 Hz, applied late) must be part of what was counted";
}

}  // namespace
}  // namespace anguilla
