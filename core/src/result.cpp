#include "slosh/core/result.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace slosh::core {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kSucceeded: return "succeeded";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kCancelled: return "cancelled";
    case RunStatus::kOutOfRange: return "out_of_range";
  }
  return "?";
}

const char* to_string(Wall wall) {
  switch (wall) {
    case Wall::kLeft: return "left";
    case Wall::kRight: return "right";
    case Wall::kBottom: return "bottom";
    case Wall::kRoof: return "roof";
  }
  return "?";
}

namespace {

// The largest value (or |value| when abs) of a series at the result's times, and its time;
// zero for an empty series.
void series_peak(const std::vector<double>& v, const std::vector<double>& time, bool abs,
                 double& peak, double& t_peak) {
  peak = 0.0;
  t_peak = 0.0;
  bool first = true;
  for (std::size_t k = 0; k < v.size() && k < time.size(); ++k) {
    const double e = abs ? std::abs(v[k]) : v[k];
    if (first || e > peak) {
      peak = e;
      t_peak = time[k];
      first = false;
    }
  }
}

}  // namespace

void compute_peaks(RunResult& result) {
  for (PressureSeries& series : result.pressure_probes)
    series_peak(series.pressure, result.time, false, series.max, series.t_max);
  LoadSeries& l = result.loads;
  series_peak(l.moment_ebp, result.time, true, l.moment_ebp_max_abs, l.moment_ebp_t_max);
  series_peak(l.moment_ibp, result.time, true, l.moment_ibp_max_abs, l.moment_ibp_t_max);
  series_peak(l.roof_force, result.time, false, l.roof_force_max, l.roof_force_t_max);
  for (ProbeSeries& series : result.probes) {
    ProbePeak peak;
    peak.max = -std::numeric_limits<double>::infinity();
    peak.min = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < series.elevation.size() && k < result.time.size(); ++k) {
      const double e = series.elevation[k];
      if (e > peak.max) { peak.max = e; peak.t_max = result.time[k]; }
      if (e < peak.min) { peak.min = e; peak.t_min = result.time[k]; }
    }
    if (series.elevation.empty()) peak = ProbePeak{};
    series.peak = peak;
  }
  result.force_max_abs = 0.0;
  result.force_t_max = 0.0;
  for (std::size_t k = 0; k < result.force.size() && k < result.time.size(); ++k) {
    if (std::abs(result.force[k]) > result.force_max_abs) {
      result.force_max_abs = std::abs(result.force[k]);
      result.force_t_max = result.time[k];
    }
  }
}

EnsembleStats ensemble_stats(std::vector<double> values) {
  EnsembleStats s;
  const std::size_t n = values.size();
  if (n == 0) return s;
  std::sort(values.begin(), values.end());
  s.min = values.front();
  s.max = values.back();
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / double(n);
  if (n > 1) {
    double ss = 0.0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / double(n - 1));
  }
  // Hyndman & Fan (1996) definition 7: the order statistic at (n - 1) p, interpolated
  const double at = 0.84 * double(n - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, n - 1);
  s.p84 = values[lo] + (at - double(lo)) * (values[hi] - values[lo]);
  return s;
}

}  // namespace slosh::core
