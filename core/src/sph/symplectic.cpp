// The symplectic integrator: kick-drift-kick Stormer-Verlet with the density drifted with the
// positions, fixed or variable step (params.hpp, Integrator::kSymplectic).

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "slosh/core/integrator.hpp"
#include "sph/internal.hpp"
#include "sph/symplectic_update.hpp"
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
    PairJob continuity = pair_job(p, s, cs.a_start);
    continuity.ar = K.g0;
    pair_groups(continuity, Pass::kContinuity, g0, g1);
    drifts(K, chunk_slots(p, nl, c), cs.reduced);
    return;
  }
  if (!cs.rebuilt) gather_chunk(p, s, cs.a_end, c, kRecordPositions);
  barrier(*cs.arrived, 1);
  PairJob job = pair_job(p, s, cs.a_end);
  job.ar = K.g1;
  pair_groups(job, Pass::kGradient, g0, g1);
  densities(K, chunk_slots(p, nl, c));
  barrier(*cs.arrived, 2);
  gather_chunk(p, s, cs.a_end, c, kRecordDensities);
  barrier(*cs.arrived, 3);
  job.ax = K.fu;
  job.ay = K.fv;
  cs.wall = pair_groups(job, Pass::kForce, g0, g1);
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
                   p.numerics.restitution, 1.0 / p.fluid.density, p.fluid.density, p.b_tait,
                   p.numerics.gamma};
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
    sph::densities(K, {0, n});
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
