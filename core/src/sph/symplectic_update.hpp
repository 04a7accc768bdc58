#pragma once
// The particle updates of a symplectic step (internal to slosh_core): the half kicks with
// bounce-back (seed eq. 15), the drift, the density by the trapezoidal rule with its Tait
// pressure (eq. 13), and the step's checks, over a range of slots. Compiled like the AB4 update
// for the x86-64 baseline, AVX2 and AVX-512 (vectors of two, four and eight particles; no FMA),
// chosen at run time (slosh/core/isa.hpp): the operations are element by element and the
// reductions are maxima, exact counts and extreme slots, so every build and every split of the
// slots into ranges gives the same bits.

#include <cstdint>

#include "sph/internal.hpp"

namespace slosh::core::sph {

// The arrays and constants of one step's particle updates, all per slot.
struct Kdk {
  double *x, *y, *u, *v, *rho, *pres, *fu, *fv, *g0, *g1, *bounce_du;
  std::uint8_t* bounced;  // reflections per particle, saturating at 255
  const double *xb, *yb;  // positions at the last rebuild
  double half, dt, L, H, br, e, inv_rho0;
  double rho0, b_tait, gamma;  // the Tait law (seed eq. 13)
};

// What the particle updates of a chunk (or of all particles) found.
struct KdkReduced {
  std::int64_t bounces = 0;
  double disp2 = 0.0, speed2 = 0.0, accel2 = 0.0;
  StepCheck check;
};

// Folds what r found into `into`: maxima, the exact count, and the check's slots by rules that
// do not depend on the order (the largest deviation at its smallest slot, the largest
// non-finite slot, the smallest slot outside the tank).
void join(KdkReduced& into, const KdkReduced& r);

// Half kick; bounce-back on the half-step velocity. The change of u by the reflection is kept
// per slot (0 without one), for the caller to sum in slot order.
void half_kicks(const Kdk& K, SlotRange slots, KdkReduced& R);
// Drift with the half-step velocity; the largest squared move since the last rebuild.
void drifts(const Kdk& K, SlotRange slots, KdkReduced& R);
// The density by the trapezoidal rule over the drift, rho += dt/2 (g0 + g1), and its pressure.
void densities(const Kdk& K, SlotRange slots);
// Second half kick, and the end-of-step checks: the largest speed and acceleration, the largest
// deviation |rho / rho0 - 1| at its smallest slot, the largest slot with a non-finite value,
// the smallest slot of a finite particle outside the tank.
void second_kicks(const Kdk& K, SlotRange slots, KdkReduced& R);

#define SLOSH_SYMPLECTIC_UPDATE_DECLARATIONS                          \
  void half_kicks(const Kdk& K, SlotRange slots, KdkReduced& R);     \
  void drifts(const Kdk& K, SlotRange slots, KdkReduced& R);         \
  void densities(const Kdk& K, SlotRange slots);                     \
  void second_kicks(const Kdk& K, SlotRange slots, KdkReduced& R);
namespace baseline {
SLOSH_SYMPLECTIC_UPDATE_DECLARATIONS
}
namespace avx2 {
SLOSH_SYMPLECTIC_UPDATE_DECLARATIONS
}
namespace avx512 {
SLOSH_SYMPLECTIC_UPDATE_DECLARATIONS
}
#undef SLOSH_SYMPLECTIC_UPDATE_DECLARATIONS

}  // namespace slosh::core::sph
