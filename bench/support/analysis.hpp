#pragma once
// Measurements on time series for the validation benches: frequency and damping of a free
// oscillation, the harmonic component at a known frequency, errors against a reference series,
// observed orders of convergence, and reading two-column reference files.

#include <string>
#include <vector>

#include "slosh/core/series.hpp"

namespace slosh::bench {

/// The free-oscillation and harmonic measurements live in the engine's library
/// (slosh/core/series.hpp), shared with the tests.
using core::analyse_free_oscillation;
using core::fit_harmonic;
using core::fit_harmonics;
using core::fit_forced;
using core::FreeOscillation;
using core::Harmonic;

/// The value of a piecewise-linear series (t ascending) at tq, clamped to its end values.
double interpolate(const std::vector<double>& t, const std::vector<double>& y, double tq);

/// Differences of a computed series from a reference over the reference's samples in [t0, t1]
/// (the computed series is interpolated at the reference times).
struct TraceError {
  int samples = 0;
  double rms = 0.0;                                // m, RMS of (computed - reference)
  double rms_reference = 0.0;                      // m, RMS of the reference
  double rms_relative = 0.0;                       // rms / rms_reference
  double max_computed = 0.0, max_reference = 0.0;  // m, largest value over the window
  double min_computed = 0.0, min_reference = 0.0;  // m, smallest value over the window
  double peak_error = 0.0;                         // m, max_computed - max_reference
  double trough_error = 0.0;                       // m, min_computed - min_reference
};
/// The computed maximum and minimum are taken over the computed samples in [t0, t1], not only at
/// the reference times, so a peak between two digitized points counts.
TraceError compare_traces(const std::vector<double>& t, const std::vector<double>& y,
                          const std::vector<double>& t_ref, const std::vector<double>& y_ref,
                          double t0, double t1);

/// Observed orders of convergence p = log(e_k / e_k+1) / log(n_k+1 / n_k) between successive
/// resolutions n (particles across, ascending) of errors e; NaN where an error is not positive.
std::vector<double> observed_orders(const std::vector<double>& n, const std::vector<double>& e);
/// The least-squares slope of -log e against log n over all positive errors (NaN if < 2).
double fitted_order(const std::vector<double>& n, const std::vector<double>& e);

/// Median of the values (NaN for none).
double median(std::vector<double> v);

/// Two numeric columns of a CSV file. Lines starting with '#' and lines whose first field is not
/// a number (a header) are skipped. Throws std::runtime_error naming the path when the file is
/// absent, unreadable or holds fewer than two rows.
struct TwoColumns {
  std::vector<double> x, y;
};
TwoColumns read_two_columns(const std::string& path);

/// Writes text to path, creating nothing else; throws std::runtime_error naming the path on
/// failure.
void write_file(const std::string& path, const std::string& text);

}  // namespace slosh::bench
