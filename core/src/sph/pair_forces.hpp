#pragma once
// The pair loop of the SPH engine (internal to slosh_core): seed eqs. 9, 10 and 12 over a
// gather-only neighbour list, two rows at a time on SIMD vectors of eight doubles. Compiled
// three times, for the x86-64 baseline, AVX2 and AVX-512; every path does the same IEEE
// operations in the same order (no fused multiply-add, the same lanes), so they give
// bit-identical results.

#include "slosh/core/isa.hpp"
#include "slosh/core/params.hpp"

namespace slosh::core::sph {

/// What one pass of the pair loop computes. kFused is the whole pair interaction at once (AB4).
/// The symplectic integrator splits it: kGradient evaluates the kernel gradients of the list,
/// keeps them per list entry and computes the density rate; kContinuity the density rate from
/// the kept gradients (for new velocities at the same positions); kForce the accelerations and
/// the wall force from the kept gradients (for new densities at the same positions).
enum class Pass { kFused, kGradient, kContinuity, kForce };

/// Lanes of one row's share of a SIMD vector: a row's entries are summed in kLanes partial sums.
inline constexpr int kLanes = 4;
/// Rows of a group: the pair loop runs the rows of a group side by side, each in its kLanes
/// lanes of a vector of kGroupLanes doubles (one AVX-512 register, two AVX2, four SSE2).
inline constexpr int kGroupRows = 2;
inline constexpr int kGroupLanes = kGroupRows * kLanes;
/// Where each of a row's four entries of a block sits in the list: entry l at slot
/// kSlotOfEntry[l] of its four (the middle two swapped). That is the order in which the
/// AVX-512 gather's in-lane unpacks deliver the records (pair_forces.inc), so that it needs no
/// permute to put them back; the other paths read the slots in this order too, so every lane
/// holds the same entry on every instruction set.
inline constexpr int kSlotOfEntry[kLanes] = {0, 2, 1, 3};

/// The inputs and outputs of the pair loop, in the sorted order of the neighbour structure.
/// The list is gather only: the row of fluid particle a holds every neighbour b of a (the
/// pair's sums go to a alone). Rows come in groups of two consecutive fluid rows (the second
/// may be the padding slot, whose outputs nobody reads); group g holds entries start[g] ..
/// start[g + 1], interleaved by kLanes: entries 8j..8j+3 of the group are entries 4j..4j+3 of
/// its first row, 8j+4..8j+7 those of its second (each four in the order of kSlotOfEntry).
/// The shorter row and a row's last entries are padded with the index of a particle far
/// outside every support, which adds exactly zero, so each row's sums are those of its own
/// entries in their order whatever its partner. Each group
/// writes only its rows' outputs, so groups may run on any thread.
struct PairJob {
  const double* kin;      // per particle x, y (m), u, v (m/s)
  const double* mat;      // per particle rho (kg/m^3), 1/rho, p/rho^2 (ghosts: the ghost
                          // pressure, seed eq. 14), 1 for a ghost and 0 for a fluid particle
  const int* start;       // group offsets into nb (multiples of kGroupLanes)
  const int* rows;        // per group: the sorted positions of its two rows
  const int* nb;          // neighbour offsets into kin and mat: 4 times the index
  double* kept_fac;       // per entry: (dW/dr)/r, 0 beyond h (kGradient writes, others read)
  double* kept_w;         // per entry: (dW/dr) r / (r^2 + eta^2)
  // the outputs, per row r of the rows [0, fluid_rows) (group g's are 2g and 2g + 1; row r's
  // particle is in slot r, Particles, so these are the integrator's arrays; the padding row,
  // r = fluid_rows, writes nothing): the pair acceleration plus the body force (kFused, kForce) and
  // the density rate (kFused, kGradient, kContinuity)
  double* ax = nullptr;   // m/s^2
  double* ay = nullptr;   // m/s^2
  double* ar = nullptr;   // kg/m^3/s
  double body_x = 0.0;    // m/s^2, the tank frame's body force added to ax: -a_g.x
  double body_y = 0.0;    // m/s^2, added to ay: -(g + a_g.y)
  int fluid_rows = 0;     // the fluid particles
  KernelType kernel = KernelType::kSpiky;
  double h = 0.0;           // m, support radius
  double mass = 0.0;        // kg/m, particle mass
  double viscosity = 0.0;   // Pa s, dynamic viscosity mu (seed eq. 12)
  double diffusion = 0.0;   // delta of the density diffusion (Molteni & Colagrossi 2009); 0 off
  // the hydrostatic form of the diffusion (DiffusionForm::kFourtakas): 1, else 0; with it the
  // term leaves out ghosts and the hydrostatic density difference rho_b^H - rho_a^H, to second
  // order about a from its local sound speed c_a^2 = gamma (p_a + B) / rho_a
  double hydrostatic_diffusion = 0.0;
  double gamma = 7.0;               // Tait exponent (seed eq. 13)
  double rho0 = 1000.0;             // kg/m^3, reference density
  double gravity_over_gamma = 0.0;  // m/s^2, g / gamma
  double b_tait = 0.0;              // Pa, B of the Tait law
  double artificial = 0.0;  // alpha of the artificial viscosity (Monaghan 1992); 0 off
  double c0 = 0.0;          // m/s, reference sound speed
};

/// Runs pass `pass` over groups [group_begin, group_end); returns the x-force of the ghosts on
/// the fluid particles of those groups' rows (N per m of breadth; 0 for passes without forces).
double pair_groups(const PairJob& job, Pass pass, int group_begin, int group_end);

/// The neighbour list's filter: writes 4 b, in increasing b, for every b in [lo, hi) other than
/// `self` with (x - sx[b])^2 + (y - sy[b])^2 < reach2 to out, and returns how many. It may write
/// up to 8 slots beyond those it keeps (the caller leaves that room). The same list on every
/// instruction set: a scalar loop on the baseline and AVX2, eight candidates per compare and
/// compress on AVX-512.
int list_candidates(const double* sx, const double* sy, int lo, int hi, int self, double x,
                    double y, double reach2, int* out);

namespace baseline {
double pair_groups(const PairJob& job, Pass pass, int group_begin, int group_end);
int list_candidates(const double* sx, const double* sy, int lo, int hi, int self, double x,
                    double y, double reach2, int* out);
}
namespace avx2 {
double pair_groups(const PairJob& job, Pass pass, int group_begin, int group_end);
int list_candidates(const double* sx, const double* sy, int lo, int hi, int self, double x,
                    double y, double reach2, int* out);
}
namespace avx512 {
double pair_groups(const PairJob& job, Pass pass, int group_begin, int group_end);
int list_candidates(const double* sx, const double* sy, int lo, int hi, int self, double x,
                    double y, double reach2, int* out);
}

}  // namespace slosh::core::sph
