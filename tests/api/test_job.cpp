// The job document: defaults, the paper preset, record forms, and errors that name the field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "slosh/api/default_job.hpp"
#include "slosh/api/job.hpp"

namespace slosh::api {
namespace {

using nlohmann::json;

json base_job() {
  return json::parse(R"({
    "tank": {"length": 0.4, "breadth": 0.3, "height": 0.4, "fill_height": 0.1},
    "excitation": {"record": {"dt": 0.01, "accel": [0.0, 0.1, -0.2, 0.05, 0.0], "units": "g"}}
  })");
}

// Expects parse_job to fail on `field` with a reason containing `words`.
void expect_error(const json& doc, const std::string& field, const std::string& words,
                  const ParseContext& ctx = {}) {
  try {
    parse_job(doc, ctx);
    FAIL() << "accepted a document that should fail on " << field;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
  }
}

TEST(JobDocument, PaperPresetIsThePaper) {
  const JobSpec job = parse_job(base_job());
  EXPECT_EQ(job.preset, "paper");
  EXPECT_EQ(job.numerics.particles_x, 60);
  EXPECT_EQ(job.numerics.beta, 2.0);
  EXPECT_EQ(job.numerics.dt, 5e-5);
  EXPECT_EQ(job.numerics.gamma, 7.0);
  EXPECT_EQ(job.numerics.restitution, 0.5);
  EXPECT_EQ(job.numerics.density_diffusion, 0.0);
  EXPECT_EQ(job.numerics.artificial_viscosity, 0.0);
  const json e = effective_parameters(job);
  EXPECT_EQ(e["particles"], 900);  // 60 x 15 (seed section 3.3)
  EXPECT_NEAR(e["dx"].get<double>(), 0.4 / 60, 1e-15);
  EXPECT_NEAR(e["h"].get<double>(), 2 * 0.4 / 60, 1e-15);
  EXPECT_NEAR(e["c0"].get<double>(), std::sqrt(200 * 9.81 * 0.1), 1e-9);  // c0^2 = 200 g h_l
  EXPECT_NEAR(e["B"].get<double>(), 200 * 1000 * 9.81 * 0.1 / 7, 1e-9);   // seed eq. 13
  ASSERT_EQ(job.output.probes.size(), 3u);  // default probes: near each wall and the centre
  EXPECT_EQ(job.output.probes[1].name, "centre");
  EXPECT_DOUBLE_EQ(job.output.probes[1].x, 0.2);
}

// Pressure gauges are parsed in order and echoed in the effective parameters; none by default.
TEST(JobDocument, PressureProbes) {
  json doc = base_job();
  EXPECT_TRUE(parse_job(doc).output.pressure_probes.empty());
  doc["output"] = {{"pressure_probes", {{{"name", "wall_low"}, {"wall", "right"}, {"at", 0.02}},
                                        {{"name", "lid"}, {"wall", "roof"}, {"at", 0.4}}}}};
  const JobSpec job = parse_job(doc);
  ASSERT_EQ(job.output.pressure_probes.size(), 2u);
  EXPECT_EQ(job.output.pressure_probes[0].wall, core::Wall::kRight);
  EXPECT_DOUBLE_EQ(job.output.pressure_probes[0].at, 0.02);
  EXPECT_EQ(job.output.pressure_probes[1].wall, core::Wall::kRoof);
  const json e = effective_parameters(job)["output"]["pressure_probes"];
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[1]["name"], "lid");
  EXPECT_EQ(e[1]["wall"], "roof");
  EXPECT_DOUBLE_EQ(e[1]["at"].get<double>(), 0.4);
  // the ACI 350.3 loads beside them: distributions at the side-wall gauges only
  const json loads = effective_parameters(job)["code_check"]["loads"];
  for (const char* key : {"impulsive_shear", "convective_shear", "base_shear", "moment_ebp",
                          "moment_ibp", "vertical_accel_g", "clauses"})
    EXPECT_TRUE(loads.contains(key)) << key;
  EXPECT_GT(loads["base_shear"].get<double>(), 0.0);
  EXPECT_TRUE(loads["pressure_probes"].contains("wall_low"));
  EXPECT_FALSE(loads["pressure_probes"].contains("lid"));
  EXPECT_NEAR(loads["pressure_probes"]["wall_low"]["hydrostatic"].get<double>(), 1000 * 9.81 * 0.08, 1e-9);
}

// excitation.vertical: a record in any form, scaled on its own, on the horizontal window; its
// errors name their path; model auto sends a vertical peak above 0.3 g to SPH.
TEST(JobDocument, VerticalExcitation) {
  json doc = base_job();
  EXPECT_FALSE(parse_job(doc).vertical);
  doc["excitation"]["vertical"] = {
      {"record", {{"dt", 0.01}, {"accel", {0.0, 0.2, -0.4, 0.1, 0.0, 0.3}}, {"units", "g"}}},
      {"scale_to_pga", 0.1}};
  doc["excitation"]["end"] = 0.03;
  const JobSpec job = parse_job(doc);
  ASSERT_TRUE(job.vertical);
  EXPECT_NEAR(job.vertical->info().pga_g, 0.1, 1e-12);     // 0.4 g scaled to 0.1 g
  EXPECT_DOUBLE_EQ(job.vertical->end_time(), 0.03);        // the horizontal window
  EXPECT_NEAR(job.vertical_scale, 0.25, 1e-12);
  const json e = effective_parameters(job)["excitation"]["vertical"];
  EXPECT_NEAR(e["pga_g"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(e["record_pga_g"].get<double>(), 0.4, 1e-12);
  EXPECT_TRUE(effective_parameters(parse_job(base_job()))["excitation"]["vertical"].is_null());

  json bad = doc;
  bad["excitation"]["vertical"].erase("record");
  expect_error(bad, "excitation.vertical.record", "is required");
  bad = doc;
  bad["excitation"]["vertical"]["record"] = {{"dt", 0.01}};
  expect_error(bad, "excitation.vertical.record", "needs exactly one of");
  bad = doc;
  bad["excitation"]["vertical"]["scale"] = 2.0;
  expect_error(bad, "excitation.vertical.scale", "either scale or scale_to_pga");
  bad = doc;
  bad["excitation"]["vertical"]["record"]["accel"][2] = "x";
  expect_error(bad, "excitation.vertical.record.accel[2]", "must be a finite number");
  bad = doc;
  bad["excitation"]["vertical"]["record"] = {{"id", "0123"}};
  expect_error(bad, "excitation.vertical.record.id", "stored records are not available");
  bad = doc;
  bad["excitation"]["vertical"]["extra"] = 1;
  expect_error(bad, "excitation.vertical.extra", "unknown field");
  // a stored record by id, as for the horizontal one
  ParseContext ctx;
  ctx.resolver = [](const std::string& id) -> std::optional<core::Accelerogram> {
    if (id != "stored") return std::nullopt;
    return core::Accelerogram::uniform(0.01, {0.0, 1.0, -2.0, 0.0}, 0.0, "stored");
  };
  json by_id = doc;
  by_id["excitation"]["vertical"] = {{"record", {{"id", "stored"}}}, {"scale", 1.5}};
  const JobSpec stored = parse_job(by_id, ctx);
  ASSERT_TRUE(stored.vertical);
  EXPECT_NEAR(stored.vertical->info().pga, 3.0, 1e-12);
  EXPECT_EQ(stored.vertical_name, "stored");

  // model auto: a small horizontal motion, linear unless the vertical peak exceeds 0.3 g
  json small = base_job();
  small["model"] = "auto";
  small["excitation"]["scale_to_pga"] = 0.001;
  EXPECT_EQ(choose_model(parse_job(small)).model, Model::kLinear);
  small["excitation"]["vertical"] = {{"record", {{"dt", 0.01}, {"accel", {0.0, 0.5, 0.0}}}},
                                     {"scale_to_pga", 0.29}};
  EXPECT_EQ(choose_model(parse_job(small)).model, Model::kLinear);
  small["excitation"]["vertical"]["scale_to_pga"] = 0.31;
  const ModelChoice choice = choose_model(parse_job(small));
  EXPECT_EQ(choice.model, Model::kSph);
  EXPECT_NE(choice.reason.find("vertical peak 0.31 g"), std::string::npos) << choice.reason;
}

TEST(JobDocument, OverridesAndUnits) {
  json doc = base_job();
  doc["numerics"] = {{"preset", "paper"}, {"particles_x", 120}, {"dt", 2.5e-5}, {"beta", 2.5}};
  doc["excitation"]["record"]["units"] = "m/s2";
  doc["excitation"]["scale"] = 2.0;
  const JobSpec job = parse_job(doc);
  EXPECT_EQ(job.numerics.particles_x, 120);
  EXPECT_EQ(job.numerics.dt, 2.5e-5);
  EXPECT_DOUBLE_EQ(job.record.at(0.02), -0.4);  // m/s2 kept, times the scale
  EXPECT_EQ(effective_parameters(job)["particles"], 120 * 30);
}

TEST(JobDocument, ScaleToPgaAndWindow) {
  json doc = base_job();
  doc["excitation"]["scale_to_pga"] = 0.1;
  doc["excitation"]["start"] = 0.01;
  doc["excitation"]["end"] = 0.035;
  const JobSpec job = parse_job(doc);
  EXPECT_NEAR(job.scale, 0.5, 1e-12);  // the record's PGA is 0.2 g
  EXPECT_DOUBLE_EQ(job.record.start_time(), 0.01);
  EXPECT_DOUBLE_EQ(job.record.end_time(), 0.035);
  EXPECT_NEAR(job.record.at(0.02), -0.1 * 9.81, 1e-12);
  EXPECT_NEAR(job.record_source.pga_g, 0.2, 1e-12);
}

TEST(JobDocument, WindowPastTheRecordContinuesAtRest) {
  json doc = base_job();
  doc["excitation"]["record"]["accel"] = {0.0, 0.1, 0.1};
  doc["excitation"]["end"] = 1.0;
  const JobSpec job = parse_job(doc);
  EXPECT_DOUBLE_EQ(job.record.end_time(), 1.0);
  EXPECT_NEAR(job.record.at(0.02), 0.1 * 9.81, 1e-12);
  EXPECT_NEAR(job.record.at(0.025), 0.05 * 9.81, 1e-12);  // ramps to zero over one dt
  EXPECT_EQ(job.record.at(0.5), 0.0);
}

TEST(JobDocument, InlineCsvAndAt2) {
  json doc = base_job();
  doc["excitation"]["record"] = {{"format", "csv"}, {"data", "t,a\n0,0\n0.01,0.1\n0.02,0\n"}};
  EXPECT_NEAR(parse_job(doc).record.at(0.01), 0.981, 1e-12);
  doc["excitation"]["record"] = {{"format", "csv"}, {"data", "0\n0.1\n0\n"}, {"dt", 0.02}};
  EXPECT_NEAR(parse_job(doc).record.at(0.02), 0.981, 1e-12);
  doc["excitation"]["record"] = {
      {"format", "at2"},
      {"data", "PEER\nrecord\nUNITS OF G\nNPTS=   3, DT=   .0100 SEC,\n 0.0 0.2 0.0\n"}};
  EXPECT_NEAR(parse_job(doc).record.at(0.01), 0.2 * 9.81, 1e-12);
}

TEST(JobDocument, ErrorsNameTheField) {
  json doc = base_job();
  doc["tank"]["fill_height"] = 0.45;
  expect_error(doc, "tank.fill_height", "must be below tank.height (0.4 m), got 0.45");
  // a fill below half a particle spacing: one row of flattened particles (found by the fuzzer,
  // fuzz/regressions/job/flat-lattice.json)
  doc = base_job();
  doc["tank"]["fill_height"] = 1e-92;
  expect_error(doc, "tank.fill_height", "must be at least half a particle spacing");
  doc = base_job();
  doc["numerics"]["particles_y"] = 100;
  expect_error(doc, "numerics.particles_y", "dy/dx must be between 0.5 and 2");
  doc = base_job();
  doc["tank"].erase("length");
  expect_error(doc, "tank.length", "is required");
  doc = base_job();
  doc["tank"]["length"] = -1;
  expect_error(doc, "tank.length", "must be in");
  doc = base_job();
  doc["tank"]["height"] = "tall";
  expect_error(doc, "tank.height", "must be a number");
  doc = base_job();
  doc["tank"]["lenght"] = 0.4;
  expect_error(doc, "tank.lenght", "unknown field");
  doc = base_job();
  doc["numerics"] = {{"preset", "fastest"}};
  expect_error(doc, "numerics.preset", "unknown preset");
  doc = base_job();
  doc["numerics"] = {{"particles_x", 2.5}};
  expect_error(doc, "numerics.particles_x", "must be an integer");
  doc = base_job();
  doc["numerics"] = {{"dt", 0}};
  expect_error(doc, "numerics.dt", "must be in (0");
  doc = base_job();
  doc["excitation"]["record"]["accel"][2] = "x";
  expect_error(doc, "excitation.record.accel[2]", "must be a finite number");
  doc = base_job();
  doc["excitation"]["record"].erase("dt");
  expect_error(doc, "excitation.record.dt", "is required");
  doc = base_job();
  doc["excitation"]["record"] = {{"format", "csv"}, {"data", "0,0\n0.01,0.1\n0.005,0\n"}};
  expect_error(doc, "excitation.record.data", "line 3");
  doc = base_job();
  doc["excitation"]["start"] = 0.5;
  expect_error(doc, "excitation.start", "must be within the record");
  doc = base_job();
  doc["excitation"]["scale"] = 1;
  doc["excitation"]["scale_to_pga"] = 1;
  expect_error(doc, "excitation.scale", "not both");
  doc = base_job();
  doc["output"] = {{"probes", {{{"name", "a"}, {"x", 0.5}}}}};
  expect_error(doc, "output.probes[0].x", "must be within the tank");
  doc = base_job();
  doc["output"] = {{"probes", {{{"name", "a"}, {"x", 0.1}}, {{"name", "a"}, {"x", 0.2}}}}};
  expect_error(doc, "output.probes[1].name", "duplicate");

  // wall pressure gauges: a list, unique names, a known wall, a position on it
  doc["output"] = {{"pressure_probes", {{"name", "a"}}}};
  expect_error(doc, "output.pressure_probes", "must be a list");
  doc["output"] = {{"pressure_probes", {{{"name", "a"}, {"wall", "left"}, {"at", 0.01}},
                                        {{"name", "a"}, {"wall", "right"}, {"at", 0.02}}}}};
  expect_error(doc, "output.pressure_probes[1].name", "duplicate");
  doc["output"] = {{"pressure_probes", {{{"name", "a"}, {"wall", "front"}, {"at", 0.01}}}}};
  expect_error(doc, "output.pressure_probes[0].wall", "must be \"left\", \"right\", \"bottom\" or \"roof\"");
  doc["output"] = {{"pressure_probes", {{{"name", "a"}, {"wall", "left"}, {"at", 0.41}}}}};
  expect_error(doc, "output.pressure_probes[0].at", "within the left wall [0, 0.4]");
  doc["output"] = {{"pressure_probes", {{{"name", "a"}, {"wall", "bottom"}, {"at", -0.01}}}}};
  expect_error(doc, "output.pressure_probes[0].at", "within the bottom wall");
  doc["output"] = {{"pressure_probes", {{{"name", "a"}, {"wall", "roof"}}}}};
  expect_error(doc, "output.pressure_probes[0].at", "is required");
  doc["output"] = {{"pressure_probes", {{{"name", "a"}, {"wall", "roof"}, {"at", 0.1}, {"y", 1}}}}};
  expect_error(doc, "output.pressure_probes[0].y", "unknown field");
  doc["output"] = {{"pressure_probes", {{{"name", "a/b"}, {"wall", "roof"}, {"at", 0.1}}}}};
  expect_error(doc, "output.pressure_probes[0].name", "without");
  doc = base_job();
  doc["output"] = {{"snapshots", {0.02, 7.0}}};
  expect_error(doc, "output.snapshots[1]", "must be within the excitation window");
  doc = base_job();
  doc["model"] = "cfd";
  expect_error(doc, "model", "must be");
  expect_error(json::array(), "(document)", "must be an object");
}

TEST(JobDocument, IntegratorTimeStepAndPresets) {
  json doc = base_job();
  doc["numerics"] = {{"integrator", "symplectic"}, {"dt", "auto"}, {"dt_safety", 0.5}};
  JobSpec job = parse_job(doc);
  EXPECT_EQ(job.numerics.integrator, core::Integrator::kSymplectic);
  EXPECT_EQ(job.numerics.time_step, core::TimeStepMode::kAuto);
  json e = effective_parameters(job);
  EXPECT_EQ(e["numerics"]["integrator"], "symplectic");
  EXPECT_EQ(e["numerics"]["dt"], "auto");
  EXPECT_EQ(e["time_step"], "auto");
  // 0.5 x the acoustic limit 0.4 h / (c0 + 0.1 c0), the smallest of the three here
  const double h = e["h"].get<double>(), c0 = e["c0"].get<double>();
  EXPECT_NEAR(e["dt"].get<double>(), 0.5 * 0.4 * h / (1.1 * c0), 1e-12);
  EXPECT_NEAR(e["dt_limits"]["acoustic"].get<double>(), 0.4 * h / (1.1 * c0), 1e-12);
  EXPECT_GT(e["dt_limits"]["body_force"].get<double>(), e["dt_limits"]["acoustic"].get<double>());

  for (const std::string name : {"accurate", "fast"}) {
    doc = base_job();
    doc["numerics"] = {{"preset", name}};
    job = parse_job(doc);
    EXPECT_EQ(job.preset, name);
    EXPECT_EQ(job.numerics.integrator, core::Integrator::kSymplectic) << name;
    EXPECT_EQ(job.numerics.time_step, core::TimeStepMode::kAuto) << name;
    EXPECT_EQ(effective_parameters(job)["preset"], name);
  }
  // the numerics whose errors tests/core (SphHarmonic.FastPresetNumericsWithinFivePercent) and
  // docs/accuracy.md measure
  const core::NumericsSpec fast = *preset_numerics("fast"), accurate = *preset_numerics("accurate");
  EXPECT_EQ(fast.kernel, core::KernelType::kWendlandC2);
  EXPECT_EQ(fast.beta, 3.0);
  EXPECT_EQ(fast.particles_x, 30);
  EXPECT_EQ(fast.settle_time, 0.5);
  EXPECT_EQ(fast.density_diffusion, 0.1);
  EXPECT_EQ(fast.diffusion_form, core::DiffusionForm::kFourtakas);
  EXPECT_EQ(accurate.density_diffusion, 0.0);
  EXPECT_EQ(accurate.kernel, core::KernelType::kWendlandC2);
  EXPECT_EQ(accurate.beta, 4.0);
  EXPECT_EQ(accurate.particles_x, 80);

  doc = base_job();
  doc["numerics"] = {{"integrator", "rk4"}};
  expect_error(doc, "numerics.integrator", "must be \"ab4\" or \"symplectic\"");
  doc["numerics"] = {{"dt", "fast"}};
  expect_error(doc, "numerics.dt", "a number of seconds or \"auto\"");
  doc["numerics"] = {{"dt_safety", 2}};
  expect_error(doc, "numerics.dt_safety", "must be in (0");
  doc["numerics"] = {{"preset", "fastest"}};
  expect_error(doc, "numerics.preset", "known: paper, accurate, fast");
}

// "resolution": "auto" takes the coarsest measured spacing whose expected error on the peak
// elevation meets the tolerance (api/src/resolution.cpp), refines it for shallow fills, and says
// so in the effective parameters.
TEST(JobDocument, ResolutionAutoMeetsTheTolerance) {
  json doc = base_job();
  // the spiky kernel at beta 4: 4.7 % at 20 across, 3.2 % at 30, 1.9 % at 40 (docs/accuracy.md,
  // section 7), so 5 % takes 20 across and 3 % takes 40
  doc["numerics"] = {{"preset", "paper"}, {"beta", 4}, {"resolution", "auto"}, {"tolerance", 0.05}};
  JobSpec job = parse_job(doc);
  ASSERT_TRUE(job.resolution.has_value());
  EXPECT_LE(job.resolution->expected_error, 0.05);
  const int coarse = job.numerics.particles_x;
  doc["numerics"]["tolerance"] = 0.03;
  job = parse_job(doc);
  EXPECT_LE(job.resolution->expected_error, 0.03);
  EXPECT_GT(job.numerics.particles_x, coarse);  // a tighter tolerance needs finer particles
  const json e = effective_parameters(job);
  EXPECT_EQ(e["numerics"]["particles_x"], job.numerics.particles_x);
  EXPECT_NE(e["resolution"]["reason"].get<std::string>().find("expected error"), std::string::npos);
  // a shallow fill (h_l/L = 0.125) takes twice the particles along the length, for the same
  // particles across the depth
  doc["tank"]["fill_height"] = 0.05;
  EXPECT_EQ(parse_job(doc).numerics.particles_x, 2 * job.numerics.particles_x);
  // the default tolerance is 0.05
  doc = base_job();
  doc["numerics"] = {{"preset", "fast"}, {"resolution", "auto"}};
  EXPECT_EQ(parse_job(doc).resolution->tolerance, 0.05);

  doc["numerics"]["tolerance"] = 0.001;
  expect_error(doc, "numerics.tolerance", "below every measured error");
  doc["numerics"] = {{"resolution", "auto"}, {"particles_x", 30}};
  expect_error(doc, "numerics.particles_x", "not both");
  doc["numerics"] = {{"resolution", "fine"}};
  expect_error(doc, "numerics.resolution", "must be \"auto\"");
  doc["numerics"] = {{"tolerance", 0.1}};
  expect_error(doc, "numerics.tolerance", "only with");
  doc["numerics"] = {{"resolution", "auto"}, {"beta", 2.5}};
  expect_error(doc, "numerics.resolution", "no convergence measurements");
}

// In a violent scene (the linear prediction's peak above a tenth of the depth) "auto" also meets
// the tolerance on the violent-regime measurements against the converged reference: the paper
// tank under 0.5 sin(2 pi t) m/s^2 for 10 s (linear peak about 0.5 of the depth; docs/
// convergence.md, case (i)).
TEST(JobDocument, ResolutionAutoAccountsForTheRegime) {
  json accel = json::array();
  for (int k = 0; k <= 2000; ++k) accel.push_back(0.5 * std::sin(2.0 * M_PI * k * 0.005));
  json doc = base_job();
  doc["excitation"] = {{"record", {{"dt", 0.005}, {"accel", accel}, {"units", "m/s2"}}}};
  doc["numerics"] = {{"preset", "fast"}, {"resolution", "auto"}};
  JobSpec job = parse_job(doc);
  ASSERT_TRUE(job.resolution.has_value());
  const std::string reason = job.resolution->reason;
  EXPECT_NE(reason.find("violent"), std::string::npos) << reason;
  // the fast family: 14.5 % at 30 and 8.4 % at 40 across in the violent regime, 3.2 % at 60
  EXPECT_EQ(job.numerics.particles_x, 60) << reason;
  EXPECT_LE(job.resolution->expected_error, 0.05);
  // the same tank barely shaken is gentle, and the gentle measurements alone decide
  for (auto& a : doc["excitation"]["record"]["accel"]) a = a.get<double>() * 0.01;
  job = parse_job(doc);
  EXPECT_NE(job.resolution->reason.find("gentle"), std::string::npos) << job.resolution->reason;
  EXPECT_EQ(job.numerics.particles_x, 20);  // the family's gentle errors: 3.6 % at 20, 1 % finer
  // accurate's family was measured in the violent regime at 80 across only: nothing coarser
  doc["excitation"]["record"]["accel"] = accel;
  doc["numerics"] = {{"preset", "accurate"}, {"resolution", "auto"}};
  EXPECT_EQ(parse_job(doc).numerics.particles_x, 80);
  // 1.8 % measured at 80 across; 1 % is below the reference's own uncertainty (1.4 %)
  doc["numerics"]["tolerance"] = 0.01;
  expect_error(doc, "numerics.tolerance", "in the violent regime");
  // the paper's spiky kernel has no violent-regime measurements
  doc["numerics"] = {{"kernel", "spiky"}, {"beta", 2}, {"resolution", "auto"}};
  expect_error(doc, "numerics.resolution", "no violent-regime measurements");
}

TEST(JobDocument, LimitsAreEnforcedAndNamed) {
  ParseContext ctx;
  ctx.limits.max_particles = 1000;
  json doc = base_job();
  doc["numerics"] = {{"particles_x", 120}};
  expect_error(doc, "numerics.particles_x", "max_particles = 1000", ctx);
  ctx.limits = Limits{};
  ctx.limits.max_duration = 0.02;
  expect_error(base_job(), "excitation.end", "max_duration", ctx);
  ctx.limits = Limits{};
  ctx.limits.max_steps = 100;
  expect_error(base_job(), "numerics.dt", "max_steps = 100", ctx);
}

TEST(JobDocument, PathsOnlyWhereAllowed) {
  const auto dir = std::filesystem::temp_directory_path() / "slosh_test_job_paths";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "rec.csv") << "0,0\n0.01,0.1\n0.02,0\n";
  json doc = base_job();
  doc["excitation"]["record"] = {{"format", "csv"}, {"path", "rec.csv"}};
  ParseContext ctx;
  ctx.base_dir = dir.string();
  EXPECT_EQ(parse_job(doc, ctx).record_name, "rec.csv");
  ctx.allow_paths = false;
  expect_error(doc, "excitation.record.path", "not accepted", ctx);
  ctx.allow_paths = true;
  doc["excitation"]["record"]["path"] = "missing.csv";
  expect_error(doc, "excitation.record.path", "cannot read", ctx);
  std::filesystem::remove_all(dir);
}

TEST(JobDocument, DefaultJobIsValidAndSynthetic) {
  const JobSpec job = parse_job(default_job());
  EXPECT_NEAR(job.record.info().pga_g, 0.2457, 1e-9);
  EXPECT_DOUBLE_EQ(job.end, 10.0);
  EXPECT_EQ(job.output.snapshot_times.size(), 3u);
  // deterministic: the same document gives the same record
  EXPECT_EQ(parse_job(default_job()).record.accel(), job.record.accel());
}

TEST(JobDocument, SnapshotInterval) {
  json doc = base_job();
  doc["output"] = {{"snapshots", {{"every", 0.01}}}};
  const JobSpec job = parse_job(doc);
  ASSERT_EQ(job.output.snapshot_times.size(), 5u);
  EXPECT_NEAR(job.output.snapshot_times.back(), 0.04, 1e-12);
}

}  // namespace
}  // namespace slosh::api

#include "slosh/api/runner.hpp"

namespace slosh::api {
namespace {

// A harmonic record of amplitude A (in g) at frequency f for 10 s, as a job document.
json harmonic_job(double amplitude_g, double frequency, double fill) {
  json accel = json::array();
  for (int k = 0; k <= 1000; ++k) accel.push_back(amplitude_g * std::sin(2 * M_PI * frequency * 0.01 * k));
  json doc = base_job();
  doc["model"] = "auto";
  doc["tank"]["fill_height"] = fill;
  doc["excitation"]["record"] = {{"dt", 0.01}, {"accel", accel}, {"units", "g"}};
  return doc;
}

TEST(ModelAuto, SmallMotionRunsLinear) {
  // 0.002 g at 0.5 f1: a fraction of a millimetre, well inside every limit
  const JobSpec job = parse_job(harmonic_job(0.002, 0.56, 0.1));
  const ModelChoice choice = choose_model(job);
  EXPECT_EQ(choice.model, Model::kLinear) << choice.reason;
  EXPECT_LT(choice.linear_peak, 0.01 * 0.1);
  const core::RunResult r = run_job(job);
  EXPECT_EQ(r.model, "linear");
  EXPECT_NE(r.model_choice.find("linear: peak"), std::string::npos) << r.model_choice;
}

TEST(ModelAuto, LargeMotionShallowFillAndRoofGoToSph) {
  // 0.05 g at resonance: the linear peak is several times 0.1 of the depth
  const ModelChoice big = choose_model(parse_job(harmonic_job(0.05, 1.131, 0.1)));
  EXPECT_EQ(big.model, Model::kSph);
  EXPECT_NE(big.reason.find("of the depth"), std::string::npos) << big.reason;
  EXPECT_GT(big.linear_peak, 0.01);
  // fill/L = 0.05: shallow water, whatever the amplitude
  const ModelChoice shallow = choose_model(parse_job(harmonic_job(0.0001, 0.3, 0.02)));
  EXPECT_EQ(shallow.model, Model::kSph);
  EXPECT_NE(shallow.reason.find("shallow water"), std::string::npos) << shallow.reason;
  // a small wave under a low roof: 0.4 m fill in a 0.41 m tank leaves 1 cm of freeboard
  json doc = harmonic_job(0.015, 1.0, 0.4);
  doc["tank"]["height"] = 0.41;
  const ModelChoice roof = choose_model(parse_job(doc));
  EXPECT_EQ(roof.model, Model::kSph) << roof.reason << " peak " << roof.linear_peak;
  EXPECT_NE(roof.reason.find("freeboard"), std::string::npos) << roof.reason;
}

}  // namespace
}  // namespace slosh::api
