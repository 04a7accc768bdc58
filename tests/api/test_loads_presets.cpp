// Wall pressure and moments of each numerics preset in a tank at rest (docs/loads.md): every
// side-wall gauge reads the hydrostatic rho g (h - y), and the overturning moments about the
// centre of the bottom, in which the two walls' hydrostatic rho g h^3 / 6 cancel, are zero,
// within tolerances derived from what the presets are known to do at rest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "slosh/api/job.hpp"
#include "slosh/api/runner.hpp"

namespace slosh::api {
namespace {

using nlohmann::json;

struct RestCase {
  const char* preset;
  double duration;  // s at rest (after the preset's own settling)
  double level;     // the surface's level error at rest, in particle spacings dx
  bool stirs;       // the lattice stirs itself at rest (the paper preset, SphRest)
};

class LoadsAtRest : public ::testing::TestWithParam<RestCase> {};

// What the gauges can miss by: the at-rest surface is level within dx/2 for the settled
// Wendland presets fast and accurate (SphRest/wendland_settled in tests/core/test_sph.cpp); a
// level error delta moves the hydrostatic pressure below it by rho g delta, so each gauge is
// asserted within rho g delta. The moments: the two walls' rho g h^3/6 cancel exactly for a
// level surface; wall levels h +- delta leave rho g h^2 delta on the walls (EBP) and the tilted
// bottom pressure's rho g delta L^2 / 6 on the bottom (IBP).
//
// The paper preset is not at rest (SphRest/paper: its square spiky lattice stirs itself at up
// to 0.13 m/s from t ~ 0.6 s, and its surface is level only within dx), and its pressure field
// is not hydrostatic: measured over 1 s, the gauges read 12-17 % above rho g (h - y) with a
// 6 Hz oscillation of +-7 % from the first 0.05 s on (docs/loads.md), the ghosts' zero pressure
// gradient across the wall (seed eq. 14, without hydrostatic_ghosts) leaving the liquid more
// compressed than hydrostatic. What physics bounds there is weak: a gauge within rho g dx plus
// the acoustic pressure rho c0 u_max of the run's own largest speed, the moments within the
// same pressure's moment over a wall (h^2/2) and over the bottom (L^2/8). The tight checks are
// the settled presets'.
TEST_P(LoadsAtRest, GaugesReadTheHydrostaticPressureAndTheMomentsAreZero) {
  const RestCase c = GetParam();
  const double L = 0.4, h = 0.1;
  json doc = {{"tank", {{"length", L}, {"breadth", 1.0}, {"height", 0.4}, {"fill_height", h}}},
              {"excitation", {{"record", {{"dt", c.duration}, {"accel", {0.0, 0.0}}}}}},
              {"numerics", {{"preset", c.preset}}},
              {"output", {{"interval", 0.01}, {"pressure_probes", json::array()}}}};
  const std::vector<double> heights = {0.02, 0.05, 0.08};
  for (const char* wall : {"left", "right"})
    for (double y : heights)
      doc["output"]["pressure_probes"].push_back(
          {{"name", std::string(wall) + std::to_string(int(std::lround(1e3 * y)))},
           {"wall", wall},
           {"at", y}});
  const JobSpec job = parse_job(doc);
  const core::RunResult r = run_job(job);
  ASSERT_EQ(r.status, core::RunStatus::kSucceeded) << r.reason;
  const double rho = job.fluid.density, g = core::kGravity;
  const double dx = L / job.numerics.particles_x, delta = c.level * dx;
  // the paper preset's stirring: the acoustic pressure of its largest speed (see above)
  const double acoustic = c.stirs ? rho * sim_params(job).c0 * r.diagnostics.max_speed : 0.0;  // Pa

  double worst = 0.0;
  for (const core::PressureSeries& s : r.pressure_probes) {
    const double expected = rho * g * (h - s.probe.at);
    for (double p : s.pressure) worst = std::max(worst, std::abs(p - expected));
    for (double p : s.pressure)
      EXPECT_NEAR(p, expected, rho * g * delta + acoustic) << s.probe.name;
  }
  double ebp = 0.0, ibp = 0.0;
  for (double m : r.loads.moment_ebp) ebp = std::max(ebp, std::abs(m));
  for (double m : r.loads.moment_ibp) ibp = std::max(ibp, std::abs(m));
  const double tol_ebp = rho * g * h * h * delta + acoustic * h * h / 2.0;
  const double tol_ibp = tol_ebp + rho * g * delta * L * L / 6.0 + acoustic * L * L / 8.0;
  std::printf(
      "[ measured ] at rest, %s: worst gauge error %.2f Pa (tolerance %.1f Pa, rho g h = "
      "%.0f Pa), max |EBP| %.4f N m/m (tolerance %.4f; one wall's rho g h^3/6 = %.4f), "
      "max |IBP| %.4f (tolerance %.4f)\n",
      c.preset, worst, rho * g * delta + acoustic, rho * g * h, ebp, tol_ebp,
      rho * g * h * h * h / 6.0, ibp, tol_ibp);
  EXPECT_LT(ebp, tol_ebp);
  EXPECT_LT(ibp, tol_ibp);
  EXPECT_EQ(r.loads.roof_force_max, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Presets, LoadsAtRest,
                         ::testing::Values(RestCase{"paper", 1.0, 1.0, true},
                                           RestCase{"fast", 1.0, 0.5, false},
                                           RestCase{"accurate", 0.3, 0.5, false}),
                         [](const auto& info) { return std::string(info.param.preset); });

}  // namespace
}  // namespace slosh::api
