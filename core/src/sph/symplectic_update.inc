// The particle updates of a symplectic step (symplectic_update.hpp), compiled once per
// instruction set: the including file defines SLOSH_ISA_NS (its namespace) and
// SLOSH_SYMPLECTIC_WIDTH (particles per vector: 2 for SSE2, 4 for AVX2, 8 for AVX-512). Built
// with -ffp-contract=off on the wider sets, so that no multiply and add fuse.

#include <cmath>
#include <cstring>

#include "sph/symplectic_update.hpp"
#include "sph/walls.hpp"

namespace slosh::core::sph::SLOSH_ISA_NS {
namespace {

constexpr int kWidth = SLOSH_SYMPLECTIC_WIDTH;
typedef double Lanes __attribute__((vector_size(8 * SLOSH_SYMPLECTIC_WIDTH)));

// Each update reads and writes kWidth particles at once (Lanes) and the remainder one by one
// (double), with the same operations lane by lane, so every particle gets the same bits.
template <class T>
constexpr int kCount = sizeof(T) / sizeof(double);
template <class T>
[[gnu::always_inline]] inline T load(const double* p) {
  if constexpr (kCount<T> == 1) {
    return *p;
  } else {
    T r;
    std::memcpy(&r, p, sizeof r);
    return r;
  }
}
template <class T>
[[gnu::always_inline]] inline void store(double* p, T a) {
  if constexpr (kCount<T> == 1) *p = a;
  else std::memcpy(p, &a, sizeof a);
}
template <class T>
[[gnu::always_inline]] inline double lane(T a, int l) {
  if constexpr (kCount<T> == 1) return a;
  else return a[l];
}
// the larger of a and b as std::max, a < b ? b : a, lane by lane
template <class T>
[[gnu::always_inline]] inline T larger(T a, T b) {
  return a < b ? b : a;
}
// the slots i, i + 1, ... of T's lanes, as doubles (exact below 2^53)
template <class T>
[[gnu::always_inline]] inline T slots_from(int i) {
  if constexpr (kCount<T> == 1) {
    return i;
  } else {
    T r;
    for (int l = 0; l < kCount<T>; ++l) r[l] = i + l;
    return r;
  }
}

// What the updates of T's lanes found so far, lane by lane (each lane's slots ascend).
template <class T>
struct Found {
  T bounces = T{} + 0.0;  // reflections, exact
  T disp2 = T{} + 0.0, speed2 = T{} + 0.0, accel2 = T{} + 0.0;
  T max_dev = T{} + 0.0, worst = T{} - 1.0, bad = T{} - 1.0, outside = T{} - 1.0;  // slots, -1: none
};

// Folds the lanes of F into R by join()'s rules.
template <class T>
void fold(const Found<T>& F, KdkReduced& R) {
  for (int l = 0; l < kCount<T>; ++l) {
    KdkReduced d;
    d.bounces = static_cast<std::int64_t>(lane(F.bounces, l));
    d.disp2 = lane(F.disp2, l);
    d.speed2 = lane(F.speed2, l);
    d.accel2 = lane(F.accel2, l);
    d.check = {lane(F.max_dev, l), static_cast<int>(lane(F.worst, l)),
               static_cast<int>(lane(F.bad, l)), static_cast<int>(lane(F.outside, l))};
    join(R, d);
  }
}

template <class T>
[[gnu::always_inline]] inline void half_kick(const Kdk& K, int i, Found<T>& F) {
  const T zero = T{} + 0.0, one = zero + 1.0;
  T un = load<T>(K.u + i) + K.half * load<T>(K.fu + i);
  T vn = load<T>(K.v + i) + K.half * load<T>(K.fv + i);
  const T u_free = un;
  const T flag = MirroredGhosts::bounce_back(K.br, K.e, K.L, K.H, load<T>(K.x + i),
                                             load<T>(K.y + i), un, vn)
                     ? one
                     : zero;
  store(K.bounce_du + i, un - u_free);
  F.bounces += flag;
  for (int l = 0; l < kCount<T>; ++l)  // saturating
    K.bounced[i + l] += static_cast<std::uint8_t>((lane(flag, l) != 0.0) & (K.bounced[i + l] != 255));
  store(K.u + i, un);
  store(K.v + i, vn);
}

template <class T>
[[gnu::always_inline]] inline void drift(const Kdk& K, int i, Found<T>& F) {
  const T x = load<T>(K.x + i) + K.dt * load<T>(K.u + i);
  const T y = load<T>(K.y + i) + K.dt * load<T>(K.v + i);
  store(K.x + i, x);
  store(K.y + i, y);
  const T mx = x - load<T>(K.xb + i), my = y - load<T>(K.yb + i);
  F.disp2 = larger(F.disp2, mx * mx + my * my);
}

template <class T>
[[gnu::always_inline]] inline void density(const Kdk& K, int i) {
  const T rho = load<T>(K.rho + i) + K.half * (load<T>(K.g0 + i) + load<T>(K.g1 + i));
  store(K.rho + i, rho);
  if (K.gamma == 7.0) {
    store(K.pres + i, tait_pressure7(rho, K.rho0, K.b_tait));
  } else {
    for (int l = 0; l < kCount<T>; ++l)
      K.pres[i + l] = tait_pressure(lane(rho, l), K.rho0, K.b_tait, K.gamma);
  }
}

template <class T>
[[gnu::always_inline]] inline void second_kick(const Kdk& K, int i, Found<T>& F) {
  const T fu = load<T>(K.fu + i), fv = load<T>(K.fv + i);
  const T un = load<T>(K.u + i) + K.half * fu, vn = load<T>(K.v + i) + K.half * fv;
  const T rn = load<T>(K.rho + i);
  store(K.u + i, un);
  store(K.v + i, vn);
  F.speed2 = larger(F.speed2, un * un + vn * vn);
  F.accel2 = larger(F.accel2, fu * fu + fv * fv);
  const T slot = slots_from<T>(i);
  T dev = rn * K.inv_rho0 - 1.0;
  dev = dev < 0.0 ? -dev : dev;
  // strictly larger: a lane's slots ascend, so a tie keeps the smaller slot
  const auto deeper = dev > F.max_dev;
  F.max_dev = deeper ? dev : F.max_dev;
  F.worst = deeper ? slot : F.worst;
  // a non-finite value makes the sum non-finite, and t - t is then NaN
  const T xn = load<T>(K.x + i), yn = load<T>(K.y + i);
  const T sum = xn + yn + un + vn + rn;
  const auto finite = sum - sum == 0.0;
  const auto inside = (xn >= 0.0) & (xn <= K.L) & (yn >= 0.0) & (yn <= K.H);
  F.bad = finite ? F.bad : slot;  // the largest
  F.outside = finite ? (inside ? F.outside : (F.outside < 0.0 ? slot : F.outside)) : F.outside;
}

// step(K, i, F) over the slots: kWidth at a time, then the rest one by one, folded into R.
template <class Step>
[[gnu::always_inline]] inline void each(const Kdk& K, SlotRange slots, KdkReduced& R, Step step) {
  Found<Lanes> wide;
  Found<double> rest;
  int i = slots.first;
  for (; i + kWidth <= slots.last; i += kWidth) step(K, i, wide);
  for (; i < slots.last; ++i) step(K, i, rest);
  fold(wide, R);
  fold(rest, R);
}

}  // namespace

void half_kicks(const Kdk& K, SlotRange slots, KdkReduced& R) {
  each(K, slots, R, [](const Kdk& k, int i, auto& f) { half_kick(k, i, f); });
}
void drifts(const Kdk& K, SlotRange slots, KdkReduced& R) {
  each(K, slots, R, [](const Kdk& k, int i, auto& f) { drift(k, i, f); });
}
void densities(const Kdk& K, SlotRange slots) {
  int i = slots.first;
  for (; i + kWidth <= slots.last; i += kWidth) density<Lanes>(K, i);
  for (; i < slots.last; ++i) density<double>(K, i);
}
void second_kicks(const Kdk& K, SlotRange slots, KdkReduced& R) {
  each(K, slots, R, [](const Kdk& k, int i, auto& f) { second_kick(k, i, f); });
}

}  // namespace slosh::core::sph::SLOSH_ISA_NS
