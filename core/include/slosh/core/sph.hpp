#pragma once
// The weakly compressible SPH engine of the seed paper (Guray, Yazici & Aksel 2018), in the
// tank's frame: continuity (seed eq. 9), momentum with Morris viscosity (eqs. 10, 12), Tait
// equation of state (eq. 13), mirrored ghost particles (eq. 14), bounce-back (eq. 15), and
// Adams-Bashforth 4 with Crank-Nicolson positions (eqs. 16-18).
//
// The split follows an immutable SimParams and a mutable SimState passed to a free step()
// function: step() keeps no hidden state, so several runs can proceed side by side.

#include <array>
#include <cmath>
#include <atomic>
#include <memory>
#include <new>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/params.hpp"

namespace slosh::core {

class PairWorker;

/// An allocator of storage aligned to a cache line (64 bytes), so that a record of four
/// doubles never straddles two lines.
template <class T>
struct CacheAligned {
  using value_type = T;
  static constexpr std::align_val_t kAlignment{64};
  CacheAligned() = default;
  template <class U>
  CacheAligned(const CacheAligned<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlignment)); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, kAlignment); }
  friend bool operator==(const CacheAligned&, const CacheAligned&) { return true; }
};
using AlignedDoubles = std::vector<double, CacheAligned<double>>;

/// The helper thread of one state's pair loop (set_threads()), or none. It belongs to its
/// state alone: a copy of a state starts without one (it runs on one thread until
/// set_threads() gives it its own), an assignment keeps the target's own, a move takes it
/// along. Results do not depend on it.
class PairThread {
 public:
  PairThread() noexcept;
  PairThread(const PairThread&) noexcept : PairThread() {}
  PairThread& operator=(const PairThread&) noexcept { return *this; }
  PairThread(PairThread&&) noexcept;
  PairThread& operator=(PairThread&&) noexcept;
  ~PairThread();
  /// Starts the thread (on) or stops it (off); nothing when it already is so.
  void enable(bool on);
  /// The worker, or null when the pair loop runs on the calling thread only.
  PairWorker* get() const { return worker_.get(); }

 private:
  std::unique_ptr<PairWorker> worker_;
};

/// The rates of the fluid particles, in the order of their slots (Particles): one evaluation
/// of the SPH equations.
struct ParticleRates {
  std::vector<double> du, dv;  // m/s^2, acceleration F (seed eqs. 10, 12 and the body force)
  std::vector<double> drho;    // kg/m^3/s, density rate G (seed eq. 9)
  /// Sizes the three to n particles (allocating only when they are smaller).
  void resize(int n) {
    du.resize(n);
    dv.resize(n);
    drho.resize(n);
  }
};

/// The Adams-Bashforth integrator's own data (core/src/sph/ab4_crank_nicolson.cpp): the history
/// of the rates, a ring of four slots (seed eqs. 16-17).
struct Ab4History {
  std::array<ParticleRates, 4> slot;
  int count = 0;  // valid slots, 0..4
  int head = 0;   // slot holding the most recent rates
  /// Forgets the history (the next step starts again at first order).
  void restart() { count = 0; }
};

/// The symplectic integrator's own data (core/src/sph/symplectic.cpp): the accelerations of
/// the current state, kept from the end of the last step, and the density rates of a step.
struct SymplecticRates {
  std::vector<double> du, dv;      // m/s^2, acceleration F of the current state
  std::vector<double> drho_start;  // kg/m^3/s, density rate G at x_n (of the half-step velocity)
  std::vector<double> drho_end;    // kg/m^3/s, density rate G at x_n+1
  bool current = false;            // whether du, dv hold the rates of the current state
  /// Forgets the kept rates (the next step evaluates them first).
  void restart() { current = false; }
};

/// The data of no integrator: a state that no integrator has prepared.
struct NoIntegratorData {
  void restart() {}
};

/// What the integrator that steps a state carries from one step to the next: one alternative
/// per integrator, which that integrator alone chooses (TimeIntegrator::prepare, integrator.hpp)
/// and touches.
using IntegratorData = std::variant<NoIntegratorData, Ab4History, SymplecticRates>;

/// The fluid particles, one array per field, slots [0, particles) (SimParams::particles). The
/// engine keeps them in the order of its neighbour list's rows (cell order): each rebuild moves
/// every particle, its integrator data and its counters to the slot of its row, so that the
/// particle loops stream and the slots of one chunk of rows are contiguous. id names the
/// particle in each slot: its index in the initial lattice, which outputs go by.
struct Particles {
  std::vector<double> x, y;  // m, position
  std::vector<double> u, v;  // m/s, velocity relative to the tank
  std::vector<double> rho;   // kg/m^3, density (integrated by continuity, seed eq. 9)
  std::vector<double> p;     // Pa, pressure from the Tait equation (seed eq. 13)
  std::vector<int> id;       // the particle in each slot (a permutation of 0 .. particles-1)
};

/// The slot of each particle, the inverse of Particles::id: particle j is in slot [j].
std::vector<int> slots_by_id(const Particles& fluid);

/// The ghost particles of the wall treatment (seed eq. 14, core/src/sph/walls.hpp): mirror
/// images of the fluid particles near a wall. The set is fixed between neighbour-list
/// rebuilds; each ghost's position and velocity follow its source through
/// x' = offset_x + sign_x x, u' = sign_x u (and the same in y). Sized for the most ghosts a
/// state can have (capacity), of which the first `count` are in use.
struct WallGhosts {
  int count = 0;
  std::vector<int> source;                         // fluid index mirrored
  std::vector<double> sign_x, offset_x, sign_y, offset_y;  // -, m
};

/// Everything the pair loop reads and writes besides the particles: the cell-linked list, the
/// Verlet neighbour list (Verlet 1967), the records of fluid and ghosts in its order, the
/// kernel gradients kept per list entry, the pair sums and the split of the rows into chunks.
/// Every buffer is sized by make_initial_state() (the list grows only under extreme
/// clustering).
struct NeighbourLists {
  // For each fluid particle, every fluid particle and ghost closer than h + skin at the last
  // rebuild, rebuilt when a particle has moved skin/2 since then. Built from a cell-linked list
  // (cell edge h + skin) in cell order; the sorted records hold the particles in that order and
  // are refreshed from the fluid state every step. The list is gather only (each particle sums
  // its own rates, sph/pair_forces.hpp): the rows of consecutive fluid particles come in groups
  // of two, interleaved four entries by four and padded with pad_index, a slot far outside
  // every support, to the longer row's length.
  double skin = 0.0;                    // m
  double cell_size = 0.0;               // m, h + skin
  int ncx = 0, ncy = 0;                 // cells along x and y, covering [-h, L+h] x [-h, H+h]
  std::vector<int> cell_start;          // ncx*ncy + 1 offsets into the sorted order
  std::vector<int> cell_of;             // cell of each particle (fluid then ghosts)
  std::vector<int> order;               // sorted position -> particle (fluid slot, or
                                        // particles + ghost index); the fluid slot of row r
                                        // is r once the rebuild has moved the particles
  int groups = 0;                       // groups of two rows in use
  std::vector<int> group_start;         // per group: offset of its entries (groups + 1)
  std::vector<int> group_rows;          // per group: the sorted positions of its two rows
  std::vector<int> entries;             // 4 b for the sorted positions b of the rows (the
                                        // offsets of their records in kin and mat)
  std::vector<int> ghost_slots;         // the sorted positions of the ghosts, in order
  std::vector<double> sorted_x, sorted_y;  // m, positions in sorted order at the last rebuild
                                           // (the list's candidates, read eight at a time)
  // the rows one by one, before they are interleaved, built in two parts of about half the
  // fluid particles each (build_rows in neighbours.cpp; the second on the helper thread when
  // there is one): per part the entries, each row's offset in them (rows + 1), each row's
  // sorted position, and the row count
  std::array<std::vector<int>, 2> row_scratch, row_begin, row_position;
  std::array<int, 2> part_rows{};
  int pad_index = 0;                    // the padding slot of the sorted arrays
  bool rebuild_needed = true;
  double max_displacement2 = 0.0;       // m^2, largest squared move since the last rebuild
  std::vector<double> x_build, y_build; // m, positions at the last rebuild
  std::int64_t rebuilds = 0;
  // gathered in sorted order, four values per particle so that the pair loop loads a
  // neighbour's values at once: kin holds x, y (m), u, v (m/s); mat holds rho (kg/m^3), 1/rho
  // (m^3/kg), p/rho^2 (Pa m^6/kg^2, with the ghost pressure of seed eq. 14) and 1 for a ghost,
  // 0 for a fluid particle
  AlignedDoubles kin, mat;
  // kernel gradients kept per list entry by the split passes of the symplectic integrator:
  // (dW/dr)/r (0 beyond h) and (dW/dr) r / (r^2 + eta^2); valid until the next rebuild
  std::vector<double> kept_fac, kept_w;
  bool kept_valid = false;

  // The pair loop runs in kChunks fixed ranges of groups (split at the rebuild so that each
  // holds about the same number of list entries); groups write only their own rows' sums, so
  // the result is the same whether the chunks run on one thread or several.
  static constexpr int kChunks = 2;
  std::array<int, kChunks + 1> chunk_start{};
  std::array<int, kChunks + 1> chunk_ghosts{};  // the chunks' shares of ghost_slots: a ghost
                                                // belongs to the chunk of its sorted position
  std::vector<double> inv_rho, p_rho2;  // per fluid particle: 1/rho and p/rho^2, scratch of
                                        // the gathers
  // the move of the particles into row order at a rebuild: slot_of_id (the slot of each
  // particle, so that the cell sort and the ghosts take the particles in the order of their
  // ids, as without the move), came_from (new slot -> old slot), moved_to (old slot -> new)
  // and scratch arrays of one field
  std::vector<int> slot_of_id, came_from, moved_to, move_scratch_int;
  std::vector<double> move_scratch;
};

/// The liquid's momentum, kg m/s per metre of breadth.
struct Momentum {
  double x = 0.0, y = 0.0;  // sum m u, sum m v
};

/// What the steps measured: read by the time-step rules (max_speed, max_acceleration,
/// step_density_deviation) and by the run's diagnostics.
struct StateDiagnostics {
  Momentum momentum;                     // kg m/s per m, the liquid's after the last step
                                         // (liquid_momentum), summed by each chunk's thread
  double wall_force = 0.0;               // N/m, x-force of the ghosts on the fluid at the
                                         // last rate evaluation (base shear)
  double max_density_deviation = 0.0;    // max |rho/rho0 - 1| so far
  double step_density_deviation = 0.0;   // max |rho/rho0 - 1| after the last step
  double max_speed = 0.0;                // m/s, largest |u| after the last step
  double max_acceleration = 0.0;         // m/s^2, largest |F| after the last symplectic step
  std::int64_t bounce_events = 0;
  double bounce_force = 0.0;             // N/m, x-force of the bounce-back reflections of the
                                         // last step on the fluid (the change of x-momentum
                                         // they made, over the step), not in wall_force
  std::vector<std::uint8_t> bounced;     // reflections of each particle, saturating at 255
  std::vector<double> bounce_flag;       // scratch: 1 for a particle the last AB4 step
                                         // reflected, else 0
  std::vector<double> bounce_du;         // m/s, scratch: each particle's change of u by the
                                         // reflection of the last AB4 step (0 without one), so
                                         // that the update loop has no floating-point sum
};

/// The mutable state of one SPH run, in its parts: the particles, the wall's ghosts, the
/// neighbour structure of the pair loop, the data of the integrator that steps it, and what
/// the steps measured. Every buffer is sized by make_initial_state() and never grows
/// afterwards, so the time-step loop does not allocate. A state is a value: a copy is a
/// state of its own that shares nothing with the original (its helper thread neither).
struct SimState {
  Particles particles;
  WallGhosts ghosts;
  NeighbourLists neighbours;
  PairThread worker;            // runs chunk 1 of each step on a second thread; none = one
  IntegratorData integrator;    // the data of the integrator of params.numerics, prepared by
                                // make_initial_state()
  StateDiagnostics diagnostics;
  double time = 0.0;            // s
  std::int64_t step = 0;
};

/// Creates the initial state: particles at the centres of a regular nx x ny lattice filling
/// the still liquid, at rest, with hydrostatic density from the Tait equation inverted for
/// p = rho0 g (h_l - y). Allocates every buffer the run needs, the data of the integrator of
/// params.numerics included. A non-zero perturbation_seed
/// moves each particle by a pseudo-random amount drawn from it (splitmix64), uniform within
/// 1e-6 of the spacing along each axis: the members of an ensemble, which differ only by it.
SimState make_initial_state(const SimParams& params, std::uint64_t perturbation_seed = 0);

/// Outcome of one step: ok, or the reason the state is no longer physical.
struct StepStatus {
  bool ok = true;
  std::string reason;  // what failed and where; empty when ok
};

/// Advances the state by params.dt under the ground acceleration a_g (m/s^2, the records' values
/// at state.time: horizontal, and vertical positive up, which adds to gravity), with the integrator of params.numerics. AB4: rates are evaluated at the
/// current state and the AB4 history (lower order for the first three steps) advances velocity
/// and density, Crank-Nicolson the positions; bounce-back is applied to the new velocities.
/// kSymplectic: step_symplectic() with a_g held over the step. Checks for non-finite values,
/// particles outside the tank and density deviations beyond
/// params.numerics.max_density_deviation.
StepStatus step(const SimParams& params, SimState& state, GroundAccel a_g);

/// One kick-drift-kick Stormer-Verlet step of length dt (Integrator::kSymplectic), with the
/// density drifted with the positions, as continuity makes it a function of them:
///   u* = u_n + dt/2 F(x_n, rho_n)                         (half kick; bounce-back on u*)
///   x_n+1 = x_n + dt u*                                   (drift)
///   rho_n+1 = rho_n + dt/2 (G(x_n, u*) + G(x_n+1, u*))    (trapezoidal along the drift)
///   u_n+1 = u* + dt/2 F(x_n+1, rho_n+1)                   (second half kick, under a_g_end)
/// G is the continuity rate (seed eq. 9, with the optional diffusion at rho_n); the viscous part
/// of F takes u*. F_n is kept from the previous step (evaluated under a_g_start on the first
/// step). Three passes over the pairs, the kernel gradients computed once per position. dt may
/// differ from step to step. Sets state.max_speed and state.max_acceleration for the next
/// step's time_step_limits(). Checks as step().
StepStatus step_symplectic(const SimParams& params, SimState& state, double dt,
                           GroundAccel a_g_start, GroundAccel a_g_end);

/// Settles a fresh state at rest (params.numerics.settle_time; nothing when 0): steps it with
/// a_g = 0 while multiplying the velocities by exp(-dt / settle_damping_time) after each step,
/// then sets the velocities, time, step count, density-deviation maximum and bounce counters to
/// zero and restarts the integrator's data (the restart() of its IntegratorData), keeping the
/// settled positions and densities. Returns the failing step's status (reason prefixed "while
/// settling: ") if the state diverges, or a status with reason "cancelled while settling" when
/// *cancel becomes true (checked every 256 steps).
StepStatus settle(const SimParams& params, SimState& state,
                  const std::atomic<bool>* cancel = nullptr);

/// Rebuilds ghosts, the cell list and the neighbour list for the current positions, as needed
/// by compute_rates(). step() rebuilds by itself when needed.
void refresh_neighbours(const SimParams& params, SimState& state);

/// Evaluates the rates of the current state into `rates` (resized to the particle count) and
/// the wall force into state.wall_force, without advancing time or touching the integrator's
/// data; for the run's initial wall force and for tests of the discretisation.
/// Precondition: refresh_neighbours() was called for the current positions.
void compute_rates(const SimParams& params, SimState& state, GroundAccel a_g,
                   ParticleRates& rates);

/// Runs the steps on `threads` threads (1 or 2; more are capped at kChunks), each thread the
/// pair groups and the particles of its chunk: starts a helper thread owned by the state, which
/// it stops when the state is destroyed. Results do not depend on the number of threads.
void set_threads(SimState& state, int threads);

/// The (fluid particle, neighbour) pairs of the neighbour list closer than h at the last
/// gather, each fluid pair counted from both sides: the kernel evaluations of one pass of the
/// pair loop. Reads the state only.
std::int64_t pairs_within_support(const SimParams& params, const SimState& state);

/// Tait equation of state (seed eq. 13): p = B ((rho/rho0)^gamma - 1), in Pa, from its
/// constants (kg/m^3, Pa, -). Inline: the integrators evaluate it for every particle at every
/// step, with the constants as locals.
/// The same for gamma = 7, by products; T is double or a GCC vector of doubles.
template <class T>
inline T tait_pressure7(T rho, double rho0, double b_tait) {
  const T r = rho / rho0, r2 = r * r, r4 = r2 * r2;
  return b_tait * (r4 * r2 * r - 1.0);
}
inline double tait_pressure(double rho, double rho0, double b_tait, double gamma) {
  if (gamma == 7.0) return tait_pressure7(rho, rho0, b_tait);
  return b_tait * (std::pow(rho / rho0, gamma) - 1.0);
}

/// The same with the run's constants.
inline double tait_pressure(const SimParams& p, double rho) {
  return tait_pressure(rho, p.fluid.density, p.b_tait, p.numerics.gamma);
}

/// Total kinetic energy of the fluid, J per metre of breadth: of the state, or of the
/// params.particles velocities (m/s) u[i], v[i].
double kinetic_energy(const SimParams& params, const SimState& state);
double kinetic_energy(const SimParams& params, const double* u, const double* v);

/// Potential energy of the fluid in gravity, sum m g y, J per metre of breadth, of the
/// params.particles heights y[i] (m) above the bottom.
double potential_energy(const SimParams& params, const double* y);

/// Elastic energy of the fluid, J per metre of breadth: sum m e(rho_i), with e the specific
/// energy of the Tait law p = B((rho/rho0)^gamma - 1) (seed eq. 13), the integral of p/rho^2
/// from rho0 to rho: e = (B/rho0) [((rho/rho0)^(gamma-1) - 1)/(gamma-1) + rho0/rho - 1]
/// (c0^2 (rho/rho0 - 1)^2 / 2 to second order). Its rate is the pressure work sum m p/rho^2
/// drho/dt of the continuity equation (Monaghan 2005, Rep. Prog. Phys. 68, sec. 4.3).
double elastic_energy(const SimParams& params, const double* rho);

/// The momentum of a state whose lists are built (refresh_neighbours): each chunk's sums of u
/// and v (four partial sums in slot order) added in chunk order, the values every step leaves
/// in StateDiagnostics::momentum, whether its chunks ran on one thread or on two.
Momentum liquid_momentum(const SimParams& params, const SimState& s);

}  // namespace slosh::core
