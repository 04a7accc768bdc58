#include "slosh/core/sph.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <chrono>
#include <numbers>
#include <thread>

#include "slosh/core/accelerogram.hpp"
#include "sph/pair_forces.hpp"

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
      s.kin[4 * a] = s.x[k];
      s.kin[4 * a + 1] = s.y[k];
      s.kin[4 * a + 2] = s.u[k];
      s.kin[4 * a + 3] = s.v[k];
      s.mat[4 * a] = s.rho[k];
      s.mat[4 * a + 1] = 1.0 / s.rho[k];
    } else {
      const int g = k - n, src = s.ghost_source[g];
      const double mx = s.ghost_sign_x[g], my = s.ghost_sign_y[g];
      s.kin[4 * a] = s.ghost_offset_x[g] + mx * s.x[src];
      s.kin[4 * a + 1] = s.ghost_offset_y[g] + my * s.y[src];
      s.kin[4 * a + 2] = mx * s.u[src];
      s.kin[4 * a + 3] = my * s.v[src];
      s.mat[4 * a] = s.rho[src];
      s.mat[4 * a + 1] = 1.0 / s.rho[src];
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
  for (int a = 0; a < total; ++a) s.mat[4 * a + 3] = s.order[a] < n ? 0.0 : 1.0;
  gather(p, s);

  // full list, gather only: for each fluid particle, every particle closer than h + skin in
  // its own and the eight cells around it, in cell order, padded with the far-away slot to a
  // multiple of the SIMD lanes; ghosts have empty rows
  const double reach2 = reach * reach;
  const int* cs = s.cell_start.data();
  const int pad = s.pad_index;
  int count = 0;
  auto push = [&s, &count](int b) {
    // the list outgrows its reserve only under extreme clustering; it then doubles
    if (count == static_cast<int>(s.neighbours.size())) {
      s.neighbours.resize(2 * count + 64);
      s.pair_fac.resize(s.neighbours.size());
      s.pair_w.resize(s.neighbours.size());
    }
    s.neighbours[count++] = b;
  };
  for (int cy = 0; cy < s.ncy; ++cy) {
    for (int cx = 0; cx < s.ncx; ++cx) {
      const int c = cy * s.ncx + cx;
      // the three rows of cells around c: each a contiguous range of sorted positions
      int lo[3], hi[3], ranges = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= s.ncy) continue;
        const int row = y * s.ncx;
        lo[ranges] = cs[row + std::max(cx - 1, 0)];
        hi[ranges] = cs[row + std::min(cx + 1, s.ncx - 1) + 1];
        ++ranges;
      }
      for (int a = cs[c]; a < cs[c + 1]; ++a) {
        s.neighbour_start[a] = count;
        if (s.mat[4 * a + 3] != 0.0) continue;
        const double xa = s.kin[4 * a], ya = s.kin[4 * a + 1];
        for (int r = 0; r < ranges; ++r) {
          for (int b = lo[r]; b < hi[r]; ++b) {
            const double rx = xa - s.kin[4 * b], ry = ya - s.kin[4 * b + 1];
            if (b != a && rx * rx + ry * ry < reach2) push(4 * b);
          }
        }
        while ((count - s.neighbour_start[a]) % sph::kLanes != 0) push(4 * pad);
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
      s.mat[4 * a + 2] = s.p[k] / (s.rho[k] * s.rho[k]);
      continue;
    }
    const int g = k - n, src = s.ghost_source[g];
    double pg = s.p[src];
    if (hydrostatic)
      pg += s.rho[src] * (-a_g * (s.kin[4 * a] - s.x[src]) - kGravity * (s.kin[4 * a + 1] - s.y[src]));
    s.mat[4 * a + 2] = pg / (s.rho[src] * s.rho[src]);
  }
}

using sph::Pass;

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

SimState make_initial_state(const SimParams& p, std::uint64_t perturbation_seed) {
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
  // reserve: a lattice has about pi (1.1 beta)^2 = 15 neighbours per particle within h + skin
  // at beta = 2, plus up to three padding entries; 2x that margin covers any weakly
  // compressible state
  const double per_particle = 2.0 * std::numbers::pi * std::pow(s.cell_size, 2) / (p.dx * p.dy);
  s.neighbours.assign(static_cast<std::size_t>((per_particle + sph::kLanes) * n) + 64, 0);
  s.pair_fac.assign(s.neighbours.size(), 0.0);
  s.pair_w.assign(s.neighbours.size(), 0.0);
  // the sorted arrays have one slot more, far outside every support: the padding of the rows
  s.pad_index = total;
  s.kin.assign(4 * (total + 1), 0.0);
  s.mat.assign(4 * (total + 1), 0.0);
  for (auto* f : {&s.sax, &s.say, &s.sdrho}) f->assign(total + 1, 0.0);
  s.kin[4 * total] = s.kin[4 * total + 1] = 1e10;  // m
  s.mat[4 * total] = p.fluid.density;
  s.mat[4 * total + 1] = 1.0 / p.fluid.density;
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
      s.x[i] += 1e-6 * p.dx * uniform();
      s.y[i] += 1e-6 * p.dy * uniform();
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
  sph::PairJob job{s.kin.data(),  s.mat.data(),    s.neighbour_start.data(), s.neighbours.data(),
                   s.pair_fac.data(), s.pair_w.data(), s.sax.data(), s.say.data(), s.sdrho.data()};
  job.kernel = p.numerics.kernel;
  job.h = p.h;
  job.mass = p.mass;
  job.viscosity = p.fluid.viscosity;
  job.diffusion = p.numerics.density_diffusion;
  job.artificial = p.numerics.artificial_viscosity;
  job.c0 = p.c0;
  // the rows in two fixed chunks (split at the rebuild), the second on the helper thread when
  // there is one; each row writes only its own sums, and the two wall forces are added in
  // chunk order, so the result does not depend on the number of threads
  struct Chunk1 {
    const sph::PairJob& job;
    int begin, end;
    double wall = 0.0;
  } chunk1{job, s.chunk_start[1], s.chunk_start[2]};
  auto run_chunk1 = [](void* c) {
    auto* part = static_cast<Chunk1*>(c);
    part->wall = sph::pair_rows(part->job, kPass, part->begin, part->end);
  };
  if (s.worker) s.worker->start(run_chunk1, &chunk1);
  const double wall0 = sph::pair_rows(job, kPass, s.chunk_start[0], s.chunk_start[1]);
  if (s.worker) s.worker->wait();
  else run_chunk1(&chunk1);
  if constexpr (kPass == Pass::kGradient) s.pair_cache_valid = true;
  if constexpr (kMomentum) s.wall_force = wall0 + chunk1.wall;
  // from sorted into fluid order, with the body force per unit mass in the tank frame
  // (inertial -a_g along x, gravity along -y)
  for (int a = 0; a < total; ++a) {
    const int k = s.order[a];
    if (k >= n) continue;
    if constexpr (kMomentum) {
      du_out[k] = s.sax[a] - a_g;
      dv_out[k] = s.say[a] - kGravity;
    }
    if constexpr (kDensity) drho_out[k] = s.sdrho[a];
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

std::int64_t pairs_within_support(const SimParams& p, const SimState& s) {
  const int total = p.particles + s.ghosts;
  const double h2 = p.h * p.h;
  std::int64_t pairs = 0;
  for (int a = 0; a < total; ++a) {
    const double xa = s.kin[4 * a], ya = s.kin[4 * a + 1];
    for (int k = s.neighbour_start[a]; k < s.neighbour_start[a + 1]; ++k) {
      const double rx = xa - s.kin[s.neighbours[k]], ry = ya - s.kin[s.neighbours[k] + 1];
      pairs += rx * rx + ry * ry < h2;
    }
  }
  return pairs;
}

double kinetic_energy(const SimParams& p, const SimState& s) {
  double sum = 0.0;
  for (int i = 0; i < p.particles; ++i) sum += s.u[i] * s.u[i] + s.v[i] * s.v[i];
  return 0.5 * p.mass * sum;
}

}  // namespace slosh::core
