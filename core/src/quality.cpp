#include "slosh/core/quality.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/linear_model.hpp"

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
  // the first-mode period (omega_1^2 = g k_1 tanh(k_1 h), THEORY.md 1.2)
  const double period1 =
      2.0 * std::numbers::pi / sloshing_omega(p.tank.length, p.tank.fill_height, 1);
  const std::size_t n = std::min({d.kinetic_energy.size(), d.potential_energy.size(),
                                  d.elastic_energy.size(), d.ground_work.size(),
                                  d.ground_speed_bound.size()});
  if (n > 0) {
    // Energy created: what the liquid holds beyond what the ground gave it, over the largest
    // energy it held; floored by the energy of the smallest wave the lattice represents, a
    // standing wave one spacing dy high (rho g A^2 L / 4 per m of breadth, all potential at
    // its crest), so that a run that hardly moves is judged against that, not round-off.
    const double floor = p.fluid.density * kGravity * p.dy * p.dy * p.tank.length / 4.0;
    double created = -1e300, held = floor;
    for (std::size_t k = 0; k < n; ++k) {
      const double e = d.kinetic_energy[k] - d.kinetic_energy[0] + d.potential_energy[k] +
                       d.elastic_energy[k];
      created = std::max(created, e - d.ground_work[k]);
      held = std::max(held, e);
    }
    const double ratio = std::max(0.0, created) / held;
    q.checks.push_back(check("energy_balance", ratio, 0.1, ratio <= 0.1,
                             "largest energy the scheme created (kinetic + potential + elastic "
                             "less the work of the ground) over the largest energy the liquid "
                             "held; at most 0.1: a wave's amplitude goes as the square root of "
                             "its energy, so 10 % of energy is 5 % of amplitude, the default "
                             "tolerance of \"resolution\": \"auto\""));
    // Lattice noise: from rest in equilibrium the rms speed sqrt(2 KE / M) can at most reach
    // the integral of |a_g| (dE/dt <= |a_g| |sum m u| <= |a_g| M v_rms and KE <= E - E_rest);
    // what exceeds it came from the lattice. Speeds below a tenth of a spacing per first-mode
    // period disturb nothing the result reports.
    const double floor_speed = 0.1 * p.dy / period1, mass = p.mass * p.particles;
    double noise = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double v_rms = std::sqrt(2.0 * std::max(0.0, d.kinetic_energy[k]) / mass);
      noise = std::max(noise, v_rms / (d.ground_speed_bound[k] + floor_speed));
    }
    q.checks.push_back(check("lattice_noise", noise, 1.0, noise <= 1.0,
                             "largest rms particle speed over the integral of |a_g| so far (the "
                             "most the ground can give a liquid that starts at rest in "
                             "equilibrium) plus a tenth of a particle spacing per first-mode "
                             "period; above 1 the lattice moved of itself, before or beyond "
                             "the forcing"));
  }
  // The bounce-back (seed eq. 15) pushes on the liquid where the ghosts did not hold it off
  // the wall; the base shear is the ghosts' force, so what the reflections carry is missing
  // from it. Floored by the force of the smallest resolved wave (the hydrostatic thrust of a
  // column h high, rho g h^2 / 2 per m), for runs that hardly move.
  const double thrust = 0.5 * p.fluid.density * kGravity * p.h * p.h;
  const double bounce = d.bounce_force_max_abs / std::max(r.force_max_abs, thrust);
  q.checks.push_back(check("bounce_force", bounce, 0.05, bounce <= 0.05,
                           "largest x-force of the bounce-back reflections (windowed as the base "
                           "shear) over the max |base shear|, which does not contain it; at "
                           "most 0.05, the default tolerance of \"resolution\": \"auto\" "
                           "(diagnostics.bounced_repeatedly counts the particles reflected more "
                           "than once per first-mode period)"));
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
