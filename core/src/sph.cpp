#include "slosh/core/sph.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "slosh/core/accelerogram.hpp"

namespace slosh::core {
namespace {

// Largest number of ghosts one fluid particle can have: two walls and their corner when the tank
// is at least 2h long and 2h high, otherwise all four walls and four corners.
int ghost_capacity(const SimParams& p) {
  const bool roomy = p.tank.length >= 2.0 * p.h && p.tank.height >= 2.0 * p.h;
  return (roomy ? 3 : 8) * p.particles;
}

void add_ghost(SimState& s, int source, GhostKind kind, double x, double y, double u, double v) {
  const int g = s.ghosts++;
  assert(g < static_cast<int>(s.gx.size()));
  s.ghost_source[g] = source;
  s.ghost_kind[g] = kind;
  s.gx[g] = x;
  s.gy[g] = y;
  s.gu[g] = u;
  s.gv[g] = v;
}

// Mirrored ghosts within h of each wall (seed eq. 14): same density and pressure, normal velocity
// reversed, tangential velocity kept (free slip). Corner ghosts are point mirrors with both
// components reversed, so that a particle in a corner sees a full kernel support.
void build_ghosts(const SimParams& p, SimState& s) {
  const double L = p.tank.length, H = p.tank.height, h = p.h;
  const bool corners = p.numerics.corner_ghosts;
  s.ghosts = 0;
  for (int i = 0; i < p.particles; ++i) {
    const double x = s.x[i], y = s.y[i], u = s.u[i], v = s.v[i];
    const bool left = x < h, right = x > L - h, bottom = y < h, top = y > H - h;
    if (left) add_ghost(s, i, GhostKind::kLeft, -x, y, -u, v);
    if (right) add_ghost(s, i, GhostKind::kRight, 2.0 * L - x, y, -u, v);
    if (bottom) add_ghost(s, i, GhostKind::kBottom, x, -y, u, -v);
    if (top) add_ghost(s, i, GhostKind::kTop, x, 2.0 * H - y, u, -v);
    if (!corners) continue;
    if (left && bottom) add_ghost(s, i, GhostKind::kLeftBottom, -x, -y, -u, -v);
    if (right && bottom) add_ghost(s, i, GhostKind::kRightBottom, 2.0 * L - x, -y, -u, -v);
    if (left && top) add_ghost(s, i, GhostKind::kLeftTop, -x, 2.0 * H - y, -u, -v);
    if (right && top) add_ghost(s, i, GhostKind::kRightTop, 2.0 * L - x, 2.0 * H - y, -u, -v);
  }
}

inline int cell_index(double inv_h, double h, int ncx, int ncy, double x, double y) {
  const int cx = std::clamp(static_cast<int>((x + h) * inv_h), 0, ncx - 1);
  const int cy = std::clamp(static_cast<int>((y + h) * inv_h), 0, ncy - 1);
  return cy * ncx + cx;
}

// Cell-linked list by counting sort, then a gather of every field the pair loop reads into cell
// order, so that the loop walks contiguous memory.
void build_cells(const SimParams& p, SimState& s) {
  const int n = p.particles, total = n + s.ghosts, cells = s.ncx * s.ncy;
  const double inv_h = 1.0 / p.h;
  std::fill(s.cell_start.begin(), s.cell_start.end(), 0);
  for (int k = 0; k < total; ++k) {
    const int c = k < n ? cell_index(inv_h, p.h, s.ncx, s.ncy, s.x[k], s.y[k])
                        : cell_index(inv_h, p.h, s.ncx, s.ncy, s.gx[k - n], s.gy[k - n]);
    s.cell_of[k] = c;
    ++s.cell_start[c + 1];
  }
  for (int c = 0; c < cells; ++c) s.cell_start[c + 1] += s.cell_start[c];
  // cell_start[c] is used as a fill cursor, then restored by one shift
  for (int k = 0; k < total; ++k) s.order[s.cell_start[s.cell_of[k]]++] = k;
  for (int c = cells; c > 0; --c) s.cell_start[c] = s.cell_start[c - 1];
  s.cell_start[0] = 0;
  for (int a = 0; a < total; ++a) {
    const int k = s.order[a];
    const int src = k < n ? k : s.ghost_source[k - n];
    s.sx[a] = k < n ? s.x[k] : s.gx[k - n];
    s.sy[a] = k < n ? s.y[k] : s.gy[k - n];
    s.su[a] = k < n ? s.u[k] : s.gu[k - n];
    s.sv[a] = k < n ? s.v[k] : s.gv[k - n];
    s.srho[a] = s.rho[src];
    s.s_fluid[a] = k < n ? 1 : 0;
  }
}

// p / rho^2 in sorted order. Ghosts take the pressure of their source (seed eq. 14) or, with
// hydrostatic_ghosts, that pressure plus rho f . (x_ghost - x_source) for the body force
// f = (-a_g, -g), so that a liquid in hydrostatic equilibrium sees the same pressure gradient
// across the wall as inside it.
void gather_pressure(const SimParams& p, SimState& s, double a_g) {
  const int n = p.particles, total = n + s.ghosts;
  const bool hydrostatic = p.numerics.hydrostatic_ghosts;
  for (int a = 0; a < total; ++a) {
    const int k = s.order[a];
    if (k < n) {
      s.sp_rho2[a] = s.p[k] / (s.rho[k] * s.rho[k]);
      continue;
    }
    const int g = k - n, src = s.ghost_source[g];
    double pg = s.p[src];
    if (hydrostatic)
      pg += s.rho[src] * (-a_g * (s.gx[g] - s.x[src]) - kGravity * (s.gy[g] - s.y[src]));
    s.sp_rho2[a] = pg / (s.rho[src] * s.rho[src]);
  }
}

// The pair interaction of seed eqs. 9, 10 and 12 (spiky kernel, eq. 4), with the optional
// delta-SPH density diffusion of Molteni & Colagrossi (2009) and Monaghan's (1992) artificial
// viscosity. Each pair is visited once and its contributions are added antisymmetrically, so
// momentum is conserved to round-off. Returns the x-force of the ghosts on the fluid (N/m).
template <bool kDiffusion, bool kArtificial>
double pair_loop(const SimParams& p, SimState& s) {
  const double h = p.h, h2 = h * h, eta2 = 0.01 * h2;
  const double three_alpha = 30.0 / (std::numbers::pi * h2 * h2 * h);
  const double mass = p.mass;
  const double visc = 2.0 * p.fluid.viscosity * mass;
  const double diffusion = 2.0 * p.numerics.density_diffusion * h * p.c0 * mass;
  const double artificial = p.numerics.artificial_viscosity * h * p.c0 * mass;
  const double* __restrict sx = s.sx.data();
  const double* __restrict sy = s.sy.data();
  const double* __restrict su = s.su.data();
  const double* __restrict sv = s.sv.data();
  const double* __restrict srho = s.srho.data();
  const double* __restrict sp = s.sp_rho2.data();
  const std::uint8_t* __restrict fluid = s.s_fluid.data();
  double* __restrict ax = s.sax.data();
  double* __restrict ay = s.say.data();
  double* __restrict ar = s.sdrho.data();
  const int* cs = s.cell_start.data();
  const int ncx = s.ncx, ncy = s.ncy;
  double wall_force = 0.0;

  for (int cy = 0; cy < ncy; ++cy) {
    for (int cx = 0; cx < ncx; ++cx) {
      const int c = cy * ncx + cx;
      const int a0 = cs[c], a1 = cs[c + 1];
      if (a0 == a1) continue;
      // half stencil: the rest of this cell, then east, north-west, north, north-east
      int lo[5], hi[5], count = 0;
      auto add_cell = [&](int cell) {
        lo[count] = cs[cell];
        hi[count] = cs[cell + 1];
        count += lo[count] < hi[count];
      };
      if (cx + 1 < ncx) add_cell(c + 1);
      if (cy + 1 < ncy) {
        if (cx > 0) add_cell(c + ncx - 1);
        add_cell(c + ncx);
        if (cx + 1 < ncx) add_cell(c + ncx + 1);
      }
      for (int a = a0; a < a1; ++a) {
        const double xa = sx[a], ya = sy[a], ua = su[a], va = sv[a];
        const double rho_a = srho[a], pa = sp[a];
        const bool fa = fluid[a];
        double acc_x = 0.0, acc_y = 0.0, acc_r = 0.0, wall = 0.0;
        lo[count] = a + 1;
        hi[count] = a1;
        for (int range = 0; range <= count; ++range) {
          for (int b = lo[range]; b < hi[range]; ++b) {
            const bool fb = fluid[b];
            if (!(fa || fb)) continue;
            const double rx = xa - sx[b], ry = ya - sy[b];
            const double r2 = rx * rx + ry * ry;
            if (r2 >= h2 || r2 < 1e-24 * h2) continue;
            const double r = std::sqrt(r2);
            const double q = h - r;
            const double fac = -three_alpha * q * q / r;  // (dW/dr) / r
            const double gx = fac * rx, gy = fac * ry;    // grad_a W_ab
            const double du = ua - su[b], dv = va - sv[b];
            const double rho_b = srho[b];
            // continuity, seed eq. 9
            const double dr = mass * (du * gx + dv * gy);
            double dra = dr, drb = dr;
            if constexpr (kDiffusion) {
              const double d = diffusion * (rho_b - rho_a) * (-fac * r2) / (r2 + eta2);
              dra += d / rho_b;
              drb -= d / rho_a;
            }
            // pressure, seed eq. 10, and Morris viscosity, seed eq. 12
            double pp = mass * (pa + sp[b]);
            if constexpr (kArtificial) {
              // Pi_ab = -alpha h c0 (u_ab . r_ab) / (rho_ab (r^2 + eta^2)) for approaching pairs
              const double ur = du * rx + dv * ry;
              if (ur < 0.0) pp -= artificial * ur / (0.5 * (rho_a + rho_b) * (r2 + eta2));
            }
            const double vis = visc / (rho_a * rho_b) * fac * r2 / (r2 + eta2);
            const double fx = -pp * gx + vis * du, fy = -pp * gy + vis * dv;
            acc_x += fx;
            acc_y += fy;
            acc_r += dra;
            ax[b] -= fx;
            ay[b] -= fy;
            ar[b] += drb;
            // the walls' share: ghost-on-fluid x-forces, per metre of breadth
            if (!fb) wall += fx;
            if (!fa) wall -= fx;
          }
        }
        ax[a] += acc_x;
        ay[a] += acc_y;
        ar[a] += acc_r;
        wall_force += mass * wall;
      }
    }
  }
  return wall_force;
}

// Adams-Bashforth coefficients of order 1..4 (seed eqs. 16-17 for order 4), newest first.
constexpr double kAB[4][4] = {
    {1.0, 0.0, 0.0, 0.0},
    {1.5, -0.5, 0.0, 0.0},
    {23.0 / 12.0, -16.0 / 12.0, 5.0 / 12.0, 0.0},
    {55.0 / 24.0, -59.0 / 24.0, 37.0 / 24.0, -9.0 / 24.0},
};

std::string describe(const char* what, double t, int i, const SimState& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s at t = %.5f s (particle %d at x = %.5g m, y = %.5g m)", what,
                t, i, s.x[i], s.y[i]);
  return buf;
}

}  // namespace

double tait_pressure(const SimParams& p, double rho) {
  const double r = rho / p.fluid.density;
  if (p.numerics.gamma == 7.0) {
    const double r2 = r * r, r4 = r2 * r2;
    return p.b_tait * (r4 * r2 * r - 1.0);
  }
  return p.b_tait * (std::pow(r, p.numerics.gamma) - 1.0);
}

SimState make_initial_state(const SimParams& p) {
  SimState s;
  const int n = p.particles;
  for (auto* f : {&s.x, &s.y, &s.u, &s.v, &s.rho, &s.p}) f->assign(n, 0.0);
  for (int k = 0; k < 4; ++k) {
    s.du[k].assign(n, 0.0);
    s.dv[k].assign(n, 0.0);
    s.drho[k].assign(n, 0.0);
  }
  const int gcap = ghost_capacity(p);
  s.ghost_source.assign(gcap, 0);
  s.ghost_kind.assign(gcap, GhostKind::kLeft);
  for (auto* f : {&s.gx, &s.gy, &s.gu, &s.gv}) f->assign(gcap, 0.0);
  s.ncx = static_cast<int>(std::ceil((p.tank.length + 2.0 * p.h) / p.h)) + 1;
  s.ncy = static_cast<int>(std::ceil((p.tank.height + 2.0 * p.h) / p.h)) + 1;
  s.cell_start.assign(static_cast<std::size_t>(s.ncx) * s.ncy + 1, 0);
  const int total = n + gcap;
  s.cell_of.assign(total, 0);
  s.order.assign(total, 0);
  for (auto* f : {&s.sx, &s.sy, &s.su, &s.sv, &s.srho, &s.sp_rho2, &s.sax, &s.say, &s.sdrho})
    f->assign(total, 0.0);
  s.s_fluid.assign(total, 0);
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
  return s;
}

void refresh_neighbours(const SimParams& p, SimState& s) {
  build_ghosts(p, s);
  build_cells(p, s);
}

void compute_rates(const SimParams& p, SimState& s, double a_g) {
  const int n = p.particles, total = n + s.ghosts;
  std::fill_n(s.sax.begin(), total, 0.0);
  std::fill_n(s.say.begin(), total, 0.0);
  std::fill_n(s.sdrho.begin(), total, 0.0);
  gather_pressure(p, s, a_g);
  const bool diffusion = p.numerics.density_diffusion > 0.0;
  const bool artificial = p.numerics.artificial_viscosity > 0.0;
  if (diffusion && artificial) s.wall_force = pair_loop<true, true>(p, s);
  else if (diffusion) s.wall_force = pair_loop<true, false>(p, s);
  else if (artificial) s.wall_force = pair_loop<false, true>(p, s);
  else s.wall_force = pair_loop<false, false>(p, s);
  // body force per unit mass in the tank frame: inertial -a_g along x, gravity along -y
  std::vector<double>& du = s.du[s.head];
  std::vector<double>& dv = s.dv[s.head];
  std::vector<double>& drho = s.drho[s.head];
  for (int a = 0; a < total; ++a) {
    const int k = s.order[a];
    if (k >= n) continue;
    du[k] = s.sax[a] - a_g;
    dv[k] = s.say[a] - kGravity;
    drho[k] = s.sdrho[a];
  }
}

StepStatus step(const SimParams& p, SimState& s, double a_g) {
  // neighbours and ghosts of the current positions
  refresh_neighbours(p, s);
  // rates F (acceleration) and G (density rate) at step k
  s.head = (s.head + 1) & 3;
  compute_rates(p, s, a_g);
  s.history = std::min(s.history + 1, 4);

  // integrate: AB4 for velocity and density (seed eqs. 16-17; lower order while the history
  // fills), bounce-back (eq. 15) on the new velocity, Crank-Nicolson for position (eq. 18)
  const double* c = kAB[s.history - 1];
  const double* du[4];
  const double* dv[4];
  const double* dr[4];
  for (int k = 0; k < 4; ++k) {
    const int slot = (s.head - k + 4) & 3;
    du[k] = s.du[slot].data();
    dv[k] = s.dv[slot].data();
    dr[k] = s.drho[slot].data();
  }
  const double dt = p.dt, L = p.tank.length, H = p.tank.height, br = p.bounce_range;
  const double e = p.numerics.restitution, rho0 = p.fluid.density;
  const double t_new = s.time + dt;
  double max_dev = 0.0;
  int worst = -1, bad = -1, outside = -1;
  for (int i = 0; i < p.particles; ++i) {
    double au = 0.0, av = 0.0, ar = 0.0;
    for (int k = 0; k < s.history; ++k) {
      au += c[k] * du[k][i];
      av += c[k] * dv[k][i];
      ar += c[k] * dr[k][i];
    }
    double un = s.u[i] + dt * au, vn = s.v[i] + dt * av;
    const double rn = s.rho[i] + dt * ar;
    const double x = s.x[i], y = s.y[i];
    bool bounce = false;
    if (x < br && un < 0.0) { un = -e * un; bounce = true; }
    if (x > L - br && un > 0.0) { un = -e * un; bounce = true; }
    if (y < br && vn < 0.0) { vn = -e * vn; bounce = true; }
    if (y > H - br && vn > 0.0) { vn = -e * vn; bounce = true; }
    if (bounce) {
      ++s.bounce_events;
      s.bounced[i] = 1;
    }
    const double xn = x + 0.5 * dt * (un + s.u[i]);
    const double yn = y + 0.5 * dt * (vn + s.v[i]);
    s.u[i] = un;
    s.v[i] = vn;
    s.x[i] = xn;
    s.y[i] = yn;
    s.rho[i] = rn;
    s.p[i] = tait_pressure(p, rn);
    // divergence checks; the comparisons are false for NaN, so a non-finite value is caught
    const double dev = std::abs(rn / rho0 - 1.0);
    if (!(dev <= max_dev)) {
      if (!std::isfinite(dev)) bad = i;
      else { max_dev = dev; worst = i; }
    }
    if (!(std::isfinite(xn) && std::isfinite(yn) && std::isfinite(un) && std::isfinite(vn)))
      bad = i;
    else if (!(xn >= 0.0 && xn <= L && yn >= 0.0 && yn <= H) && outside < 0)
      outside = i;
  }
  s.time = t_new;
  ++s.step;
  s.max_density_deviation = std::max(s.max_density_deviation, max_dev);

  StepStatus status;
  if (bad >= 0) {
    status.ok = false;
    status.reason = describe("non-finite position, velocity or density", t_new, bad, s);
  } else if (outside >= 0) {
    status.ok = false;
    status.reason = describe("particle left the tank", t_new, outside, s);
  } else if (max_dev > p.numerics.max_density_deviation) {
    char what[128];
    std::snprintf(what, sizeof what, "density deviation %.3g exceeds the limit %.3g", max_dev,
                  p.numerics.max_density_deviation);
    status.ok = false;
    status.reason = describe(what, t_new, worst, s);
  }
  return status;
}

double kinetic_energy(const SimParams& p, const SimState& s) {
  double sum = 0.0;
  for (int i = 0; i < p.particles; ++i) sum += s.u[i] * s.u[i] + s.v[i] * s.v[i];
  return 0.5 * p.mass * sum;
}

}  // namespace slosh::core
