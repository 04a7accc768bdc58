// Ensembles (slosh/core/ensemble.hpp): the job field, the members' perturbations, the
// statistics, and independence from the number of threads.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <string>

#include "slosh/api/job.hpp"
#include "slosh/api/runner.hpp"
#include "slosh/core/ensemble.hpp"

namespace slosh::api {
namespace {

using nlohmann::json;

// The paper tank near its first mode (1.5 m/s^2 at 1 Hz), coarse (20 across) and short, so
// that an ensemble fits the default suite; the run-up reaches a few centimetres.
json ensemble_job(double end, json ensemble) {
  json accel = json::array();
  const double dt = 0.005;
  for (int k = 0; k * dt <= end + 1e-12; ++k) accel.push_back(1.5 * std::sin(2.0 * M_PI * k * dt));
  json doc = {{"tank", {{"length", 0.4}, {"height", 0.4}, {"fill_height", 0.1}}},
              {"excitation", {{"record", {{"dt", dt}, {"accel", accel}, {"units", "m/s2"}}}}},
              {"numerics", {{"preset", "fast"}, {"particles_x", 20}, {"settle_time", 0.1}}},
              {"output", {{"interval", 0.01},
                          {"probes", json::array({{{"name", "left"}, {"x", 0.01}},
                                                  {{"name", "right"}, {"x", 0.39}}})}}}};
  if (!ensemble.is_null()) doc["ensemble"] = std::move(ensemble);
  return doc;
}

void expect_rejected(const json& doc, const std::string& field, const std::string& words) {
  try {
    parse_job(doc);
    ADD_FAILURE() << "accepted; expected an error at " << field;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(EnsembleStats, MeanSampleSdAndP84ByDefinition7) {
  // 1..5: mean 3, sample variance 10/4, p84 at (n - 1) 0.84 = 3.36 -> 4 + 0.36 (5 - 4)
  const core::EnsembleStats s = core::ensemble_stats({5.0, 1.0, 4.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(2.5));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_DOUBLE_EQ(s.p84, 4.36);
  const core::EnsembleStats one = core::ensemble_stats({2.0});
  EXPECT_EQ(one.sd, 0.0);
  EXPECT_EQ(one.p84, 2.0);
  const core::EnsembleStats none = core::ensemble_stats({});
  EXPECT_EQ(none.mean, 0.0);
}

TEST(EnsembleSeeds, MemberZeroIsTheLatticeAndSeedsAreDistinct) {
  EXPECT_EQ(core::member_perturbation_seed(123, 0), 0u);
  EXPECT_EQ(core::member_perturbation_seed(0, 1), 1u);  // the seeds of the free-decay members
  EXPECT_NE(core::member_perturbation_seed(1, 63), core::member_perturbation_seed(2, 1));
  EXPECT_NE(core::member_perturbation_seed(core::kMaxEnsembleSeed, 63), 0u);
}

TEST(EnsembleJob, FieldIsValidatedAndEchoed) {
  const JobSpec job = parse_job(ensemble_job(0.5, {{"members", 3}}));
  ASSERT_TRUE(job.ensemble);
  EXPECT_EQ(job.ensemble->members, 3);
  EXPECT_EQ(job.ensemble->seed, 1u);  // the default
  const json e = effective_parameters(job);
  EXPECT_EQ(e["ensemble"]["members"], 3);
  EXPECT_EQ(e["ensemble"]["seed"], 1);
  EXPECT_TRUE(effective_parameters(parse_job(ensemble_job(0.5, nullptr)))["ensemble"].is_null());

  expect_rejected(ensemble_job(0.5, {{"members", 1}}), "ensemble.members", "[2, 64]");
  expect_rejected(ensemble_job(0.5, {{"members", 65}}), "ensemble.members", "[2, 64]");
  expect_rejected(ensemble_job(0.5, {{"members", 2.5}}), "ensemble.members", "integer");
  expect_rejected(ensemble_job(0.5, {{"seed", 4}}), "ensemble.members", "required");
  expect_rejected(ensemble_job(0.5, {{"members", 4}, {"seed", -1}}), "ensemble.seed", "must be in");
  expect_rejected(ensemble_job(0.5, {{"members", 4}, {"seed", 9.1e15}}), "ensemble.seed",
                  "must be in");
  expect_rejected(ensemble_job(0.5, {{"members", 4}, {"sede", 4}}), "ensemble.sede", "unknown");
  expect_rejected(ensemble_job(0.5, json::array({4})), "ensemble", "object");
  json linear = ensemble_job(0.5, {{"members", 4}});
  linear["model"] = "linear";
  expect_rejected(linear, "ensemble", "deterministic");
  // the members together count against max_steps
  ParseContext small;
  const JobSpec one = parse_job(ensemble_job(0.5, nullptr));
  small.limits.max_steps = std::int64_t(effective_parameters(one)["steps"].get<double>() * 3);
  EXPECT_NO_THROW(parse_job(ensemble_job(0.5, {{"members", 2}}), small));
  try {
    parse_job(ensemble_job(0.5, {{"members", 8}}), small);
    ADD_FAILURE() << "8 members accepted under a limit of 3 runs";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "ensemble.members") << e.what();
  }
}

TEST(EnsembleRun, MembersAreTheirSeedsRunsAndStatisticsAreOfTheirPeaks) {
  const JobSpec job = parse_job(ensemble_job(1.0, {{"members", 4}, {"seed", 9}}));
  core::RunControl two;
  two.threads = 2;
  std::mutex m;
  double last_fraction = -1.0;
  int reports = 0;
  two.progress_interval = 0.0;
  two.on_progress = [&](const core::Progress& p) {
    std::lock_guard<std::mutex> lock(m);
    EXPECT_GE(p.fraction, 0.0);
    EXPECT_LE(p.fraction, 1.0);
    last_fraction = p.fraction;
    ++reports;
  };
  const core::RunResult r = run_job(job, two);
  ASSERT_EQ(r.status, core::RunStatus::kSucceeded) << r.reason;
  ASSERT_TRUE(r.ensemble);
  const core::EnsembleResult& e = *r.ensemble;
  EXPECT_GT(reports, 0);
  EXPECT_DOUBLE_EQ(last_fraction, 1.0);  // the last member's end
  EXPECT_EQ(e.members, 4);
  EXPECT_EQ(e.seed, 9u);
  EXPECT_EQ(e.succeeded, 4);
  ASSERT_EQ(e.member.size(), 4u);

  // each member is the plain run of its perturbation seed; member 0 is the result itself
  const core::SimParams p = sim_params(job);
  for (int k = 0; k < 4; ++k) {
    core::RunControl c;
    c.perturbation_seed = core::member_perturbation_seed(9, k);
    const core::RunResult alone = core::run_sph(p, job.record, job.output, c);
    const core::EnsembleMember& mk = e.member[k];
    EXPECT_EQ(mk.member, k);
    EXPECT_EQ(mk.force, alone.force) << "member " << k;
    EXPECT_EQ(mk.force_max_abs, alone.force_max_abs) << "member " << k;
    EXPECT_EQ(mk.moment_ibp_max_abs, alone.loads.moment_ibp_max_abs) << "member " << k;
    for (std::size_t j = 0; j < alone.probes.size(); ++j) {
      EXPECT_EQ(mk.elevation[j], alone.probes[j].elevation) << "member " << k;
      EXPECT_EQ(mk.probes[j].max, alone.probes[j].peak.max) << "member " << k;
    }
    if (k == 0) {
      EXPECT_EQ(r.force, alone.force);
      EXPECT_EQ(r.probes[0].elevation, alone.probes[0].elevation);
    }
  }
  // the perturbation of 1e-6 dx grows: members differ by the end of the second
  EXPECT_NE(e.member[1].force, e.member[0].force);
  EXPECT_NE(e.member[2].force, e.member[1].force);

  // the statistics are those of the members' peaks
  std::vector<double> left_max, force, ebp;
  for (const core::EnsembleMember& mk : e.member) {
    left_max.push_back(mk.probes[0].max);
    force.push_back(mk.force_max_abs);
    ebp.push_back(mk.moment_ebp_max_abs);
  }
  EXPECT_EQ(e.moment_ebp_max_abs.mean, core::ensemble_stats(ebp).mean);
  EXPECT_EQ(e.moment_ebp_max_abs.max, core::ensemble_stats(ebp).max);
  EXPECT_GT(e.moment_ebp_max_abs.sd, 0.0);
  EXPECT_EQ(e.member[0].moment_ebp_max_abs, r.loads.moment_ebp_max_abs);
  const core::EnsembleStats lm = core::ensemble_stats(left_max), f = core::ensemble_stats(force);
  EXPECT_EQ(e.probe_max[0].mean, lm.mean);
  EXPECT_EQ(e.probe_max[0].p84, lm.p84);
  EXPECT_EQ(e.force_max_abs.sd, f.sd);
  EXPECT_GT(e.force_max_abs.sd, 0.0);
  // the envelope holds every member at every sample, and is reached by one
  ASSERT_EQ(e.force_low.size(), r.time.size());
  for (std::size_t i = 0; i < r.time.size(); ++i) {
    bool low_reached = false, high_reached = false;
    for (const core::EnsembleMember& mk : e.member) {
      EXPECT_LE(e.force_low[i], mk.force[i]);
      EXPECT_GE(e.force_high[i], mk.force[i]);
      EXPECT_LE(e.elevation_low[1][i], mk.elevation[1][i]);
      EXPECT_GE(e.elevation_high[1][i], mk.elevation[1][i]);
      low_reached = low_reached || e.force_low[i] == mk.force[i];
      high_reached = high_reached || e.force_high[i] == mk.force[i];
    }
    EXPECT_TRUE(low_reached && high_reached) << "t = " << r.time[i];
  }

  // one thread gives the same ensemble
  const core::RunResult one = run_job(job, core::RunControl{});
  ASSERT_TRUE(one.ensemble);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(one.ensemble->member[k].force, e.member[k].force) << "member " << k;
    EXPECT_EQ(one.ensemble->member[k].elevation, e.member[k].elevation) << "member " << k;
  }
}

TEST(EnsembleRun, OnlyMemberZeroTakesSnapshotsAndCancelStopsAll) {
  json doc = ensemble_job(0.5, {{"members", 2}});
  doc["output"]["snapshots"] = json::array({0.25});
  const JobSpec job = parse_job(doc);
  const core::RunResult r = run_job(job);
  ASSERT_EQ(r.status, core::RunStatus::kSucceeded) << r.reason;
  EXPECT_EQ(r.snapshots.size(), 1u);

  std::atomic<bool> cancel{true};
  core::RunControl c;
  c.cancel = &cancel;
  const core::RunResult stopped = run_job(parse_job(ensemble_job(1.0, {{"members", 3}})), c);
  EXPECT_EQ(stopped.status, core::RunStatus::kCancelled);
  ASSERT_TRUE(stopped.ensemble);
  for (const core::EnsembleMember& mk : stopped.ensemble->member)
    EXPECT_EQ(mk.status, core::RunStatus::kCancelled);
}

TEST(EnsembleRun, LinearChoiceSaysWhyThereIsNoEnsemble) {
  json doc = ensemble_job(0.5, {{"members", 4}});
  doc["model"] = "auto";
  // a gentle forcing: the linear model is kept
  for (json& a : doc["excitation"]["record"]["accel"]) a = a.get<double>() * 0.001;
  const core::RunResult r = run_job(parse_job(doc));
  EXPECT_EQ(r.model, "linear");
  EXPECT_FALSE(r.ensemble);
  EXPECT_NE(r.model_choice.find("no ensemble"), std::string::npos) << r.model_choice;
}

}  // namespace
}  // namespace slosh::api
