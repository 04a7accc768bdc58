#pragma once
// Ground-acceleration records a_g(t): storage, linear interpolation, scaling, windowing and
// metadata. Parsing of record files lives in slosh::io; this header knows no file formats.

#include <cstddef>
#include <string>
#include <vector>

namespace slosh::core {

/// Gravitational acceleration used for the body force and for records given in g (m/s^2),
/// the value of the seed paper (section 2).
inline constexpr double kGravity = 9.81;

/// The tank's rigid acceleration at one instant (m/s^2): horizontal along +x and vertical,
/// positive up. A number converts to a horizontal acceleration alone, as the engine took it
/// before vertical shaking existed.
struct GroundAccel {
  double x = 0.0;  // m/s^2, horizontal
  double y = 0.0;  // m/s^2, vertical, positive up
  constexpr GroundAccel(double horizontal = 0.0, double vertical = 0.0)  // NOLINT: implicit
      : x(horizontal), y(vertical) {}
};

/// Summary figures of a record, as reported to users.
struct RecordInfo {
  std::size_t npts = 0;   // number of samples
  double dt = 0.0;        // s, nominal sample spacing (the mean spacing if non-uniform)
  double duration = 0.0;  // s, time of the last sample minus time of the first
  double pga = 0.0;       // m/s^2, peak absolute ground acceleration
  double pga_g = 0.0;     // g, the same in units of kGravity
  double pga_time = 0.0;  // s, time of the peak
};

/// A ground-acceleration history, positive toward +x (the tank accelerates toward its right
/// wall). Samples are at strictly increasing times; between samples the acceleration is linear,
/// outside the sampled span it is zero.
class Accelerogram {
 public:
  Accelerogram() = default;

  /// Builds a record from samples at t_k = t0 + k*dt. Precondition: dt > 0, accel non-empty and
  /// finite (validated by the caller).
  static Accelerogram uniform(double dt, std::vector<double> accel_mps2, double t0 = 0.0,
                              std::string name = {});

  /// Builds a record from explicit sample times. Precondition: time strictly increasing and
  /// of the same length as accel.
  static Accelerogram sampled(std::vector<double> time_s, std::vector<double> accel_mps2,
                              std::string name = {});

  /// Acceleration at time t (m/s^2) by linear interpolation of the samples, zero outside.
  double at(double t) const;

  /// Returns a copy with every sample multiplied by factor.
  Accelerogram scaled(double factor) const;

  /// Returns a copy restricted to [t_start, t_end] (s): samples inside the window plus
  /// interpolated end points. Precondition: t_start < t_end.
  Accelerogram window(double t_start, double t_end) const;

  RecordInfo info() const;

  const std::vector<double>& time() const { return time_; }   // s
  const std::vector<double>& accel() const { return accel_; } // m/s^2
  const std::string& name() const { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }
  bool empty() const { return accel_.empty(); }
  double start_time() const { return time_.empty() ? 0.0 : time_.front(); }
  double end_time() const { return time_.empty() ? 0.0 : time_.back(); }

 private:
  std::vector<double> time_;   // s, strictly increasing
  std::vector<double> accel_;  // m/s^2
  std::string name_;
  bool uniform_ = false;       // samples at exact multiples of dt_ from time_[0]
  double dt_ = 0.0;            // s, spacing when uniform_
};

/// The ground motion that drives a run: the horizontal record (m/s^2, along +x) and, when given,
/// a vertical one (m/s^2, positive up) on the same window. A record alone converts to it:
/// horizontal shaking only. Holds references: it lives no longer than the records.
struct GroundMotion {
  const Accelerogram& horizontal;
  const Accelerogram* vertical = nullptr;
  GroundMotion(const Accelerogram& h, const Accelerogram* v = nullptr)  // NOLINT: implicit
      : horizontal(h), vertical(v) {}
  /// Both components at time t (s), zero outside their records.
  GroundAccel at(double t) const { return {horizontal.at(t), vertical ? vertical->at(t) : 0.0}; }
};

/// A deterministic synthetic ground motion for examples and defaults: a sum of 40 sinusoids
/// between 0.5 and 8 Hz with phases from a fixed-seed generator, shaped by the Jennings et al.
/// (1968) envelope (quadratic rise to 0.2 of the duration, plateau to 0.5, exponential decay)
/// and scaled to the peak pga (m/s^2). Sampled at dt (s) from t = 0 to duration (s).
Accelerogram synthetic_accelerogram(double duration, double dt, double pga, unsigned seed = 1);

}  // namespace slosh::core
