#pragma once
// Smoothing kernels in 2-D with compact support radius h. One type per kernel, used alike by
// the pair loop of the SPH engine (grad_factor, on SIMD vectors of doubles there), the
// free-surface gauges (w) and the tests.

#include <algorithm>
#include <numbers>

namespace slosh::core {

/// Spiky kernel (Desbrun & Gascuel 1996; seed eq. 4): W = alpha (h - r)^3 for r < h, with
/// alpha = 10 / (pi h^5), which integrates to one over the plane.
struct SpikyKernel {
  double h = 0.0;           // m, support radius
  double alpha = 0.0;       // 1/m^5
  double grad_scale = 0.0;  // 1/m^5, -3 alpha (grad_factor's constant, computed once)

  explicit SpikyKernel(double support)
      : h(support),
        alpha(10.0 / (std::numbers::pi * support * support * support * support * support)),
        grad_scale(-3.0 * alpha) {}

  /// W(r) in 1/m^2.
  double w(double r) const {
    if (r >= h) return 0.0;
    const double q = h - r;
    return alpha * q * q * q;
  }
  /// (dW/dr) / r in 1/m^4 for 0 < r < h, from r and 1/r: -3 alpha (h - r)^2 / r. T is double or
  /// a GCC vector of doubles (lane by lane the same operations, so the same result).
  template <class T>
  T grad_factor(T r, T inv_r) const {
    const T q = h - r;
    return grad_scale * q * q * inv_r;
  }
  /// dW/dr in 1/m^3 (negative inside the support; 0 outside).
  double dwdr(double r) const { return r >= h || r <= 0.0 ? 0.0 : grad_factor(r, 1.0 / r) * r; }
};

/// Wendland C2 kernel in 2-D (Wendland 1995): W = 7/(pi R^2) (1 - q)^4 (1 + 4q), q = r/R < 1.
/// Smoother than the spiky kernel, so its lattice sums are close to one at any point; used for
/// free-surface measurement, and in the pair forces with numerics.kernel = wendland_c2.
struct WendlandC2Kernel {
  double h = 0.0;           // m, support radius R
  double norm = 0.0;        // 1/m^2, 7/(pi R^2)
  double inv_h = 0.0;       // 1/m, 1/R
  double grad_scale = 0.0;  // 1/m^4, -20 norm / R^2
  // (grad_factor's constants, computed once: in its loop they were a scalar division and
  // multiplications per call, on the divider the vector square roots and divisions need)

  explicit WendlandC2Kernel(double support)
      : h(support),
        norm(7.0 / (std::numbers::pi * support * support)),
        inv_h(1.0 / support),
        grad_scale(-20.0 * norm / (support * support)) {}

  /// W(r) in 1/m^2.
  double w(double r) const { return r >= h ? 0.0 : w_within(r); }
  /// W(r) for a finite r >= 0 without a branch (1 - q clamped at 0 past the support, where W is
  /// 0 either way), so that loops over it vectorise: the values of w().
  double w_within(double r) const {
    const double q = r / h, a = std::max(1.0 - q, 0.0);
    return norm * a * a * a * a * (1.0 + 4.0 * q);
  }
  /// (dW/dr) / r in 1/m^4 for 0 <= r < h: -20 norm (1 - q)^3 / R^2 (finite at r = 0). T is
  /// double or a GCC vector of doubles; inv_r is not needed.
  template <class T>
  T grad_factor(T r, T /*inv_r*/) const {
    const T a = 1.0 - r * inv_h;
    return grad_scale * a * a * a;
  }
  /// dW/dr in 1/m^3: -20 q (1 - q)^3 norm / R.
  double dwdr(double r) const { return r >= h ? 0.0 : grad_factor(r, 0.0) * r; }
};

}  // namespace slosh::core
