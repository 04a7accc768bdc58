#include "slosh/core/series.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace slosh::core {

namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

FreeOscillation analyse_free_oscillation(const std::vector<double>& t,
                                         const std::vector<double>& eta, double t_start) {
  double mean = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_start) {
      mean += eta[i];
      ++count;
    }
  mean /= std::max(count, 1);
  std::vector<double> zc;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i - 1] < t_start) continue;
    const double a = eta[i - 1] - mean, b = eta[i] - mean;
    if ((a < 0.0) != (b < 0.0)) zc.push_back(t[i - 1] + (t[i] - t[i - 1]) * a / (a - b));
  }
  FreeOscillation out;
  out.crossings = int(zc.size());
  if (zc.size() < 3) return out;
  std::vector<double> index(zc.size());
  for (std::size_t k = 0; k < zc.size(); ++k) index[k] = double(k);
  out.frequency = 0.5 / least_squares_slope(index, zc);
  std::vector<double> tp, lp;
  for (std::size_t c = 0; c + 1 < zc.size(); ++c) {
    double peak = 0.0, t_peak = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] > zc[c] && t[i] < zc[c + 1] && std::abs(eta[i] - mean) > peak) {
        peak = std::abs(eta[i] - mean);
        t_peak = t[i];
      }
    if (peak <= 0.0) continue;
    tp.push_back(t_peak);
    lp.push_back(std::log(peak));
  }
  if (tp.size() < 2) return out;
  out.first_peak = std::exp(lp.front());
  out.damping_ratio = -least_squares_slope(tp, lp) / (2.0 * kPi * out.frequency);
  return out;
}

Harmonic fit_harmonic(const std::vector<double>& t, const std::vector<double>& eta, double f,
                      double t0, double t1) {
  return fit_harmonics(t, eta, {f}, t0, t1)[0];
}

std::vector<Harmonic> fit_harmonics(const std::vector<double>& t, const std::vector<double>& eta,
                                    const std::vector<double>& f, double t0, double t1,
                                    double* rms_residual) {
  const std::size_t k = f.size(), n = 2 * k + 1;
  std::vector<std::vector<double>> m(n, std::vector<double>(n + 1, 0.0));
  std::vector<double> basis(n);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 || t[i] > t1) continue;
    for (std::size_t j = 0; j < k; ++j) {
      basis[2 * j] = std::cos(2 * kPi * f[j] * t[i]);
      basis[2 * j + 1] = std::sin(2 * kPi * f[j] * t[i]);
    }
    basis[n - 1] = 1.0;
    for (std::size_t r = 0; r < n; ++r) {
      for (std::size_t c = 0; c < n; ++c) m[r][c] += basis[r] * basis[c];
      m[r][n] += basis[r] * eta[i];
    }
  }
  // Gauss-Jordan elimination with partial pivoting on the normal equations
  for (std::size_t r = 0; r < n; ++r) {
    std::size_t pivot = r;
    for (std::size_t q = r + 1; q < n; ++q)
      if (std::abs(m[q][r]) > std::abs(m[pivot][r])) pivot = q;
    std::swap(m[r], m[pivot]);
    for (std::size_t q = 0; q < n; ++q) {
      if (q == r) continue;
      const double ratio = m[q][r] / m[r][r];
      for (std::size_t c = r; c <= n; ++c) m[q][c] -= ratio * m[r][c];
    }
  }
  std::vector<double> x(n);
  for (std::size_t r = 0; r < n; ++r) x[r] = m[r][n] / m[r][r];
  std::vector<Harmonic> out(k);
  for (std::size_t j = 0; j < k; ++j) out[j] = {std::hypot(x[2 * j], x[2 * j + 1]),
                                                std::atan2(x[2 * j + 1], x[2 * j])};
  if (rms_residual) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] < t0 || t[i] > t1) continue;
      double model = x[n - 1];
      for (std::size_t j = 0; j < k; ++j)
        model += x[2 * j] * std::cos(2 * kPi * f[j] * t[i]) +
                 x[2 * j + 1] * std::sin(2 * kPi * f[j] * t[i]);
      sum += (eta[i] - model) * (eta[i] - model);
      ++count;
    }
    *rms_residual = count ? std::sqrt(sum / double(count)) : 0.0;
  }
  return out;
}

Harmonic fit_forced(const std::vector<double>& t, const std::vector<double>& eta, double f,
                    double f_free, double t0, double t1, double* free_frequency) {
  Harmonic best;
  double best_residual = 0.0, best_free = f_free;
  for (int step = 0; step <= 100; ++step) {
    const double g = (0.9 + 0.0025 * step) * f_free;
    double residual = 0.0;
    const Harmonic forced = fit_harmonics(t, eta, {f, g}, t0, t1, &residual)[0];
    if (step == 0 || residual < best_residual) {
      best = forced;
      best_residual = residual;
      best_free = g;
    }
  }
  if (free_frequency) *free_frequency = best_free;
  return best;
}

}  // namespace slosh::core
