#include "slosh/core/sph.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <chrono>
#include <numbers>
#include <thread>

#include "slosh/core/accelerogram.hpp"

namespace slosh::core {
namespace {

// Verlet skin as a fraction of h: 0.1 h keeps the list 21% larger than the interaction area and
// lets a particle move 0.05 h between rebuilds.
constexpr double kSkinFraction = 0.1;

// Largest number of ghosts one fluid particle can have: two walls and their corner when the tank
// is at least 2(h + skin) long and high, otherwise all four walls and four corners.
int ghost_capacity(const SimParams& p, double band) {
  const bool roomy = p.tank.length >= 2.0 * band && p.tank.height >= 2.0 * band;
  return (roomy ? 3 : 8) * p.particles;
}

// Mirrored ghosts of the particles within `band` (h plus the skin) of each wall (seed eq. 14):
// same density and pressure, normal velocity reversed, tangential velocity kept (free slip).
// Corner ghosts are point mirrors with both components reversed, so that a particle in a corner
// sees a full kernel support.
void build_ghosts(const SimParams& p, SimState& s, double band) {
  const double L = p.tank.length, H = p.tank.height;
  const bool corners = p.numerics.corner_ghosts;
  s.ghosts = 0;
  auto add = [&s](int source, double sx, double ox, double sy, double oy) {
    const int g = s.ghosts++;
    assert(g < static_cast<int>(s.ghost_source.size()));
    s.ghost_source[g] = source;
    s.ghost_sign_x[g] = sx;
    s.ghost_offset_x[g] = ox;
    s.ghost_sign_y[g] = sy;
    s.ghost_offset_y[g] = oy;
  };
  for (int i = 0; i < p.particles; ++i) {
    const double x = s.x[i], y = s.y[i];
    const bool left = x < band, right = x > L - band, bottom = y < band, top = y > H - band;
    // (sign_x, offset_x, sign_y, offset_y) of the mirror across each wall, then each corner
    if (left) add(i, -1.0, 0.0, 1.0, 0.0);
    if (right) add(i, -1.0, 2.0 * L, 1.0, 0.0);
    if (bottom) add(i, 1.0, 0.0, -1.0, 0.0);
    if (top) add(i, 1.0, 0.0, -1.0, 2.0 * H);
    if (!corners) continue;
    if (left && bottom) add(i, -1.0, 0.0, -1.0, 0.0);
    if (right && bottom) add(i, -1.0, 2.0 * L, -1.0, 0.0);
    if (left && top) add(i, -1.0, 0.0, -1.0, 2.0 * H);
    if (right && top) add(i, -1.0, 2.0 * L, -1.0, 2.0 * H);
  }
}

// Copies positions, velocities and densities of fluid and ghosts into cell order.
void gather(const SimParams& p, SimState& s) {
  const int n = p.particles, total = n + s.ghosts;
  for (int a = 0; a < total; ++a) {
    const int k = s.order[a];
    if (k < n) {
      s.sx[a] = s.x[k];
      s.sy[a] = s.y[k];
      s.su[a] = s.u[k];
      s.sv[a] = s.v[k];
      s.srho[a] = s.rho[k];
      s.sinv_rho[a] = 1.0 / s.rho[k];
    } else {
      const int g = k - n, src = s.ghost_source[g];
      const double mx = s.ghost_sign_x[g], my = s.ghost_sign_y[g];
      s.sx[a] = s.ghost_offset_x[g] + mx * s.x[src];
      s.sy[a] = s.ghost_offset_y[g] + my * s.y[src];
      s.su[a] = mx * s.u[src];
      s.sv[a] = my * s.v[src];
      s.srho[a] = s.rho[src];
      s.sinv_rho[a] = 1.0 / s.rho[src];
    }
  }
}

// Ghosts, cell-linked list (counting sort, cell edge h + skin), the gather into cell order, and
// the half neighbour list of pairs closer than h + skin with at least one fluid particle.
void rebuild(const SimParams& p, SimState& s) {
  const double reach = p.h + s.skin;
  build_ghosts(p, s, reach);
  const int n = p.particles, total = n + s.ghosts, cells = s.ncx * s.ncy;
  const double inv = 1.0 / s.cell_size;
  auto cell_index = [&](double x, double y) {
    const int cx = std::clamp(static_cast<int>((x + s.cell_size) * inv), 0, s.ncx - 1);
    const int cy = std::clamp(static_cast<int>((y + s.cell_size) * inv), 0, s.ncy - 1);
    return cy * s.ncx + cx;
  };
  std::fill(s.cell_start.begin(), s.cell_start.end(), 0);
  for (int k = 0; k < total; ++k) {
    double x, y;
    if (k < n) {
      x = s.x[k];
      y = s.y[k];
    } else {
      const int g = k - n, src = s.ghost_source[g];
      x = s.ghost_offset_x[g] + s.ghost_sign_x[g] * s.x[src];
      y = s.ghost_offset_y[g] + s.ghost_sign_y[g] * s.y[src];
    }
    const int c = cell_index(x, y);
    s.cell_of[k] = c;
    ++s.cell_start[c + 1];
  }
  for (int c = 0; c < cells; ++c) s.cell_start[c + 1] += s.cell_start[c];
  // cell_start[c] serves as a fill cursor, then is restored by one shift
  for (int k = 0; k < total; ++k) s.order[s.cell_start[s.cell_of[k]]++] = k;
  for (int c = cells; c > 0; --c) s.cell_start[c] = s.cell_start[c - 1];
  s.cell_start[0] = 0;
  for (int a = 0; a < total; ++a) s.s_fluid[a] = s.order[a] < n ? 1 : 0;
  gather(p, s);

  // half list: the rest of a's cell, then east, north-west, north, north-east
  const double reach2 = reach * reach;
  const int* cs = s.cell_start.data();
  int count = 0;
  for (int cy = 0; cy < s.ncy; ++cy) {
    for (int cx = 0; cx < s.ncx; ++cx) {
      const int c = cy * s.ncx + cx;
      int lo[5], hi[5], ranges = 0;
      auto add_cell = [&](int cell) {
        lo[ranges] = cs[cell];
        hi[ranges] = cs[cell + 1];
        ranges += lo[ranges] < hi[ranges];
      };
      if (cx + 1 < s.ncx) add_cell(c + 1);
      if (cy + 1 < s.ncy) {
        if (cx > 0) add_cell(c + s.ncx - 1);
        add_cell(c + s.ncx);
        if (cx + 1 < s.ncx) add_cell(c + s.ncx + 1);
      }
      for (int a = cs[c]; a < cs[c + 1]; ++a) {
        s.neighbour_start[a] = count;
        lo[ranges] = a + 1;
        hi[ranges] = cs[c + 1];
        for (int r = 0; r <= ranges; ++r) {
          for (int b = lo[r]; b < hi[r]; ++b) {
            if (!(s.s_fluid[a] | s.s_fluid[b])) continue;
            const double rx = s.sx[a] - s.sx[b], ry = s.sy[a] - s.sy[b];
            if (rx * rx + ry * ry >= reach2) continue;
            // the list outgrows its reserve only under extreme clustering; it then doubles
            if (count == static_cast<int>(s.neighbours.size())) {
              s.neighbours.resize(2 * count + 64);
              s.pair_fac.resize(s.neighbours.size());
              s.pair_w.resize(s.neighbours.size());
            }
            s.neighbours[count++] = b;
          }
        }
      }
    }
  }
  s.neighbour_start[total] = count;
  // chunk boundaries at equal shares of the list entries
  s.chunk_start[0] = 0;
  for (int c = 1; c < SimState::kChunks; ++c) {
    const int target = static_cast<int>(static_cast<std::int64_t>(count) * c / SimState::kChunks);
    s.chunk_start[c] = static_cast<int>(
        std::lower_bound(s.neighbour_start.begin(), s.neighbour_start.begin() + total, target) -
        s.neighbour_start.begin());
  }
  s.chunk_start[SimState::kChunks] = total;
  for (int i = 0; i < n; ++i) {
    s.x_build[i] = s.x[i];
    s.y_build[i] = s.y[i];
  }
  s.max_displacement2 = 0.0;
  s.rebuild_needed = false;
  s.pair_cache_valid = false;
  ++s.rebuilds;
}

// Rebuilds the neighbour list when a particle has moved half the skin since the last rebuild,
// else refreshes the gathered state of the fixed list.
void update_neighbours(const SimParams& p, SimState& s) {
  if (s.rebuild_needed || 4.0 * s.max_displacement2 > s.skin * s.skin) rebuild(p, s);
  else gather(p, s);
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
      pg += s.rho[src] * (-a_g * (s.sx[a] - s.x[src]) - kGravity * (s.sy[a] - s.y[src]));
    s.sp_rho2[a] = pg / (s.rho[src] * s.rho[src]);
  }
}

// What one pass of the pair loop computes. kFused is the whole pair interaction at once (AB4).
// The symplectic integrator splits it: kGradient evaluates the kernel gradients of the list,
// keeps them per list entry and adds the density rate; kContinuity adds the density rate from
// the kept gradients (for new velocities at the same positions); kForce adds the accelerations
// and the wall force from the kept gradients (for new densities at the same positions).
enum class Pass { kFused, kGradient, kContinuity, kForce };

// The pair interaction of seed eqs. 9, 10 and 12 (spiky kernel, eq. 4, or Wendland C2), with
// the optional delta-SPH density diffusion of Molteni & Colagrossi (2009) and Monaghan's (1992)
// artificial viscosity, over the neighbour list. Each pair is visited once and its contributions
// are added antisymmetrically, so momentum is conserved to round-off. Returns the x-force of the
// ghosts on the fluid (N per m of breadth; 0 for passes without forces).
template <KernelType kKernel, bool kDiffusion, bool kArtificial, Pass kPass>
double pair_loop(const SimParams& p, SimState& s, int chunk) {
  constexpr bool kDensity = kPass != Pass::kForce;
  constexpr bool kMomentum = kPass == Pass::kFused || kPass == Pass::kForce;
  constexpr bool kKept = kPass == Pass::kContinuity || kPass == Pass::kForce;
  const double h = p.h, h2 = h * h, eta2 = 0.01 * h2;
  // (dW/dr)/r = -3 alpha (h - r)^2 / r for the spiky kernel (alpha = 10/(pi h^5)) and
  // -140/(pi h^4) (1 - r/h)^3 for Wendland C2 (see kernel.hpp)
  const double three_alpha = 30.0 / (std::numbers::pi * h2 * h2 * h);
  const double wendland = 140.0 / (std::numbers::pi * h2 * h2);
  const double mass = p.mass;
  const double visc = 2.0 * p.fluid.viscosity * mass;
  const double diffusion = 2.0 * p.numerics.density_diffusion * h * p.c0 * mass;
  const double artificial = p.numerics.artificial_viscosity * h * p.c0 * mass;
  const double* __restrict sx = s.sx.data();
  const double* __restrict sy = s.sy.data();
  const double* __restrict su = s.su.data();
  const double* __restrict sv = s.sv.data();
  const double* __restrict srho = s.srho.data();
  const double* __restrict sinv = s.sinv_rho.data();
  const double* __restrict sp = s.sp_rho2.data();
  const std::uint8_t* __restrict fluid = s.s_fluid.data();
  const int* __restrict start = s.neighbour_start.data();
  const int* __restrict nb = s.neighbours.data();
  double* __restrict kept_fac = s.pair_fac.data();  // (dW/dr)/r per list entry, 0 beyond h
  double* __restrict kept_w = s.pair_w.data();      // (dW/dr) r / (r^2 + eta^2) per entry
  double* __restrict ax = s.sax[chunk].data();
  double* __restrict ay = s.say[chunk].data();
  double* __restrict ar = s.sdrho[chunk].data();
  const int total = p.particles + s.ghosts;
  if constexpr (kMomentum) {
    std::fill_n(ax, total, 0.0);
    std::fill_n(ay, total, 0.0);
  }
  if constexpr (kDensity) std::fill_n(ar, total, 0.0);
  double wall_force = 0.0;

  for (int a = s.chunk_start[chunk]; a < s.chunk_start[chunk + 1]; ++a) {
    const int k0 = start[a], k1 = start[a + 1];
    if (k0 == k1) continue;
    const double xa = sx[a], ya = sy[a], ua = su[a], va = sv[a];
    const double rho_a = srho[a], inv_a = sinv[a], pa = sp[a];
    const bool fa = fluid[a];
    double acc_x = 0.0, acc_y = 0.0, acc_r = 0.0, wall = 0.0;
    for (int k = k0; k < k1; ++k) {
      const int b = nb[k];
      const double rx = xa - sx[b], ry = ya - sy[b];
      double fac;  // (dW/dr) / r
      double w;    // (dW/dr) r / (r^2 + eta^2) = fac r^2 / (r^2 + eta^2)
      double inv_e = 0.0;  // 1 / (r^2 + eta^2)
      double r2 = 0.0;
      if constexpr (kKept) {
        fac = kept_fac[k];
        if (fac == 0.0) continue;
        w = kept_w[k];
        if constexpr (kArtificial && kMomentum) inv_e = 1.0 / (rx * rx + ry * ry + eta2);
      } else {
        r2 = rx * rx + ry * ry;
        if (r2 >= h2 || r2 < 1e-24 * h2) {
          if constexpr (kPass == Pass::kGradient) kept_fac[k] = 0.0;
          continue;
        }
        // one division gives both 1/r and 1/(r^2 + eta^2)
        const double r = std::sqrt(r2), e = r2 + eta2;
        const double inv = 1.0 / (r * e), inv_r = inv * e;
        inv_e = inv * r;
        if constexpr (kKernel == KernelType::kSpiky) {
          const double q = h - r;
          fac = -three_alpha * q * q * inv_r;
        } else {
          const double q = 1.0 - r / h;
          fac = -wendland * q * q * q;
        }
        w = fac * r2 * inv_e;
        if constexpr (kPass == Pass::kGradient) {
          kept_fac[k] = fac;
          kept_w[k] = w;
        }
      }
      const double gx = fac * rx, gy = fac * ry;    // grad_a W_ab
      const double du = ua - su[b], dv = va - sv[b];
      const double rho_b = srho[b], inv_b = sinv[b];
      if constexpr (kDensity) {
        // continuity, seed eq. 9
        const double dr = mass * (du * gx + dv * gy);
        double dra = dr, drb = dr;
        if constexpr (kDiffusion) {
          // (kFused keeps the association of its first form, so that AB4 runs are unchanged)
          const double d = kPass == Pass::kFused ? diffusion * (rho_b - rho_a) * (-fac * r2) * inv_e
                                                 : diffusion * (rho_b - rho_a) * (-w);
          dra += d * inv_b;
          drb -= d * inv_a;
        }
        acc_r += dra;
        ar[b] += drb;
      }
      if constexpr (kMomentum) {
        // pressure, seed eq. 10, and Morris viscosity, seed eq. 12
        double pp = mass * (pa + sp[b]);
        if constexpr (kArtificial) {
          // Pi_ab = -alpha h c0 (u_ab . r_ab) / (rho_ab (r^2 + eta^2)) for approaching pairs
          const double ur = du * rx + dv * ry;
          if (ur < 0.0) pp -= artificial * ur * inv_e / (0.5 * (rho_a + rho_b));
        }
        const double vis = kPass == Pass::kFused ? visc * inv_a * inv_b * fac * r2 * inv_e
                                                 : visc * inv_a * inv_b * w;
        const double fx = -pp * gx + vis * du, fy = -pp * gy + vis * dv;
        acc_x += fx;
        acc_y += fy;
        ax[b] -= fx;
        ay[b] -= fy;
        // the walls' share: ghost-on-fluid x-forces
        if (!fluid[b]) wall += fx;
        if (!fa) wall -= fx;
      }
    }
    if constexpr (kMomentum) {
      ax[a] += acc_x;
      ay[a] += acc_y;
      wall_force += mass * wall;
    }
    if constexpr (kDensity) ar[a] += acc_r;
  }
  return wall_force;
}

// The pair loop instantiated for the options that are switched on.
template <KernelType kKernel, Pass kPass>
double pair_loop_for(const SimParams& p, SimState& s, int chunk) {
  const bool diffusion = p.numerics.density_diffusion > 0.0;
  const bool artificial = p.numerics.artificial_viscosity > 0.0;
  if (diffusion && artificial) return pair_loop<kKernel, true, true, kPass>(p, s, chunk);
  if (diffusion) return pair_loop<kKernel, true, false, kPass>(p, s, chunk);
  if (artificial) return pair_loop<kKernel, false, true, kPass>(p, s, chunk);
  return pair_loop<kKernel, false, false, kPass>(p, s, chunk);
}

template <Pass kPass>
double pair_chunk(const SimParams& p, SimState& s, int chunk) {
  return p.numerics.kernel == KernelType::kWendlandC2
             ? pair_loop_for<KernelType::kWendlandC2, kPass>(p, s, chunk)
             : pair_loop_for<KernelType::kSpiky, kPass>(p, s, chunk);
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

// What the update loop of a step found: the largest density deviation and its particle, a
// particle with a non-finite value, and one outside the tank (-1: none).
struct StepCheck {
  double max_dev = 0.0;
  int worst = -1, bad = -1, outside = -1;
};

// Bounce-back (seed eq. 15): within br of a wall of the L x H tank, a velocity component toward
// it is reversed and scaled by the restitution e. Returns whether any component was. The
// constants come as values, hoisted out of the particle loop by the caller.
inline bool bounce_back(double br, double e, double L, double H, double x, double y, double& u,
                        double& v) {
  bool bounce = false;
  if (x < br && u < 0.0) { u = -e * u; bounce = true; }
  if (x > L - br && u > 0.0) { u = -e * u; bounce = true; }
  if (y < br && v < 0.0) { v = -e * v; bounce = true; }
  if (y > H - br && v > 0.0) { v = -e * v; bounce = true; }
  return bounce;
}

// Records the step's density deviation and turns its check into a status.
StepStatus finish_step(const SimParams& p, SimState& s, const StepCheck& c) {
  s.max_density_deviation = std::max(s.max_density_deviation, c.max_dev);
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

}  // namespace

// A helper thread that runs one task at a time for compute_rates(): start() hands it a task,
// wait() returns once it is done. A step takes tens of microseconds, less than a sleep and
// wake-up, so both sides spin, yielding the core after a while and sleeping once idle long
// (between output samples, or after the run).
class PairWorker {
 public:
  PairWorker() : thread_([this] { loop(); }) {}
  ~PairWorker() {
    stop_.store(true, std::memory_order_release);
    epoch_.fetch_add(1, std::memory_order_release);
    thread_.join();
  }
  PairWorker(const PairWorker&) = delete;
  PairWorker& operator=(const PairWorker&) = delete;

  // Runs fn(context) on the helper thread; no allocation.
  void start(void (*fn)(void*), void* context) {
    fn_ = fn;
    context_ = context;
    epoch_.fetch_add(1, std::memory_order_release);
  }
  void wait() const {
    const unsigned target = epoch_.load(std::memory_order_relaxed);
    for (unsigned spin = 0; done_.load(std::memory_order_acquire) != target; ++spin) pause(spin);
  }

 private:
  static void pause(unsigned spin) {
    if (spin > (1u << 20)) std::this_thread::sleep_for(std::chrono::microseconds(50));
    else if (spin > 2000) std::this_thread::yield();
  }
  void loop() {
    unsigned seen = 0;
    for (;;) {
      for (unsigned spin = 0; epoch_.load(std::memory_order_acquire) == seen; ++spin) pause(spin);
      seen = epoch_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_acquire)) return;
      fn_(context_);
      done_.store(seen, std::memory_order_release);
    }
  }

  void (*fn_)(void*) = nullptr;
  void* context_ = nullptr;
  std::atomic<unsigned> epoch_{0};
  std::atomic<unsigned> done_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: starts after the members it reads are initialised
};

void set_threads(SimState& s, int threads) {
  if (threads >= 2 && !s.worker) s.worker = std::make_shared<PairWorker>();
  if (threads < 2) s.worker.reset();
}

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
  for (auto* f : {&s.x, &s.y, &s.u, &s.v, &s.rho, &s.p, &s.x_build, &s.y_build}) f->assign(n, 0.0);
  for (int k = 0; k < 4; ++k) {
    s.du[k].assign(n, 0.0);
    s.dv[k].assign(n, 0.0);
    s.drho[k].assign(n, 0.0);
  }
  s.skin = kSkinFraction * p.h;
  s.cell_size = p.h + s.skin;
  const int gcap = ghost_capacity(p, s.cell_size);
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
  // reserve: a lattice has about pi (1.1 beta)^2 / 2 = 7.6 half-list neighbours per particle at
  // beta = 2; 4x that margin covers any weakly compressible state
  const double per_particle = 2.0 * std::numbers::pi * std::pow(s.cell_size, 2) / (p.dx * p.dy);
  s.neighbours.assign(static_cast<std::size_t>(per_particle * total) + 64, 0);
  if (p.numerics.integrator == Integrator::kSymplectic) {
    s.pair_fac.assign(s.neighbours.size(), 0.0);
    s.pair_w.assign(s.neighbours.size(), 0.0);
  }
  for (auto* f : {&s.sx, &s.sy, &s.su, &s.sv, &s.srho, &s.sinv_rho, &s.sp_rho2}) f->assign(total, 0.0);
  for (int c = 0; c < SimState::kChunks; ++c) {
    s.sax[c].assign(total, 0.0);
    s.say[c].assign(total, 0.0);
    s.sdrho[c].assign(total, 0.0);
  }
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

void refresh_neighbours(const SimParams& p, SimState& s) { rebuild(p, s); }

namespace {

// Runs one pass of the pair loop over both chunks (chunk 1 on the helper thread when there is
// one) and scatters its sums from sorted into fluid order: the accelerations, with the body
// force per unit mass in the tank frame (inertial -a_g along x, gravity along -y), into
// du_out/dv_out and the wall force into state.wall_force when the pass has forces, the density
// rate into drho_out when it has one.
template <Pass kPass>
void run_pass(const SimParams& p, SimState& s, double a_g, double* du_out, double* dv_out,
              double* drho_out) {
  static_assert(SimState::kChunks == 2);
  const int n = p.particles, total = n + s.ghosts;
  constexpr bool kDensity = kPass != Pass::kForce;
  constexpr bool kMomentum = kPass == Pass::kFused || kPass == Pass::kForce;
  if constexpr (kMomentum) gather_pressure(p, s, a_g);
  struct Chunk1 {
    const SimParams& p;
    SimState& s;
    double wall = 0.0;
  } chunk1{p, s};
  auto run_chunk1 = [](void* c) {
    auto* job = static_cast<Chunk1*>(c);
    job->wall = pair_chunk<kPass>(job->p, job->s, 1);
  };
  if (s.worker) s.worker->start(run_chunk1, &chunk1);
  const double wall0 = pair_chunk<kPass>(p, s, 0);
  if (s.worker) s.worker->wait();
  else run_chunk1(&chunk1);
  if constexpr (kPass == Pass::kGradient) s.pair_cache_valid = true;
  const double* ax0 = s.sax[0].data();
  const double* ax1 = s.sax[1].data();
  const double* ay0 = s.say[0].data();
  const double* ay1 = s.say[1].data();
  const double* ar0 = s.sdrho[0].data();
  const double* ar1 = s.sdrho[1].data();
  if constexpr (kMomentum) s.wall_force = wall0 + chunk1.wall;
  for (int a = 0; a < total; ++a) {
    const int k = s.order[a];
    if (k >= n) continue;
    if constexpr (kMomentum) {
      du_out[k] = (ax0[a] + ax1[a]) - a_g;
      dv_out[k] = (ay0[a] + ay1[a]) - kGravity;
    }
    if constexpr (kDensity) drho_out[k] = ar0[a] + ar1[a];
  }
}

}  // namespace

void compute_rates(const SimParams& p, SimState& s, double a_g) {
  run_pass<Pass::kFused>(p, s, a_g, s.du[s.head].data(), s.dv[s.head].data(),
                         s.drho[s.head].data());
}

StepStatus step(const SimParams& p, SimState& s, double a_g) {
  if (p.numerics.integrator == Integrator::kSymplectic) return step_symplectic(p, s, p.dt, a_g, a_g);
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
  double max_dev = 0.0, disp2 = s.max_displacement2, speed2 = 0.0;
  int worst = -1, bad = -1, outside = -1;
  for (int i = 0; i < p.particles; ++i) {
    double un = u[i] + c0 * du[0][i] + c1 * du[1][i] + c2 * du[2][i] + c3 * du[3][i];
    double vn = v[i] + c0 * dv[0][i] + c1 * dv[1][i] + c2 * dv[2][i] + c3 * dv[3][i];
    const double rn = rho[i] + c0 * dr[0][i] + c1 * dr[1][i] + c2 * dr[2][i] + c3 * dr[3][i];
    const double xi = x[i], yi = y[i];
    if (bounce_back(br, e, L, H, xi, yi, un, vn)) {
      ++s.bounce_events;
      s.bounced[i] = 1;
    }
    const double xn = xi + 0.5 * dt * (un + u[i]);
    const double yn = yi + 0.5 * dt * (vn + v[i]);
    u[i] = un;
    v[i] = vn;
    x[i] = xn;
    y[i] = yn;
    rho[i] = rn;
    speed2 = std::max(speed2, un * un + vn * vn);
    pres[i] = tait_pressure(p, rn);
    const double mx = xn - xb[i], my = yn - yb[i];
    disp2 = std::max(disp2, mx * mx + my * my);
    // divergence checks: a non-finite value makes the sum non-finite
    const double dev = std::abs(rn * inv_rho0 - 1.0);
    if (dev > max_dev) {
      max_dev = dev;
      worst = i;
    }
    if (!std::isfinite(xn + yn + un + vn + rn)) bad = i;
    else if (!(xn >= 0.0 && xn <= L && yn >= 0.0 && yn <= H) && outside < 0) outside = i;
  }
  s.max_displacement2 = disp2;
  s.max_speed = std::sqrt(speed2);
  s.time = t_new;
  ++s.step;
  return finish_step(p, s, {max_dev, worst, bad, outside});
}

StepStatus step_symplectic(const SimParams& p, SimState& s, double dt, double a_g_start,
                           double a_g_end) {
  const int n = p.particles;
  double* __restrict x = s.x.data();
  double* __restrict y = s.y.data();
  double* __restrict u = s.u.data();
  double* __restrict v = s.v.data();
  double* __restrict rho = s.rho.data();
  double* __restrict pres = s.p.data();
  double* __restrict fu = s.du[0].data();  // acceleration of the current state
  double* __restrict fv = s.dv[0].data();
  double* __restrict g0 = s.drho[0].data();  // density rates at x_n and at x_n+1
  double* __restrict g1 = s.drho[1].data();
  if (s.history == 0) {  // no rates of the current state yet: the first step, or after settling
    update_neighbours(p, s);
    run_pass<Pass::kGradient>(p, s, a_g_start, nullptr, nullptr, g0);
    run_pass<Pass::kForce>(p, s, a_g_start, fu, fv, nullptr);
    s.head = 0;
    s.history = 1;
  } else if (!s.pair_cache_valid) {  // the lists were rebuilt since the last step
    run_pass<Pass::kGradient>(p, s, a_g_start, nullptr, nullptr, g0);
  }
  const double L = p.tank.length, H = p.tank.height, br = p.bounce_range;
  const double e = p.numerics.restitution, inv_rho0 = 1.0 / p.fluid.density, half = 0.5 * dt;
  const double* __restrict xb = s.x_build.data();
  const double* __restrict yb = s.y_build.data();

  // half kick; bounce-back (seed eq. 15) on the half-step velocity
  for (int i = 0; i < n; ++i) {
    double un = u[i] + half * fu[i], vn = v[i] + half * fv[i];
    const double xi = x[i], yi = y[i];
    if (bounce_back(br, e, L, H, xi, yi, un, vn)) {
      ++s.bounce_events;
      s.bounced[i] = 1;
    }
    u[i] = un;
    v[i] = vn;
  }
  // density rate of the half-step velocity at x_n, from the kept gradients
  gather(p, s);
  run_pass<Pass::kContinuity>(p, s, a_g_start, nullptr, nullptr, g0);
  // drift
  double disp2 = s.max_displacement2;
  for (int i = 0; i < n; ++i) {
    x[i] += dt * u[i];
    y[i] += dt * v[i];
    const double mx = x[i] - xb[i], my = y[i] - yb[i];
    disp2 = std::max(disp2, mx * mx + my * my);
  }
  s.max_displacement2 = disp2;
  // density rate of the half-step velocity at x_n+1 (and the gradients there), then the density
  // by the trapezoidal rule over the drift: rho_n+1 = rho_n + dt/2 (G(x_n) + G(x_n+1)). With the
  // density as a function of the positions, as continuity makes it, this is the drift of a
  // Stormer-Verlet step, not an explicit Runge-Kutta stage, which matters: the latter is
  // unstable for the undamped acoustic modes (its amplification exceeds 1 on the imaginary axis).
  update_neighbours(p, s);
  run_pass<Pass::kGradient>(p, s, a_g_end, nullptr, nullptr, g1);
  for (int i = 0; i < n; ++i) {
    rho[i] += half * (g0[i] + g1[i]);
    pres[i] = tait_pressure(p, rho[i]);
  }
  // accelerations at x_n+1 with the new density (viscosity from the half-step velocity)
  gather(p, s);
  run_pass<Pass::kForce>(p, s, a_g_end, fu, fv, nullptr);

  // second half kick
  StepCheck check;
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
  s.max_speed = std::sqrt(speed2);
  s.max_acceleration = std::sqrt(accel2);
  s.time += dt;
  ++s.step;
  return finish_step(p, s, check);
}

StepStatus settle(const SimParams& p, SimState& s, const std::atomic<bool>* cancel) {
  const std::int64_t steps = std::llround(p.numerics.settle_time / p.dt);
  if (steps <= 0) return {};
  assert(p.numerics.settle_damping_time > 0.0);
  const double damping = std::exp(-p.dt / p.numerics.settle_damping_time);
  for (std::int64_t k = 0; k < steps; ++k) {
    if ((k & 255) == 0 && cancel && cancel->load(std::memory_order_relaxed))
      return {false, "cancelled while settling"};
    StepStatus status = step(p, s, 0.0);
    if (!status.ok) {
      status.reason = "while settling: " + status.reason;
      return status;
    }
    for (int i = 0; i < p.particles; ++i) {
      s.u[i] *= damping;
      s.v[i] *= damping;
    }
  }
  // restart at rest from the settled positions and densities
  std::fill(s.u.begin(), s.u.end(), 0.0);
  std::fill(s.v.begin(), s.v.end(), 0.0);
  s.history = 0;
  s.time = 0.0;
  s.step = 0;
  s.max_density_deviation = 0.0;
  s.bounce_events = 0;
  std::fill(s.bounced.begin(), s.bounced.end(), std::uint8_t{0});
  return {};
}

double kinetic_energy(const SimParams& p, const SimState& s) {
  double sum = 0.0;
  for (int i = 0; i < p.particles; ++i) sum += s.u[i] * s.u[i] + s.v[i] * s.v[i];
  return 0.5 * p.mass * sum;
}

}  // namespace slosh::core
