#include "slosh/core/free_surface.hpp"

#include <algorithm>
#include <cmath>

#include "slosh/core/kernel.hpp"

namespace slosh::core {
namespace {

// Sum over fluid and ghost particles within h of (x, y) of weight(j) W(r), with the Wendland C2
// measurement kernel of support h (smooth, so sums are near one at any point, unlike the
// spiky kernel's; see tests/core/test_kernel.cpp).
template <class Weight>
double kernel_sum(const SimParams& p, const SimState& s, double x, double y, Weight weight) {
  const WendlandC2Kernel kernel(p.h);
  const double h2 = p.h * p.h;
  // cells are at least h wide, so the 3 x 3 block around (x, y) holds the whole support
  const int cx = static_cast<int>(std::floor((x + s.cell_size) / s.cell_size));
  const int cy = static_cast<int>(std::floor((y + s.cell_size) / s.cell_size));
  double sum = 0.0;
  for (int j = std::max(cy - 1, 0); j <= std::min(cy + 1, s.ncy - 1); ++j) {
    for (int i = std::max(cx - 1, 0); i <= std::min(cx + 1, s.ncx - 1); ++i) {
      const int c = j * s.ncx + i;
      for (int a = s.cell_start[c]; a < s.cell_start[c + 1]; ++a) {
        const double rx = x - s.sx[a], ry = y - s.sy[a];
        const double r2 = rx * rx + ry * ry;
        if (r2 < h2) sum += weight(a) * kernel.w(std::sqrt(r2));
      }
    }
  }
  return sum;
}

}  // namespace

double fluid_fraction(const SimParams& p, const SimState& s, double x, double y) {
  return kernel_sum(p, s, x, y, [&](int a) { return p.mass / s.srho[a]; });
}

double smoothed_density(const SimParams& p, const SimState& s, double x, double y) {
  return kernel_sum(p, s, x, y, [&](int) { return p.mass; });
}

double probe_elevation(const SimParams& p, const SimState& s, double x) {
  const double H = p.tank.height;
  const double step = 0.5 * p.dy;
  x = std::clamp(x, 0.0, p.tank.length);
  double below = 0.0;
  for (double y = 0.5 * step; y <= H; y += step) {
    if (fluid_fraction(p, s, x, y) < 0.5) {
      // the fraction crossed 1/2 between `below` and y: bisect to 1/256 of the scan step
      double lo = below, hi = y;
      for (int k = 0; k < 8; ++k) {
        const double mid = 0.5 * (lo + hi);
        (fluid_fraction(p, s, x, mid) < 0.5 ? hi : lo) = mid;
      }
      return 0.5 * (lo + hi) - p.tank.fill_height;
    }
    below = y;
  }
  return H - p.tank.fill_height;
}

std::vector<Vec2> surface_outline(const SimParams& p, const SimState& s, double delta) {
  const double H = p.tank.height, rho0 = p.fluid.density;
  const double step = 0.5 * std::min(p.dx, p.dy);
  const int m_top = static_cast<int>(std::floor(H / step));
  const double norm = p.h * p.h / (rho0 * step * step);  // 5-point Laplacian scaled by h^2/rho0
  std::vector<double> mid(m_top + 1), lap(m_top + 1);
  std::vector<Vec2> outline;
  outline.reserve(p.nx + 1);
  for (int k = 0; k <= p.nx; ++k) {
    const double x = k * p.dx;
    for (int m = 0; m <= m_top; ++m) mid[m] = smoothed_density(p, s, x, m * step);
    // Laplacian of the smoothed density (seed eq. 19) by the 5-point stencil
    for (int m = 1; m < m_top; ++m) {
      const double y = m * step;
      const double sides = smoothed_density(p, s, x - step, y) + smoothed_density(p, s, x + step, y);
      lap[m] = norm * (sides + mid[m - 1] + mid[m + 1] - 4.0 * mid[m]);
    }
    // scan upward: the surface is the first zero crossing from below after the Laplacian has
    // entered the band lap < -delta, where the smoothed density is between 0.2 and 0.8 rho0
    double y_surface = -1.0;
    bool inside_band = false;
    for (int m = 2; m < m_top; ++m) {
      if (lap[m - 1] < -delta) inside_band = true;
      if (inside_band && lap[m - 1] < 0.0 && lap[m] >= 0.0) {
        const double y = (m - 1 + lap[m - 1] / (lap[m - 1] - lap[m])) * step;
        const double level = 0.5 * (mid[m - 1] + mid[m]) / rho0;
        if (level > 0.2 && level < 0.8) {
          y_surface = y;
          break;
        }
        inside_band = false;
      }
    }
    if (y_surface < 0.0) {
      // no crossing in the band (dry column or liquid up to the roof): fall back to the height
      // where the smoothed density falls below half of rho0
      y_surface = H;
      for (int m = 0; m <= m_top; ++m) {
        if (mid[m] < 0.5 * rho0) {
          y_surface = m * step;
          break;
        }
      }
    }
    outline.push_back({x, y_surface});
  }
  return outline;
}

}  // namespace slosh::core
