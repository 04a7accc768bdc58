// Stability of the paper's AB4 + Crank-Nicolson stepping across its time-step limit, at two
// resolutions (issue: stability where methods fail).
//
// Measured (synthetic record, PGA 0.1 g, 2 s; Courant number C = c0 dt / h, c0 = 14 m/s):
//   30 across (h = 26.7 mm): dt 3e-4 (C 0.158) succeeds, max density deviation 0.011;
//                            dt 4e-4 (C 0.210) diverges at t = 1.67 s; 6e-4 at t = 0.03 s
//   60 across (h = 13.3 mm): dt 1.5e-4 (C 0.158) succeeds, 0.011;
//                            dt 2e-4 (C 0.210) diverges at t = 0.91 s; 3e-4 at t = 0.02 s
// So the limit is 0.16 < C < 0.21 at both resolutions: AB4's stability interval on the
// imaginary axis is |omega dt| < 0.43, and the fastest acoustic mode of the spiky kernel has
// omega ~ 2 c0 / h. The paper's dt = 5e-5 s is C = 0.053, a factor 3-4 inside.
//
// The symplectic integrator (Stormer-Verlet with the density drifted with the positions), the
// same record, fixed dt:
//   30 across: C 0.8 succeeds, max density deviation 0.012; C 1.0 ends at t = 0.36 s (a particle
//              left the tank), C 1.2 diverges at t = 0.02 s
//   60 across: C 0.8 succeeds, 0.013; C 1.0 diverges at t = 0.29 s, C 1.2 at t = 0.015 s
// So its limit is 0.8 < C < 1.0 at both resolutions, 4-5 times AB4's (Stormer-Verlet is stable
// for omega dt < 2 on an undamped oscillator). The first form of it, which kicked the density
// with the rates at both ends of the step (a Heun stage for the acoustic modes), diverged at
// C = 0.12 at 60 across: the density must be drifted with the positions.
//
// The automatic step (TimeStepLimits) is C = 0.1/1.1 = 0.091 for AB4 and 0.4/1.1 = 0.36 for the
// symplectic integrator, 0.43 and 0.36 of the diverging C; the runs at it are asserted below.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>
#include <ostream>
#include <string>

#include "slosh/core/linear_model.hpp"
#include "slosh/core/run.hpp"

namespace slosh::core {
namespace {

struct StabilityCase {
  const char* name;
  int particles_x;
  double courant;  // c0 dt / h; 0 = the automatic time step
  bool stable;
  Integrator integrator = Integrator::kAdamsBashforth4;
};
void PrintTo(const StabilityCase& c, std::ostream* os) { *os << c.name; }

class SphStability : public ::testing::TestWithParam<StabilityCase> {};

TEST_P(SphStability, AcrossTheTimeStepLimit) {
  const StabilityCase& c = GetParam();
  TankSpec tank;
  FluidSpec fluid;
  NumericsSpec numerics;
  numerics.particles_x = c.particles_x;
  numerics.integrator = c.integrator;
  const Accelerogram rec = synthetic_accelerogram(2.0, 0.01, 0.1 * kGravity);
  SimParams p = derive_params(tank, fluid, numerics);
  if (c.courant > 0.0) {
    numerics.dt = c.courant * p.h / p.c0;
  } else {
    numerics.time_step = TimeStepMode::kAuto;
    // the automatic step is well inside the measured limit (C = 0.21 for AB4, 1.0 symplectic)
    const double limit = c.integrator == Integrator::kSymplectic ? 1.0 : 0.21;
    const double auto_c = derive_params(tank, fluid, numerics, rec.info().pga).dt * p.c0 / p.h;
    EXPECT_LT(auto_c, 0.5 * limit);
    EXPECT_GT(auto_c, 0.3 * limit);  // and not needlessly small
  }
  p = derive_params(tank, fluid, numerics, rec.info().pga);
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}};
  const RunResult r = run_sph(p, rec, out);
  if (c.stable) {
    ASSERT_EQ(r.status, RunStatus::kSucceeded) << r.reason;
    EXPECT_LT(r.diagnostics.max_density_deviation, 0.02);  // the paper's ~1%, with margin
    EXPECT_EQ(r.diagnostics.mass_final, r.diagnostics.mass_initial);
  } else {
    ASSERT_EQ(r.status, RunStatus::kDiverged);
    EXPECT_NE(r.reason.find("at t = "), std::string::npos) << r.reason;
    EXPECT_LT(r.end_time, 2.0);
    // nothing non-finite was stored before the run stopped
    for (double e : r.probes[0].elevation) EXPECT_TRUE(std::isfinite(e));
    for (double f : r.force) EXPECT_TRUE(std::isfinite(f));
  }
}

INSTANTIATE_TEST_SUITE_P(
    SphTimeStep, SphStability,
    ::testing::Values(StabilityCase{"nx30_C0.10", 30, 0.10, true},
                      StabilityCase{"nx30_C0.30", 30, 0.30, false},
                      StabilityCase{"nx60_C0.10", 60, 0.10, true},
                      StabilityCase{"nx60_C0.30", 60, 0.30, false},
                      StabilityCase{"nx30_auto", 30, 0.0, true},
                      StabilityCase{"nx60_auto", 60, 0.0, true},
                      StabilityCase{"symplectic_nx30_C0.6", 30, 0.6, true, Integrator::kSymplectic},
                      StabilityCase{"symplectic_nx30_C1.2", 30, 1.2, false, Integrator::kSymplectic},
                      StabilityCase{"symplectic_nx60_C0.6", 60, 0.6, true, Integrator::kSymplectic},
                      StabilityCase{"symplectic_nx60_C1.2", 60, 1.2, false, Integrator::kSymplectic},
                      StabilityCase{"symplectic_nx30_auto", 30, 0.0, true, Integrator::kSymplectic},
                      StabilityCase{"symplectic_nx60_auto", 60, 0.0, true, Integrator::kSymplectic}),
    [](const ::testing::TestParamInfo<StabilityCase>& info) {
      std::string name = info.param.name;
      for (char& ch : name) if (ch == '.') ch = '_';
      return name;
    });

}  // namespace
}  // namespace slosh::core

namespace slosh::core {
namespace {

struct ViolentCase {
  const char* name;
  double fill;        // m
  double height;      // m
  double resonance;   // m/s^2 amplitude of a sine at f1 (0 = none)
  double pga_g;       // synthetic record peak (0 = none)
  bool symplectic_auto = false;  // the symplectic integrator with its variable automatic step
};
void PrintTo(const ViolentCase& c, std::ostream* os) { *os << c.name; }

class SphViolent : public ::testing::TestWithParam<ViolentCase> {};

// Violent scenes at a coarse resolution (30 across, dt 1e-4 s, C = 0.05): each either completes
// with every particle inside the tank and the mass unchanged, or ends as diverged with a reason;
// no output is ever non-finite and no failure passes as a success.
TEST_P(SphViolent, CompletesOrDivergesCleanly) {
  const ViolentCase& c = GetParam();
  TankSpec tank;
  tank.fill_height = c.fill;
  tank.height = c.height;
  FluidSpec fluid;
  NumericsSpec numerics;
  numerics.particles_x = 30;
  numerics.dt = 1e-4;
  if (c.symplectic_auto) {
    numerics.integrator = Integrator::kSymplectic;
    numerics.time_step = TimeStepMode::kAuto;
  }
  const double duration = 2.0, dt = 0.001;
  const double omega = sloshing_omega(tank.length, tank.fill_height, 1);
  std::vector<double> a(static_cast<std::size_t>(duration / dt) + 1, 0.0);
  if (c.resonance > 0.0)
    for (std::size_t k = 0; k < a.size(); ++k) a[k] = c.resonance * std::sin(omega * dt * double(k));
  Accelerogram rec = Accelerogram::uniform(dt, a);
  if (c.pga_g > 0.0) rec = synthetic_accelerogram(duration, 0.01, c.pga_g * kGravity);
  const SimParams p = derive_params(tank, fluid, numerics, rec.info().pga);
  OutputSpec out;
  out.interval = 0.01;
  out.probes = {{"left", 0.01}, {"right", 0.39}};
  out.snapshot_times = {duration};
  const RunResult r = run_sph(p, rec, out);
  double eta_max = 0.0;
  for (const ProbeSeries& s : r.probes) eta_max = std::max(eta_max, s.peak.max);
  std::printf("[ measured ] %s: %s at t = %.3f s, peak %.3f m (freeboard %.3f m), max density "
              "deviation %.3f, %lld bounces%s%s\n",
              c.name, to_string(r.status), r.end_time, eta_max, c.height - c.fill,
              r.diagnostics.max_density_deviation,
              static_cast<long long>(r.diagnostics.bounce_events), r.reason.empty() ? "" : ": ",
              r.reason.c_str());
  ASSERT_TRUE(r.status == RunStatus::kSucceeded || r.status == RunStatus::kDiverged);
  for (const ProbeSeries& s : r.probes)
    for (double e : s.elevation) ASSERT_TRUE(std::isfinite(e));
  for (double f : r.force) ASSERT_TRUE(std::isfinite(f));
  // the roof case must reach the roof, or it tests nothing
  if (c.resonance > 0.0) {
    EXPECT_GT(eta_max, 0.9 * (c.height - c.fill));
  }
  if (r.status == RunStatus::kSucceeded) {
    EXPECT_EQ(r.diagnostics.mass_final, r.diagnostics.mass_initial);
    ASSERT_EQ(r.snapshots.size(), 1u);
    for (const Vec2& q : r.snapshots[0].position) {
      ASSERT_TRUE(q.x >= 0.0 && q.x <= tank.length && q.y >= 0.0 && q.y <= tank.height);
    }
    EXPECT_NEAR(r.end_time, duration, 1e-9);
  } else {
    EXPECT_FALSE(r.reason.empty());
    EXPECT_NE(r.reason.find("at t = "), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    SphScenes, SphViolent,
    ::testing::Values(ViolentCase{"roof_impact", 0.1, 0.15, 2.0, 0.0},
                      ViolentCase{"shallow_fill", 0.02, 0.4, 0.0, 0.3},
                      ViolentCase{"pga_1g", 0.1, 0.4, 0.0, 1.0},
                      ViolentCase{"symplectic_roof_impact", 0.1, 0.15, 2.0, 0.0, true},
                      ViolentCase{"symplectic_shallow_fill", 0.02, 0.4, 0.0, 0.3, true},
                      ViolentCase{"symplectic_pga_1g", 0.1, 0.4, 0.0, 1.0, true}),
    [](const ::testing::TestParamInfo<ViolentCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace slosh::core
