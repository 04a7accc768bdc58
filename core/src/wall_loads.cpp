#include "slosh/core/wall_loads.hpp"

#include <algorithm>
#include <cmath>

#include "slosh/core/kernel.hpp"
#include "wall_profile.hpp"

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
    b.pressure.assign(cells, 0.0);
    b.near.assign(particles_, 0);
    // the bins of the images along the wall: one per cell, and reach_cells + 1 beyond each end
    // for the images across the end walls (within h of them). An image within h of cell k's
    // midpoint (k + 1/2) ds lies in cell k - m .. k + m for m = floor(h / ds + 1/2) (the
    // 1e-9 keeps an image at h on the safe side of the rounding of h / ds).
    b.reach_cells = int(std::floor(h_ / b.ds + 0.5 + 1e-9));
    b.bins = cells + 2 * b.reach_cells + 2;
    b.bin_start.assign(b.bins + 1, 0);
    const std::size_t images = 3 * std::size_t(particles_);  // a particle and its two images
    for (auto* f : {&b.image_s, &b.image_d2, &b.image_v, &b.image_c0, &b.image_c1, &b.sorted_s,
                    &b.sorted_d2, &b.sorted_v, &b.sorted_c0, &b.sorted_c1})
      f->assign(images, 0.0);
    b.image_bin.assign(images, 0);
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
  // each wall's profile. The images (each particle near the wall, and its images across the
  // walls at the ends of this one within h of them) are put in bins of the cells along the
  // wall (a stable counting sort), so that the images within h of a cell's midpoint lie in
  // the bins of reach_cells cells either side of its own; each cell then sums its own
  // (wall::profile). Scattering each image to the cells within its reach instead was bound
  // by latency: consecutive images share cells, so each waited for the last one's sums.
  const wall::ProfileFn profile = wall::profile_for_current_isa();
  for (int w = 0; w < 4; ++w) {
    Band& b = walls_[w];
    const Wall wall = Wall(w);
    double xw0 = 0.0, yw0 = 0.0, xw1 = 0.0, yw1 = 0.0;  // the wall point at s = 0 and s = 1 m
    wall_point(wall, 0.0, xw0, yw0);
    wall_point(wall, 1.0, xw1, yw1);
    const double dfds = fx * (xw1 - xw0) + fy * (yw1 - yw0);  // m/s^2, f . dr_w/ds
    const double inv_ds = 1.0 / b.ds;
    const int offset = b.reach_cells + 1;  // the bin of cell 0
    int images = 0;
    for (int n = 0; n < b.count; ++n) {
      const int j = b.near[n];
      double sj = 0.0, dj = 0.0;
      wall_coordinates(wall, length_, height_, x[j], y[j], sj, dj);
      if (dj * dj >= h2) continue;
      const double volume = mass_ / rho[j];
      // the carried pressure is linear along the wall: value(s) = c0 + c1 s
      const double c0 = p[j] + rho[j] * (fx * (xw0 - x[j]) + fy * (yw0 - y[j]));
      const double c1 = rho[j] * dfds;
      const double at[3] = {sj, -sj, 2.0 * b.length - sj};
      const bool present[3] = {true, sj < h, sj > b.length - h};
      for (int m = 0; m < 3; ++m) {
        if (!present[m]) continue;
        b.image_s[images] = at[m];
        b.image_d2[images] = dj * dj;
        b.image_v[images] = volume;
        b.image_c0[images] = c0;
        b.image_c1[images] = c1;
        b.image_bin[images] =
            std::clamp(int(std::floor(at[m] * inv_ds)) + offset, 0, b.bins - 1);
        ++images;
      }
    }
    int* const start = b.bin_start.data();
    std::fill(b.bin_start.begin(), b.bin_start.end(), 0);
    for (int i = 0; i < images; ++i) ++start[b.image_bin[i] + 1];
    for (int c = 0; c < b.bins; ++c) start[c + 1] += start[c];
    // start[c] serves as the fill cursor of bin c, then is restored by one shift
    for (int i = 0; i < images; ++i) {
      const int to = start[b.image_bin[i]]++;
      b.sorted_s[to] = b.image_s[i];
      b.sorted_d2[to] = b.image_d2[i];
      b.sorted_v[to] = b.image_v[i];
      b.sorted_c0[to] = b.image_c0[i];
      b.sorted_c1[to] = b.image_c1[i];
    }
    for (int c = b.bins; c > 0; --c) start[c] = start[c - 1];
    start[0] = 0;
    const wall::BinnedImages binned{b.sorted_s.data(),  b.sorted_d2.data(), b.sorted_v.data(),
                                    b.sorted_c0.data(), b.sorted_c1.data(), start,
                                    b.bins,             b.reach_cells};
    profile(binned, int(b.pressure.size()), b.ds, kernel, kWet, b.pressure.data());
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
