// The seed paper's integrator: Adams-Bashforth 4 for velocity and density, Crank-Nicolson for
// the positions (seed eqs. 16-18), with a fixed step.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "slosh/core/integrator.hpp"
#include "sph/internal.hpp"
#include "sph/walls.hpp"

namespace slosh::core::sph {
namespace {

// Adams-Bashforth coefficients of order 1..4 (seed eqs. 16-17 for order 4), newest first.
constexpr double kAB[4][4] = {
    {1.0, 0.0, 0.0, 0.0},
    {1.5, -0.5, 0.0, 0.0},
    {23.0 / 12.0, -16.0 / 12.0, 5.0 / 12.0, 0.0},
    {55.0 / 24.0, -59.0 / 24.0, 37.0 / 24.0, -9.0 / 24.0},
};

// One step of the seed paper's scheme: rates at the current state, AB4 for velocity and density
// (seed eqs. 16-17; AB1-AB3 while the history fills), bounce-back (eq. 15) on the new velocity,
// Crank-Nicolson for the positions (eq. 18). The history ring is the state's Ab4History.
StepStatus step_ab4(const SimParams& p, SimState& s, Ab4History& h, GroundAccel a_g) {
  update_neighbours(p, s);
  // rates F (acceleration) and G (density rate) at step k
  h.head = (h.head + 1) & 3;
  run_pass<Pass::kFused>(p, s, a_g, h.slot[h.head].du.data(), h.slot[h.head].dv.data(),
                         h.slot[h.head].drho.data());
  h.count = std::min(h.count + 1, 4);

  // integrate: AB4 for velocity and density (seed eqs. 16-17; lower order while the history
  // fills), bounce-back (eq. 15) on the new velocity, Crank-Nicolson for position (eq. 18)
  // (unused history slots have zero coefficients, so the four-term sum holds at every order)
  const double* c = kAB[h.count - 1];
  const ParticleRates &r0 = h.slot[h.head], &r1 = h.slot[(h.head + 3) & 3],
                      &r2 = h.slot[(h.head + 2) & 3], &r3 = h.slot[(h.head + 1) & 3];
  // everything the loop reads, as locals: a store through the byte array `bounced` may alias
  // anything, and would otherwise make the compiler reload each value read through s or p
  const double* __restrict du0 = r0.du.data();
  const double* __restrict du1 = r1.du.data();
  const double* __restrict du2 = r2.du.data();
  const double* __restrict du3 = r3.du.data();
  const double* __restrict dv0 = r0.dv.data();
  const double* __restrict dv1 = r1.dv.data();
  const double* __restrict dv2 = r2.dv.data();
  const double* __restrict dv3 = r3.dv.data();
  const double* __restrict dr0 = r0.drho.data();
  const double* __restrict dr1 = r1.drho.data();
  const double* __restrict dr2 = r2.drho.data();
  const double* __restrict dr3 = r3.drho.data();
  double* __restrict x = s.particles.x.data();
  double* __restrict y = s.particles.y.data();
  double* __restrict u = s.particles.u.data();
  double* __restrict v = s.particles.v.data();
  double* __restrict rho = s.particles.rho.data();
  double* __restrict pres = s.particles.p.data();
  std::uint8_t* __restrict bounced = s.diagnostics.bounced.data();
  const double* __restrict xb = s.neighbours.x_build.data();
  const double* __restrict yb = s.neighbours.y_build.data();
  const double dt = p.dt, L = p.tank.length, H = p.tank.height, br = p.bounce_range;
  const double e = p.numerics.restitution, inv_rho0 = 1.0 / p.fluid.density;
  const double rho0 = p.fluid.density, b_tait = p.b_tait, gamma = p.numerics.gamma;
  const double c0 = dt * c[0], c1 = dt * c[1], c2 = dt * c[2], c3 = dt * c[3];
  const double t_new = s.time + dt;
  const int n = p.particles;
  auto outside_tank = [L, H](double xn, double yn) {
    return !(xn >= 0.0 && xn <= L && yn >= 0.0 && yn <= H);
  };
  double max_dev = 0.0, disp2 = s.neighbours.max_displacement2, speed2 = 0.0;
  std::int64_t bounces = 0;
  double* __restrict bounce_du = s.diagnostics.bounce_du.data();  // m/s, per particle
  bool nonfinite = false, outside = false;
  // a straight loop: flags and maxima only; which particle failed is found below, when one did
  for (int i = 0; i < n; ++i) {
    double un = u[i] + c0 * du0[i] + c1 * du1[i] + c2 * du2[i] + c3 * du3[i];
    double vn = v[i] + c0 * dv0[i] + c1 * dv1[i] + c2 * dv2[i] + c3 * dv3[i];
    const double rn = rho[i] + c0 * dr0[i] + c1 * dr1[i] + c2 * dr2[i] + c3 * dr3[i];
    const double xi = x[i], yi = y[i], u_free = un;
    const bool bounce = MirroredGhosts::bounce_back(br, e, L, H, xi, yi, un, vn);
    bounce_du[i] = un - u_free;
    bounces += bounce;
    bounced[i] += static_cast<std::uint8_t>(bounce & (bounced[i] != 255));  // saturating count
    const double xn = xi + 0.5 * dt * (un + u[i]);
    const double yn = yi + 0.5 * dt * (vn + v[i]);
    u[i] = un;
    v[i] = vn;
    x[i] = xn;
    y[i] = yn;
    rho[i] = rn;
    speed2 = std::max(speed2, un * un + vn * vn);
    pres[i] = tait_pressure(rn, rho0, b_tait, gamma);
    const double mx = xn - xb[i], my = yn - yb[i];
    disp2 = std::max(disp2, mx * mx + my * my);
    // divergence checks: a non-finite value makes the sum non-finite
    max_dev = std::max(max_dev, std::abs(rn * inv_rho0 - 1.0));
    nonfinite |= !std::isfinite(xn + yn + un + vn + rn);
    outside |= outside_tank(xn, yn);
  }
  // the first particle of the largest deviation, the last non-finite one, the first outside
  // the tank among the finite ones
  int worst = -1, bad = -1, first_outside = -1;
  if (nonfinite || outside || max_dev > p.numerics.max_density_deviation) {
    for (int i = 0; i < n; ++i) {
      if (worst < 0 && std::abs(rho[i] * inv_rho0 - 1.0) == max_dev) worst = i;
      if (!std::isfinite(x[i] + y[i] + u[i] + v[i] + rho[i])) bad = i;
      else if (first_outside < 0 && outside_tank(x[i], y[i])) first_outside = i;
    }
  }
  s.diagnostics.bounce_events += bounces;
  // the reflections' x-force: summed only in a step that had one
  double du = 0.0;
  if (bounces > 0)
    for (int i = 0; i < n; ++i) du += bounce_du[i];
  s.diagnostics.bounce_force = p.mass * du / dt;
  s.neighbours.max_displacement2 = disp2;
  s.diagnostics.max_speed = std::sqrt(speed2);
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
