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
                                    const std::vector<double>& f, double t0, double t1,
                                    double* rms_residual = nullptr);

/// The forced component at f (Hz) of a series over [t0, t1] that also holds a free oscillation
/// near f_free (Hz; the first mode's frequency by theory): fit_harmonics() at f and at the
/// free frequency, which is taken, within 0.9 to 1.15 f_free in steps of 0.0025 f_free, where
/// the fit's residual is least, so that a model whose own first mode is off theory's (SPH is a
/// few % stiff) has its free oscillation fitted at its own frequency. The chosen free
/// frequency into *free_frequency when given.
Harmonic fit_forced(const std::vector<double>& t, const std::vector<double>& eta, double f,
                    double f_free, double t0, double t1, double* free_frequency = nullptr);

/// The least-squares slope of y against x (same sizes, at least two distinct x).
double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace slosh::core
