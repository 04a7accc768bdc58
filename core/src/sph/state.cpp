// The state of an SPH run: its creation (the paper's lattice, hydrostatic density), the
// equation of state, the end-of-step checks and the thread setting.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/integrator.hpp"
#include "sph/internal.hpp"
#include "sph/worker.hpp"

namespace slosh::core {
namespace sph {
namespace {

std::string describe(const char* what, double t, int i, const SimState& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s at t = %.5f s (particle %d at x = %.5g m, y = %.5g m)", what,
                t, i, s.x[i], s.y[i]);
  return buf;
}

}  // namespace

// Records the step's density deviation and turns its check into a status.
StepStatus finish_step(const SimParams& p, SimState& s, const StepCheck& c) {
  s.max_density_deviation = std::max(s.max_density_deviation, c.max_dev);
  s.step_density_deviation = c.max_dev;
  StepStatus status;
  if (c.bad >= 0) {
    status.ok = false;
    status.reason = describe("non-finite position, velocity or density", s.time, c.bad, s);
  } else if (c.outside >= 0) {
    status.ok = false;
    status.reason = describe("particle left the tank", s.time, c.outside, s);
  } else if (c.max_dev > p.numerics.max_density_deviation) {
    char what[128];
    std::snprintf(what, sizeof what, "density deviation %.3g exceeds the limit %.3g", c.max_dev,
                  p.numerics.max_density_deviation);
    status.ok = false;
    status.reason = describe(what, s.time, c.worst, s);
  }
  return status;
}

}  // namespace sph

PairThread::PairThread() noexcept = default;
PairThread::PairThread(PairThread&&) noexcept = default;
PairThread& PairThread::operator=(PairThread&&) noexcept = default;
PairThread::~PairThread() = default;

void PairThread::enable(bool on) {
  if (on && !worker_) worker_ = std::make_unique<PairWorker>();
  if (!on) worker_.reset();
}

void set_threads(SimState& s, int threads) { s.worker.enable(threads >= 2); }

SimState make_initial_state(const SimParams& p, std::uint64_t perturbation_seed) {
  SimState s;
  const int n = p.particles;
  for (auto* f : {&s.x, &s.y, &s.u, &s.v, &s.rho, &s.p, &s.x_build, &s.y_build}) f->assign(n, 0.0);
  integrator_for(p.numerics.integrator).prepare(p, s);
  s.skin = sph::kSkinFraction * p.h;
  s.cell_size = p.h + s.skin;
  const int gcap = sph::ghost_capacity(p, s.cell_size);
  s.ghost_source.assign(gcap, 0);
  for (auto* f : {&s.ghost_sign_x, &s.ghost_offset_x, &s.ghost_sign_y, &s.ghost_offset_y})
    f->assign(gcap, 0.0);
  s.ncx = static_cast<int>(std::ceil((p.tank.length + 2.0 * s.cell_size) / s.cell_size)) + 1;
  s.ncy = static_cast<int>(std::ceil((p.tank.height + 2.0 * s.cell_size) / s.cell_size)) + 1;
  s.cell_start.assign(static_cast<std::size_t>(s.ncx) * s.ncy + 1, 0);
  const int total = n + gcap;
  s.cell_of.assign(total, 0);
  s.order.assign(total, 0);
  s.neighbour_start.assign(total + 1, 0);
  // reserve: a lattice has about pi (1.1 beta)^2 = 15 neighbours per particle within h + skin
  // at beta = 2, plus up to three padding entries; 2x that margin covers any weakly
  // compressible state
  const double per_particle = 2.0 * std::numbers::pi * std::pow(s.cell_size, 2) / (p.dx * p.dy);
  s.neighbours.assign(static_cast<std::size_t>((per_particle + sph::kLanes) * n) + 64, 0);
  s.pair_fac.assign(s.neighbours.size(), 0.0);
  s.pair_w.assign(s.neighbours.size(), 0.0);
  // the sorted arrays have one slot more, far outside every support: the padding of the rows
  s.pad_index = total;
  s.kin.assign(4 * (total + 1), 0.0);
  s.mat.assign(4 * (total + 1), 0.0);
  for (auto* f : {&s.sax, &s.say, &s.sdrho}) f->assign(total + 1, 0.0);
  s.kin[4 * total] = s.kin[4 * total + 1] = 1e10;  // m
  s.mat[4 * total] = p.fluid.density;
  s.mat[4 * total + 1] = 1.0 / p.fluid.density;
  s.bounced.assign(n, 0);
  // lattice of the still liquid with hydrostatic density: p = rho0 g (h_l - y) inverted through
  // the Tait equation (seed eq. 13)
  const double rho0 = p.fluid.density;
  for (int j = 0; j < p.ny; ++j) {
    for (int i = 0; i < p.nx; ++i) {
      const int k = j * p.nx + i;
      s.x[k] = (i + 0.5) * p.dx;
      s.y[k] = (j + 0.5) * p.dy;
      const double ph = rho0 * kGravity * (p.tank.fill_height - s.y[k]);
      s.rho[k] = rho0 * std::pow(1.0 + ph / p.b_tait, 1.0 / p.numerics.gamma);
      s.p[k] = tait_pressure(p, s.rho[k]);
    }
  }
  // an ensemble member's perturbation of the lattice: splitmix64 (Steele, Lea & Flood 2014)
  // drawn from the seed, uniform in [-1e-6, 1e-6] of the spacing along each axis
  if (perturbation_seed != 0) {
    std::uint64_t state = perturbation_seed;
    auto uniform = [&state] {  // in [-1, 1)
      std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      z ^= z >> 31;
      return 2.0 * (double(z >> 11) * 0x1.0p-53) - 1.0;
    };
    for (int i = 0; i < n; ++i) {
      s.x[i] += 1e-6 * p.dx * uniform();
      s.y[i] += 1e-6 * p.dy * uniform();
    }
  }
  return s;
}

double kinetic_energy(const SimParams& p, const double* u, const double* v) {
  double sum = 0.0;
  for (int i = 0; i < p.particles; ++i) sum += u[i] * u[i] + v[i] * v[i];
  return 0.5 * p.mass * sum;
}

double kinetic_energy(const SimParams& p, const SimState& s) {
  return kinetic_energy(p, s.u.data(), s.v.data());
}

}  // namespace slosh::core
