// Kernel properties on a lattice (seed eq. 4): normalisation and a vanishing gradient sum.
#include <gtest/gtest.h>

#include <cmath>

#include "slosh/core/kernel.hpp"

namespace slosh::core {
namespace {

// Sums W and grad W over a regular lattice of spacing dx around an interior point.
struct LatticeSums {
  double w = 0.0, gx = 0.0, gy = 0.0;
};

LatticeSums lattice_sums(double h, double dx, double ox, double oy) {
  const SpikyKernel kernel(h);
  LatticeSums s;
  const int n = static_cast<int>(std::ceil(h / dx)) + 2;
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      const double rx = ox - i * dx, ry = oy - j * dx;
      const double r = std::hypot(rx, ry);
      s.w += kernel.w(r) * dx * dx;
      if (r > 0.0) {
        const double f = kernel.dwdr(r) / r;
        s.gx += f * rx * dx * dx;
        s.gy += f * ry * dx * dx;
      }
    }
  }
  return s;
}

class KernelLattice : public ::testing::TestWithParam<double> {};

// The lattice sum of W dx^2, averaged over evaluation points spread across one lattice cell,
// equals the integral of W over the plane (Poisson summation): it must be one.
TEST_P(KernelLattice, CellAveragedLatticeSumIsOne) {
  const double beta = GetParam();
  const double dx = 0.01;
  const int m = 20;
  double mean = 0.0;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b)
      mean += lattice_sums(beta * dx, dx, (a + 0.5) * dx / m, (b + 0.5) * dx / m).w / (m * m);
  EXPECT_NEAR(mean, 1.0, 2e-3) << "beta = " << beta;
}

// Evaluated on a particle itself, the spiky kernel's cusp (self term 10/(pi beta^2)) makes the
// sum exceed one: 1.274 at the paper's beta = 2, converging as beta^-3 (measured 2.2/beta^3).
// This is why the free-surface gauges use the Wendland kernel, and why the paper's density comes
// from the continuity equation rather than a kernel sum.
TEST_P(KernelLattice, OnLatticeSumConvergesAsBetaCubed) {
  const double beta = GetParam();
  const double dx = 0.01;
  const double err = lattice_sums(beta * dx, dx, 0.0, 0.0).w - 1.0;
  EXPECT_GT(err, 0.0);
  EXPECT_LT(err, 2.3 / (beta * beta * beta)) << "beta = " << beta;
}

TEST_P(KernelLattice, GradientSumsToZeroOnSymmetricLattice) {
  const double beta = GetParam();
  const double dx = 0.01;
  const LatticeSums s = lattice_sums(beta * dx, dx, 0.0, 0.0);
  // The gradient scale is 1/h; a symmetric lattice cancels it to round-off.
  EXPECT_LT(std::abs(s.gx) * beta * dx, 1e-12);
  EXPECT_LT(std::abs(s.gy) * beta * dx, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Betas, KernelLattice, ::testing::Values(2.0, 3.0, 4.0, 6.0));

TEST(WendlandKernel, LatticeSumNearOneAnywhere) {
  // Support 2 dx, the measurement kernel at the paper's resolution: within 4% at any point.
  const double dx = 0.01, R = 2 * dx;
  const WendlandC2Kernel kernel(R);
  for (double ox : {0.0, 0.25 * dx, 0.5 * dx}) {
    for (double oy : {0.0, 0.1 * dx, 0.5 * dx}) {
      double s = 0.0;
      for (int i = -4; i <= 4; ++i)
        for (int j = -4; j <= 4; ++j) s += kernel.w(std::hypot(ox - i * dx, oy - j * dx)) * dx * dx;
      EXPECT_NEAR(s, 1.0, 0.04) << ox << "," << oy;
    }
  }
  const double e = 1e-7, r = 0.7 * R;
  EXPECT_NEAR(kernel.dwdr(r), (kernel.w(r + e) - kernel.w(r - e)) / (2 * e), 1e-4);
}

TEST(SpikyKernel, ContinuousIntegralIsOne) {
  // Midpoint rule of 2 pi r W(r) over [0, h] with fine steps: the exact normalisation.
  const SpikyKernel kernel(0.02);
  const int n = 200000;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) * kernel.h / n;
    sum += 2.0 * M_PI * r * kernel.w(r) * kernel.h / n;
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(SpikyKernel, DerivativeMatchesFiniteDifference) {
  const SpikyKernel kernel(0.02);
  for (double r : {0.001, 0.005, 0.01, 0.015, 0.019}) {
    const double e = 1e-7;
    const double fd = (kernel.w(r + e) - kernel.w(r - e)) / (2 * e);
    EXPECT_NEAR(kernel.dwdr(r), fd, 1e-6 * std::abs(fd)) << "r = " << r;
  }
  EXPECT_EQ(kernel.w(0.02), 0.0);
  EXPECT_EQ(kernel.dwdr(0.021), 0.0);
}

}  // namespace
}  // namespace slosh::core
