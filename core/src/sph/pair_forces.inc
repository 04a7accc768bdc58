// The pair loop, compiled once per instruction set: pair_forces.cpp includes this file for the
// x86-64 baseline and pair_forces_avx2.cpp with -mavx2. SLOSH_ISA_NS names the namespace.
// Everything here is plain C++ on GCC vector types of four doubles; the compiler maps them onto
// two SSE2 registers or one AVX register, lane by lane the same operations.

#include <cmath>
#include <cstring>

#include "slosh/core/kernel.hpp"
#include "sph/pair_forces.hpp"

namespace slosh::core::sph::SLOSH_ISA_NS {
namespace {

typedef double v4 __attribute__((vector_size(32)));     // four doubles
typedef long long m4 __attribute__((vector_size(32)));  // four lane masks

[[gnu::always_inline]] inline v4 load(const double* p) {
  v4 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
[[gnu::always_inline]] inline void store(double* p, v4 a) { std::memcpy(p, &a, sizeof a); }
// The four values of four particles in records of four (kin or mat), at offsets b0..b3 (4 times
// the particle's index), transposed into four vectors of one field each.
struct Fields {
  v4 f0, f1, f2, f3;
};
[[gnu::always_inline]] inline Fields gather(const double* rec, int b0, int b1, int b2, int b3) {
  const v4 r0 = load(rec + b0), r1 = load(rec + b1), r2 = load(rec + b2), r3 = load(rec + b3);
  // the same two-input lane selection, spelled by each compiler
#if defined(__clang__)
#define SLOSH_SHUFFLE(a, b, i0, i1, i2, i3) __builtin_shufflevector(a, b, i0, i1, i2, i3)
#else
  typedef long long i4 __attribute__((vector_size(32)));
#define SLOSH_SHUFFLE(a, b, i0, i1, i2, i3) __builtin_shuffle(a, b, i4{i0, i1, i2, i3})
#endif
  const v4 t0 = SLOSH_SHUFFLE(r0, r1, 0, 4, 2, 6);  // f0 f0 f2 f2 of b0 b1 b0 b1
  const v4 t1 = SLOSH_SHUFFLE(r0, r1, 1, 5, 3, 7);  // f1 f1 f3 f3
  const v4 t2 = SLOSH_SHUFFLE(r2, r3, 0, 4, 2, 6);
  const v4 t3 = SLOSH_SHUFFLE(r2, r3, 1, 5, 3, 7);
  return {SLOSH_SHUFFLE(t0, t2, 0, 1, 4, 5), SLOSH_SHUFFLE(t1, t3, 0, 1, 4, 5),
          SLOSH_SHUFFLE(t0, t2, 2, 3, 6, 7), SLOSH_SHUFFLE(t1, t3, 2, 3, 6, 7)};
#undef SLOSH_SHUFFLE
}
[[gnu::always_inline]] inline v4 vsqrt(v4 a) { return v4{std::sqrt(a[0]), std::sqrt(a[1]), std::sqrt(a[2]), std::sqrt(a[3])}; }
// the lanes added in a fixed order, the same on every instruction set
[[gnu::always_inline]] inline double lane_sum(v4 a) { return (a[0] + a[1]) + (a[2] + a[3]); }

// Rows [a0, a1) of the pair interaction of seed eqs. 9, 10 and 12 (the kernel's grad_factor
// for eq. 4 or Wendland C2), with the optional delta-SPH density diffusion of Molteni &
// Colagrossi (2009) and Monaghan's (1992) artificial viscosity. Each fluid particle a sums the
// contributions of all its neighbours b (gather only, no scatter), four entries at a time;
// entries beyond h (the Verlet skin and the padding) and coincident pairs (r < 1e-12 h, whose
// gradient has no direction) contribute exactly zero through masks, without branches.
template <class Kernel, bool kDiffusion, bool kArtificial, Pass kPass>
double rows(const PairJob& J, const Kernel& kernel, int a0, int a1) {
  constexpr bool kDensity = kPass != Pass::kForce;
  constexpr bool kMomentum = kPass == Pass::kFused || kPass == Pass::kForce;
  constexpr bool kKept = kPass == Pass::kContinuity || kPass == Pass::kForce;
  const double h2 = J.h * J.h, eta2 = 0.01 * h2, tiny2 = 1e-24 * h2;
  // every particle has the same mass m_b = mass, so it multiplies the sums once, at the end
  const double mass = J.mass;
  const double visc = 2.0 * J.viscosity;  // seed eq. 12: 2 mu (times m_b / (rho_a rho_b))
  const double diffusion = 2.0 * J.diffusion * J.h * J.c0;
  const double artificial = J.artificial * J.h * J.c0;
  const v4 zero = {0.0, 0.0, 0.0, 0.0};
  double wall_force = 0.0;
  for (int a = a0; a < a1; ++a) {
    const int k0 = J.start[a], k1 = J.start[a + 1];
    const double xa = J.kin[4 * a], ya = J.kin[4 * a + 1], ua = J.kin[4 * a + 2], va = J.kin[4 * a + 3];
    const double rho_a = J.mat[4 * a], inv_a = J.mat[4 * a + 1], pa = J.mat[4 * a + 2];
    const double visc_a = visc * inv_a;
    // The hydrostatic density rho^H(y) = rho0 (1 + rho0 g (h_l - y) / B)^(1/gamma) (the
    // initial state's) about a to second order: rho^H_b - rho^H_a = k_a r_y + q_a r_y^2 (r_y =
    // y_a - y_b), with k_a = -d rho^H / dy = rho0 rho_a g / (gamma (p_a + B)) and q_a =
    // (1 - gamma) k_a^2 / (2 rho_a), both in a's own density and pressure; times 1 or 0
    // (PairJob::hydrostatic_diffusion). pa is p_a / rho_a^2. Only the diffusion reads them.
    [[maybe_unused]] double k_a = 0.0, q_a = 0.0;
    if constexpr (kDiffusion) {
      k_a = J.hydrostatic_diffusion * J.gravity_over_gamma * J.rho0 * inv_a /
            (pa + J.b_tait * inv_a * inv_a);
      q_a = 0.5 * (1.0 - J.gamma) * k_a * k_a * inv_a;
    }
    v4 acc_x = zero, acc_y = zero, acc_r = zero, wall = zero;
    for (int k = k0; k < k1; k += kLanes) {
      // the list holds offsets into the records of four: 4 b
      const int b0 = J.nb[k], b1 = J.nb[k + 1], b2 = J.nb[k + 2], b3 = J.nb[k + 3];
      const Fields kin = gather(J.kin, b0, b1, b2, b3);  // x, y, u, v
      const Fields mat = gather(J.mat, b0, b1, b2, b3);  // rho, 1/rho, p/rho^2, ghost
      const v4 rx = xa - kin.f0, ry = ya - kin.f1;
      v4 fac, w;       // (dW/dr)/r and (dW/dr) r / (r^2 + eta^2)
      v4 inv_e = zero; // 1 / (r^2 + eta^2)
      if constexpr (kKept) {
        fac = load(J.kept_fac + k);
        w = load(J.kept_w + k);
        if constexpr (kArtificial && kMomentum) inv_e = 1.0 / (rx * rx + ry * ry + eta2);
      } else {
        const v4 r2 = rx * rx + ry * ry;
        const m4 inside = (r2 < h2) & (r2 >= tiny2);
        // one division, d = 1 / (r^2 (r^2 + eta^2)), gives 1/(r^2 + eta^2) = d r^2 and
        // 1/r = r d (r^2 + eta^2); it runs beside the square root, not after it
        const v4 e = r2 + eta2;
        const v4 d = 1.0 / (r2 * e);
        const v4 r = vsqrt(r2);
        fac = inside ? kernel.grad_factor(r, r * (d * e)) : zero;
        inv_e = inside ? d * r2 : zero;
        w = fac * r2 * inv_e;
        if constexpr (kPass == Pass::kGradient) {
          store(J.kept_fac + k, fac);
          store(J.kept_w + k, w);
        }
      }
      const v4 gx = fac * rx, gy = fac * ry;  // grad_a W_ab
      const v4 du = ua - kin.f2, dv = va - kin.f3;
      if constexpr (kDensity) {
        // continuity, seed eq. 9
        v4 dr = du * gx + dv * gy;
        if constexpr (kDiffusion) {
          // Molteni & Colagrossi (2009); with the hydrostatic form, Fourtakas et al. (2019)
          // eq. 16: the dynamic density difference, fluid pairs only (k_a = 0 and the mask 1
          // otherwise, which leaves the first form's values exactly as they are)
          const v4 fluid = 1.0 - J.hydrostatic_diffusion * mat.f3;
          dr += diffusion * ((mat.f0 - rho_a) - ry * (k_a + q_a * ry)) * (zero - w) * mat.f1 * fluid;
        }
        acc_r += dr;
      }
      if constexpr (kMomentum) {
        // pressure, seed eq. 10, and Morris viscosity, seed eq. 12
        v4 pp = pa + mat.f2;
        if constexpr (kArtificial) {
          // Pi_ab = -alpha h c0 (u_ab . r_ab) / (rho_ab (r^2 + eta^2)) for approaching pairs
          const v4 ur = du * rx + dv * ry;
          const v4 rho_ab = 0.5 * (rho_a + mat.f0);
          pp -= ur < 0.0 ? artificial * ur * inv_e / rho_ab : zero;
        }
        const v4 vis = visc_a * mat.f1 * w;
        const v4 fx = vis * du - pp * gx, fy = vis * dv - pp * gy;
        acc_x += fx;
        acc_y += fy;
        wall += mat.f3 * fx;  // the walls' share: ghost-on-fluid
      }
    }
    if constexpr (kMomentum) {
      J.ax[a] = mass * lane_sum(acc_x);
      J.ay[a] = mass * lane_sum(acc_y);
      wall_force += mass * (mass * lane_sum(wall));  // m_a times the acceleration from ghosts
    }
    if constexpr (kDensity) J.ar[a] = mass * lane_sum(acc_r);
  }
  return wall_force;
}

template <class Kernel, Pass kPass>
double rows_for(const PairJob& J, int a0, int a1) {
  const Kernel kernel(J.h);
  const bool diffusion = J.diffusion > 0.0, artificial = J.artificial > 0.0;
  if (diffusion && artificial) return rows<Kernel, true, true, kPass>(J, kernel, a0, a1);
  if (diffusion) return rows<Kernel, true, false, kPass>(J, kernel, a0, a1);
  if (artificial) return rows<Kernel, false, true, kPass>(J, kernel, a0, a1);
  return rows<Kernel, false, false, kPass>(J, kernel, a0, a1);
}

template <Pass kPass>
double rows_pass(const PairJob& J, int a0, int a1) {
  return J.kernel == KernelType::kWendlandC2 ? rows_for<WendlandC2Kernel, kPass>(J, a0, a1)
                                             : rows_for<SpikyKernel, kPass>(J, a0, a1);
}

}  // namespace

double pair_rows(const PairJob& job, Pass pass, int row_begin, int row_end) {
  switch (pass) {
    case Pass::kFused: return rows_pass<Pass::kFused>(job, row_begin, row_end);
    case Pass::kGradient: return rows_pass<Pass::kGradient>(job, row_begin, row_end);
    case Pass::kContinuity: return rows_pass<Pass::kContinuity>(job, row_begin, row_end);
    case Pass::kForce: return rows_pass<Pass::kForce>(job, row_begin, row_end);
  }
  return 0.0;
}

}  // namespace slosh::core::sph::SLOSH_ISA_NS
