// Observing a run does not change it: the output interval, the probes, snapshots and progress
// reports only read the state, so the series agree bit for bit at the sample times they share.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "slosh/api/job.hpp"
#include "slosh/api/runner.hpp"

namespace slosh::api {
namespace {

using nlohmann::json;

// The paper tank under 1.5 m/s^2 at 1 Hz, near its first mode (1.13 Hz): run-up grows to a
// few centimetres within a second, with list rebuilds every few steps.
json base_job(const std::string& preset, double end) {
  json accel = json::array();
  const double dt = 0.005;
  for (int k = 0; k * dt <= end + 1e-12; ++k) accel.push_back(1.5 * std::sin(2.0 * M_PI * k * dt));
  return {{"tank", {{"length", 0.4}, {"breadth", 0.3}, {"height", 0.4}, {"fill_height", 0.1}}},
          {"excitation", {{"record", {{"dt", dt}, {"accel", accel}, {"units", "m/s2"}}},
                          {"end", end}}},
          {"numerics", {{"preset", preset}}},
          {"output", {{"interval", 0.01},
                      {"probes", json::array({{{"name", "left"}, {"x", 0.01}},
                                              {{"name", "right"}, {"x", 0.39}}})}}}};
}

struct Observed {
  core::RunResult result;
  std::map<double, std::size_t> index;  // sample time -> index
};

Observed run(const json& doc, bool progress = false) {
  core::RunControl control;
  int reports = 0;
  if (progress) {
    control.progress_interval = 0.0;  // a report at every check, every 256 steps
    control.on_progress = [&](const core::Progress&) { ++reports; };
  }
  Observed o{run_job(parse_job(doc), control), {}};
  if (progress) {
    EXPECT_GT(reports, 0);
  }
  for (std::size_t k = 0; k < o.result.time.size(); ++k) o.index[o.result.time[k]] = k;
  return o;
}

// Compares the series of b with those of a at every time they share; returns the count.
int expect_identical(const Observed& a, const Observed& b, const std::string& what) {
  int common = 0;
  for (const auto& [t, kb] : b.index) {
    const auto it = a.index.find(t);
    if (it == a.index.end()) continue;
    const std::size_t ka = it->second;
    ++common;
    EXPECT_EQ(a.result.force[ka], b.result.force[kb]) << what << ", force at t = " << t;
    EXPECT_EQ(a.result.diagnostics.kinetic_energy[ka], b.result.diagnostics.kinetic_energy[kb])
        << what << ", kinetic energy at t = " << t;
    EXPECT_EQ(a.result.loads.moment_ebp[ka], b.result.loads.moment_ebp[kb]) << what << ", EBP at t = " << t;
    EXPECT_EQ(a.result.loads.moment_ibp[ka], b.result.loads.moment_ibp[kb]) << what << ", IBP at t = " << t;
    EXPECT_EQ(a.result.loads.roof_force[ka], b.result.loads.roof_force[kb]) << what << ", roof at t = " << t;
    for (const core::ProbeSeries& pb : b.result.probes)
      for (const core::ProbeSeries& pa : a.result.probes)
        if (pa.probe.name == pb.probe.name) {
          EXPECT_EQ(pa.elevation[ka], pb.elevation[kb]) << what << ", " << pb.probe.name << " at t = " << t;
        }
  }
  EXPECT_EQ(a.result.diagnostics.steps, b.result.diagnostics.steps) << what;
  EXPECT_EQ(a.result.end_time, b.result.end_time) << what;
  EXPECT_EQ(a.result.force_max_abs, b.result.force_max_abs) << what;
  EXPECT_EQ(a.result.loads.moment_ebp_max_abs, b.result.loads.moment_ebp_max_abs) << what;
  EXPECT_EQ(a.result.loads.moment_ibp_t_max, b.result.loads.moment_ibp_t_max) << what;
  EXPECT_EQ(a.result.diagnostics.max_density_deviation, b.result.diagnostics.max_density_deviation)
      << what;
  return common;
}

struct Case {
  const char* preset;
  double end;  // s of record: short enough for the default suite at each preset's cost
};

class Observation : public ::testing::TestWithParam<Case> {};

TEST_P(Observation, DoesNotChangeTheRun) {
  const Case c = GetParam();
  const json doc = base_job(c.preset, c.end);
  const Observed reference = run(doc);
  ASSERT_EQ(reference.result.status, core::RunStatus::kSucceeded) << reference.result.reason;
  // the motion is not trivial: the wave at the wall is more than a particle spacing high
  const double spacing = 0.4 / parse_job(doc).numerics.particles_x;
  EXPECT_GT(reference.result.probes[0].peak.max, spacing);

  json coarse = doc;  // every second sample, one probe
  coarse["output"]["interval"] = 0.02;
  coarse["output"]["probes"] = json::array({{{"name", "right"}, {"x", 0.39}}});
  coarse["output"]["pressure_probes"] =
      json::array({{{"name", "p"}, {"wall", "left"}, {"at", 0.02}},
                   {{"name", "q"}, {"wall", "bottom"}, {"at", 0.2}}});
  const int n = expect_identical(reference, run(coarse), "interval 0.02 s, one probe");
  EXPECT_EQ(n, static_cast<int>(reference.result.time.size() / 2) + 1);

  json watched = doc;  // snapshots between and on sample times, and progress at every check
  watched["output"]["snapshots"] = {{"every", 0.035}};
  const Observed w = run(watched, true);
  EXPECT_GT(w.result.snapshots.size(), 5u);
  EXPECT_EQ(expect_identical(reference, w, "snapshots and progress"),
            static_cast<int>(reference.result.time.size()));

  json odd = doc;  // an interval that is no multiple of the other: only t0 is shared
  odd["output"]["interval"] = 0.013;
  const Observed o = run(odd);
  EXPECT_EQ(o.result.diagnostics.steps, reference.result.diagnostics.steps);
  EXPECT_EQ(o.result.force_max_abs, reference.result.force_max_abs);
}

INSTANTIATE_TEST_SUITE_P(Presets, Observation,
                         ::testing::Values(Case{"paper", 0.8}, Case{"fast", 1.5},
                                           Case{"accurate", 0.3}),
                         [](const auto& info) { return std::string(info.param.preset); });

// Two threads where a step is long enough to share them, one below kShareableParticles: the
// same bits either way, and diagnostics.threads says which ran (fast: 240 particles; paper: 900).
TEST(Threads, ASmallRunStaysOnOneThreadWithTheSameBits) {
  for (const auto& [preset, expected] : {std::pair{"fast", 1}, std::pair{"paper", 2}}) {
    const JobSpec job = parse_job(base_job(preset, 0.05));
    ASSERT_EQ(sim_params(job).particles < kShareableParticles, expected == 1) << preset;
    core::RunControl one, two;
    two.threads = 2;
    const core::RunResult r1 = run_job(job, one), r2 = run_job(job, two);
    ASSERT_EQ(r2.status, core::RunStatus::kSucceeded) << preset << ": " << r2.reason;
    EXPECT_EQ(r1.diagnostics.threads, 1) << preset;
    EXPECT_EQ(r2.diagnostics.threads, expected) << preset;
    EXPECT_EQ(r2.probes[0].elevation, r1.probes[0].elevation) << preset;
    EXPECT_EQ(r2.force, r1.force) << preset;
  }
}

}  // namespace
}  // namespace slosh::api
