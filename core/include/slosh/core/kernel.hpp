#pragma once
// Smoothing kernels in 2-D with compact support radius h.

#include <numbers>

namespace slosh::core {

/// Spiky kernel (Desbrun & Gascuel 1996; seed eq. 4): W = alpha (h - r)^3 for r < h, with
/// alpha = 10 / (pi h^5), which integrates to one over the plane.
struct SpikyKernel {
  double h = 0.0;      // m, support radius
  double alpha = 0.0;  // 1/m^5

  explicit SpikyKernel(double support) : h(support), alpha(10.0 / (std::numbers::pi * support * support * support * support * support)) {}

  /// W(r) in 1/m^2.
  double w(double r) const {
    if (r >= h) return 0.0;
    const double q = h - r;
    return alpha * q * q * q;
  }
  /// dW/dr in 1/m^3 (negative inside the support).
  double dwdr(double r) const {
    if (r >= h) return 0.0;
    const double q = h - r;
    return -3.0 * alpha * q * q;
  }
};

/// Wendland C2 kernel in 2-D (Wendland 1995): W = 7/(pi R^2) (1 - q)^4 (1 + 4q), q = r/R < 1.
/// Smoother than the spiky kernel, so its lattice sums are close to one at any point; used for
/// free-surface measurement.
struct WendlandC2Kernel {
  double h = 0.0;      // m, support radius R
  double norm = 0.0;   // 1/m^2, 7/(pi R^2)

  explicit WendlandC2Kernel(double support) : h(support), norm(7.0 / (std::numbers::pi * support * support)) {}

  /// W(r) in 1/m^2.
  double w(double r) const {
    if (r >= h) return 0.0;
    const double q = r / h, a = 1.0 - q;
    return norm * a * a * a * a * (1.0 + 4.0 * q);
  }
  /// dW/dr in 1/m^3: -20 q (1 - q)^3 norm / R.
  double dwdr(double r) const {
    if (r >= h) return 0.0;
    const double q = r / h, a = 1.0 - q;
    return -20.0 * norm * q * a * a * a / h;
  }
};

}  // namespace slosh::core
