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
// periods at 0.01 m from the left wall against run_linear (25 modes, laminar damping 0.113 %);
// the symplectic integrator with the automatic step, Wendland C2 settled 0.5 s. The rows are
// printed by `bench_validate resolution`.
struct Measured {
  core::KernelType kernel;
  double beta;
  int particles_x;
  double error;
};
constexpr Measured kMeasured[] = {
    {core::KernelType::kSpiky, 2.0, 20, 0.1954},
    {core::KernelType::kSpiky, 2.0, 30, 0.2138},
    {core::KernelType::kSpiky, 2.0, 40, 0.2032},
    {core::KernelType::kSpiky, 2.0, 60, 0.1060},
    {core::KernelType::kSpiky, 2.0, 80, 0.1372},
    {core::KernelType::kSpiky, 2.0, 120, 0.1260},
    {core::KernelType::kSpiky, 4.0, 20, 0.1037},
    {core::KernelType::kSpiky, 4.0, 30, 0.0524},
    {core::KernelType::kSpiky, 4.0, 40, 0.0510},
    {core::KernelType::kSpiky, 4.0, 60, 0.0343},
    {core::KernelType::kSpiky, 4.0, 80, 0.0320},
    {core::KernelType::kSpiky, 4.0, 120, 0.0297},
    {core::KernelType::kWendlandC2, 3.0, 20, 0.0901},
    {core::KernelType::kWendlandC2, 3.0, 30, 0.0364},
    {core::KernelType::kWendlandC2, 3.0, 40, 0.0513},
    {core::KernelType::kWendlandC2, 3.0, 60, 0.0351},
    {core::KernelType::kWendlandC2, 3.0, 80, 0.0273},
    {core::KernelType::kWendlandC2, 3.0, 120, 0.0261},
    {core::KernelType::kWendlandC2, 4.0, 20, 0.1470},
    {core::KernelType::kWendlandC2, 4.0, 30, 0.0442},
    {core::KernelType::kWendlandC2, 4.0, 40, 0.0244},
    {core::KernelType::kWendlandC2, 4.0, 60, 0.0113},
    {core::KernelType::kWendlandC2, 4.0, 80, 0.0067},
    {core::KernelType::kWendlandC2, 4.0, 120, 0.0091},
};

// The still-liquid depth over the tank length of the measurements: their depth resolution is a
// quarter of their resolution along the length.
constexpr double kMeasuredDepthRatio = 0.25;

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

int resolution_for(double tolerance, const core::TankSpec& tank, const core::NumericsSpec& numerics,
                   ResolutionChoice& choice) {
  std::vector<Measured> rows;
  std::copy_if(std::begin(kMeasured), std::end(kMeasured), std::back_inserter(rows),
               [&](const Measured& m) {
                 return m.kernel == numerics.kernel && std::abs(m.beta - numerics.beta) < 1e-9;
               });
  if (rows.empty()) {
    std::string known;
    for (const Measured& m : kMeasured) {
      const std::string family =
          std::string(core::to_string(m.kernel)) + " at beta " + fmt(m.beta);
      if (known.find(family) == std::string::npos) known += (known.empty() ? "" : ", ") + family;
    }
    throw ValidationError("numerics.resolution",
                          "no convergence measurements for kernel " +
                              std::string(core::to_string(numerics.kernel)) + " at beta " +
                              fmt(numerics.beta) + " (measured: " + known +
                              "); give numerics.particles_x instead");
  }
  std::sort(rows.begin(), rows.end(),
            [](const Measured& a, const Measured& b) { return a.particles_x < b.particles_x; });
  // the expected error at a resolution is the largest measured at it or any finer one: single
  // measurements scatter by a percent or so, and an envelope keeps finer never worse
  for (std::size_t k = 0; k < rows.size(); ++k) {
    double expected = 0.0;
    for (std::size_t j = k; j < rows.size(); ++j) expected = std::max(expected, rows[j].error);
    if (expected > tolerance) continue;
    const int across = rows[k].particles_x;
    // at least the measurements' resolution of the depth as well
    const int particles_x = std::max(
        across, static_cast<int>(std::ceil(kMeasuredDepthRatio * across * tank.length /
                                           tank.fill_height - 1e-9)));
    choice.tolerance = tolerance;
    choice.expected_error = expected;
    choice.reason = "coarsest measured resolution within " + fmt(tolerance) + ": " +
                    std::to_string(across) + " across an h_l/L = 0.25 tank, expected error " +
                    fmt(expected) + " on the peak elevation (" + core::to_string(numerics.kernel) +
                    ", beta " + fmt(numerics.beta) + "); " + std::to_string(particles_x) +
                    " across this tank for the same resolution of the depth";
    return particles_x;
  }
  double best = 1.0;
  for (const Measured& m : rows) best = std::min(best, m.error);
  throw ValidationError("numerics.tolerance",
                        fmt(tolerance) + " is below every measured error of " +
                            core::to_string(numerics.kernel) + " at beta " + fmt(numerics.beta) +
                            " (the finest measured resolution gives " + fmt(rows.back().error) +
                            ", the best " + fmt(best) + ")");
}

}  // namespace slosh::api
