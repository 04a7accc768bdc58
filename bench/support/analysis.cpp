#include "analysis.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace slosh::bench {

double interpolate(const std::vector<double>& t, const std::vector<double>& y, double tq) {
  if (t.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (tq <= t.front()) return y.front();
  if (tq >= t.back()) return y[t.size() - 1];
  const std::size_t k = std::size_t(std::upper_bound(t.begin(), t.end(), tq) - t.begin());
  const double w = (tq - t[k - 1]) / (t[k] - t[k - 1]);
  return y[k - 1] + w * (y[k] - y[k - 1]);
}

TraceError compare_traces(const std::vector<double>& t, const std::vector<double>& y,
                          const std::vector<double>& t_ref, const std::vector<double>& y_ref,
                          double t0, double t1) {
  TraceError e;
  double se = 0.0, sr = 0.0;
  e.max_reference = -std::numeric_limits<double>::infinity();
  e.min_reference = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < t_ref.size(); ++i) {
    if (t_ref[i] < t0 || t_ref[i] > t1) continue;
    const double d = interpolate(t, y, t_ref[i]) - y_ref[i];
    se += d * d;
    sr += y_ref[i] * y_ref[i];
    e.max_reference = std::max(e.max_reference, y_ref[i]);
    e.min_reference = std::min(e.min_reference, y_ref[i]);
    ++e.samples;
  }
  e.max_computed = -std::numeric_limits<double>::infinity();
  e.min_computed = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 || t[i] > t1) continue;
    e.max_computed = std::max(e.max_computed, y[i]);
    e.min_computed = std::min(e.min_computed, y[i]);
  }
  if (e.samples == 0) return e;
  e.rms = std::sqrt(se / e.samples);
  e.rms_reference = std::sqrt(sr / e.samples);
  e.rms_relative = e.rms / e.rms_reference;
  e.peak_error = e.max_computed - e.max_reference;
  e.trough_error = e.min_computed - e.min_reference;
  return e;
}

std::vector<double> observed_orders(const std::vector<double>& n, const std::vector<double>& e) {
  std::vector<double> p;
  for (std::size_t k = 0; k + 1 < n.size() && k + 1 < e.size(); ++k) {
    if (e[k] > 0.0 && e[k + 1] > 0.0 && n[k + 1] != n[k])
      p.push_back(std::log(e[k] / e[k + 1]) / std::log(n[k + 1] / n[k]));
    else
      p.push_back(std::numeric_limits<double>::quiet_NaN());
  }
  return p;
}

double fitted_order(const std::vector<double>& n, const std::vector<double>& e) {
  std::vector<double> x, y;
  for (std::size_t k = 0; k < n.size() && k < e.size(); ++k)
    if (e[k] > 0.0 && n[k] > 0.0) {
      x.push_back(std::log(n[k]));
      y.push_back(-std::log(e[k]));
    }
  if (x.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  return core::least_squares_slope(x, y);
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

TwoColumns read_two_columns(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (absent or unreadable)");
  TwoColumns out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double a = 0.0, b = 0.0;
    if (!(fields >> a >> b)) continue;  // a header or a blank line
    out.x.push_back(a);
    out.y.push_back(b);
  }
  if (out.x.size() < 2) throw std::runtime_error(path + ": fewer than two numeric rows");
  return out;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace slosh::bench
