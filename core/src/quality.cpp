#include "slosh/core/quality.hpp"

#include <algorithm>
#include <cmath>

namespace slosh::core {

namespace {

QualityCheck check(const char* name, double value, double limit, bool ok, const char* why) {
  return QualityCheck{name, value, limit, ok, why};
}

}  // namespace

void assess_quality(const SimParams& p, RunResult& r) {
  Quality q;
  const Diagnostics& d = r.diagnostics;
  q.checks.push_back(check("density_deviation", d.max_density_deviation, 0.01,
                           d.max_density_deviation <= 0.01,
                           "max |rho/rho0 - 1| over particles and steps; the weakly compressible "
                           "premise (Mach <= 0.1, density varying by about M^2; Monaghan 1994)"));
  double peak = 0.0;
  for (const ProbeSeries& s : r.probes) peak = std::max({peak, std::abs(s.peak.max), std::abs(s.peak.min)});
  const double spacings = peak / p.dy, needed = p.h / p.dy;
  q.checks.push_back(check("wave_height", spacings, needed, spacings >= needed,
                           "largest elevation at the gauges in particle spacings dy, at least "
                           "h / dy: a wave lower than the smoothing length is smoothed over, "
                           "not resolved"));
  const double outside = p.mass > 0.0 ? std::round((d.mass_initial - d.mass_final) / p.mass) : 0.0;
  q.checks.push_back(check("particles_outside", outside, 0.0, outside <= 0.0,
                           "particles outside the tank at the end: 0 (one that left escaped the "
                           "wall treatment, and its mass is lost)"));
  if (r.ensemble && r.ensemble->succeeded >= 2) {
    const EnsembleResult& e = *r.ensemble;
    const double n = std::sqrt(double(e.succeeded));
    double worst = e.force_max_abs.mean != 0.0 ? e.force_max_abs.sd / n / std::abs(e.force_max_abs.mean) : 0.0;
    for (const EnsembleStats& s : e.probe_max)
      if (s.mean != 0.0) worst = std::max(worst, s.sd / n / std::abs(s.mean));
    q.checks.push_back(check("ensemble_error", worst, 0.05, worst <= 0.05,
                             "largest standard error of the ensemble-mean peaks (elevations at "
                             "the gauges, base shear), sd / sqrt(members) over the mean; at most "
                             "the default tolerance of \"resolution\": \"auto\", 0.05"));
  }
  for (const QualityCheck& c : q.checks)
    if (!c.ok) q.verdict = "suspect";
  r.quality = std::move(q);
}

}  // namespace slosh::core
