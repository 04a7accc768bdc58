// Properties of the time-step loop: it allocates nothing, a run is deterministic whatever the
// number of pair-loop threads, and a copied state runs on threads of its own.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <thread>

#include "slosh/core/run.hpp"
#include "slosh/core/sph.hpp"

#include "first_mode_shaking.hpp"

namespace {
// Counts heap allocations made by this thread while counting is on.
thread_local bool g_counting = false;
std::atomic<long> g_allocations{0};
}  // namespace

// The replacement pair allocates with malloc and frees with free; GCC cannot see that they
// belong together and warns at some optimisation levels.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace slosh::core {
namespace {

SimParams paper_params() {
  TankSpec tank;
  FluidSpec fluid;
  NumericsSpec numerics;
  return derive_params(tank, fluid, numerics);
}

// Shaking at the first mode makes the liquid move, so the neighbour list is rebuilt many times
// within the counted steps (the rebuild is part of the loop and must not allocate either).
TEST(SphStep, AllocatesNothing) {
  const SimParams p = paper_params();
  SimState s = make_initial_state(p);
  auto shake = [&](std::int64_t k) { return 3.0 * std::sin(2.0 * M_PI * 1.13 * double(k) * p.dt); };
  for (std::int64_t k = 0; k < 2000; ++k) ASSERT_TRUE(step(p, s, shake(k)).ok);
  const std::int64_t rebuilds_before = s.neighbours.rebuilds;
  g_allocations = 0;
  g_counting = true;
  bool ok = true;
  for (std::int64_t k = 2000; k < 6000; ++k) ok = ok && step(p, s, shake(k)).ok;
  g_counting = false;
  ASSERT_TRUE(ok);
  EXPECT_GT(s.neighbours.rebuilds, rebuilds_before);
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations in 4000 steps";
}

// The same job gives the same bits: twice on one thread, and on two threads (each pair-loop
// row writes only its own sums, each chunk updates its own particles with the operations of
// the one-thread update, and the chunks' wall forces and maxima are combined in a fixed order).
TEST(SphStep, RunIsDeterministicForAnyThreadCount) {
  const SimParams p = paper_params();
  const Accelerogram rec = first_mode_shaking(2.0, 301);
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}, {"right", 0.39}};
  out.snapshot_times = {0.3};
  RunControl one, two;
  two.threads = 2;
  const RunResult r1 = run_sph(p, rec, out, one);
  const RunResult r2 = run_sph(p, rec, out, one);
  const RunResult r3 = run_sph(p, rec, out, two);
  ASSERT_EQ(r1.status, RunStatus::kSucceeded);
  for (const RunResult* r : {&r2, &r3}) {
    EXPECT_EQ(r->probes[0].elevation, r1.probes[0].elevation);
    EXPECT_EQ(r->force, r1.force);
    EXPECT_EQ(r->diagnostics.max_density_deviation, r1.diagnostics.max_density_deviation);
    EXPECT_EQ(r->diagnostics.bounce_events, r1.diagnostics.bounce_events);
    EXPECT_EQ(r->diagnostics.bounce_force_max_abs, r1.diagnostics.bounce_force_max_abs);
    // the ground's work, from the momentum each chunk's thread sums over its own particles
    EXPECT_EQ(r->diagnostics.ground_work, r1.diagnostics.ground_work);
    ASSERT_EQ(r->snapshots.size(), 1u);
    for (std::size_t i = 0; i < r1.snapshots[0].position.size(); ++i) {
      ASSERT_EQ(r->snapshots[0].position[i].x, r1.snapshots[0].position[i].x) << i;
      ASSERT_EQ(r->snapshots[0].density[i], r1.snapshots[0].density[i]) << i;
    }
  }
  EXPECT_GT(r1.probes[0].peak.max, 0.001);  // the liquid moved: the comparison means something
}

// A copy of a two-thread state holds no thread of the original's (an assignment keeps the
// target's own), so copies can run side by side: the original and two copies, stepped at once
// on threads of their own, each end where a fresh one-thread state stepped alike ends.
TEST(SphStep, CopiedStateRunsOnThreadsOfItsOwn) {
  const SimParams p = paper_params();
  auto shake = [&](std::int64_t k) { return 3.0 * std::sin(2.0 * M_PI * 1.13 * double(k) * p.dt); };
  auto run = [&](SimState& s, std::int64_t from, std::int64_t to) {
    bool ok = true;
    for (std::int64_t k = from; k < to; ++k) ok = ok && step(p, s, shake(k)).ok;
    return ok;
  };
  SimState reference = make_initial_state(p);
  ASSERT_TRUE(run(reference, 0, 3000));

  SimState original = make_initial_state(p);
  set_threads(original, 2);
  ASSERT_TRUE(run(original, 0, 1000));
  ASSERT_NE(original.worker.get(), nullptr);
  const std::int64_t rebuilds_at_copy = original.neighbours.rebuilds;
  SimState copy = original;
  EXPECT_EQ(copy.worker.get(), nullptr);
  SimState assigned = make_initial_state(p);
  set_threads(assigned, 2);
  const PairWorker* own = assigned.worker.get();
  assigned = original;
  EXPECT_EQ(assigned.worker.get(), own);
  set_threads(copy, 2);
  EXPECT_NE(copy.worker.get(), original.worker.get());

  bool ok[3] = {false, false, false};
  SimState* states[3] = {&original, &copy, &assigned};
  std::thread runners[3];
  for (int r = 0; r < 3; ++r)
    runners[r] = std::thread([&, r] { ok[r] = run(*states[r], 1000, 3000); });
  for (std::thread& t : runners) t.join();
  for (int r = 0; r < 3; ++r) {
    ASSERT_TRUE(ok[r]) << r;
    EXPECT_EQ(states[r]->particles.x, reference.particles.x) << r;
    EXPECT_EQ(states[r]->particles.y, reference.particles.y) << r;
    EXPECT_EQ(states[r]->particles.u, reference.particles.u) << r;
    EXPECT_EQ(states[r]->particles.v, reference.particles.v) << r;
    EXPECT_EQ(states[r]->particles.rho, reference.particles.rho) << r;
    EXPECT_GT(states[r]->neighbours.rebuilds, rebuilds_at_copy) << r;  // they rebuilt their lists
  }
}

// The first progress report comes at the first check, step 256, with an estimate of the time
// left; later ones come about every progress_interval of wall time, with rising fractions.
TEST(SphRun, ReportsProgressWithAnEstimateAtOnce) {
  const SimParams p = paper_params();
  const Accelerogram rec = synthetic_accelerogram(0.1, 0.01, 1.0);
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}};
  std::vector<Progress> reports;
  RunControl control;  // the default interval, 0.5 s
  control.on_progress = [&](const Progress& progress) { reports.push_back(progress); };
  const RunResult r = run_sph(p, rec, out, control);
  ASSERT_EQ(r.status, RunStatus::kSucceeded);
  ASSERT_GE(reports.size(), 1u);
  EXPECT_EQ(reports[0].steps, 256);  // of 2000 steps of 5e-5 s
  EXPECT_NEAR(reports[0].fraction, 256.0 / 2000.0, 1e-9);
  EXPECT_GT(reports[0].eta_seconds, 0.0);
  for (std::size_t k = 1; k < reports.size(); ++k)
    EXPECT_GT(reports[k].fraction, reports[k - 1].fraction);
}

// The symplectic integrator's three passes and its kept gradients allocate nothing either.
TEST(SphStep, SymplecticAllocatesNothing) {
  TankSpec tank;
  FluidSpec fluid;
  NumericsSpec numerics;
  numerics.integrator = Integrator::kSymplectic;
  numerics.dt = 2e-4;
  const SimParams p = derive_params(tank, fluid, numerics);
  SimState s = make_initial_state(p);
  auto shake = [&](std::int64_t k) { return 3.0 * std::sin(2.0 * M_PI * 1.13 * double(k) * p.dt); };
  for (std::int64_t k = 0; k < 500; ++k) ASSERT_TRUE(step(p, s, shake(k)).ok);
  const std::int64_t rebuilds_before = s.neighbours.rebuilds;
  g_allocations = 0;
  g_counting = true;
  bool ok = true;
  for (std::int64_t k = 500; k < 1500; ++k) ok = ok && step(p, s, shake(k)).ok;
  g_counting = false;
  ASSERT_TRUE(ok);
  EXPECT_GT(s.neighbours.rebuilds, rebuilds_before);
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations in 1000 symplectic steps";
}

// The variable step of the symplectic integrator with the automatic time step: deterministic
// for any thread count, sampled at every output time and snapshot time (interpolated within
// the step in which it falls), and ending on the record's last time.
TEST(SphStep, VariableStepIsDeterministicAndSamplesAtOutputTimes) {
  TankSpec tank;
  FluidSpec fluid;
  NumericsSpec numerics;
  numerics.integrator = Integrator::kSymplectic;
  numerics.time_step = TimeStepMode::kAuto;
  const Accelerogram rec = first_mode_shaking(2.0, 501);
  const SimParams p = derive_params(tank, fluid, numerics, 2.0);
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}};
  out.snapshot_times = {0.1234, 0.4};
  RunControl one, two;
  two.threads = 2;
  const RunResult r1 = run_sph(p, rec, out, one);
  const RunResult r2 = run_sph(p, rec, out, two);
  ASSERT_EQ(r1.status, RunStatus::kSucceeded) << r1.reason;
  EXPECT_EQ(r2.probes[0].elevation, r1.probes[0].elevation);
  EXPECT_EQ(r2.force, r1.force);
  EXPECT_EQ(r2.diagnostics.ground_work, r1.diagnostics.ground_work);
  EXPECT_GT(std::abs(r1.diagnostics.ground_work.back()), 0.0);  // the ground did work
  ASSERT_EQ(r1.time.size(), 51u);  // 0, 0.01, ..., 0.5
  for (std::size_t k = 0; k < r1.time.size(); ++k) EXPECT_NEAR(r1.time[k], 0.01 * double(k), 1e-12);
  ASSERT_EQ(r1.snapshots.size(), 2u);
  EXPECT_NEAR(r1.snapshots[0].t, 0.1234, 1e-12);
  EXPECT_NEAR(r1.snapshots[1].t, 0.4, 1e-12);
  EXPECT_NEAR(r1.end_time, 0.5, 1e-12);
  // about 0.36 c0 dt / h: far fewer steps than the paper's fixed 5e-5 s (10 000)
  EXPECT_LT(r1.diagnostics.steps, 2000);
  EXPECT_GT(r1.probes[0].peak.max, 0.001);
}

// A run that goes wrong ends alike on one thread and on two: the chunks' checks name the same
// particle (the largest deviation at its smallest index, the largest non-finite index, the
// smallest index outside the tank) at the same step, for each integrator. A shaking of 40 m/s^2
// at the first mode throws the liquid against the roof within a few tenths of a second.
TEST(SphStep, DivergenceIsReportedAlikeOnAnyThreadCount) {
  const Accelerogram rec = first_mode_shaking(40.0, 401);
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}};
  for (Integrator integrator : {Integrator::kAdamsBashforth4, Integrator::kSymplectic}) {
    NumericsSpec n;
    n.integrator = integrator;
    if (integrator == Integrator::kSymplectic) n.time_step = TimeStepMode::kAuto;
    const SimParams p = derive_params(TankSpec{}, FluidSpec{}, n, 2.0);
    RunControl one, two;
    two.threads = 2;
    const RunResult r1 = run_sph(p, rec, out, one);
    const RunResult r2 = run_sph(p, rec, out, two);
    EXPECT_EQ(r1.status, RunStatus::kDiverged) << to_string(integrator) << ": " << r1.reason;
    EXPECT_EQ(r2.status, r1.status) << to_string(integrator);
    EXPECT_EQ(r2.reason, r1.reason) << to_string(integrator);
    EXPECT_EQ(r2.end_time, r1.end_time) << to_string(integrator);
    EXPECT_EQ(r2.diagnostics.bounce_events, r1.diagnostics.bounce_events);
    EXPECT_GT(r1.diagnostics.bounce_events, 0) << to_string(integrator);
  }
}

}  // namespace
}  // namespace slosh::core
