#include "slosh/core/result.hpp"

#include <cmath>
#include <limits>

namespace slosh::core {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kSucceeded: return "succeeded";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kCancelled: return "cancelled";
  }
  return "?";
}

void compute_peaks(RunResult& result) {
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

}  // namespace slosh::core
