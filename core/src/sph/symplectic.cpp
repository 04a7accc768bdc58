// The symplectic integrator: kick-drift-kick Stormer-Verlet with the density drifted with the
// positions, fixed or variable step (params.hpp, Integrator::kSymplectic).

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "slosh/core/integrator.hpp"
#include "sph/internal.hpp"
#include "sph/walls.hpp"
#include "sph/worker.hpp"

namespace slosh::core {
namespace sph {
namespace {

// The integrator's rates, zero and not current, in its own alternative of the state's data.
SymplecticRates& rates_of(const SimParams& p, SimState& s) {
  if (SymplecticRates* r = std::get_if<SymplecticRates>(&s.integrator)) return *r;
  SymplecticRates& r = s.integrator.emplace<SymplecticRates>();
  for (auto* f : {&r.du, &r.dv, &r.drho_start, &r.drho_end}) f->assign(p.particles, 0.0);
  return r;
}

}  // namespace
}  // namespace sph

namespace sph {
namespace {

// The arrays and constants of one step's particle updates. Each update is one particle's, so
// that the one-thread path (all slots in turn) and the chunks of the two-thread path (each its
// own slots) do the same operations; what they reduce is reduced by rules that do not depend on
// the order (maxima, and the smallest or largest slot).
struct Kdk {
  double *x, *y, *u, *v, *rho, *pres, *fu, *fv, *g0, *g1, *bounce_du;
  std::uint8_t* bounced;
  const double *xb, *yb;
  double half, dt, L, H, br, e, inv_rho0;
};

// What the particle updates of a chunk (or of all particles) found.
struct KdkReduced {
  std::int64_t bounces = 0;
  double disp2 = 0.0, speed2 = 0.0, accel2 = 0.0;
  StepCheck check;
};

// The particle updates run over a range of slots, their reductions in locals that live in
// registers: a reduction through the KdkReduced of the caller, whose address escapes, put a
// store and a reload in every iteration's chain (a fifth of the step's own time on `fast`).

// Half kick; bounce-back (seed eq. 15) on the half-step velocity. The change of u by the
// reflection is kept per slot (0 without one) and summed in slot order afterwards.
[[gnu::always_inline]] inline void half_kicks(const Kdk& K, SlotRange slots, KdkReduced& R) {
  std::int64_t bounces = 0;
  for (int i = slots.first; i < slots.last; ++i) {
    double un = K.u[i] + K.half * K.fu[i], vn = K.v[i] + K.half * K.fv[i];
    const double u_free = un;
    const bool bounce = MirroredGhosts::bounce_back(K.br, K.e, K.L, K.H, K.x[i], K.y[i], un, vn);
    K.bounce_du[i] = un - u_free;
    bounces += bounce;
    K.bounced[i] += static_cast<std::uint8_t>(bounce & (K.bounced[i] != 255));  // saturating
    K.u[i] = un;
    K.v[i] = vn;
  }
  R.bounces += bounces;
}

// Drift with the half-step velocity; the largest move since the last rebuild.
[[gnu::always_inline]] inline void drifts(const Kdk& K, SlotRange slots, KdkReduced& R) {
  double disp2 = R.disp2;
  for (int i = slots.first; i < slots.last; ++i) {
    K.x[i] += K.dt * K.u[i];
    K.y[i] += K.dt * K.v[i];
    const double mx = K.x[i] - K.xb[i], my = K.y[i] - K.yb[i];
    disp2 = std::max(disp2, mx * mx + my * my);
  }
  R.disp2 = disp2;
}

// The density by the trapezoidal rule over the drift, and its pressure.
[[gnu::always_inline]] inline void densities(const SimParams& p, const Kdk& K, SlotRange slots) {
  for (int i = slots.first; i < slots.last; ++i) {
    K.rho[i] += K.half * (K.g0[i] + K.g1[i]);
    K.pres[i] = tait_pressure(p, K.rho[i]);
  }
}

// Second half kick, and the end-of-step checks: the largest deviation at its smallest slot,
// the largest non-finite slot, the smallest slot of a finite particle outside the tank.
[[gnu::always_inline]] inline void second_kicks(const Kdk& K, SlotRange slots, KdkReduced& R) {
  double speed2 = R.speed2, accel2 = R.accel2;
  StepCheck c = R.check;
  for (int i = slots.first; i < slots.last; ++i) {
    const double un = K.u[i] + K.half * K.fu[i], vn = K.v[i] + K.half * K.fv[i], rn = K.rho[i];
    K.u[i] = un;
    K.v[i] = vn;
    speed2 = std::max(speed2, un * un + vn * vn);
    accel2 = std::max(accel2, K.fu[i] * K.fu[i] + K.fv[i] * K.fv[i]);
    const double dev = std::abs(rn * K.inv_rho0 - 1.0);
    if (dev > c.max_dev || (dev == c.max_dev && c.worst >= 0 && i < c.worst)) {
      c.max_dev = dev;
      c.worst = i;
    }
    const double xn = K.x[i], yn = K.y[i];
    if (!std::isfinite(xn + yn + un + vn + rn)) c.bad = std::max(c.bad, i);
    else if (!(xn >= 0.0 && xn <= K.L && yn >= 0.0 && yn <= K.H) && (c.outside < 0 || i < c.outside))
      c.outside = i;
  }
  R.speed2 = speed2;
  R.accel2 = accel2;
  R.check = c;
}

void join(KdkReduced& into, const KdkReduced& r) {
  into.bounces += r.bounces;
  into.disp2 = std::max(into.disp2, r.disp2);
  into.speed2 = std::max(into.speed2, r.speed2);
  into.accel2 = std::max(into.accel2, r.accel2);
  StepCheck& c = into.check;
  const StepCheck& d = r.check;
  if (d.max_dev > c.max_dev || (d.max_dev == c.max_dev && d.worst >= 0 && (c.worst < 0 || d.worst < c.worst))) {
    c.max_dev = d.max_dev;
    c.worst = d.worst;
  }
  c.bad = std::max(c.bad, d.bad);
  if (d.outside >= 0 && (c.outside < 0 || d.outside < c.outside)) c.outside = d.outside;
}

// One chunk's share of a step on two threads, in two tasks split by the rebuild (the rebuild
// needs every chunk's drift). Task 0: half kick, (barrier) the velocities of the chunk's
// records, (barrier) the density rate at x_n from the kept gradients, the drift. Task 1: the
// positions of the chunk's records unless just rebuilt, (barrier) the gradients and density
// rate at x_n+1, the density, (barrier) the densities of the records, (barrier) the
// accelerations, the second half kick. Each gather writes only what changed since the last
// (RecordFields). A barrier
// stands wherever a chunk next reads what the other wrote (a ghost's source, a neighbour's
// record). The values are those of the one-thread path.
struct SymChunk {
  const SimParams* p;
  SimState* s;
  const Kdk* K;
  GroundAccel a_start, a_end;
  std::atomic<int>* arrived;  // chunk arrivals at this task's barriers
  int chunk, task;
  bool rebuilt = false;
  double wall = 0.0;
  KdkReduced reduced{};
  VelocitySums velocity{};  // over the chunk's slots at the end of task 1
};

void barrier(std::atomic<int>& arrived, int number) {
  arrived.fetch_add(1, std::memory_order_acq_rel);
  while (arrived.load(std::memory_order_acquire) < number * NeighbourLists::kChunks)
    cpu_relax();
}

void run_sym_chunk(void* context) {
  SymChunk& cs = *static_cast<SymChunk*>(context);
  const SimParams& p = *cs.p;
  SimState& s = *cs.s;
  const Kdk& K = *cs.K;
  NeighbourLists& nl = s.neighbours;
  const int c = cs.chunk;
  const int g0 = nl.chunk_start[c], g1 = nl.chunk_start[c + 1];
  // the chunk's particles, row r's in slot r (Particles): chunk_slots(); the slots change at
  // the rebuild between the tasks
  if (cs.task == 0) {
    half_kicks(K, chunk_slots(p, nl, c), cs.reduced);
    barrier(*cs.arrived, 1);
    gather_chunk(p, s, cs.a_start, c, kRecordVelocities);
    barrier(*cs.arrived, 2);
    pair_groups(pair_job(p, s, cs.a_start), Pass::kContinuity, g0, g1);
    copy_rates(nl, cs.a_start, chunk_slots(p, nl, c), nullptr, nullptr, K.g0);
    drifts(K, chunk_slots(p, nl, c), cs.reduced);
    return;
  }
  if (!cs.rebuilt) gather_chunk(p, s, cs.a_end, c, kRecordPositions);
  barrier(*cs.arrived, 1);
  const PairJob job = pair_job(p, s, cs.a_end);
  pair_groups(job, Pass::kGradient, g0, g1);
  copy_rates(nl, cs.a_end, chunk_slots(p, nl, c), nullptr, nullptr, K.g1);
  densities(p, K, chunk_slots(p, nl, c));
  barrier(*cs.arrived, 2);
  gather_chunk(p, s, cs.a_end, c, kRecordDensities);
  barrier(*cs.arrived, 3);
  cs.wall = pair_groups(job, Pass::kForce, g0, g1);
  copy_rates(nl, cs.a_end, chunk_slots(p, nl, c), K.fu, K.fv, nullptr);
  second_kicks(K, chunk_slots(p, nl, c), cs.reduced);
  cs.velocity = velocity_sums(s, chunk_slots(p, nl, c));
}

}  // namespace
}  // namespace sph

StepStatus step_symplectic(const SimParams& p, SimState& s, double dt, GroundAccel a_g_start,
                           GroundAccel a_g_end) {
  using sph::KdkReduced;
  SymplecticRates& rates = sph::rates_of(p, s);
  const int n = p.particles;
  double* __restrict fu = rates.du.data();  // acceleration of the current state
  double* __restrict fv = rates.dv.data();
  double* __restrict g0 = rates.drho_start.data();  // density rates at x_n and at x_n+1
  double* __restrict g1 = rates.drho_end.data();
  if (!rates.current) {  // no rates of the current state yet: the first step, or after settling
    sph::update_neighbours(p, s);
    sph::run_pass<sph::Pass::kGradient>(p, s, a_g_start, nullptr, nullptr, g0);
    sph::MirroredGhosts::gather_pressure(p, s, a_g_start);
    sph::run_pass<sph::Pass::kForce>(p, s, a_g_start, fu, fv, nullptr);
    rates.current = true;
  } else if (!s.neighbours.kept_valid) {  // the lists were rebuilt since the last step
    sph::run_pass<sph::Pass::kGradient>(p, s, a_g_start, nullptr, nullptr, g0);
  }
  const sph::Kdk K{s.particles.x.data(), s.particles.y.data(), s.particles.u.data(),
                   s.particles.v.data(), s.particles.rho.data(), s.particles.p.data(),
                   fu, fv, g0, g1, s.diagnostics.bounce_du.data(), s.diagnostics.bounced.data(),
                   s.neighbours.x_build.data(), s.neighbours.y_build.data(),
                   0.5 * dt, dt, p.tank.length, p.tank.height, p.bounce_range,
                   p.numerics.restitution, 1.0 / p.fluid.density};
  KdkReduced R;
  if (PairWorker* const worker = s.worker.get()) {
    // two tasks on two threads, split by the rebuild (sph::run_sym_chunk)
    std::atomic<int> arrived{0};
    sph::SymChunk first{&p, &s, &K, a_g_start, a_g_end, &arrived, 0, 0};
    sph::SymChunk second{&p, &s, &K, a_g_start, a_g_end, &arrived, 1, 0};
    worker->start(sph::run_sym_chunk, &second);
    sph::run_sym_chunk(&first);
    worker->wait();
    s.neighbours.max_displacement2 =
        std::max({s.neighbours.max_displacement2, first.reduced.disp2, second.reduced.disp2});
    const bool rebuilt = sph::rebuild_if_needed(p, s);
    arrived.store(0, std::memory_order_relaxed);
    for (sph::SymChunk* cs : {&first, &second}) {
      sph::join(R, cs->reduced);
      cs->reduced = KdkReduced{};
      cs->task = 1;
      cs->rebuilt = rebuilt;
    }
    worker->start(sph::run_sym_chunk, &second);
    sph::run_sym_chunk(&first);
    worker->wait();
    s.neighbours.kept_valid = true;
    s.diagnostics.wall_force = first.wall + second.wall;
    const sph::VelocitySums sums[] = {first.velocity, second.velocity};
    s.diagnostics.momentum = sph::momentum_of(p, sums);
    R.check = {};
    sph::join(R, first.reduced);
    sph::join(R, second.reduced);
  } else {
    sph::half_kicks(K, {0, n}, R);
    // density rate of the half-step velocity at x_n, from the kept gradients (the records
    // hold x_n and rho_n from the last step's force pass, or from the rebuild)
    sph::gather_fields(p, s, sph::kRecordVelocities);
    sph::run_pass<sph::Pass::kContinuity>(p, s, a_g_start, nullptr, nullptr, g0);
    sph::drifts(K, {0, n}, R);
    s.neighbours.max_displacement2 = std::max(s.neighbours.max_displacement2, R.disp2);
    // density rate of the half-step velocity at x_n+1 (and the gradients there), then the
    // density by the trapezoidal rule over the drift: rho_n+1 = rho_n + dt/2 (G(x_n) +
    // G(x_n+1)). With the density as a function of the positions, as continuity makes it, this
    // is the drift of a Stormer-Verlet step, not an explicit Runge-Kutta stage, which matters:
    // the latter is unstable for the undamped acoustic modes (its amplification exceeds 1 on
    // the imaginary axis).
    if (!sph::rebuild_if_needed(p, s)) sph::gather_fields(p, s, sph::kRecordPositions);
    sph::run_pass<sph::Pass::kGradient>(p, s, a_g_end, nullptr, nullptr, g1);
    sph::densities(p, K, {0, n});
    // accelerations at x_n+1 with the new density (viscosity from the half-step velocity)
    sph::gather_fields(p, s, sph::kRecordDensities, &a_g_end);  // with p/rho^2
    sph::run_pass<sph::Pass::kForce>(p, s, a_g_end, fu, fv, nullptr);
    sph::second_kicks(K, {0, n}, R);
    s.diagnostics.momentum = liquid_momentum(p, s);
  }
  // the reflections' x-force: their changes of u summed in slot order, in a step that had
  // one
  double bounce_du = 0.0;  // m/s
  if (R.bounces > 0)
    for (int i = 0; i < n; ++i) bounce_du += K.bounce_du[i];
  s.diagnostics.bounce_events += R.bounces;
  s.diagnostics.max_speed = std::sqrt(R.speed2);
  s.diagnostics.max_acceleration = std::sqrt(R.accel2);
  s.diagnostics.bounce_force = p.mass * bounce_du / dt;
  s.time += dt;
  ++s.step;
  return sph::finish_step(p, s, R.check);
}

namespace sph {
namespace {

// Stable to 4-5 times AB4's step: it diverges at c0 dt / h = 1.0 and is stable at 0.8 (30 and
// 60 particles across, docs/stability.md), so C = 0.4 stays a factor 2 inside. With
// TimeStepMode::kAuto the step is re-evaluated from the current state at every step, never
// above the step at rest (params.dt); the last two steps split what is left of the record
// evenly, so that the run ends on its last time without a sliver of a step.
class StormerVerlet final : public TimeIntegrator {
 public:
  const char* name() const override { return "symplectic"; }
  double courant() const override { return 0.4; }
  bool variable_step(const SimParams& p) const override {
    return p.numerics.time_step == TimeStepMode::kAuto;
  }
  double step_size(const SimParams& p, const SimState& s, double left) const override {
    if (!variable_step(p)) return p.dt;
    // the sound speed of the acoustic criterion: c0, or the largest local one of the last
    // step, c0 (rho / rho0)^((gamma - 1) / 2) at its largest density deviation
    const StateDiagnostics& last = s.diagnostics;
    const double c = p.numerics.local_sound_speed
                         ? p.c0 * std::pow(1.0 + last.step_density_deviation,
                                           0.5 * (p.numerics.gamma - 1.0))
                         : p.c0;
    const double limit =
        std::min(p.dt, p.numerics.dt_safety * time_step_limits(p.numerics.integrator, p.h, c,
                                                               p.nu, last.max_speed,
                                                               last.max_acceleration).dt());
    if (limit < 1e-3 * p.dt) return limit;
    return left < 2.0 * limit ? left / std::ceil(left / limit - 1e-9) : limit;
  }
  void prepare(const SimParams& p, SimState& s) const override { rates_of(p, s); }
  StepStatus advance(const SimParams& p, SimState& s, double dt, GroundAccel a_start,
                     GroundAccel a_end) const override {
    return step_symplectic(p, s, dt, a_start, a_end);
  }
};

}  // namespace

const TimeIntegrator& stormer_verlet() {
  static const StormerVerlet integrator;
  return integrator;
}

}  // namespace sph
}  // namespace slosh::core
