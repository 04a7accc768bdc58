// The verdict on an SPH result (slosh/core/quality.hpp): each check against its limit, on runs
// that break a premise and on one that keeps them all.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "slosh/api/job.hpp"
#include "slosh/api/runner.hpp"

namespace slosh::api {
namespace {

using nlohmann::json;

// The paper tank under A sin(2 pi f t) m/s^2 for `end` s with the given numerics.
json sine_job(double amplitude, double f, double end, json numerics) {
  json accel = json::array();
  const double dt = 0.005;
  for (int k = 0; k * dt <= end + 1e-12; ++k) accel.push_back(amplitude * std::sin(2.0 * M_PI * f * k * dt));
  return {{"tank", {{"length", 0.4}, {"height", 0.4}, {"fill_height", 0.1}}},
          {"excitation", {{"record", {{"dt", dt}, {"accel", accel}, {"units", "m/s2"}}}}},
          {"numerics", std::move(numerics)}};
}

std::map<std::string, core::QualityCheck> checks_of(const core::RunResult& r) {
  std::map<std::string, core::QualityCheck> out;
  for (const core::QualityCheck& c : r.quality->checks) out[c.name] = c;
  return out;
}

void expect_consistent(const core::RunResult& r) {
  ASSERT_TRUE(r.quality);
  bool all = true;
  for (const core::QualityCheck& c : r.quality->checks) {
    EXPECT_FALSE(c.why.empty()) << c.name;
    all = all && c.ok;
  }
  EXPECT_EQ(r.quality->verdict, all ? "ok" : "suspect");
}

// A wave of 2-3 cm at 30 across (fast preset, h = 3 dx = 4 cm): lower than the smoothing
// length, so not resolved, and the verdict says so; its density stays within the premise.
TEST(Quality, AWaveLowerThanTheSmoothingLengthIsSuspect) {
  const JobSpec job = parse_job(sine_job(0.2, 1.13, 2.0, {{"preset", "fast"}}));
  const core::RunResult r = run_job(job);
  ASSERT_EQ(r.status, core::RunStatus::kSucceeded) << r.reason;
  expect_consistent(r);
  auto c = checks_of(r);
  const core::SimParams p = sim_params(job);
  EXPECT_DOUBLE_EQ(c["wave_height"].limit, p.h / p.dy);
  EXPECT_LT(c["wave_height"].value, c["wave_height"].limit);
  EXPECT_FALSE(c["wave_height"].ok);
  EXPECT_EQ(r.quality->verdict, "suspect");
  EXPECT_EQ(c["particles_outside"].value, 0.0);
  EXPECT_TRUE(c["particles_outside"].ok);
  EXPECT_EQ(c.count("ensemble_error"), 0u);  // no ensemble, no such check
}

// The paper's numbers under near-resonant shaking: the run-up grows past the smoothing length,
// and the flow compresses the liquid by more than the weakly compressible premise allows.
TEST(Quality, ViolentPaperRunBreaksTheWeaklyCompressiblePremise) {
  const core::RunResult r =
      run_job(parse_job(sine_job(1.5, 1.13, 2.0, {{"preset", "paper"}, {"particles_x", 40}})));
  ASSERT_EQ(r.status, core::RunStatus::kSucceeded) << r.reason;
  expect_consistent(r);
  auto c = checks_of(r);
  EXPECT_TRUE(c["wave_height"].ok) << c["wave_height"].value;
  EXPECT_DOUBLE_EQ(c["density_deviation"].value, r.diagnostics.max_density_deviation);
  EXPECT_EQ(c["density_deviation"].limit, 0.01);
  EXPECT_GT(c["density_deviation"].value, 0.01);
  EXPECT_EQ(r.quality->verdict, "suspect");
}

// An ensemble adds its own check: the standard error of its mean peaks.
TEST(Quality, AnEnsembleChecksTheStandardErrorOfItsMeans) {
  json doc = sine_job(1.5, 1.13, 1.0, {{"preset", "fast"}});
  doc["ensemble"] = {{"members", 3}};
  const core::RunResult r = run_job(parse_job(doc));
  ASSERT_EQ(r.status, core::RunStatus::kSucceeded) << r.reason;
  expect_consistent(r);
  auto c = checks_of(r);
  ASSERT_EQ(c.count("ensemble_error"), 1u);
  const core::EnsembleStats& f = r.ensemble->force_max_abs;
  EXPECT_GE(c["ensemble_error"].value, f.sd / std::sqrt(3.0) / f.mean);
  EXPECT_EQ(c["ensemble_error"].limit, 0.05);
}

TEST(Quality, TheLinearModelHasNoVerdict) {
  json doc = sine_job(0.01, 0.5, 1.0, nullptr);
  doc.erase("numerics");
  doc["model"] = "linear";
  EXPECT_FALSE(run_job(parse_job(doc)).quality);
}

}  // namespace
}  // namespace slosh::api
