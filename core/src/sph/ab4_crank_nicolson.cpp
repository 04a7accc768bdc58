// The seed paper's integrator: Adams-Bashforth 4 for velocity and density, Crank-Nicolson for
// the positions (seed eqs. 16-18), with a fixed step.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "slosh/core/integrator.hpp"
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


// One step of the seed paper's scheme: rates at the current state, AB4 for velocity and density
// (seed eqs. 16-17; AB1-AB3 while the history fills), bounce-back (eq. 15) on the new velocity,
// Crank-Nicolson for the positions (eq. 18). The history ring is SimState::du, dv, drho.
StepStatus step_ab4(const SimParams& p, SimState& s, double a_g) {
  update_neighbours(p, s);
  // rates F (acceleration) and G (density rate) at step k
  s.head = (s.head + 1) & 3;
  compute_rates(p, s, a_g);
  s.history = std::min(s.history + 1, 4);

  // integrate: AB4 for velocity and density (seed eqs. 16-17; lower order while the history
  // fills), bounce-back (eq. 15) on the new velocity, Crank-Nicolson for position (eq. 18)
  // (unused history slots have zero coefficients, so the four-term sum holds at every order)
  const double* c = kAB[s.history - 1];
  const double* __restrict du[4];
  const double* __restrict dv[4];
  const double* __restrict dr[4];
  for (int k = 0; k < 4; ++k) {
    const int slot = (s.head - k + 4) & 3;
    du[k] = s.du[slot].data();
    dv[k] = s.dv[slot].data();
    dr[k] = s.drho[slot].data();
  }
  const double dt = p.dt, L = p.tank.length, H = p.tank.height, br = p.bounce_range;
  const double e = p.numerics.restitution, inv_rho0 = 1.0 / p.fluid.density;
  const double c0 = dt * c[0], c1 = dt * c[1], c2 = dt * c[2], c3 = dt * c[3];
  const double t_new = s.time + dt;
  double* __restrict x = s.x.data();
  double* __restrict y = s.y.data();
  double* __restrict u = s.u.data();
  double* __restrict v = s.v.data();
  double* __restrict rho = s.rho.data();
  double* __restrict pres = s.p.data();
  const double* __restrict xb = s.x_build.data();
  const double* __restrict yb = s.y_build.data();
  // what each half finds: the largest density deviation and its first particle, the last
  // particle with a non-finite value, the first outside the tank, maxima and bounce count
  struct Found {
    double max_dev = 0.0, disp2 = 0.0, speed2 = 0.0;
    int worst = -1, bad = -1, outside = -1;
    std::int64_t bounces = 0;
  };
  std::array<Found, 2> found;
  std::uint8_t* __restrict bounced = s.bounced.data();
  auto body = [&](int begin, int end, int part) {
    Found f;
    for (int i = begin; i < end; ++i) {
      double un = u[i] + c0 * du[0][i] + c1 * du[1][i] + c2 * du[2][i] + c3 * du[3][i];
      double vn = v[i] + c0 * dv[0][i] + c1 * dv[1][i] + c2 * dv[2][i] + c3 * dv[3][i];
      const double rn = rho[i] + c0 * dr[0][i] + c1 * dr[1][i] + c2 * dr[2][i] + c3 * dr[3][i];
      const double xi = x[i], yi = y[i];
      if (MirroredGhosts::bounce_back(br, e, L, H, xi, yi, un, vn)) {
        ++f.bounces;
        bounced[i] = 1;
      }
      const double xn = xi + 0.5 * dt * (un + u[i]);
      const double yn = yi + 0.5 * dt * (vn + v[i]);
      u[i] = un;
      v[i] = vn;
      x[i] = xn;
      y[i] = yn;
      rho[i] = rn;
      f.speed2 = std::max(f.speed2, un * un + vn * vn);
      pres[i] = tait_pressure(p, rn);
      const double mx = xn - xb[i], my = yn - yb[i];
      f.disp2 = std::max(f.disp2, mx * mx + my * my);
      // divergence checks: a non-finite value makes the sum non-finite
      const double dev = std::abs(rn * inv_rho0 - 1.0);
      if (dev > f.max_dev) {
        f.max_dev = dev;
        f.worst = i;
      }
      if (!std::isfinite(xn + yn + un + vn + rn)) f.bad = i;
      else if (!(xn >= 0.0 && xn <= L && yn >= 0.0 && yn <= H) && f.outside < 0) f.outside = i;
    }
    found[part] = f;
  };
  in_two_halves(s, p.particles, body);
  const Found& f0 = found[0];
  const Found& f1 = found[1];
  const bool second_worse = f1.max_dev > f0.max_dev;
  const double max_dev = second_worse ? f1.max_dev : f0.max_dev;
  const int worst = second_worse ? f1.worst : f0.worst;
  const int bad = f1.bad >= 0 ? f1.bad : f0.bad;
  const int outside = f0.outside >= 0 ? f0.outside : f1.outside;
  const double disp2 = std::max({s.max_displacement2, f0.disp2, f1.disp2});
  const double speed2 = std::max(f0.speed2, f1.speed2);
  s.bounce_events += f0.bounces + f1.bounces;
  s.max_displacement2 = disp2;
  s.max_speed = std::sqrt(speed2);
  s.time = t_new;
  ++s.step;
  return finish_step(p, s, {max_dev, worst, bad, outside});
}


// The fixed-step scheme of the seed paper. Its acoustic limit, measured at 30 and 60 particles
// across (docs/stability.md): it diverges at c0 dt / h = 0.21 and is stable at 0.16, so the
// automatic step (chosen once, before the run, by derive_params) takes C = 0.1, a factor 1.6
// inside.
class Ab4CrankNicolson final : public TimeIntegrator {
 public:
  const char* name() const override { return "ab4"; }
  double courant() const override { return 0.1; }
  bool variable_step(const SimParams&) const override { return false; }
  double step_size(const SimParams& p, const SimState&, double) const override { return p.dt; }
  StepStatus advance(const SimParams& p, SimState& s, double, double a_start,
                     double) const override {
    return step_ab4(p, s, a_start);
  }
};

}  // namespace

const TimeIntegrator& ab4_crank_nicolson() {
  static const Ab4CrankNicolson integrator;
  return integrator;
}

}  // namespace slosh::core::sph
