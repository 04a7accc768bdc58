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

}  // namespace slosh::core
