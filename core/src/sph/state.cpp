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
                t, s.particles.id[i], s.particles.x[i], s.particles.y[i]);
  return buf;
}

}  // namespace

// Records the step's density deviation and turns its check into a status.
StepStatus finish_step(const SimParams& p, SimState& s, const StepCheck& c) {
  s.diagnostics.max_density_deviation = std::max(s.diagnostics.max_density_deviation, c.max_dev);
  s.diagnostics.step_density_deviation = c.max_dev;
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
  Particles& fluid = s.particles;
  NeighbourLists& nl = s.neighbours;
  const int n = p.particles;
  for (auto* f : {&fluid.x, &fluid.y, &fluid.u, &fluid.v, &fluid.rho, &fluid.p}) f->assign(n, 0.0);
  fluid.id.resize(n);
  for (int i = 0; i < n; ++i) fluid.id[i] = i;
  integrator_for(p.numerics.integrator).prepare(p, s);
  nl.skin = sph::kSkinFraction * p.h;
  nl.cell_size = p.h + nl.skin;
  const int gcap = sph::ghost_capacity(p, nl.cell_size);
  s.ghosts.source.assign(gcap, 0);
  for (auto* f : {&s.ghosts.sign_x, &s.ghosts.offset_x, &s.ghosts.sign_y, &s.ghosts.offset_y})
    f->assign(gcap, 0.0);
  nl.ncx = static_cast<int>(std::ceil((p.tank.length + 2.0 * nl.cell_size) / nl.cell_size)) + 1;
  nl.ncy = static_cast<int>(std::ceil((p.tank.height + 2.0 * nl.cell_size) / nl.cell_size)) + 1;
  nl.cell_start.assign(static_cast<std::size_t>(nl.ncx) * nl.ncy + 1, 0);
  const int total = n + gcap;
  nl.cell_of.assign(total, 0);
  nl.order.assign(total, 0);
  nl.group_start.assign(n / sph::kGroupRows + 2, 0);
  nl.group_rows.assign(n + sph::kGroupRows, 0);
  for (int part = 0; part < 2; ++part) {
    nl.row_begin[part].assign(n + 1, 0);
    nl.row_position[part].assign(n, 0);
  }
  nl.ghost_slots.assign(gcap, 0);
  nl.sorted_x.assign(total + 8, 0.0);
  nl.sorted_y.assign(total + 8, 0.0);
  nl.inv_rho.assign(n, 0.0);
  nl.p_rho2.assign(n, 0.0);
  for (auto* f : {&nl.slot_of_id, &nl.came_from, &nl.moved_to, &nl.move_scratch_int})
    f->assign(n, 0);
  nl.move_scratch.assign(n, 0.0);
  // reserve: a lattice has about pi (1.1 beta)^2 = 15 neighbours per particle within h + skin
  // at beta = 2, plus up to three padding entries; 2x that margin covers any weakly
  // compressible state
  // (and never more than every particle and ghost: a lattice of flattened particles asks for
  // absurd counts)
  const double per_particle =
      std::min(2.0 * std::numbers::pi * std::pow(nl.cell_size, 2) / (p.dx * p.dy), double(total));
  const std::size_t rows_size = static_cast<std::size_t>((per_particle + sph::kLanes) * n) + 64;
  for (std::vector<int>& scratch : nl.row_scratch) scratch.assign(rows_size, 0);
  nl.entries.assign(2 * rows_size, 0);
  nl.kept_fac.assign(nl.entries.size(), 0.0);
  nl.kept_w.assign(nl.entries.size(), 0.0);
  // the sorted arrays have one slot more, far outside every support: the padding of the rows
  nl.pad_index = total;
  nl.kin.assign(4 * (total + 1), 0.0);
  nl.mat.assign(4 * (total + 1), 0.0);
  nl.kin[4 * total] = nl.kin[4 * total + 1] = 1e10;  // m
  nl.mat[4 * total] = p.fluid.density;
  nl.mat[4 * total + 1] = 1.0 / p.fluid.density;
  nl.x_build.assign(n, 0.0);
  nl.y_build.assign(n, 0.0);
  s.diagnostics.bounced.assign(n, 0);
  s.diagnostics.bounce_du.assign(n, 0.0);
  s.diagnostics.bounce_flag.assign(n, 0.0);
  // lattice of the still liquid with hydrostatic density: p = rho0 g (h_l - y) inverted through
  // the Tait equation (seed eq. 13)
  const double rho0 = p.fluid.density;
  for (int j = 0; j < p.ny; ++j) {
    for (int i = 0; i < p.nx; ++i) {
      const int k = j * p.nx + i;
      fluid.x[k] = (i + 0.5) * p.dx;
      fluid.y[k] = (j + 0.5) * p.dy;
      const double ph = rho0 * kGravity * (p.tank.fill_height - fluid.y[k]);
      fluid.rho[k] = rho0 * std::pow(1.0 + ph / p.b_tait, 1.0 / p.numerics.gamma);
      fluid.p[k] = tait_pressure(p, fluid.rho[k]);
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
      fluid.x[i] += 1e-6 * p.dx * uniform();
      fluid.y[i] += 1e-6 * p.dy * uniform();
    }
  }
  return s;
}

std::vector<int> slots_by_id(const Particles& fluid) {
  std::vector<int> slot(fluid.id.size());
  for (std::size_t i = 0; i < slot.size(); ++i) slot[fluid.id[i]] = static_cast<int>(i);
  return slot;
}

double kinetic_energy(const SimParams& p, const double* u, const double* v) {
  double sum = 0.0;
  for (int i = 0; i < p.particles; ++i) sum += u[i] * u[i] + v[i] * v[i];
  return 0.5 * p.mass * sum;
}

double potential_energy(const SimParams& p, const double* y) {
  double sum = 0.0;
  for (int i = 0; i < p.particles; ++i) sum += y[i];
  return p.mass * kGravity * sum;
}

double elastic_energy(const SimParams& p, const double* rho) {
  const double rho0 = p.fluid.density, gamma = p.numerics.gamma;
  double sum = 0.0;
  for (int i = 0; i < p.particles; ++i) {
    const double r = rho[i] / rho0;
    sum += (std::pow(r, gamma - 1.0) - 1.0) / (gamma - 1.0) + 1.0 / r - 1.0;
  }
  return p.mass * p.b_tait / rho0 * sum;
}

namespace sph {

VelocitySums velocity_sums(const SimState& s, SlotRange slots) {
  // four partial sums in a fixed order (independent chains of additions, one vector)
  const double* __restrict u = s.particles.u.data();
  const double* __restrict v = s.particles.v.data();
  double pu[4] = {0.0, 0.0, 0.0, 0.0}, pv[4] = {0.0, 0.0, 0.0, 0.0};
  int i = slots.first;
  for (; i + 4 <= slots.last; i += 4) {
    for (int l = 0; l < 4; ++l) pu[l] += u[i + l];
    for (int l = 0; l < 4; ++l) pv[l] += v[i + l];
  }
  for (; i < slots.last; ++i) {
    pu[0] += u[i];
    pv[0] += v[i];
  }
  return {(pu[0] + pu[1]) + (pu[2] + pu[3]), (pv[0] + pv[1]) + (pv[2] + pv[3])};
}

Momentum momentum_of(const SimParams& p, const VelocitySums* chunks) {
  double su = 0.0, sv = 0.0;
  for (int c = 0; c < NeighbourLists::kChunks; ++c) {
    su += chunks[c].u;
    sv += chunks[c].v;
  }
  return {p.mass * su, p.mass * sv};
}

}  // namespace sph

Momentum liquid_momentum(const SimParams& p, const SimState& s) {
  sph::VelocitySums chunks[NeighbourLists::kChunks];
  for (int c = 0; c < NeighbourLists::kChunks; ++c)
    chunks[c] = sph::velocity_sums(s, sph::chunk_slots(p, s.neighbours, c));
  return sph::momentum_of(p, chunks);
}

double kinetic_energy(const SimParams& p, const SimState& s) {
  return kinetic_energy(p, s.particles.u.data(), s.particles.v.data());
}

}  // namespace slosh::core
