// The symplectic integrator: kick-drift-kick Stormer-Verlet with the density drifted with the
// positions, fixed or variable step (params.hpp, Integrator::kSymplectic).

#include <algorithm>
#include <cmath>

#include "slosh/core/integrator.hpp"
#include "sph/internal.hpp"
#include "sph/walls.hpp"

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

StepStatus step_symplectic(const SimParams& p, SimState& s, double dt, GroundAccel a_g_start,
                           GroundAccel a_g_end) {
  SymplecticRates& rates = sph::rates_of(p, s);
  const int n = p.particles;
  double* __restrict x = s.particles.x.data();
  double* __restrict y = s.particles.y.data();
  double* __restrict u = s.particles.u.data();
  double* __restrict v = s.particles.v.data();
  double* __restrict rho = s.particles.rho.data();
  double* __restrict pres = s.particles.p.data();
  double* __restrict fu = rates.du.data();  // acceleration of the current state
  double* __restrict fv = rates.dv.data();
  double* __restrict g0 = rates.drho_start.data();  // density rates at x_n and at x_n+1
  double* __restrict g1 = rates.drho_end.data();
  if (!rates.current) {  // no rates of the current state yet: the first step, or after settling
    sph::update_neighbours(p, s);
    sph::run_pass<sph::Pass::kGradient>(p, s, a_g_start, nullptr, nullptr, g0);
    sph::run_pass<sph::Pass::kForce>(p, s, a_g_start, fu, fv, nullptr);
    rates.current = true;
  } else if (!s.neighbours.kept_valid) {  // the lists were rebuilt since the last step
    sph::run_pass<sph::Pass::kGradient>(p, s, a_g_start, nullptr, nullptr, g0);
  }
  const double L = p.tank.length, H = p.tank.height, br = p.bounce_range;
  const double e = p.numerics.restitution, inv_rho0 = 1.0 / p.fluid.density, half = 0.5 * dt;
  const double* __restrict xb = s.neighbours.x_build.data();
  const double* __restrict yb = s.neighbours.y_build.data();

  // half kick; bounce-back (seed eq. 15) on the half-step velocity
  double bounce_du = 0.0;  // m/s, the sum of the reflections' changes of u
  for (int i = 0; i < n; ++i) {
    double un = u[i] + half * fu[i], vn = v[i] + half * fv[i];
    const double xi = x[i], yi = y[i], u_free = un;
    if (sph::MirroredGhosts::bounce_back(br, e, L, H, xi, yi, un, vn)) {
      bounce_du += un - u_free;
      ++s.diagnostics.bounce_events;
      s.diagnostics.bounced[i] += s.diagnostics.bounced[i] != 255;  // saturating count
    }
    u[i] = un;
    v[i] = vn;
  }
  // density rate of the half-step velocity at x_n, from the kept gradients
  sph::gather(p, s);
  sph::run_pass<sph::Pass::kContinuity>(p, s, a_g_start, nullptr, nullptr, g0);
  // drift
  double disp2 = s.neighbours.max_displacement2;
  for (int i = 0; i < n; ++i) {
    x[i] += dt * u[i];
    y[i] += dt * v[i];
    const double mx = x[i] - xb[i], my = y[i] - yb[i];
    disp2 = std::max(disp2, mx * mx + my * my);
  }
  s.neighbours.max_displacement2 = disp2;
  // density rate of the half-step velocity at x_n+1 (and the gradients there), then the density
  // by the trapezoidal rule over the drift: rho_n+1 = rho_n + dt/2 (G(x_n) + G(x_n+1)). With the
  // density as a function of the positions, as continuity makes it, this is the drift of a
  // Stormer-Verlet step, not an explicit Runge-Kutta stage, which matters: the latter is
  // unstable for the undamped acoustic modes (its amplification exceeds 1 on the imaginary axis).
  sph::update_neighbours(p, s);
  sph::run_pass<sph::Pass::kGradient>(p, s, a_g_end, nullptr, nullptr, g1);
  for (int i = 0; i < n; ++i) {
    rho[i] += half * (g0[i] + g1[i]);
    pres[i] = tait_pressure(p, rho[i]);
  }
  // accelerations at x_n+1 with the new density (viscosity from the half-step velocity)
  sph::gather(p, s);
  sph::run_pass<sph::Pass::kForce>(p, s, a_g_end, fu, fv, nullptr);

  // second half kick
  sph::StepCheck check;
  double speed2 = 0.0, accel2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double un = u[i] + half * fu[i], vn = v[i] + half * fv[i], rn = rho[i];
    u[i] = un;
    v[i] = vn;
    speed2 = std::max(speed2, un * un + vn * vn);
    accel2 = std::max(accel2, fu[i] * fu[i] + fv[i] * fv[i]);
    const double dev = std::abs(rn * inv_rho0 - 1.0);
    if (dev > check.max_dev) {
      check.max_dev = dev;
      check.worst = i;
    }
    const double xn = x[i], yn = y[i];
    if (!std::isfinite(xn + yn + un + vn + rn)) check.bad = i;
    else if (!(xn >= 0.0 && xn <= L && yn >= 0.0 && yn <= H) && check.outside < 0)
      check.outside = i;
  }
  s.diagnostics.max_speed = std::sqrt(speed2);
  s.diagnostics.max_acceleration = std::sqrt(accel2);
  s.diagnostics.bounce_force = p.mass * bounce_du / dt;
  s.time += dt;
  ++s.step;
  return sph::finish_step(p, s, check);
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
