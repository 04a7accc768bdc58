#include "slosh/core/free_surface.hpp"

#include <algorithm>
#include <cmath>

#include "slosh/core/kernel.hpp"

namespace slosh::core {

void build_measure_grid(const SimParams& p, const double* x, const double* y, const double* rho,
                        MeasureGrid& g) {
  const double L = p.tank.length, H = p.tank.height, h = p.h;
  const bool corners = p.numerics.corner_ghosts;
  g.ux.clear();
  g.uy.clear();
  g.urho.clear();
  auto add = [&g](double xi, double yi, double ri) {
    g.ux.push_back(xi);
    g.uy.push_back(yi);
    g.urho.push_back(ri);
  };
  for (int i = 0; i < p.particles; ++i) {
    const double xi = x[i], yi = y[i], ri = rho[i];
    add(xi, yi, ri);
    // mirror images across each wall within h, then across each corner (seed eq. 14)
    const bool left = xi < h, right = xi > L - h, bottom = yi < h, top = yi > H - h;
    if (left) add(-xi, yi, ri);
    if (right) add(2.0 * L - xi, yi, ri);
    if (bottom) add(xi, -yi, ri);
    if (top) add(xi, 2.0 * H - yi, ri);
    if (!corners) continue;
    if (left && bottom) add(-xi, -yi, ri);
    if (right && bottom) add(2.0 * L - xi, -yi, ri);
    if (left && top) add(-xi, 2.0 * H - yi, ri);
    if (right && top) add(2.0 * L - xi, 2.0 * H - yi, ri);
  }
  // cell-linked list of edge h by a counting sort (cells hold the support of any point)
  g.cell_size = h;
  g.ncx = static_cast<int>(std::ceil((L + 2.0 * h) / h)) + 1;
  g.ncy = static_cast<int>(std::ceil((H + 2.0 * h) / h)) + 1;
  const int cells = g.ncx * g.ncy, total = static_cast<int>(g.ux.size());
  g.cell_start.assign(static_cast<std::size_t>(cells) + 1, 0);
  g.cell_of.resize(total);
  const double inv = 1.0 / h;
  for (int k = 0; k < total; ++k) {
    const int cx = std::clamp(static_cast<int>((g.ux[k] + h) * inv), 0, g.ncx - 1);
    const int cy = std::clamp(static_cast<int>((g.uy[k] + h) * inv), 0, g.ncy - 1);
    g.cell_of[k] = cy * g.ncx + cx;
    ++g.cell_start[g.cell_of[k] + 1];
  }
  for (int c = 0; c < cells; ++c) g.cell_start[c + 1] += g.cell_start[c];
  g.x.resize(total);
  g.y.resize(total);
  g.rho.resize(total);
  // cell_start[c] serves as a fill cursor, then is restored by one shift
  for (int k = 0; k < total; ++k) {
    const int a = g.cell_start[g.cell_of[k]]++;
    g.x[a] = g.ux[k];
    g.y[a] = g.uy[k];
    g.rho[a] = g.urho[k];
  }
  for (int c = cells; c > 0; --c) g.cell_start[c] = g.cell_start[c - 1];
  g.cell_start[0] = 0;
}

namespace {

// Sum over the grid's entries within h of (x, y) of weight(j) W(r), with the Wendland C2
// measurement kernel of support h (smooth, so sums are near one at any point, unlike the
// spiky kernel's; see tests/core/test_kernel.cpp).
template <class Weight>
double kernel_sum(const SimParams& p, const MeasureGrid& g, double x, double y, Weight weight) {
  const WendlandC2Kernel kernel(p.h);
  const double h2 = p.h * p.h;
  // cells are h wide, so the 3 x 3 block around (x, y) holds the whole support
  const int cx = static_cast<int>(std::floor((x + g.cell_size) / g.cell_size));
  const int cy = static_cast<int>(std::floor((y + g.cell_size) / g.cell_size));
  double sum = 0.0;
  for (int j = std::max(cy - 1, 0); j <= std::min(cy + 1, g.ncy - 1); ++j) {
    for (int i = std::max(cx - 1, 0); i <= std::min(cx + 1, g.ncx - 1); ++i) {
      const int c = j * g.ncx + i;
      for (int a = g.cell_start[c]; a < g.cell_start[c + 1]; ++a) {
        const double rx = x - g.x[a], ry = y - g.y[a];
        const double r2 = rx * rx + ry * ry;
        if (r2 < h2) sum += weight(a) * kernel.w(std::sqrt(r2));
      }
    }
  }
  return sum;
}

}  // namespace

double fluid_fraction(const SimParams& p, const MeasureGrid& g, double x, double y) {
  return kernel_sum(p, g, x, y, [&](int a) { return p.mass / g.rho[a]; });
}

double smoothed_density(const SimParams& p, const MeasureGrid& g, double x, double y) {
  return kernel_sum(p, g, x, y, [&](int) { return p.mass; });
}

double probe_elevation(const SimParams& p, const MeasureGrid& g, double x) {
  const double H = p.tank.height;
  const double step = 0.5 * p.dy;
  x = std::clamp(x, 0.0, p.tank.length);
  double below = 0.0;
  for (double y = 0.5 * step; y <= H; y += step) {
    if (fluid_fraction(p, g, x, y) < 0.5) {
      // the fraction crossed 1/2 between `below` and y: bisect to 1/256 of the scan step
      double lo = below, hi = y;
      for (int k = 0; k < 8; ++k) {
        const double mid = 0.5 * (lo + hi);
        (fluid_fraction(p, g, x, mid) < 0.5 ? hi : lo) = mid;
      }
      return 0.5 * (lo + hi) - p.tank.fill_height;
    }
    below = y;
  }
  return H - p.tank.fill_height;
}

std::vector<Vec2> surface_outline(const SimParams& p, const MeasureGrid& g, double delta) {
  const double H = p.tank.height, rho0 = p.fluid.density;
  const double step = 0.5 * std::min(p.dx, p.dy);
  const int m_top = static_cast<int>(std::floor(H / step));
  const double norm = p.h * p.h / (rho0 * step * step);  // 5-point Laplacian scaled by h^2/rho0
  std::vector<double> mid(m_top + 1), lap(m_top + 1);
  std::vector<Vec2> outline;
  outline.reserve(p.nx + 1);
  for (int k = 0; k <= p.nx; ++k) {
    const double x = k * p.dx;
    for (int m = 0; m <= m_top; ++m) mid[m] = smoothed_density(p, g, x, m * step);
    // Laplacian of the smoothed density (seed eq. 19) by the 5-point stencil
    for (int m = 1; m < m_top; ++m) {
      const double y = m * step;
      const double sides = smoothed_density(p, g, x - step, y) + smoothed_density(p, g, x + step, y);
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
