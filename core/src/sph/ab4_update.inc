// The AB4 particle update (ab4_update.hpp), compiled once per instruction set: the including
// file defines SLOSH_ISA_NS (its namespace) and SLOSH_AB4_WIDTH (particles per vector: 2 for
// SSE2, 4 for AVX2, 8 for AVX-512). Built with -ffp-contract=off on the wider sets, so that no
// multiply and add fuse.

#include <cstring>

#include "slosh/core/sph.hpp"
#include "sph/ab4_update.hpp"
#include "sph/walls.hpp"

namespace slosh::core::sph::SLOSH_ISA_NS {
namespace {

constexpr int kWidth = SLOSH_AB4_WIDTH;
typedef double Lanes __attribute__((vector_size(8 * SLOSH_AB4_WIDTH)));

// The update reads and writes kWidth particles at once (Lanes) and the remainder one by one
// (double), with the same operations lane by lane, so every particle gets the same bits.
template <class T>
[[gnu::always_inline]] inline T load(const double* p) {
  if constexpr (sizeof(T) == sizeof(double)) {
    return *p;
  } else {
    T r;
    std::memcpy(&r, p, sizeof r);
    return r;
  }
}
template <class T>
[[gnu::always_inline]] inline void store(double* p, T a) {
  if constexpr (sizeof(T) == sizeof(double)) *p = a;
  else std::memcpy(p, &a, sizeof a);
}
// the larger of a and b as std::max, a < b ? b : a, lane by lane
template <class T>
[[gnu::always_inline]] inline T larger(T a, T b) {
  return a < b ? b : a;
}

// Particles i .. i + lanes of T - 1: AB4 for velocity and density (seed eqs. 16-17),
// bounce-back (eq. 15) on the new velocity, Crank-Nicolson for position (eq. 18), the Tait
// pressure (eq. 13), and the maxima and flags of the step's checks, without branches.
template <class T>
[[gnu::always_inline]] inline void ab4_lanes(const Ab4Update& U, int i, Ab4Reduced<T>& R) {
  const T zero = T{} + 0.0, one = zero + 1.0;
  const T u0 = load<T>(U.u + i), v0 = load<T>(U.v + i);
  T un = u0 + U.c0 * load<T>(U.du0 + i) + U.c1 * load<T>(U.du1 + i) + U.c2 * load<T>(U.du2 + i) +
         U.c3 * load<T>(U.du3 + i);
  T vn = v0 + U.c0 * load<T>(U.dv0 + i) + U.c1 * load<T>(U.dv1 + i) + U.c2 * load<T>(U.dv2 + i) +
         U.c3 * load<T>(U.dv3 + i);
  const T rn = load<T>(U.rho + i) + U.c0 * load<T>(U.dr0 + i) + U.c1 * load<T>(U.dr1 + i) +
               U.c2 * load<T>(U.dr2 + i) + U.c3 * load<T>(U.dr3 + i);
  const T xi = load<T>(U.x + i), yi = load<T>(U.y + i), u_free = un;
  const T flag = MirroredGhosts::bounce_back(U.br, U.e, U.L, U.H, xi, yi, un, vn) ? one : zero;
  store(U.bounce_du + i, un - u_free);
  store(U.bounce_flag + i, flag);
  R.bounces += flag;
  const T xn = xi + 0.5 * U.dt * (un + u0);
  const T yn = yi + 0.5 * U.dt * (vn + v0);
  store(U.u + i, un);
  store(U.v + i, vn);
  store(U.x + i, xn);
  store(U.y + i, yn);
  store(U.rho + i, rn);
  R.speed2 = larger(R.speed2, un * un + vn * vn);
  // the Tait pressure for gamma = 7 (step_ab4 writes it again for another exponent)
  store(U.pres + i, tait_pressure7(rn, U.rho0, U.b_tait));
  const T mx = xn - load<T>(U.xb + i), my = yn - load<T>(U.yb + i);
  R.disp2 = larger(R.disp2, mx * mx + my * my);
  // divergence checks: a non-finite value makes the sum non-finite, and t - t is then NaN
  const T dev = rn * U.inv_rho0 - 1.0;
  R.max_dev = larger(R.max_dev, dev < 0.0 ? -dev : dev);
  const T sum = xn + yn + un + vn + rn;
  const auto inside = (xn >= 0.0) & (xn <= U.L) & (yn >= 0.0) & (yn <= U.H);
  R.bad = ((sum - sum == 0.0) & inside) ? R.bad : one;
}

}  // namespace

// kWidth particles at a time, then the rest one by one.
void ab4_slots(const Ab4Update& U, int first, int last, Ab4Reduced<double>& R) {
  Ab4Reduced<Lanes> wide{};
  int i = first;
  for (; i + kWidth <= last; i += kWidth) ab4_lanes(U, i, wide);
  for (; i < last; ++i) ab4_lanes(U, i, R);
  for (int l = 0; l < kWidth; ++l) {
    R.max_dev = larger(R.max_dev, wide.max_dev[l]);
    R.disp2 = larger(R.disp2, wide.disp2[l]);
    R.speed2 = larger(R.speed2, wide.speed2[l]);
    R.bounces += wide.bounces[l];
    R.bad = larger(R.bad, wide.bad[l]);
  }
}

}  // namespace slosh::core::sph::SLOSH_ISA_NS
