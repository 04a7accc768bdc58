#include "slosh/core/wall_loads.hpp"

#include <algorithm>
#include <cmath>

#include "slosh/core/kernel.hpp"

namespace slosh::core {
namespace {

// A wall point is wet when the kernel sum of the fluid there reaches this: the fluid fraction
// 1/2 of the free-surface gauges (free_surface.hpp) over a half-support (the wall cuts the
// other half away, where the gauges count the mirror images).
constexpr double kWet = 0.25;

bool side_wall(Wall w) { return w == Wall::kLeft || w == Wall::kRight; }

// Along-wall coordinate s and distance d from the wall (m) of a point (x, y).
void wall_coordinates(Wall w, double L, double H, double x, double y, double& s, double& d) {
  switch (w) {
    case Wall::kLeft:
      s = y;
      d = x;
      return;
    case Wall::kRight:
      s = y;
      d = L - x;
      return;
    case Wall::kBottom:
      s = x;
      d = y;
      return;
    case Wall::kRoof:
      s = x;
      d = H - y;
      return;
  }
}

// One particle (or image) at s = si along a wall and d from it (d2 = d^2) added to the profile
// cells lo..hi, whose midpoints lie within the kernel's support of it: the weights
// V W(r) and V W(r) (c0 + c1 s), W without its branch (WendlandC2Kernel::w_within), so that the
// loop over the cells vectorises.
void scatter(double* __restrict num, double* __restrict den, int lo, int hi, double ds_cell,
             double si, double d2, double volume, double c0, double c1,
             const WendlandC2Kernel& kernel) {
  for (int k = lo; k <= hi; ++k) {
    const double s = (k + 0.5) * ds_cell, ds = s - si;
    const double wk = volume * kernel.w_within(std::sqrt(d2 + ds * ds));
    num[k] += wk * (c0 + c1 * s);
    den[k] += wk;
  }
}

}  // namespace

WallPressureMeter::WallPressureMeter(const SimParams& params, std::vector<PressureProbe> probes)
    : length_(params.tank.length),
      height_(params.tank.height),
      h_(params.h),
      mass_(params.mass),
      particles_(params.particles),
      probes_(std::move(probes)),
      probe_pressure_(probes_.size(), 0.0) {
  const double target = std::min(params.dx, params.dy);  // m, profile cell
  for (int w = 0; w < 4; ++w) {
    Band& b = walls_[w];
    b.length = side_wall(Wall(w)) ? height_ : length_;
    const int cells = std::max(1, int(std::ceil(b.length / target)));
    b.ds = b.length / cells;
    b.num.assign(cells, 0.0);
    b.den.assign(cells, 0.0);
    b.pressure.assign(cells, 0.0);
    b.near.assign(particles_, 0);
  }
}

void WallPressureMeter::wall_point(Wall wall, double s, double& xw, double& yw) const {
  switch (wall) {
    case Wall::kLeft:
      xw = 0.0;
      yw = s;
      return;
    case Wall::kRight:
      xw = length_;
      yw = s;
      return;
    case Wall::kBottom:
      xw = s;
      yw = 0.0;
      return;
    case Wall::kRoof:
      xw = s;
      yw = height_;
      return;
  }
}

double WallPressureMeter::point_pressure(Wall wall, double s, const double* x, const double* y,
                                         const double* rho, const double* p, double fx,
                                         double fy) const {
  const WendlandC2Kernel kernel(h_);
  const Band& b = walls_[int(wall)];
  double xw = 0.0, yw = 0.0;
  wall_point(wall, s, xw, yw);
  const double h2 = h_ * h_;
  double num = 0.0, den = 0.0;
  for (int k = 0; k < b.count; ++k) {
    const int j = b.near[k];
    double sj = 0.0, dj = 0.0;
    wall_coordinates(wall, length_, height_, x[j], y[j], sj, dj);
    // the particle and its images across the walls at the two ends of this one
    for (const double si : {sj, -sj, 2.0 * b.length - sj}) {
      const double r2 = dj * dj + (s - si) * (s - si);
      if (r2 >= h2) continue;
      const double w = mass_ / rho[j] * kernel.w(std::sqrt(r2));
      num += w * (p[j] + rho[j] * (fx * (xw - x[j]) + fy * (yw - y[j])));
      den += w;
    }
  }
  return den >= kWet ? num / den : 0.0;
}

void WallPressureMeter::measure(const double* x, const double* y, const double* rho,
                                const double* p, double fx, double fy) {
  const WendlandC2Kernel kernel(h_);
  const double h = h_, h2 = h * h;
  // the particles within h of each wall
  for (Band& b : walls_) b.count = 0;
  for (int j = 0; j < particles_; ++j) {
    if (x[j] < h) walls_[int(Wall::kLeft)].near[walls_[int(Wall::kLeft)].count++] = j;
    if (x[j] > length_ - h) walls_[int(Wall::kRight)].near[walls_[int(Wall::kRight)].count++] = j;
    if (y[j] < h) walls_[int(Wall::kBottom)].near[walls_[int(Wall::kBottom)].count++] = j;
    if (y[j] > height_ - h) walls_[int(Wall::kRoof)].near[walls_[int(Wall::kRoof)].count++] = j;
  }
  // each wall's profile: every particle near it scattered to the cell midpoints within h
  for (int w = 0; w < 4; ++w) {
    Band& b = walls_[w];
    const Wall wall = Wall(w);
    const int cells = int(b.num.size());
    std::fill(b.num.begin(), b.num.end(), 0.0);
    std::fill(b.den.begin(), b.den.end(), 0.0);
    double* const num = b.num.data();
    double* const den = b.den.data();
    double xw0 = 0.0, yw0 = 0.0, xw1 = 0.0, yw1 = 0.0;  // the wall point at s = 0 and s = 1 m
    wall_point(wall, 0.0, xw0, yw0);
    wall_point(wall, 1.0, xw1, yw1);
    const double dfds = fx * (xw1 - xw0) + fy * (yw1 - yw0);  // m/s^2, f . dr_w/ds
    const double inv_ds = 1.0 / b.ds;
    for (int n = 0; n < b.count; ++n) {
      const int j = b.near[n];
      double sj = 0.0, dj = 0.0;
      wall_coordinates(wall, length_, height_, x[j], y[j], sj, dj);
      const double reach2 = h2 - dj * dj;
      if (reach2 <= 0.0) continue;
      const double reach = std::sqrt(reach2), volume = mass_ / rho[j];
      // the carried pressure is linear along the wall: value(s) = c0 + c1 s
      const double c0 = p[j] + rho[j] * (fx * (xw0 - x[j]) + fy * (yw0 - y[j]));
      const double c1 = rho[j] * dfds;
      // the particle, and its images across the walls at the ends of this one within h of them
      const double images[3] = {sj, -sj, 2.0 * b.length - sj};
      const bool present[3] = {true, sj<h, sj> b.length - h};
      for (int m = 0; m < 3; ++m) {
        if (!present[m]) continue;
        const double si = images[m];
        const int lo = std::max(0, int(std::ceil((si - reach) * inv_ds - 0.5)));
        const int hi = std::min(cells - 1, int(std::floor((si + reach) * inv_ds - 0.5)));
        scatter(num, den, lo, hi, b.ds, si, dj * dj, volume, c0, c1, kernel);
      }
    }
    for (int k = 0; k < cells; ++k) b.pressure[k] = b.den[k] >= kWet ? b.num[k] / b.den[k] : 0.0;
  }
  // the loads: midpoint-rule integrals of the profiles
  auto integral = [](const Band& b, auto lever) {
    double sum = 0.0;
    for (std::size_t k = 0; k < b.pressure.size(); ++k)
      sum += b.pressure[k] * lever((double(k) + 0.5) * b.ds);
    return sum * b.ds;
  };
  const double half = 0.5 * length_;
  loads_.moment_left = integral(walls_[int(Wall::kLeft)], [](double s) { return s; });
  loads_.moment_right = -integral(walls_[int(Wall::kRight)], [](double s) { return s; });
  loads_.moment_bottom =
      -integral(walls_[int(Wall::kBottom)], [half](double s) { return s - half; });
  loads_.moment_ebp = loads_.moment_left + loads_.moment_right;
  loads_.moment_ibp = loads_.moment_ebp + loads_.moment_bottom;
  loads_.roof_force = integral(walls_[int(Wall::kRoof)], [](double) { return 1.0; });
  for (std::size_t g = 0; g < probes_.size(); ++g)
    probe_pressure_[g] = point_pressure(probes_[g].wall, probes_[g].at, x, y, rho, p, fx, fy);
}

}  // namespace slosh::core
