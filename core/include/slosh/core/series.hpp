#pragma once
// Measurements on elevation time series used to judge a run against linear theory: the
// frequency and damping of a free oscillation, and the harmonic component at a known frequency.
// Used by the tests (tests/core) and the validation benches (bench/).

#include <vector>

namespace slosh::core {

/// First-mode frequency and damping of a free oscillation: zero crossings of the series minus its
/// mean after t_start, interpolated linearly, give the half period by a least-squares line
/// through the crossing times against their index; the largest |eta| between consecutive
/// crossings gives the decay rate by a least-squares line of log(peak) against time. Fewer than
/// 3 crossings (or 2 peaks) leave frequency (or damping) at 0.
struct FreeOscillation {
  int crossings = 0;
  double frequency = 0.0;      // Hz
  double damping_ratio = 0.0;  // decay rate / (2 pi f)
  double first_peak = 0.0;     // m
};
FreeOscillation analyse_free_oscillation(const std::vector<double>& t,
                                         const std::vector<double>& eta, double t_start);

/// Amplitude (m) and phase (rad) of the component at f (Hz) of a series over [t0, t1], by least
/// squares on eta = a cos(2 pi f t) + b sin(2 pi f t) + c: amplitude hypot(a, b), phase
/// atan2(b, a).
struct Harmonic {
  double amplitude = 0.0;
  double phase = 0.0;
};
Harmonic fit_harmonic(const std::vector<double>& t, const std::vector<double>& eta, double f,
                      double t0, double t1);

/// The components at the distinct frequencies f[0], f[1], ... (Hz) of a series over [t0, t1],
/// fitted together by least squares on eta = sum_k (a_k cos 2 pi f_k t + b_k sin 2 pi f_k t) + c,
/// so that one component (a free oscillation beside a forced one) does not leak into another
/// over a window that holds few periods of their difference. One Harmonic per frequency, as
/// fit_harmonic().
std::vector<Harmonic> fit_harmonics(const std::vector<double>& t, const std::vector<double>& eta,
                                    const std::vector<double>& f, double t0, double t1);

/// The least-squares slope of y against x (same sizes, at least two distinct x).
double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace slosh::core
