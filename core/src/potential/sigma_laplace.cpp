#include "potential/sigma_laplace.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>

namespace slosh::core::potential {

SigmaLaplace::SigmaLaplace(int nx, int ny, double dx)
    : nx_(nx), ny_(ny), dx_(dx), ds_(1.0 / ny) {
  assert(nx >= 2 && ny >= 2 && dx > 0.0);
  n_ = (nx + 1) * ny;
  band_ = ny + 1;
  width_ = 2 * band_ + 1;
  a_.assign(std::size_t(n_) * width_, 0.0);
  slot_.assign(std::size_t(n_) * 9, -1);
  surface_node_.assign(std::size_t(n_) * 9, -1);
  coef_.assign(std::size_t(n_) * 9, 0.0);
  depth_.assign(nx + 1, 0.0);
  eta_x_.assign(nx + 1, 0.0);
  eta_xx_.assign(nx + 1, 0.0);
  x_.assign(n_, 0.0);
  // the 9-point stencil of every unknown with the ghosts folded onto their mirror images
  // (entries that fold together share a slot and are summed)
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const int u = unknown(i, j);
      for (int k = 0; k < 9; ++k) {
        const int di = k / 3 - 1, dj = k % 3 - 1;
        const int ti = fold_i(i + di);
        const int tj = j + dj < 0 ? -(j + dj) : j + dj;
        if (tj == ny) {
          surface_node_[std::size_t(u) * 9 + k] = ti;
        } else {
          const int c = unknown(ti, tj);
          assert(std::abs(c - u) <= band_);
          slot_[std::size_t(u) * 9 + k] = u * width_ + (c - u + band_);
        }
      }
    }
}

bool SigmaLaplace::factorize(const std::vector<double>& eta, double h) {
  assert(int(eta.size()) == nx_ + 1);
  // surface geometry: depth, slope and curvature by central differences, eta even about the
  // walls (eta_{-1} = eta_1)
  for (int i = 0; i <= nx_; ++i) {
    const double em = eta[fold_i(i - 1)], ep = eta[fold_i(i + 1)];
    depth_[i] = h + eta[i];
    eta_x_[i] = (ep - em) / (2.0 * dx_);
    eta_xx_[i] = (ep - 2.0 * eta[i] + em) / (dx_ * dx_);
  }
  std::fill(a_.begin(), a_.end(), 0.0);
  const double cxx = 1.0 / (dx_ * dx_);
  for (int i = 0; i <= nx_; ++i) {
    const double d = depth_[i], ex = eta_x_[i], exx = eta_xx_[i];
    for (int j = 0; j < ny_; ++j) {
      const double sigma = j * ds_;
      const double sx = -sigma * ex / d;                              // d sigma / dx
      const double sxx = sigma * (2.0 * ex * ex - d * exx) / (d * d);  // d2 sigma / dx2
      const double cm = sx / (2.0 * dx_ * ds_);       // 2 s_x f_xs, 4-point cross difference
      const double css = (sx * sx + 1.0 / (d * d)) / (ds_ * ds_);
      const double cs = sxx / (2.0 * ds_);
      double* c = &coef_[std::size_t(unknown(i, j)) * 9];
      // k = 3 (di + 1) + (dj + 1)
      c[0] = cm;  c[1] = cxx;                 c[2] = -cm;
      c[3] = css - cs; c[4] = -2.0 * (cxx + css); c[5] = css + cs;
      c[6] = -cm; c[7] = cxx;                 c[8] = cm;
      const std::size_t base = std::size_t(unknown(i, j)) * 9;
      for (int k = 0; k < 9; ++k)
        if (slot_[base + k] >= 0) a_[std::size_t(slot_[base + k])] += c[k];
    }
  }
  // band LU without pivoting (Golub & Van Loan, algorithm 4.3.1): a(r, c) at r width + c - r + band
  const int b = band_, w = width_;
  for (int k = 0; k < n_; ++k) {
    const double pivot = a_[std::size_t(k) * w + b];
    if (!(std::abs(pivot) > 0.0) || !std::isfinite(pivot)) return false;
    const int last = std::min(n_ - 1, k + b);
    const double* row_k = &a_[std::size_t(k) * w + b];  // row_k[c - k] = a(k, c)
    for (int r = k + 1; r <= last; ++r) {
      double* row_r = &a_[std::size_t(r) * w + b - (r - k)];  // row_r[c - k] = a(r, c)
      const double l = row_r[0] / pivot;
      row_r[0] = l;
      if (l == 0.0) continue;
      for (int c = 1; c <= last - k; ++c) row_r[c] -= l * row_k[c];
    }
  }
  return true;
}

void SigmaLaplace::solve(const std::vector<double>& phi_s, std::vector<double>& field) {
  const int n = (nx_ + 1) * ny_;
  for (int u = 0; u < n; ++u) {
    double r = 0.0;
    const std::size_t base = std::size_t(u) * 9;
    for (int k = 0; k < 9; ++k)
      if (surface_node_[base + k] >= 0) r -= coef_[base + k] * phi_s[surface_node_[base + k]];
    x_[u] = r;
  }
  // forward substitution with the unit lower factor, then back substitution with the upper
  const int b = band_, w = width_;
  for (int r = 1; r < n_; ++r) {
    const double* row = &a_[std::size_t(r) * w + b];  // row[c - r] = a(r, c)
    double sum = x_[r];
    for (int c = std::max(0, r - b); c < r; ++c) sum -= row[c - r] * x_[c];
    x_[r] = sum;
  }
  for (int r = n_ - 1; r >= 0; --r) {
    const double* row = &a_[std::size_t(r) * w + b];
    double sum = x_[r];
    for (int c = r + 1; c <= std::min(n_ - 1, r + b); ++c) sum -= row[c - r] * x_[c];
    x_[r] = sum / row[0];
  }
  field.resize(std::size_t(nx_ + 1) * (ny_ + 1));
  for (int i = 0; i <= nx_; ++i) {
    for (int j = 0; j < ny_; ++j) field[std::size_t(i) * (ny_ + 1) + j] = x_[unknown(i, j)];
    field[std::size_t(i) * (ny_ + 1) + ny_] = phi_s[i];
  }
}

double SigmaLaplace::phi_z_surface(const std::vector<double>& f, int i) const {
  const std::size_t c = std::size_t(i) * (ny_ + 1) + ny_;
  // third-order one-sided difference (the second-order one, (3 f_N - 4 f_N-1 + f_N-2) / 2,
  // has four times the error of the interior central differences and dominated the frequency
  // error: -1.2e-3 against -4e-4 at 40 x 10 in the paper's tank)
  if (ny_ >= 3)
    return (11.0 * f[c] - 18.0 * f[c - 1] + 9.0 * f[c - 2] - 2.0 * f[c - 3]) /
           (6.0 * ds_ * depth_[i]);
  return (3.0 * f[c] - 4.0 * f[c - 1] + f[c - 2]) / (2.0 * ds_ * depth_[i]);
}

double SigmaLaplace::phi_z(const std::vector<double>& f, int i, int j) const {
  if (j == ny_) return phi_z_surface(f, i);
  if (j == 0) return 0.0;  // the bottom condition
  const std::size_t c = std::size_t(i) * (ny_ + 1) + j;
  return (f[c + 1] - f[c - 1]) / (2.0 * ds_ * depth_[i]);
}

double SigmaLaplace::phi_x(const std::vector<double>& f, int i, int j) const {
  const std::size_t stride = std::size_t(ny_ + 1);
  const double fx = (f[std::size_t(fold_i(i + 1)) * stride + j] -
                     f[std::size_t(fold_i(i - 1)) * stride + j]) / (2.0 * dx_);
  const double sigma = j * ds_;
  const double sx = -sigma * eta_x_[i] / depth_[i];
  // f_sigma = D phi_z
  return fx + sx * depth_[i] * phi_z(f, i, j);
}

}  // namespace slosh::core::potential
