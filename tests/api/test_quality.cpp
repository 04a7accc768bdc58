// The verdict on an SPH result (slosh/core/quality.hpp): each check against its limit, on runs
// that break a premise and on one that keeps them all.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "slosh/api/job.hpp"
#include "slosh/api/runner.hpp"
#include "slosh/core/quality.hpp"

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
  // the reflections push on the liquid where the ghosts do not hold it, with a force (about 30 %
  // of the max base shear here) that the base shear does not contain
  EXPECT_DOUBLE_EQ(c["bounce_force"].value, r.diagnostics.bounce_force_max_abs / r.force_max_abs);
  EXPECT_FALSE(c["bounce_force"].ok) << c["bounce_force"].value;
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

// The energy balance against a case known exactly: a slow half-cosine ramp of the ground's
// acceleration to a = 2 m/s^2 over 3 s (3.4 first-mode periods), held for 1 s. Quasi-statically
// the surface tilts to a/g and the ground's work is what the tilt stores, -integral a dX =
// M a^2 L^2 / (24 g h) = 1.087 J/m (the centroid moves by -(a/g) L^2 / (12 h) in x and rises by
// (a/g)^2 L^2 / (24 h)); the sloshing the ramp leaves is 0.7 % in amplitude (5e-5 in energy) of
// the static tilt on the first mode. What the schemes dissipate comes on top of the stored
// energy, and the limit of both is the energy_balance limit, 10 %: a scheme whose work or
// stored energy is 10 % off changes an amplitude by 5 %, the default tolerance.
TEST(Quality, TheGroundsWorkOnASlowTiltIsTheEnergyItStores) {
  json accel = json::array();
  const double dt = 0.005, ramp = 3.0, a = 2.0;
  for (int k = 0; k * dt <= 4.0 + 1e-12; ++k) {
    const double t = k * dt;
    accel.push_back(t < ramp ? a * 0.5 * (1.0 - std::cos(M_PI * t / ramp)) : a);
  }
  const double mass = 1000.0 * 0.4 * 0.1, L = 0.4, h = 0.1, g = 9.81;
  const double stored = mass * a * a * L * L / (24.0 * g * h);  // J/m
  for (const json& numerics : {json{{"preset", "paper"}, {"particles_x", 40}},
                               json{{"preset", "fast"}}}) {
    json doc = {{"tank", {{"length", L}, {"height", 0.4}, {"fill_height", h}}},
                {"excitation", {{"record", {{"dt", dt}, {"accel", accel}, {"units", "m/s2"}}}}},
                {"numerics", numerics}};
    const core::RunResult r = run_job(parse_job(doc));
    ASSERT_EQ(r.status, core::RunStatus::kSucceeded) << r.reason;
    expect_consistent(r);
    const core::Diagnostics& d = r.diagnostics;
    ASSERT_EQ(d.ground_work.size(), r.time.size());
    EXPECT_NEAR(d.ground_work.back(), stored, 0.1 * stored) << numerics;
    EXPECT_NEAR(d.potential_energy.back(), stored, 0.1 * stored) << numerics;
    auto c = checks_of(r);
    EXPECT_TRUE(c["energy_balance"].ok) << c["energy_balance"].value << " " << numerics;
    EXPECT_EQ(c["energy_balance"].limit, 0.1);
  }
}

// The verdict's arithmetic on results made by hand: energy the scheme created, a lattice that
// moved of itself, and reflections that carry a share of the wall force each fail their check.
TEST(Quality, EachNewCheckFailsWhenItsPremiseIsBroken) {
  const core::SimParams p = sim_params(parse_job(sine_job(0.5, 1.13, 1.0, {{"preset", "fast"}})));
  auto made = [&](double created, double noise_speed, double bounce) {
    core::RunResult r;
    r.time = {0.0, 0.5, 1.0};
    core::Diagnostics& d = r.diagnostics;
    const double mass = p.mass * p.particles;
    d.kinetic_energy = {0.0, 0.5 * mass * noise_speed * noise_speed, 1.0};
    d.potential_energy = {0.0, 0.5, 1.0 + created};
    d.elastic_energy = {0.0, 0.0, 0.0};
    d.ground_work = {0.0, 1.0, 2.0};
    d.ground_speed_bound = {0.0, 0.0, 1.0};
    d.bounce_force_max_abs = bounce;
    r.force_max_abs = 100.0;
    core::assess_quality(p, r);
    return checks_of(r);
  };
  auto fine = made(0.0, 0.0, 1.0);
  EXPECT_TRUE(fine["energy_balance"].ok);
  EXPECT_TRUE(fine["lattice_noise"].ok);
  EXPECT_TRUE(fine["bounce_force"].ok);
  EXPECT_DOUBLE_EQ(fine["bounce_force"].value, 0.01);
  // 2.5 J/m held at the end against 2 J/m given: 0.5 created over 2.5 held
  auto created = made(0.5, 0.0, 1.0);
  EXPECT_FALSE(created["energy_balance"].ok);
  EXPECT_DOUBLE_EQ(created["energy_balance"].value, 0.5 / 2.5);
  // 1 cm/s rms before the ground has moved at all, far above a tenth of a spacing per period
  EXPECT_FALSE(made(0.0, 0.01, 1.0)["lattice_noise"].ok);
  EXPECT_FALSE(made(0.0, 0.0, 10.0)["bounce_force"].ok);
}

// The paper starts from a lattice that is not in equilibrium with its kernel sums: in the first
// hundredth of a second it moves at 5 mm/s rms, against a ground that has given it next to
// nothing, and the verdict says so; half a second of damped settling (the reference scheme of
// docs/convergence.md) removes it.
TEST(Quality, ThePapersLatticeMovesOfItselfAndSettlingStopsIt) {
  const core::RunResult paper = run_job(parse_job(sine_job(0.05, 1.13, 0.5, {{"preset", "paper"}, {"particles_x", 40}})));
  ASSERT_EQ(paper.status, core::RunStatus::kSucceeded) << paper.reason;
  expect_consistent(paper);
  EXPECT_GT(checks_of(paper)["lattice_noise"].value, 1.0);
  const core::RunResult settled = run_job(parse_job(sine_job(
      0.05, 1.13, 0.5,
      {{"kernel", "wendland_c2"}, {"beta", 3}, {"integrator", "symplectic"}, {"dt", "auto"},
       {"density_diffusion", 0.1}, {"diffusion_form", "fourtakas"}, {"hydrostatic_ghosts", true},
       {"settle_time", 0.5}, {"particles_x", 30}})));
  ASSERT_EQ(settled.status, core::RunStatus::kSucceeded) << settled.reason;
  EXPECT_LE(checks_of(settled)["lattice_noise"].value, 1.0);
}

TEST(Quality, TheLinearModelHasNoVerdict) {
  json doc = sine_job(0.01, 0.5, 1.0, nullptr);
  doc.erase("numerics");
  doc["model"] = "linear";
  EXPECT_FALSE(run_job(parse_job(doc)).quality);
}

}  // namespace
}  // namespace slosh::api
