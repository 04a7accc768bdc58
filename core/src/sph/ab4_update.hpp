#pragma once
// The particle update of an AB4 step (internal to slosh_core): AB4 for velocity and density
// (seed eqs. 16-17), bounce-back (eq. 15), Crank-Nicolson for the positions (eq. 18), the Tait
// pressure (eq. 13) and the step's checks, over a range of slots. Compiled like the pair loop
// for the x86-64 baseline, AVX2 and AVX-512 (vectors of two, four and eight particles; no FMA),
// chosen at run time (slosh/core/isa.hpp): the operations are element by element, so every
// build gives every particle the same bits.

namespace slosh::core::sph {

// The arrays and constants of one AB4 update: the history's rates, newest first, and the
// particle fields, all per slot.
struct Ab4Update {
  const double *du0, *du1, *du2, *du3, *dv0, *dv1, *dv2, *dv3, *dr0, *dr1, *dr2, *dr3;
  double *x, *y, *u, *v, *rho, *pres, *bounce_du, *bounce_flag;
  const double *xb, *yb;
  double c0, c1, c2, c3, dt, L, H, br, e, inv_rho0, rho0, b_tait, gamma;
};

// What an update found, as lanes of T: the largest density deviation, squared move since the
// rebuild and squared speed, the count of reflected particles, and 1 where a value is
// non-finite or a particle outside the tank.
template <class T>
struct Ab4Reduced {
  T max_dev, disp2, speed2, bounces, bad;
};

// Folds what r found into `into`: the maxima, and the sum of the counts (exact).
inline void join(Ab4Reduced<double>& into, const Ab4Reduced<double>& r) {
  into.max_dev = into.max_dev < r.max_dev ? r.max_dev : into.max_dev;
  into.disp2 = into.disp2 < r.disp2 ? r.disp2 : into.disp2;
  into.speed2 = into.speed2 < r.speed2 ? r.speed2 : into.speed2;
  into.bounces += r.bounces;
  into.bad = into.bad < r.bad ? r.bad : into.bad;
}

// Updates slots [first, last), folding what it finds into R; the maxima and counts are exact
// whatever the split into ranges or lanes.
void ab4_slots(const Ab4Update& U, int first, int last, Ab4Reduced<double>& R);

namespace baseline {
void ab4_slots(const Ab4Update& U, int first, int last, Ab4Reduced<double>& R);
}
namespace avx2 {
void ab4_slots(const Ab4Update& U, int first, int last, Ab4Reduced<double>& R);
}
namespace avx512 {
void ab4_slots(const Ab4Update& U, int first, int last, Ab4Reduced<double>& R);
}

}  // namespace slosh::core::sph
