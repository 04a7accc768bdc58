// The pair loop, compiled once per instruction set: pair_forces.cpp includes this file for the
// x86-64 baseline, pair_forces_avx2.cpp with -mavx2 and pair_forces_avx512.cpp with -mavx512f
// (SLOSH_WIDE). SLOSH_ISA_NS names the namespace. Everything here is plain C++ on GCC vector
// types of doubles, lane by lane the same operations on every instruction set: with AVX-512 a
// group's two rows run side by side in vectors of eight (one register), otherwise one after
// the other in vectors of four (two SSE2 registers or one AVX register).

#include <cmath>
#include <cstring>
#if defined(SLOSH_WIDE)
#include <immintrin.h>
#endif

#include "slosh/core/kernel.hpp"
#include "sph/pair_forces.hpp"

namespace slosh::core::sph::SLOSH_ISA_NS {
namespace {

typedef double v4 __attribute__((vector_size(32)));     // four doubles: one row's lanes
typedef double v8 __attribute__((vector_size(64)));     // eight doubles: two rows' lanes
typedef long long m4 __attribute__((vector_size(32)));  // lane masks
typedef long long m8 __attribute__((vector_size(64)));

template <class V>
struct Lanes;
template <>
struct Lanes<v4> {
  using Mask = m4;
  static constexpr int kCount = 4;
};
template <>
struct Lanes<v8> {
  using Mask = m8;
  static constexpr int kCount = 8;
};

template <class V>
[[gnu::always_inline]] inline V load(const double* p) {
  V r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
template <class V>
[[gnu::always_inline]] inline void store(double* p, V a) {
  std::memcpy(p, &a, sizeof a);
}
[[gnu::always_inline]] inline v8 concat(v4 lo, v4 hi) {
  return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
}
// A per-row value in a row's lanes: for vectors of eight, the group's first row's in the first
// four lanes and its second row's in the last four.
[[gnu::always_inline]] inline v4 row_value(v4*, const double* first, const double*) {
  return v4{} + *first;
}
[[gnu::always_inline]] inline v8 row_value(v8*, const double* first, const double* second) {
  return v8{*first, *first, *first, *first, *second, *second, *second, *second};
}

// The four values of four or eight particles in records of four (kin or mat), at the offsets
// of a block of the list (4 times the particle's index; each four in the slots of
// kSlotOfEntry), transposed into four vectors of one field each, lane l holding the block's
// entry l.
template <class V>
struct Fields {
  V f0, f1, f2, f3;
};
[[gnu::always_inline]] inline Fields<v4> gather(v4*, const double* rec, const int* b) {
  const v4 r0 = load<v4>(rec + b[kSlotOfEntry[0]]), r1 = load<v4>(rec + b[kSlotOfEntry[1]]),
           r2 = load<v4>(rec + b[kSlotOfEntry[2]]), r3 = load<v4>(rec + b[kSlotOfEntry[3]]);
  const v4 t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6);  // f0 f0 f2 f2 of b0 b1 b0 b1
  const v4 t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);  // f1 f1 f3 f3
  const v4 t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6);
  const v4 t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
  return {__builtin_shufflevector(t0, t2, 0, 1, 4, 5), __builtin_shufflevector(t1, t3, 0, 1, 4, 5),
          __builtin_shufflevector(t0, t2, 2, 3, 6, 7), __builtin_shufflevector(t1, t3, 2, 3, 6, 7)};
}
// The records at lo and hi in one register of eight. With AVX-512 the second is inserted
// straight from memory (vinsertf64x4 with a memory operand: 7 % faster on the paper case's fused
// pass than a load and a register insert, bench_pass); the same values. (The masked insert
// keeping every lane is the plain one: GCC 12's _mm512_insertf64x4 reads an undefined
// register, which -Werror=maybe-uninitialized rejects.)
[[gnu::always_inline]] inline v8 two_records(const double* lo, const double* hi) {
#if defined(SLOSH_WIDE)
  const __m512d low = _mm512_castpd256_pd512(_mm256_loadu_pd(lo));
  return v8(_mm512_mask_insertf64x4(low, 0xFF, low, _mm256_loadu_pd(hi), 1));
#else
  return concat(load<v4>(lo), load<v4>(hi));
#endif
}
// Two records per register (slots 0 and 1, 2 and 3, ...), then one round of in-lane unpacks
// (vunpcklpd, vunpckhpd) and one of 128-bit lane selects (vshuff64x2). These leave slot
// s_l of each four in lane l, s = (0, 2, 1, 3): entry l, as the list is stored
// (kSlotOfEntry). On the paper case's fused pass 5 % faster than two rounds of full
// permutes (vpermt2pd and vshuff64x2) of the slots in their order (bench_pass).
static_assert(kSlotOfEntry[0] == 0 && kSlotOfEntry[1] == 2 && kSlotOfEntry[2] == 1 &&
              kSlotOfEntry[3] == 3);
[[gnu::always_inline]] inline Fields<v8> gather(v8*, const double* rec, const int* b) {
  const v8 z01 = two_records(rec + b[0], rec + b[1]);  // f0 f1 f2 f3 of slot 0, of slot 1
  const v8 z23 = two_records(rec + b[2], rec + b[3]);
  const v8 z45 = two_records(rec + b[4], rec + b[5]);
  const v8 z67 = two_records(rec + b[6], rec + b[7]);
  // by pairs of lanes: f0 of slots 0 2, f2 of 0 2, f0 of 1 3, f2 of 1 3 (t1: f1 and f3)
  const v8 t0 = __builtin_shufflevector(z01, z23, 0, 8, 2, 10, 4, 12, 6, 14);
  const v8 t1 = __builtin_shufflevector(z01, z23, 1, 9, 3, 11, 5, 13, 7, 15);
  const v8 t2 = __builtin_shufflevector(z45, z67, 0, 8, 2, 10, 4, 12, 6, 14);
  const v8 t3 = __builtin_shufflevector(z45, z67, 1, 9, 3, 11, 5, 13, 7, 15);
  // one field of slots 0 2 1 3 4 6 5 7: entries 0 1 2 3 4 5 6 7
  return {__builtin_shufflevector(t0, t2, 0, 1, 4, 5, 8, 9, 12, 13),
          __builtin_shufflevector(t1, t3, 0, 1, 4, 5, 8, 9, 12, 13),
          __builtin_shufflevector(t0, t2, 2, 3, 6, 7, 10, 11, 14, 15),
          __builtin_shufflevector(t1, t3, 2, 3, 6, 7, 10, 11, 14, 15)};
}
template <class V>
[[gnu::always_inline]] inline V vsqrt(V a) {
  V r;
  for (int l = 0; l < Lanes<V>::kCount; ++l) r[l] = std::sqrt(a[l]);
  return r;
}
// a row's four lanes, from lane l0 on, added in a fixed order, the same on every instruction set
template <class V>
[[gnu::always_inline]] inline double row_sum(V a, int l0) {
  return (a[l0] + a[l0 + 1]) + (a[l0 + 2] + a[l0 + 3]);
}

// What a row's pair loop reads of its own particle a, in a row's lanes.
template <class V>
struct Own {
  V x, y, u, v, rho, inv, p;  // p is p_a / rho_a^2
};
template <class V>
struct Sums {
  V x, y, r, wall;  // acceleration, density rate, and the ghosts' share of the x-force
};

// The constants of the pair interaction, the same for every row.
struct PairConstants {
  double h2, eta2, tiny2;  // m^2: h^2, (0.1 h)^2, (1e-12 h)^2
  double visc;             // 2 mu (seed eq. 12, times m_b / (rho_a rho_b))
  double diffusion;        // 2 delta h c0
  double artificial;       // alpha h c0
};
inline PairConstants pair_constants(const PairJob& J) {
  const double h2 = J.h * J.h;
  return {h2, 0.01 * h2, 1e-24 * h2, 2.0 * J.viscosity, 2.0 * J.diffusion * J.h * J.c0,
          J.artificial * J.h * J.c0};
}

// What a row's sums use of its own particle beyond its values.
template <class V>
struct RowTerms {
  V visc_a;    // 2 mu / rho_a
  V k_a, q_a;  // the hydrostatic density's slope and curvature about a (below)
};
template <class V, bool kDiffusion>
[[gnu::always_inline]] inline RowTerms<V> row_terms(const PairJob& J, const PairConstants& C,
                                                    const Own<V>& A) {
  const V zero = {};
  RowTerms<V> T{C.visc * A.inv, zero, zero};
  // The hydrostatic density rho^H(y) = rho0 (1 + rho0 g (h_l - y) / B)^(1/gamma) (the initial
  // state's) about a to second order: rho^H_b - rho^H_a = k_a r_y + q_a r_y^2 (r_y = y_a -
  // y_b), with k_a = -d rho^H / dy = rho0 rho_a g / (gamma (p_a + B)) and q_a = (1 - gamma)
  // k_a^2 / (2 rho_a), both in a's own density and pressure; times 1 or 0
  // (PairJob::hydrostatic_diffusion). Only the diffusion reads them.
  if constexpr (kDiffusion) {
    T.k_a = J.hydrostatic_diffusion * J.gravity_over_gamma * J.rho0 * A.inv /
            (A.p + J.b_tait * A.inv * A.inv);
    T.q_a = 0.5 * (1.0 - J.gamma) * T.k_a * T.k_a * A.inv;
  }
  return T;
}

// The pair interaction of seed eqs. 9, 10 and 12 (the kernel's grad_factor for eq. 4 or
// Wendland C2), with the optional delta-SPH density diffusion of Molteni & Colagrossi (2009)
// and Monaghan's (1992) artificial viscosity, of the entries k .. k + kGroupLanes - 1 (the
// lanes of V from k), added to acc: the entries of one row for vectors of four, of both rows
// of a group for vectors of eight. Gather only: each particle sums the contributions of all
// its neighbours b, no scatter. Entries beyond h (the Verlet skin and the padding) and
// coincident pairs (r < 1e-12 h, whose gradient has no direction) contribute exactly zero
// through masks, without branches.
template <class V, class Kernel, bool kDiffusion, bool kArtificial, Pass kPass>
[[gnu::always_inline]] inline void add_entries(const PairJob& J, const PairConstants& C,
                                               const Kernel& kernel, const Own<V>& A,
                                               const RowTerms<V>& T, int k, Sums<V>& acc) {
  using Mask = typename Lanes<V>::Mask;
  constexpr bool kDensity = kPass != Pass::kForce;
  constexpr bool kMomentum = kPass == Pass::kFused || kPass == Pass::kForce;
  constexpr bool kKept = kPass == Pass::kContinuity || kPass == Pass::kForce;
  const V zero = {};
  // the list holds offsets into the records of four: 4 b
  const Fields<V> kin = gather(static_cast<V*>(nullptr), J.kin, J.nb + k);  // x, y, u, v
  const Fields<V> mat = gather(static_cast<V*>(nullptr), J.mat, J.nb + k);  // rho, 1/rho,
                                                                            // p/rho^2, ghost
  const V rx = A.x - kin.f0, ry = A.y - kin.f1;
  V fac, w;        // (dW/dr)/r and (dW/dr) r / (r^2 + eta^2)
  V inv_e = zero;  // 1 / (r^2 + eta^2)
  if constexpr (kKept) {
    fac = load<V>(J.kept_fac + k);
    w = load<V>(J.kept_w + k);
    if constexpr (kArtificial && kMomentum) inv_e = 1.0 / (rx * rx + ry * ry + C.eta2);
  } else {
    const V r2 = rx * rx + ry * ry;
    const Mask inside = (r2 < C.h2) & (r2 >= C.tiny2);
    // one division, d = 1 / (r^2 (r^2 + eta^2)), gives 1/(r^2 + eta^2) = d r^2 and 1/r = r d
    // (r^2 + eta^2); it runs beside the square root, not after it
    const V e = r2 + C.eta2;
    const V d = 1.0 / (r2 * e);
    const V r = vsqrt(r2);
    fac = inside ? kernel.grad_factor(r, r * (d * e)) : zero;
    inv_e = inside ? d * r2 : zero;
    w = fac * r2 * inv_e;
    if constexpr (kPass == Pass::kGradient) {
      store(J.kept_fac + k, fac);
      store(J.kept_w + k, w);
    }
  }
  const V gx = fac * rx, gy = fac * ry;  // grad_a W_ab
  const V du = A.u - kin.f2, dv = A.v - kin.f3;
  if constexpr (kDensity) {
    // continuity, seed eq. 9
    V dr = du * gx + dv * gy;
    if constexpr (kDiffusion) {
      // Molteni & Colagrossi (2009); with the hydrostatic form, Fourtakas et al. (2019) eq.
      // 16: the dynamic density difference, fluid pairs only (k_a = 0 and the mask 1
      // otherwise, which leaves the first form's values exactly as they are)
      const V fluid = 1.0 - J.hydrostatic_diffusion * mat.f3;
      dr += C.diffusion * ((mat.f0 - A.rho) - ry * (T.k_a + T.q_a * ry)) * (zero - w) * mat.f1 *
            fluid;
    }
    acc.r += dr;
  }
  if constexpr (kMomentum) {
    // pressure, seed eq. 10, and Morris viscosity, seed eq. 12
    V pp = A.p + mat.f2;
    if constexpr (kArtificial) {
      // Pi_ab = -alpha h c0 (u_ab . r_ab) / (rho_ab (r^2 + eta^2)) for approaching pairs
      const V ur = du * rx + dv * ry;
      const V rho_ab = 0.5 * (A.rho + mat.f0);
      pp -= ur < 0.0 ? C.artificial * ur * inv_e / rho_ab : zero;
    }
    const V vis = T.visc_a * mat.f1 * w;
    const V fx = vis * du - pp * gx, fy = vis * dv - pp * gy;
    acc.x += fx;
    acc.y += fy;
    acc.wall += mat.f3 * fx;  // the walls' share: ghost-on-fluid
  }
}

// The sums of the entries k0 + kGroupLanes j (j = 0, 1, ...) below k1.
template <class V, class Kernel, bool kDiffusion, bool kArtificial, Pass kPass>
[[gnu::always_inline]] inline Sums<V> sums(const PairJob& J, const PairConstants& C,
                                           const Kernel& kernel, const Own<V>& A, int k0,
                                           int k1) {
  const RowTerms<V> T = row_terms<V, kDiffusion>(J, C, A);
  Sums<V> acc{};
  for (int k = k0; k < k1; k += kGroupLanes)
    add_entries<V, Kernel, kDiffusion, kArtificial, kPass>(J, C, kernel, A, T, k, acc);
  return acc;
}

// Groups [g0, g1): with AVX-512 both rows of a group at once in vectors of eight, which halves
// the instructions per entry and gives the processor two independent chains of a row's short
// loop (about twelve entries at beta = 2) to overlap, and two groups at a time, their entries'
// steps alternating (the same operations in the same order for each group: the same bits), so
// that four chains are in flight; otherwise row by row in vectors of four. Every particle has
// the same mass m_b = mass, so it multiplies the sums once, at the end.
template <class Kernel, bool kDiffusion, bool kArtificial, Pass kPass>
double groups(const PairJob& J, const Kernel& kernel, int g0, int g1) {
  constexpr bool kDensity = kPass != Pass::kForce;
  constexpr bool kMomentum = kPass == Pass::kFused || kPass == Pass::kForce;
#if defined(SLOSH_WIDE)
  using V = v8;
  constexpr int kPasses = 1;  // both rows in one loop
#else
  using V = v4;
  constexpr int kPasses = kGroupRows;  // one loop per row
#endif
  const PairConstants C = pair_constants(J);
  const double mass = J.mass;
  // (copied, as the stores into the outputs could otherwise alias them)
  const double body_x = J.body_x, body_y = J.body_y;
  const int fluid_rows = J.fluid_rows;
  double* const out_x = J.ax;
  double* const out_y = J.ay;
  double* const out_r = J.ar;
  double wall_force = 0.0;
  // row q's values (and, for vectors of eight, the group's second row's) of group g
  auto own = [&J](int g, int q) {
    const int* rows = J.rows + kGroupRows * g;
    const double* k_first = J.kin + 4 * rows[q];
    const double* k_second = J.kin + 4 * rows[kGroupRows - 1];
    const double* m_first = J.mat + 4 * rows[q];
    const double* m_second = J.mat + 4 * rows[kGroupRows - 1];
    V* const tag = nullptr;
    return Own<V>{row_value(tag, k_first, k_second),         row_value(tag, k_first + 1, k_second + 1),
                  row_value(tag, k_first + 2, k_second + 2), row_value(tag, k_first + 3, k_second + 3),
                  row_value(tag, m_first, m_second),         row_value(tag, m_first + 1, m_second + 1),
                  row_value(tag, m_first + 2, m_second + 2)};
  };
  // the sums of row q (and the second) of group g to the rows' outputs, rows 2g + q (and
  // 2g + 1): lanes 4r..4r+3 hold row q + r
  auto finish = [&](int g, [[maybe_unused]] int q,
                    const Sums<V>& S) __attribute__((always_inline)) {
#if defined(SLOSH_WIDE)
    // both rows' four sums at once, each (s0 + s1) + (s2 + s3) of its row's lanes as
    // row_sum() adds them, in two rounds of permutes and additions: lanes 0-3 of t hold the
    // first row's x, y, wall and density sums, lanes 4-7 the second row's
    const v8 xy = __builtin_shufflevector(S.x, S.y, 0, 8, 2, 10, 4, 12, 6, 14) +
                  __builtin_shufflevector(S.x, S.y, 1, 9, 3, 11, 5, 13, 7, 15);
    const v8 wr = __builtin_shufflevector(S.wall, S.r, 0, 8, 2, 10, 4, 12, 6, 14) +
                  __builtin_shufflevector(S.wall, S.r, 1, 9, 3, 11, 5, 13, 7, 15);
    const v8 t = mass * (__builtin_shufflevector(xy, wr, 0, 1, 8, 9, 4, 5, 12, 13) +
                         __builtin_shufflevector(xy, wr, 2, 3, 10, 11, 6, 7, 14, 15));
    typedef double v2 __attribute__((vector_size(16)));
    const int r0 = kGroupRows * g;
    // both rows, or the first alone when the second is the padding row, by a masked store
    // (with a branch here instead GCC compiled the finish as a function of its own, and the
    // fused pass took 6 % longer, bench_pass)
    const __mmask8 rows = r0 + 1 < fluid_rows ? 0x3 : 0x1;
    auto put = [&](double* out, v2 value) __attribute__((always_inline)) {
      _mm_mask_storeu_pd(out + r0, rows, __m128d(value));
    };
    if constexpr (kMomentum) {
      put(out_x, __builtin_shufflevector(t, t, 0, 4) + body_x);
      put(out_y, __builtin_shufflevector(t, t, 1, 5) + body_y);
      // m_a times the acceleration from ghosts, row by row (the padding row adds zero)
      wall_force += mass * t[2];
      wall_force += mass * t[6];
    }
    if constexpr (kDensity) put(out_r, __builtin_shufflevector(t, t, 3, 7));
#else
    for (int r = 0; r < Lanes<V>::kCount / kLanes; ++r) {
      const int row = kGroupRows * g + q + r, l0 = kLanes * r;
      if constexpr (kMomentum) {
        const double ax = mass * row_sum(S.x, l0), ay = mass * row_sum(S.y, l0);
        // m_a times the acceleration from ghosts, row by row (the padding row adds zero)
        wall_force += mass * (mass * row_sum(S.wall, l0));
        if (row < fluid_rows) {
          out_x[row] = ax + body_x;
          out_y[row] = ay + body_y;
        }
      }
      if constexpr (kDensity)
        if (row < fluid_rows) out_r[row] = mass * row_sum(S.r, l0);
    }
#endif
  };
  int g = g0;
#if defined(SLOSH_WIDE)
  for (; g + 1 < g1; g += 2) {
    const Own<V> A = own(g, 0), B = own(g + 1, 0);
    const RowTerms<V> TA = row_terms<V, kDiffusion>(J, C, A), TB = row_terms<V, kDiffusion>(J, C, B);
    Sums<V> sa{}, sb{};
    int ka = J.start[g], kb = J.start[g + 1];
    const int a1 = J.start[g + 1], b1 = J.start[g + 2];
    for (; ka < a1 && kb < b1; ka += kGroupLanes, kb += kGroupLanes) {
      add_entries<V, Kernel, kDiffusion, kArtificial, kPass>(J, C, kernel, A, TA, ka, sa);
      add_entries<V, Kernel, kDiffusion, kArtificial, kPass>(J, C, kernel, B, TB, kb, sb);
    }
    for (; ka < a1; ka += kGroupLanes)
      add_entries<V, Kernel, kDiffusion, kArtificial, kPass>(J, C, kernel, A, TA, ka, sa);
    for (; kb < b1; kb += kGroupLanes)
      add_entries<V, Kernel, kDiffusion, kArtificial, kPass>(J, C, kernel, B, TB, kb, sb);
    finish(g, 0, sa);
    finish(g + 1, 0, sb);
  }
#endif
  for (; g < g1; ++g) {
    const int k0 = J.start[g], k1 = J.start[g + 1];
    for (int q = 0; q < kPasses; ++q)
      finish(g, q, sums<V, Kernel, kDiffusion, kArtificial, kPass>(J, C, kernel, own(g, q),
                                                                     k0 + kLanes * q, k1));
  }
  return wall_force;
}

template <class Kernel, Pass kPass>
double rows_for(const PairJob& J, int a0, int a1) {
  const Kernel kernel(J.h);
  const bool diffusion = J.diffusion > 0.0, artificial = J.artificial > 0.0;
  if (diffusion && artificial) return groups<Kernel, true, true, kPass>(J, kernel, a0, a1);
  if (diffusion) return groups<Kernel, true, false, kPass>(J, kernel, a0, a1);
  if (artificial) return groups<Kernel, false, true, kPass>(J, kernel, a0, a1);
  return groups<Kernel, false, false, kPass>(J, kernel, a0, a1);
}

template <Pass kPass>
double rows_pass(const PairJob& J, int a0, int a1) {
  return J.kernel == KernelType::kWendlandC2 ? rows_for<WendlandC2Kernel, kPass>(J, a0, a1)
                                             : rows_for<SpikyKernel, kPass>(J, a0, a1);
}

}  // namespace

double pair_groups(const PairJob& job, Pass pass, int group_begin, int group_end) {
  switch (pass) {
    case Pass::kFused: return rows_pass<Pass::kFused>(job, group_begin, group_end);
    case Pass::kGradient: return rows_pass<Pass::kGradient>(job, group_begin, group_end);
    case Pass::kContinuity: return rows_pass<Pass::kContinuity>(job, group_begin, group_end);
    case Pass::kForce: return rows_pass<Pass::kForce>(job, group_begin, group_end);
  }
  return 0.0;
}

int list_candidates(const double* sx, const double* sy, int lo, int hi, int self, double x,
                    double y, double reach2, int* out) {
  int count = 0, b = lo;
#if defined(SLOSH_WIDE)
  // eight candidates at a time: one compare gives the mask of those kept, which the compress
  // packs to the front of a vector of their offsets, stored whole (the rest is overwritten)
  const __m512d vx = _mm512_set1_pd(x), vy = _mm512_set1_pd(y), vr = _mm512_set1_pd(reach2);
  const __m256i step = _mm256_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28);
  for (; b < hi; b += 8) {
    const int left = hi - b;
    const __mmask8 valid = left >= 8 ? __mmask8(0xff) : __mmask8((1u << left) - 1u);
    const __m512d dx = _mm512_sub_pd(vx, _mm512_maskz_loadu_pd(valid, sx + b));
    const __m512d dy = _mm512_sub_pd(vy, _mm512_maskz_loadu_pd(valid, sy + b));
    const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    __mmask8 keep = _mm512_mask_cmp_pd_mask(valid, r2, vr, _CMP_LT_OQ);
    if (self >= b && self < b + 8) keep = __mmask8(keep & ~(1u << (self - b)));
    const __m256i offsets = _mm256_add_epi32(_mm256_set1_epi32(4 * b), step);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + count),
                        _mm256_maskz_compress_epi32(keep, offsets));
    count += __builtin_popcount(keep);
  }
#else
  // every candidate written, kept by advancing the count: no branch on the distance
  for (; b < hi; ++b) {
    const double rx = x - sx[b], ry = y - sy[b];
    out[count] = 4 * b;
    count += (b != self) & (rx * rx + ry * ry < reach2);
  }
#endif
  return count;
}

}  // namespace slosh::core::sph::SLOSH_ISA_NS
