// Froude and acoustic similarity (slosh/api/job.hpp, acoustic_time_ratio): a tank 25 times the
// paper's, shaken by the same accelerations on a time axis 5 times as long, must give the paper
// tank's answer in scaled units (elevations x 25, forces per metre x 625), which holds only when
// the defaults that are times in the paper's tank (the force window, the presets' settling)
// scale with the tank.
#include <gtest/gtest.h>

#include <cmath>

#include "slosh/api/job.hpp"
#include "slosh/api/runner.hpp"

namespace slosh::api {
namespace {

using nlohmann::json;

// The paper tank times `scale` under 0.1 sin(2 pi t / sqrt(scale)) m/s^2 for 4 sqrt(scale) s
// (near the first mode, 1.13 Hz in the paper's tank), inviscid, preset fast.
json scaled_job(double scale, double viscosity) {
  const double time = std::sqrt(scale), dt = 0.005 * time;
  json accel = json::array();
  for (int k = 0; k * dt <= 4.0 * time + 1e-9; ++k)
    accel.push_back(0.1 * std::sin(2.0 * M_PI * k * dt / time));
  return {{"tank", {{"length", 0.4 * scale}, {"height", 0.4 * scale}, {"fill_height", 0.1 * scale}}},
          {"fluid", {{"density", 1000.0}, {"viscosity", viscosity}}},
          {"excitation", {{"record", {{"dt", dt}, {"accel", accel}, {"units", "m/s2"}}}}},
          {"numerics", {{"preset", "fast"}}},
          {"output", {{"interval", 0.01 * time}, {"probes", json::array({{{"name", "left"}, {"x", 0.01 * scale}}})}}}};
}

TEST(Similarity, TheTimeDefaultsScaleWithTheTanksAcousticTime) {
  const JobSpec paper = parse_job(scaled_job(1.0, 0.001));
  EXPECT_EQ(acoustic_time_ratio(paper.tank, paper.numerics), 1.0);
  EXPECT_EQ(paper.output.force_window, kPaperForceWindow);
  EXPECT_EQ(paper.numerics.settle_time, 0.5);
  const JobSpec big = parse_job(scaled_job(25.0, 0.001));
  EXPECT_DOUBLE_EQ(acoustic_time_ratio(big.tank, big.numerics), 5.0);
  EXPECT_DOUBLE_EQ(big.output.force_window, 0.05);
  EXPECT_DOUBLE_EQ(big.numerics.settle_time, 2.5);
  EXPECT_DOUBLE_EQ(big.numerics.settle_damping_time, 0.5);
  // what the job gives is kept as given
  json doc = scaled_job(25.0, 0.001);
  doc["numerics"]["settle_time"] = 0.5;
  doc["output"]["force_window"] = 0.01;
  const JobSpec given = parse_job(doc);
  EXPECT_EQ(given.numerics.settle_time, 0.5);
  EXPECT_EQ(given.output.force_window, 0.01);
}

// Inviscid, every term of the scheme is similar, so the two runs are the same but for the
// rounding of scaled numbers: the elevations agree to 0.1 % (a non-chaotic, gentle wave: 0.016
// of the length), and the windowed base shear to 2 %, the acoustic noise in it being what the
// rounding decorrelates first. With the window unscaled (0.01 s, a fifth of an acoustic
// crossing of the big tank's depth) the big tank's base shear came out 22 % above the paper
// tank's; the fluid's viscosity is not similar (the same nu in a tank 25 times larger), so
// this comparison is made without it.
TEST(Similarity, AScaledTankGivesTheSameAnswerInScaledUnits) {
  const core::RunResult small = run_job(parse_job(scaled_job(1.0, 0.0)));
  const core::RunResult big = run_job(parse_job(scaled_job(25.0, 0.0)));
  ASSERT_EQ(small.status, core::RunStatus::kSucceeded) << small.reason;
  ASSERT_EQ(big.status, core::RunStatus::kSucceeded) << big.reason;
  EXPECT_EQ(big.diagnostics.steps, small.diagnostics.steps);
  EXPECT_NEAR(big.probes[0].peak.max / 25.0, small.probes[0].peak.max, 1e-3 * small.probes[0].peak.max);
  EXPECT_NEAR(big.force_max_abs / 625.0, small.force_max_abs, 0.02 * small.force_max_abs);
}

}  // namespace
}  // namespace slosh::api
