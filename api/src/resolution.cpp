#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include "slosh/api/job.hpp"

namespace slosh::api {
namespace {

// Measured relative error of the peak elevation against linear theory, by kernel, beta and
// particles across the tank length (docs/accuracy.md, section 7): harmonic forcing
// a_g = 0.25 m/s^2 sin(2 pi 0.7 f1 t) after a two-period ramp, 7 s, in the paper tank
// (L = 0.4 m, h_l = 0.1 m, k1 eta = 0.07), amplitude of the response at f over the last four
// periods at 0.01 m from the left wall, fitted together with the free first mode the ramp leaves
// (at each model's own frequency, fit_forced), against run_linear (25 modes, laminar damping
// 0.113 %);
// the symplectic integrator with the automatic step, Wendland C2 settled 0.5 s. The rows are
// printed by `bench_validate resolution`.
struct Measured {
  core::KernelType kernel;
  double beta;
  bool fourtakas;  // with the hydrostatic density diffusion at delta 0.1; else without diffusion
  int particles_x;
  double error;
};

// The family of numerics a row was measured with: kernel, beta and density diffusion (none, or
// the hydrostatic form of Fourtakas et al. 2019 at delta 0.1).
bool same_family(const Measured& m, const core::NumericsSpec& n) {
  if (m.kernel != n.kernel || std::abs(m.beta - n.beta) >= 1e-9) return false;
  if (m.fourtakas)
    return n.density_diffusion == 0.1 && n.diffusion_form == core::DiffusionForm::kFourtakas;
  return n.density_diffusion == 0.0;
}

std::string family_name(core::KernelType kernel, double beta, bool fourtakas);
constexpr Measured kMeasured[] = {
    {core::KernelType::kSpiky, 2.0, false, 20, 0.2146},
    {core::KernelType::kSpiky, 2.0, false, 30, 0.1673},
    {core::KernelType::kSpiky, 2.0, false, 40, 0.0918},
    {core::KernelType::kSpiky, 2.0, false, 60, 0.1051},
    {core::KernelType::kSpiky, 2.0, false, 80, 0.0937},
    {core::KernelType::kSpiky, 2.0, false, 120, 0.1052},
    {core::KernelType::kSpiky, 4.0, false, 20, 0.0473},
    {core::KernelType::kSpiky, 4.0, false, 30, 0.0316},
    {core::KernelType::kSpiky, 4.0, false, 40, 0.0190},
    {core::KernelType::kSpiky, 4.0, false, 60, 0.0027},
    {core::KernelType::kSpiky, 4.0, false, 80, 0.0067},
    {core::KernelType::kSpiky, 4.0, false, 120, 0.0035},
    {core::KernelType::kWendlandC2, 3.0, false, 20, 0.0580},
    {core::KernelType::kWendlandC2, 3.0, false, 30, 0.0217},
    {core::KernelType::kWendlandC2, 3.0, false, 40, 0.0169},
    {core::KernelType::kWendlandC2, 3.0, false, 60, 0.0077},
    {core::KernelType::kWendlandC2, 3.0, false, 80, 0.0018},
    {core::KernelType::kWendlandC2, 3.0, false, 120, 0.0012},
    {core::KernelType::kWendlandC2, 4.0, false, 20, 0.0536},
    {core::KernelType::kWendlandC2, 4.0, false, 30, 0.0010},
    {core::KernelType::kWendlandC2, 4.0, false, 40, 0.0012},
    {core::KernelType::kWendlandC2, 4.0, false, 60, 0.0128},
    {core::KernelType::kWendlandC2, 4.0, false, 80, 0.0156},
    {core::KernelType::kWendlandC2, 4.0, false, 120, 0.0127},
    // the fast preset's family, with the hydrostatic density diffusion
    {core::KernelType::kWendlandC2, 3.0, true, 20, 0.0364},
    {core::KernelType::kWendlandC2, 3.0, true, 30, 0.0097},
    {core::KernelType::kWendlandC2, 3.0, true, 40, 0.0101},
    {core::KernelType::kWendlandC2, 3.0, true, 60, 0.0089},
    {core::KernelType::kWendlandC2, 3.0, true, 80, 0.0023},
    {core::KernelType::kWendlandC2, 3.0, true, 120, 0.0062},
};

// Measured relative error of the ensemble-mean peak elevation at the walls (the larger of the
// two, at 0.01 m and 0.39 m from the left wall) against the converged reference of
// docs/convergence.md (240 across), in its case (i): 0.5 sin(2 pi t) m/s^2 for 10 s in the
// paper tank, run-up past the depth; 8-member ensembles, the symplectic integrator with the
// automatic step, Wendland C2 settled 0.5 s. The rows are `bench_speed_vs_accuracy violent`
// (docs/speed_violent.csv); the reference's own error is its noise floor, 1.4 % on the peaks
// (docs/convergence.md).
constexpr Measured kMeasuredViolent[] = {
    {core::KernelType::kWendlandC2, 3.0, false, 30, 0.2445},
    {core::KernelType::kWendlandC2, 3.0, true, 30, 0.1450},
    {core::KernelType::kWendlandC2, 3.0, true, 40, 0.0844},
    {core::KernelType::kWendlandC2, 3.0, true, 60, 0.0316},
    {core::KernelType::kWendlandC2, 4.0, true, 30, 0.1576},
    {core::KernelType::kWendlandC2, 4.0, true, 40, 0.0724},
    {core::KernelType::kWendlandC2, 4.0, false, 80, 0.0179},
};

// Above this linear peak over the depth the scene is violent (THEORY.md section 5: the limit
// of linear theory, as "model": "auto" uses it).
constexpr double kViolentPeakOverDepth = 0.1;

// The still-liquid depth over the tank length of the measurements: their depth resolution is a
// quarter of their resolution along the length.
constexpr double kMeasuredDepthRatio = 0.25;

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string family_name(core::KernelType kernel, double beta, bool fourtakas) {
  return std::string(core::to_string(kernel)) + " at beta " + fmt(beta) +
         (fourtakas ? " with the fourtakas diffusion at delta 0.1" : "");
}

}  // namespace

int resolution_for(double tolerance, const core::TankSpec& tank, const core::NumericsSpec& numerics,
                   double linear_peak, ResolutionChoice& choice) {
  const bool violent = linear_peak > kViolentPeakOverDepth * tank.fill_height;
  const bool fourtakas = numerics.density_diffusion > 0.0;
  auto family_rows = [&](const auto& table) {
    std::vector<Measured> rows;
    std::copy_if(std::begin(table), std::end(table), std::back_inserter(rows),
                 [&](const Measured& m) { return same_family(m, numerics); });
    std::sort(rows.begin(), rows.end(),
              [](const Measured& a, const Measured& b) { return a.particles_x < b.particles_x; });
    return rows;
  };
  auto known_families = [](const auto& table) {
    std::string known;
    for (const Measured& m : table) {
      const std::string family = family_name(m.kernel, m.beta, m.fourtakas);
      if (known.find(family) == std::string::npos) known += (known.empty() ? "" : ", ") + family;
    }
    return known;
  };
  std::string asked = family_name(numerics.kernel, numerics.beta, false);
  if (fourtakas)
    asked += std::string(" with the ") + core::to_string(numerics.diffusion_form) +
             " diffusion at delta " + fmt(numerics.density_diffusion);
  const std::vector<Measured> gentle = family_rows(kMeasured);
  if (gentle.empty())
    throw ValidationError("numerics.resolution", "no convergence measurements for " + asked +
                                                     " (measured: " + known_families(kMeasured) +
                                                     "); give numerics.particles_x instead");
  const std::string regime =
      "the linear prediction's peak " + fmt(linear_peak) + " m is " +
      fmt(linear_peak / tank.fill_height) + " of the depth";
  std::vector<Measured> strong;
  if (violent) {
    strong = family_rows(kMeasuredViolent);
    if (strong.empty())
      throw ValidationError("numerics.resolution",
                            "the scene is violent (" + regime + ", above " +
                                fmt(kViolentPeakOverDepth) +
                                ") and there are no violent-regime measurements for " + asked +
                                " (measured: " + known_families(kMeasuredViolent) +
                                "); give numerics.particles_x instead");
  }
  // the expected error at a resolution, in each regime that applies: the largest measured at
  // the finest measured resolution not above it and at every finer one (single measurements
  // scatter by a percent or so, and the envelope keeps finer never worse); none below the
  // coarsest measured resolution
  auto envelope = [](const std::vector<Measured>& rows, int across) {
    int from = -1;
    for (const Measured& m : rows)
      if (m.particles_x <= across) from = std::max(from, m.particles_x);
    if (from < 0) return -1.0;  // coarser than anything measured
    double e = 0.0;
    for (const Measured& m : rows)
      if (m.particles_x >= from) e = std::max(e, m.error);
    return e;
  };
  std::vector<int> ladder;
  for (const Measured& m : gentle) ladder.push_back(m.particles_x);
  for (const Measured& m : strong) ladder.push_back(m.particles_x);
  std::sort(ladder.begin(), ladder.end());
  ladder.erase(std::unique(ladder.begin(), ladder.end()), ladder.end());
  double best = 1e300;
  for (const int across : ladder) {
    const double e_gentle = envelope(gentle, across);
    const double e_violent = violent ? envelope(strong, across) : 0.0;
    if (e_gentle < 0.0 || e_violent < 0.0) continue;  // not measured this fine
    const double expected = std::max(e_gentle, e_violent);
    best = std::min(best, expected);
    if (expected > tolerance) continue;
    // at least the measurements' resolution of the depth as well
    const int particles_x = std::max(
        across, static_cast<int>(std::ceil(kMeasuredDepthRatio * across * tank.length /
                                           tank.fill_height - 1e-9)));
    choice.tolerance = tolerance;
    choice.expected_error = expected;
    choice.reason = "coarsest measured resolution within " + fmt(tolerance) + ": " +
                    std::to_string(across) + " across an h_l/L = 0.25 tank, expected error " +
                    fmt(expected) + " on the peak elevation (" +
                    family_name(numerics.kernel, numerics.beta, fourtakas) + "; " +
                    (violent ? "violent: " + regime + ", the larger of the gentle-regime " +
                                   fmt(e_gentle) + " and the violent-regime " + fmt(e_violent)
                             : "gentle: " + regime) +
                    "); " + std::to_string(particles_x) +
                    " across this tank for the same resolution of the depth";
    return particles_x;
  }
  throw ValidationError("numerics.tolerance",
                        fmt(tolerance) + " is below every measured error of " +
                            family_name(numerics.kernel, numerics.beta, fourtakas) +
                            (violent ? " in the violent regime (" + regime + ")" : "") +
                            " (the best it measured: " + fmt(best) + ")");
}

}  // namespace slosh::api
