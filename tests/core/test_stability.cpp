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
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>

#include "slosh/core/run.hpp"

namespace slosh::core {
namespace {

struct StabilityCase {
  const char* name;
  int particles_x;
  double courant;  // c0 dt / h
  bool stable;
};
void PrintTo(const StabilityCase& c, std::ostream* os) { *os << c.name; }

class SphStability : public ::testing::TestWithParam<StabilityCase> {};

TEST_P(SphStability, Ab4AcrossItsTimeStepLimit) {
  const StabilityCase& c = GetParam();
  TankSpec tank;
  FluidSpec fluid;
  NumericsSpec numerics;
  numerics.particles_x = c.particles_x;
  SimParams p = derive_params(tank, fluid, numerics);
  numerics.dt = c.courant * p.h / p.c0;
  p = derive_params(tank, fluid, numerics);
  const Accelerogram rec = synthetic_accelerogram(2.0, 0.01, 0.1 * kGravity);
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
                      StabilityCase{"nx60_C0.30", 60, 0.30, false}),
    [](const ::testing::TestParamInfo<StabilityCase>& info) {
      std::string name = info.param.name;
      for (char& ch : name) if (ch == '.') ch = '_';
      return name;
    });

}  // namespace
}  // namespace slosh::core
