#pragma once
// The pair loop of the SPH engine (internal to slosh_core): seed eqs. 9, 10 and 12 over a
// gather-only neighbour list, on SIMD vectors of four doubles. Compiled twice, for the x86-64
// baseline and for AVX2; both paths do the same IEEE operations in the same order (no fused
// multiply-add, the same four lanes), so they give bit-identical results.

#include "slosh/core/isa.hpp"
#include "slosh/core/params.hpp"

namespace slosh::core::sph {

/// What one pass of the pair loop computes. kFused is the whole pair interaction at once (AB4).
/// The symplectic integrator splits it: kGradient evaluates the kernel gradients of the list,
/// keeps them per list entry and computes the density rate; kContinuity the density rate from
/// the kept gradients (for new velocities at the same positions); kForce the accelerations and
/// the wall force from the kept gradients (for new densities at the same positions).
enum class Pass { kFused, kGradient, kContinuity, kForce };

/// Lanes of the SIMD vectors: every row of the neighbour list is padded to a multiple of it.
inline constexpr int kLanes = 4;

/// The inputs and outputs of the pair loop, in the sorted order of the neighbour structure.
/// Row a of the list (entries start[a] .. start[a + 1], a multiple of kLanes, padded with the
/// index of a particle far outside every support) holds every neighbour b of fluid particle a;
/// ghost rows are empty. Each row writes only its own outputs, so rows may run on any thread.
struct PairJob {
  const double* kin;      // per particle x, y (m), u, v (m/s)
  const double* mat;      // per particle rho (kg/m^3), 1/rho, p/rho^2 (ghosts: the ghost
                          // pressure, seed eq. 14), 1 for a ghost and 0 for a fluid particle
  const int* start;       // row offsets into nb
  const int* nb;          // neighbour offsets into kin and mat: 4 times the index
  double* kept_fac;       // per entry: (dW/dr)/r, 0 beyond h (kGradient writes, others read)
  double* kept_w;         // per entry: (dW/dr) r / (r^2 + eta^2)
  double* ax;             // m/s^2, per row: pair acceleration (kFused, kForce)
  double* ay;             // m/s^2
  double* ar;             // kg/m^3/s, per row: density rate (kFused, kGradient, kContinuity)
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

/// Runs pass `pass` over rows [row_begin, row_end); returns the x-force of the ghosts on the
/// fluid particles of those rows (N per m of breadth; 0 for passes without forces).
double pair_rows(const PairJob& job, Pass pass, int row_begin, int row_end);

namespace baseline {
double pair_rows(const PairJob& job, Pass pass, int row_begin, int row_end);
}
namespace avx2 {
double pair_rows(const PairJob& job, Pass pass, int row_begin, int row_end);
}

}  // namespace slosh::core::sph
