// The seed paper's integrator: Adams-Bashforth 4 for velocity and density, Crank-Nicolson for
// the positions (seed eqs. 16-18), with a fixed step.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "slosh/core/integrator.hpp"
#include "sph/ab4_update.hpp"
#include "sph/internal.hpp"
#include "sph/walls.hpp"
#include "sph/worker.hpp"

namespace slosh::core::sph {
namespace {

// Adams-Bashforth coefficients of order 1..4 (seed eqs. 16-17 for order 4), newest first.
constexpr double kAB[4][4] = {
    {1.0, 0.0, 0.0, 0.0},
    {1.5, -0.5, 0.0, 0.0},
    {23.0 / 12.0, -16.0 / 12.0, 5.0 / 12.0, 0.0},
    {55.0 / 24.0, -59.0 / 24.0, 37.0 / 24.0, -9.0 / 24.0},
};

// The arrays and constants of the update of step k (the history's head holds its rates).
Ab4Update update_of(const SimParams& p, SimState& s, const Ab4History& h) {
  const double* c = kAB[h.count - 1];
  const ParticleRates &r0 = h.slot[h.head], &r1 = h.slot[(h.head + 3) & 3],
                      &r2 = h.slot[(h.head + 2) & 3], &r3 = h.slot[(h.head + 1) & 3];
  const double dt = p.dt;
  return Ab4Update{r0.du.data(), r1.du.data(), r2.du.data(), r3.du.data(),
                   r0.dv.data(), r1.dv.data(), r2.dv.data(), r3.dv.data(),
                   r0.drho.data(), r1.drho.data(), r2.drho.data(), r3.drho.data(),
                   s.particles.x.data(), s.particles.y.data(), s.particles.u.data(),
                   s.particles.v.data(), s.particles.rho.data(), s.particles.p.data(),
                   s.diagnostics.bounce_du.data(), s.diagnostics.bounce_flag.data(),
                   s.neighbours.x_build.data(), s.neighbours.y_build.data(),
                   dt * c[0], dt * c[1], dt * c[2], dt * c[3], dt, p.tank.length,
                   p.tank.height, p.bounce_range, p.numerics.restitution,
                   1.0 / p.fluid.density, p.fluid.density, p.b_tait, p.numerics.gamma};
}

// One chunk's share of a step on two threads (NeighbourLists::kChunks): the records of its own
// sorted positions; then, once every chunk has written its records (its rows read neighbours'
// in the other chunk), the pair loop over its groups, its rows' rates into the history and
// the update of its particles, whose slots are contiguous (Particles). Each thread so keeps
// its chunk's data in its core's cache from step to step; only the rows at the boundary read
// the other's. The values are those of the one-thread path, particle by particle.
struct ChunkStep {
  const SimParams* p;
  SimState* s;
  Ab4History* h;
  const Ab4Update* U;  // the step's update (update_of)
  GroundAccel a_g;
  std::atomic<int>* gathered;  // chunks whose records are written
  int chunk;
  double wall = 0.0;
  Ab4Reduced<double> reduced{};
  VelocitySums velocity{};  // over the chunk's slots after its update
};

void run_chunk(void* context) {
  ChunkStep& cs = *static_cast<ChunkStep*>(context);
  const SimParams& p = *cs.p;
  SimState& s = *cs.s;
  NeighbourLists& nl = s.neighbours;
  gather_chunk(p, s, cs.a_g, cs.chunk);
  cs.gathered->fetch_add(1, std::memory_order_acq_rel);
  while (cs.gathered->load(std::memory_order_acquire) < NeighbourLists::kChunks)
    cpu_relax();
  ParticleRates& now = cs.h->slot[cs.h->head];
  PairJob job = pair_job(p, s, cs.a_g);
  job.ax = now.du.data();
  job.ay = now.dv.data();
  job.ar = now.drho.data();
  cs.wall = pair_groups(job, Pass::kFused, nl.chunk_start[cs.chunk], nl.chunk_start[cs.chunk + 1]);
  const SlotRange own = chunk_slots(p, nl, cs.chunk);
  ab4_slots(*cs.U, own.first, own.last, cs.reduced);
  cs.velocity = velocity_sums(s, own);
}

// One step of the seed paper's scheme: rates at the current state, AB4 for velocity and density
// (seed eqs. 16-17; AB1-AB3 while the history fills), bounce-back (eq. 15) on the new velocity,
// Crank-Nicolson for the positions (eq. 18). The history ring is the state's Ab4History. On
// one thread the passes run over all particles in turn; with the helper thread each thread
// runs its chunk's share of the whole step (run_chunk), the rebuild staying on this one.
StepStatus step_ab4(const SimParams& p, SimState& s, Ab4History& h, GroundAccel a_g) {
  PairWorker* const worker = s.worker.get();
  // (a rebuild moves the particles and their history: Particles)
  if (worker) rebuild_if_needed(p, s);
  else update_neighbours(p, s, &a_g);  // the records with their p/rho^2, in one walk
  h.head = (h.head + 1) & 3;
  h.count = std::min(h.count + 1, 4);
  // (unused history slots have zero coefficients, so the four-term sum holds at every order)
  const Ab4Update U = update_of(p, s, h);
  const double dt = p.dt, L = p.tank.length, H = p.tank.height;
  const int n = p.particles;
  Ab4Reduced<double> R{};  // the largest move since the rebuild joins it below
  if (!worker) {
    // rates F (acceleration) and G (density rate) at step k
    run_pass<Pass::kFused>(p, s, a_g, h.slot[h.head].du.data(), h.slot[h.head].dv.data(),
                           h.slot[h.head].drho.data());
    ab4_slots(U, 0, n, R);
    s.diagnostics.momentum = liquid_momentum(p, s);
  } else {
    static_assert(NeighbourLists::kChunks == 2);
    std::atomic<int> gathered{0};
    ChunkStep second{&p, &s, &h, &U, a_g, &gathered, 1};
    ChunkStep first{&p, &s, &h, &U, a_g, &gathered, 0};
    worker->start(run_chunk, &second);
    run_chunk(&first);
    worker->wait();
    s.diagnostics.wall_force = first.wall + second.wall;
    const VelocitySums sums[] = {first.velocity, second.velocity};
    s.diagnostics.momentum = momentum_of(p, sums);
    join(R, first.reduced);
    join(R, second.reduced);
  }
  R.disp2 = std::max(R.disp2, s.neighbours.max_displacement2);
  const double t_new = s.time + dt;
  double* __restrict x = s.particles.x.data();
  double* __restrict y = s.particles.y.data();
  double* __restrict u = s.particles.u.data();
  double* __restrict v = s.particles.v.data();
  double* __restrict rho = s.particles.rho.data();
  const double inv_rho0 = U.inv_rho0;
  // another Tait exponent than the lanes' 7: the pressure again, from its general form
  if (p.numerics.gamma != 7.0)
    for (int k = 0; k < n; ++k) U.pres[k] = tait_pressure(rho[k], U.rho0, U.b_tait, U.gamma);
  const double max_dev = R.max_dev;
  const auto bounces = static_cast<std::int64_t>(R.bounces);
  auto outside_tank = [L, H](double xn, double yn) {
    return !(xn >= 0.0 && xn <= L && yn >= 0.0 && yn <= H);
  };
  // the first particle of the largest deviation, the last non-finite one, the first outside
  // the tank among the finite ones
  int worst = -1, bad = -1, first_outside = -1;
  if (R.bad != 0.0 || max_dev > p.numerics.max_density_deviation) {
    for (int i = 0; i < n; ++i) {
      if (worst < 0 && std::abs(rho[i] * inv_rho0 - 1.0) == max_dev) worst = i;
      if (!std::isfinite(x[i] + y[i] + u[i] + v[i] + rho[i])) bad = i;
      else if (first_outside < 0 && outside_tank(x[i], y[i])) first_outside = i;
    }
  }
  s.diagnostics.bounce_events += bounces;
  // the reflections' x-force and the particles' counts: only in a step that had one
  double du = 0.0;
  if (bounces > 0) {
    std::uint8_t* bounced = s.diagnostics.bounced.data();
    for (int k = 0; k < n; ++k) {
      du += U.bounce_du[k];
      bounced[k] += static_cast<std::uint8_t>(U.bounce_flag[k] != 0.0 && bounced[k] != 255);
    }
  }
  s.diagnostics.bounce_force = p.mass * du / dt;
  s.neighbours.max_displacement2 = R.disp2;
  s.diagnostics.max_speed = std::sqrt(R.speed2);
  s.time = t_new;
  ++s.step;
  return finish_step(p, s, {max_dev, worst, bad, first_outside});
}

// The fixed-step scheme of the seed paper. Its acoustic limit, measured at 30 and 60 particles
// across (docs/stability.md): it diverges at c0 dt / h = 0.21 and is stable at 0.16, so the
// automatic step (chosen once, before the run, by derive_params) takes C = 0.1, a factor 1.6
// inside.
class Ab4CrankNicolson final : public TimeIntegrator {
 public:
  // the history, zero, in its own alternative of the state's data
  static Ab4History& history(const SimParams& p, SimState& s) {
    if (Ab4History* h = std::get_if<Ab4History>(&s.integrator)) return *h;
    Ab4History& h = s.integrator.emplace<Ab4History>();
    for (ParticleRates& r : h.slot) r.resize(p.particles);
    return h;
  }
  const char* name() const override { return "ab4"; }
  double courant() const override { return 0.1; }
  bool variable_step(const SimParams&) const override { return false; }
  double step_size(const SimParams& p, const SimState&, double) const override { return p.dt; }
  void prepare(const SimParams& p, SimState& s) const override { history(p, s); }
  StepStatus advance(const SimParams& p, SimState& s, double, GroundAccel a_start,
                     GroundAccel) const override {
    return step_ab4(p, s, history(p, s), a_start);
  }
};

}  // namespace

const TimeIntegrator& ab4_crank_nicolson() {
  static const Ab4CrankNicolson integrator;
  return integrator;
}

}  // namespace slosh::core::sph
