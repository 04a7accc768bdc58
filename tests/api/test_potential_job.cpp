// "model": "potential" in the job document: its settings, their defaults and echo, the errors
// that name the field, and a run through run_job().
#include <gtest/gtest.h>

#include <cmath>

#include "slosh/api/job.hpp"
#include "slosh/api/runner.hpp"

namespace slosh::api {
namespace {

using nlohmann::json;

json potential_job() {
  return json::parse(R"({
    "model": "potential",
    "tank": {"length": 0.4, "breadth": 0.3, "height": 0.4, "fill_height": 0.1},
    "excitation": {"record": {"dt": 0.01, "accel": [0.0, 0.001, -0.002, 0.0005, 0.0], "units": "g"}}
  })");
}

void expect_error(const json& doc, const std::string& field, const std::string& words) {
  try {
    parse_job(doc);
    FAIL() << "accepted a document that should fail on " << field;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
  }
}

TEST(PotentialJob, DefaultsAreEchoed) {
  const JobSpec job = parse_job(potential_job());
  EXPECT_EQ(job.model, Model::kPotential);
  EXPECT_EQ(job.potential.cells_x, core::PotentialSpec{}.cells_x);
  EXPECT_EQ(job.potential.cells_y, core::PotentialSpec{}.cells_y);
  // the default damping is the laminar estimate, 0.113 % in the paper's tank (THEORY.md 4)
  EXPECT_NEAR(job.potential.damping_ratio, 0.00113, 5e-6);
  const json e = effective_parameters(job);
  EXPECT_EQ(e["model"], "potential");
  ASSERT_TRUE(e.contains("potential"));
  EXPECT_EQ(e["potential"]["cells_x"], job.potential.cells_x);
  EXPECT_EQ(e["potential"]["cells_y"], job.potential.cells_y);
  EXPECT_EQ(e["potential"]["cfl"], job.potential.cfl);
  EXPECT_DOUBLE_EQ(e["potential"]["damping_ratio"].get<double>(), job.potential.damping_ratio);
  // the step of the criterion, shortened to a whole number per output interval (0.01 s)
  const double dt = e["potential"]["dt"].get<double>();
  EXPECT_LE(dt, core::potential_time_step(job.tank, job.potential) + 1e-15);
  EXPECT_NEAR(0.01 / dt, std::round(0.01 / dt), 1e-9);
  EXPECT_FALSE(e.contains("particles"));  // no SPH figures for a potential run
}

TEST(PotentialJob, SettingsAreRead) {
  json doc = potential_job();
  doc["potential"] = {{"cells_x", 32}, {"cells_y", 8}, {"dt", 0.002}, {"damping_ratio", 0.01}};
  const JobSpec job = parse_job(doc);
  EXPECT_EQ(job.potential.cells_x, 32);
  EXPECT_EQ(job.potential.cells_y, 8);
  EXPECT_EQ(job.potential.dt, 0.002);
  EXPECT_EQ(job.potential.damping_ratio, 0.01);
  const json e = effective_parameters(job);
  EXPECT_TRUE(e["potential"]["cfl"].is_null());
  EXPECT_NEAR(e["potential"]["dt"].get<double>(), 0.002, 1e-15);
}

TEST(PotentialJob, ErrorsNameTheField) {
  json doc = potential_job();
  doc["potential"] = {{"cells", 32}};
  expect_error(doc, "potential.cells", "unknown field");
  doc["potential"] = {{"cells_x", 2}};
  expect_error(doc, "potential.cells_x", "must be in [4, 4000]");
  doc["potential"] = {{"cells_y", 1}};
  expect_error(doc, "potential.cells_y", "must be in [2, 400]");
  doc["potential"] = {{"cfl", 0.95}};
  expect_error(doc, "potential.cfl", "must be in (0, 0.9]");
  doc["potential"] = {{"cfl", 0.5}, {"dt", 0.001}};
  expect_error(doc, "potential.dt", "either dt or cfl");
  doc["potential"] = {{"damping_ratio", -0.1}};
  expect_error(doc, "potential.damping_ratio", "must be in [0, 0.99]");
  doc["potential"] = 3;
  expect_error(doc, "potential", "must be an object");
  doc = potential_job();
  doc["model"] = "potentail";
  expect_error(doc, "model", "\"potential\"");
  doc = potential_job();
  doc["ensemble"] = {{"members", 4}};
  expect_error(doc, "ensemble", "deterministic");
}

TEST(PotentialJob, LimitsAreNamed) {
  json doc = potential_job();
  doc["potential"] = {{"cells_x", 4000}, {"cells_y", 400}};
  expect_error(doc, "potential.cells_x", "max_particles");
  doc["potential"] = {{"dt", 1e-7}};
  ParseContext ctx;
  ctx.limits.max_steps = 1000;
  try {
    parse_job(doc, ctx);
    FAIL() << "accepted 4e5 steps over a limit of 1000";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "potential.dt") << e.what();
  }
}

TEST(PotentialJob, RunsThroughRunJob) {
  json doc = potential_job();
  doc["potential"] = {{"cells_x", 20}, {"cells_y", 5}};
  doc["output"] = {{"snapshots", {{"every", 0.02}}},
                   {"pressure_probes", {{{"name", "p_left"}, {"wall", "left"}, {"at", 0.05}}}}};
  const core::RunResult r = run_job(parse_job(doc));
  EXPECT_EQ(r.model, "potential");
  EXPECT_EQ(r.status, core::RunStatus::kSucceeded) << r.reason;
  EXPECT_EQ(r.time.size(), 5u);  // 0.04 s at 0.01 s
  ASSERT_FALSE(r.snapshots.empty());
  EXPECT_EQ(r.snapshots[0].surface.size(), 21u);  // the surface at every node
  EXPECT_TRUE(r.snapshots[0].position.empty());   // no particles
  EXPECT_NEAR(r.snapshots[0].surface[0].y, 0.1, 1e-6);
  // the loads of docs/loads.md: the gauge near its hydrostatic 490 Pa (the record's 0.002 g
  // moves it by less than rho a L / 2 = 4 Pa), the moments and the roof force sampled with the rest
  ASSERT_EQ(r.pressure_probes.size(), 1u);
  ASSERT_EQ(r.pressure_probes[0].pressure.size(), r.time.size());
  EXPECT_NEAR(r.pressure_probes[0].pressure[0], 1000.0 * 9.81 * 0.05, 4.0);
  EXPECT_EQ(r.loads.moment_ebp.size(), r.time.size());
  EXPECT_EQ(r.loads.moment_ibp.size(), r.time.size());
  EXPECT_EQ(r.loads.roof_force.size(), r.time.size());
  EXPECT_NE(r.loads.filter.find("potential"), std::string::npos);
}

// A harmonic record of amplitude A (in g) at frequency f (Hz) for the given duration, model auto.
json harmonic_auto(double amplitude_g, double frequency, double duration) {
  json accel = json::array();
  for (int k = 0; k * 0.01 <= duration + 1e-9; ++k)
    accel.push_back(amplitude_g * std::sin(2 * M_PI * frequency * 0.01 * k));
  json doc = potential_job();
  doc["model"] = "auto";
  doc["excitation"]["record"] = {{"dt", 0.01}, {"accel", accel}, {"units", "g"}};
  return doc;
}

// 0.03 g at 0.7 f_1: the linear peak is beyond 0.1 of the depth, but the wave stays well
// inside the potential model's limits for the 10 s: potential flow is kept, and model_choice
// says why linear was left.
TEST(PotentialJob, AutoKeepsPotentialFlowBetweenLinearAndSph) {
  const core::RunResult r = run_job(parse_job(harmonic_auto(0.03, 0.7 * 1.1313, 10.0)));
  EXPECT_EQ(r.model, "potential") << r.model_choice;
  EXPECT_EQ(r.status, core::RunStatus::kSucceeded) << r.reason;
  EXPECT_NE(r.model_choice.find("linear left: linear peak"), std::string::npos) << r.model_choice;
  EXPECT_NE(r.model_choice.find("potential flow kept"), std::string::npos) << r.model_choice;
}

// 0.1 g at resonance: potential flow stops out of range within two periods, and SPH (the fast
// preset, to keep the test short) runs the whole record.
TEST(PotentialJob, AutoFallsBackToSphWherePotentialFlowStops) {
  json doc = harmonic_auto(0.1, 1.1313, 2.5);
  doc["numerics"] = {{"preset", "fast"}};
  const core::RunResult r = run_job(parse_job(doc));
  EXPECT_EQ(r.model, "sph") << r.model_choice;
  EXPECT_NE(r.model_choice.find("potential flow left: out_of_range"), std::string::npos) << r.model_choice;
  EXPECT_NE(r.model_choice.find("SPH runs the whole record"), std::string::npos) << r.model_choice;
  EXPECT_NEAR(r.end_time, 2.5, 1e-6);
}

// Under limits the potential grid exceeds, "potential" is rejected with the field, while "auto"
// stays valid and leaves the potential step out of its choice, saying why.
TEST(PotentialJob, AutoSkipsPotentialFlowBeyondTheLimits) {
  ParseContext ctx;
  ctx.limits.max_particles = 5000;  // SPH's 900 particles fit, 201 x 40 grid nodes do not
  json doc = harmonic_auto(0.1, 1.1313, 0.5);
  doc["potential"] = {{"cells_x", 200}, {"cells_y", 40}};
  const JobSpec job = parse_job(doc, ctx);
  EXPECT_NE(job.potential_skipped.find("potential.cells_x"), std::string::npos) << job.potential_skipped;
  const core::RunResult r = run_job(job);
  EXPECT_EQ(r.model, "sph") << r.model_choice;
  EXPECT_NE(r.model_choice.find("potential flow skipped"), std::string::npos) << r.model_choice;
  doc["model"] = "potential";
  try {
    parse_job(doc, ctx);
    FAIL() << "accepted 8040 grid nodes over a limit of 5000";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "potential.cells_x") << e.what();
  }
}

}  // namespace
}  // namespace slosh::api
