#pragma once
// What the files of the SPH engine share (internal to slosh_core): the neighbour structure, the
// rate passes and the end-of-step checks. The public interface is slosh/core/sph.hpp.

#include <string>

#include "slosh/core/sph.hpp"
#include "sph/pair_forces.hpp"

namespace slosh::core::sph {

// Verlet skin as a fraction of h: 0.1 h keeps the list 21% larger than the interaction area and
// lets a particle move 0.05 h between rebuilds.
constexpr double kSkinFraction = 0.1;

// Largest number of ghosts one fluid particle can have: two walls and their corner when the tank
// is at least 2(h + skin) long and high, otherwise all four walls and four corners.
int ghost_capacity(const SimParams& p, double band);

// The fields of the records (kin and mat) a gather writes. A step whose integrator changes
// some fields only (the symplectic kick changes the velocities, the drift the positions, the
// density update the densities) refreshes those, the others being already in the records.
enum RecordFields : int {
  kRecordPositions = 1,   // x, y
  kRecordVelocities = 2,  // u, v
  kRecordDensities = 4,   // rho, 1/rho, and p/rho^2 when asked
  kRecordAll = 7,
};

// Copies positions, velocities and densities of fluid and ghosts into cell order (the records
// kin and mat); with pressure_under, p/rho^2 too, the ghosts' under the body force of that
// ground acceleration (what MirroredGhosts::gather_pressure() writes), in the same walk.
void gather(const SimParams& p, SimState& s, const GroundAccel* pressure_under = nullptr);
// The same for the given fields alone (p/rho^2 with the densities).
void gather_fields(const SimParams& p, SimState& s, RecordFields fields,
                   const GroundAccel* pressure_under = nullptr);

// Ghosts, cell-linked list (counting sort, cell edge h + skin), the gather-only neighbour list
// of each fluid particle (pairs closer than h + skin), the move of the particles into the slots
// of their rows (Particles) and the gather into cell order.
void rebuild(const SimParams& p, SimState& s);

// Rebuilds the neighbour list when a particle has moved half the skin since the last rebuild,
// else refreshes the gathered state of the fixed list; with pressure_under, the records' p/rho^2
// too, as gather().
void update_neighbours(const SimParams& p, SimState& s, const GroundAccel* pressure_under = nullptr);

// The rebuild of update_neighbours alone: whether it rebuilt.
bool rebuild_if_needed(const SimParams& p, SimState& s);

// The slots [first, last) of the particles of chunk c's rows (NeighbourLists::chunk_start).
struct SlotRange {
  int first = 0, last = 0;
};
SlotRange chunk_slots(const SimParams& p, const NeighbourLists& nl, int c);

// The sums of u and of v over the slots, four partial sums in slot order: a chunk's share of
// liquid_momentum(), which its own thread takes at the end of its part of a step.
struct VelocitySums {
  double u = 0.0, v = 0.0;
};
VelocitySums velocity_sums(const SimState& s, SlotRange slots);
// The momentum of the chunks' sums, added in chunk order (liquid_momentum()).
Momentum momentum_of(const SimParams& p, const VelocitySums* chunks);

// The records of chunk c's own sorted positions (its fluid rows and the ghosts among them),
// with p/rho^2 (the ghosts' under the body force of a_g): the same values gather() and
// MirroredGhosts::gather_pressure() write there, for the chunk's thread alone.
void gather_chunk(const SimParams& p, SimState& s, GroundAccel a_g, int c,
                  RecordFields fields = kRecordAll);

// The pair loop's inputs for the state's neighbour structure under ground acceleration a_g
// (the body force among them); the caller points its outputs at the arrays the pass writes.
PairJob pair_job(const SimParams& p, SimState& s, GroundAccel a_g);

// Runs one pass of the pair loop over both chunks (chunk 1 on the helper thread when there is
// one), its sums written straight into the particles' slots (row r's particle is in slot r,
// Particles): the accelerations, with the body force per unit mass in the tank frame (inertial
// -a_g.x along x, -(g + a_g.y) along y), into du_out/dv_out and the wall force into
// state.wall_force when the pass has forces, the density rate into drho_out when it has one.
// A pass with forces reads p/rho^2 from the records, which the caller has gathered under a_g
// (gather() or update_neighbours() with it, or MirroredGhosts::gather_pressure()).
template <Pass kPass>
void run_pass(const SimParams& p, SimState& s, GroundAccel a_g, double* du_out, double* dv_out,
              double* drho_out);

// What the update loop of a step found: the largest density deviation and its particle, a
// particle with a non-finite value, and one outside the tank (-1: none).
struct StepCheck {
  double max_dev = 0.0;
  int worst = -1, bad = -1, outside = -1;
};


// Records the step's density deviation and turns its check into a status.
StepStatus finish_step(const SimParams& p, SimState& s, const StepCheck& c);

}  // namespace slosh::core::sph
