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
  // what each half finds: the largest density deviation and its first particle, the last
  // particle with a non-finite value, the first outside the tank, maxima and bounce count
  struct Found {
    double max_dev = 0.0, disp2 = 0.0, speed2 = 0.0;
    int worst = -1, bad = -1, outside = -1;
    std::int64_t bounces = 0;
  };
  std::array<Found, 2> found;
  const double limit = p.numerics.max_density_deviation;
  auto outside_tank = [L, H](double xn, double yn) {
    return !(xn >= 0.0 && xn <= L && yn >= 0.0 && yn <= H);
  };
  auto body = [&, L, H](int begin, int end, int part) {
    // everything the loop reads, as locals: a store through the byte array `bounced` may alias
    // anything, and would otherwise make the compiler reload each captured value after it
    double* __restrict x = s.x.data();
    double* __restrict y = s.y.data();
    double* __restrict u = s.u.data();
    double* __restrict v = s.v.data();
    double* __restrict rho = s.rho.data();
    double* __restrict pres = s.p.data();
    std::uint8_t* __restrict bounced = s.bounced.data();
    const double* __restrict xb = s.x_build.data();
    const double* __restrict yb = s.y_build.data();
    const double* __restrict du0 = du[0];
    const double* __restrict du1 = du[1];
    const double* __restrict du2 = du[2];
    const double* __restrict du3 = du[3];
    const double* __restrict dv0 = dv[0];
    const double* __restrict dv1 = dv[1];
    const double* __restrict dv2 = dv[2];
    const double* __restrict dv3 = dv[3];
    const double* __restrict dr0 = dr[0];
    const double* __restrict dr1 = dr[1];
    const double* __restrict dr2 = dr[2];
    const double* __restrict dr3 = dr[3];
    const double k0 = c0, k1 = c1, k2 = c2, k3 = c3, step = dt, bounce_range = br, e_r = e;
    const double inv0 = inv_rho0;
    // the Tait pressure (seed eq. 13) with its constants in registers
    const double rho0 = p.fluid.density, b_tait = p.b_tait, gamma = p.numerics.gamma;
    auto tait = [rho0, b_tait, gamma](double r_new) {
      const double r = r_new / rho0;
      if (gamma == 7.0) {
        const double r2 = r * r, r4 = r2 * r2;
        return b_tait * (r4 * r2 * r - 1.0);
      }
      return b_tait * (std::pow(r, gamma) - 1.0);
    };
    Found f;
    bool nonfinite = false, outside = false;
    // a straight loop: flags and maxima only; which particle failed is found below, when one did
    for (int i = begin; i < end; ++i) {
      double un = u[i] + k0 * du0[i] + k1 * du1[i] + k2 * du2[i] + k3 * du3[i];
      double vn = v[i] + k0 * dv0[i] + k1 * dv1[i] + k2 * dv2[i] + k3 * dv3[i];
      const double rn = rho[i] + k0 * dr0[i] + k1 * dr1[i] + k2 * dr2[i] + k3 * dr3[i];
      const double xi = x[i], yi = y[i];
      const bool bounce = MirroredGhosts::bounce_back(bounce_range, e_r, L, H, xi, yi, un, vn);
      f.bounces += bounce;
      bounced[i] |= static_cast<std::uint8_t>(bounce);
      const double xn = xi + 0.5 * step * (un + u[i]);
      const double yn = yi + 0.5 * step * (vn + v[i]);
      u[i] = un;
      v[i] = vn;
      x[i] = xn;
      y[i] = yn;
      rho[i] = rn;
      f.speed2 = std::max(f.speed2, un * un + vn * vn);
      pres[i] = tait(rn);
      const double mx = xn - xb[i], my = yn - yb[i];
      f.disp2 = std::max(f.disp2, mx * mx + my * my);
      // divergence checks: a non-finite value makes the sum non-finite
      f.max_dev = std::max(f.max_dev, std::abs(rn * inv0 - 1.0));
      nonfinite |= !std::isfinite(xn + yn + un + vn + rn);
      outside |= outside_tank(xn, yn);
    }
    if (nonfinite || outside || f.max_dev > limit) {
      // the first particle of the largest deviation, the last non-finite one, the first
      // outside the tank among the finite ones
      for (int i = begin; i < end; ++i) {
        if (f.worst < 0 && std::abs(rho[i] * inv_rho0 - 1.0) == f.max_dev) f.worst = i;
        if (!std::isfinite(x[i] + y[i] + u[i] + v[i] + rho[i])) f.bad = i;
        else if (f.outside < 0 && outside_tank(x[i], y[i])) f.outside = i;
      }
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
