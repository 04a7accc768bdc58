#include "slosh/core/accelerogram.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace slosh::core {

Accelerogram Accelerogram::uniform(double dt, std::vector<double> accel_mps2, double t0,
                                   std::string name) {
  assert(dt > 0.0 && !accel_mps2.empty());
  Accelerogram rec;
  rec.time_.resize(accel_mps2.size());
  for (std::size_t k = 0; k < accel_mps2.size(); ++k) rec.time_[k] = t0 + dt * double(k);
  rec.accel_ = std::move(accel_mps2);
  rec.name_ = std::move(name);
  rec.uniform_ = true;
  rec.dt_ = dt;
  return rec;
}

Accelerogram Accelerogram::sampled(std::vector<double> time_s, std::vector<double> accel_mps2,
                                   std::string name) {
  assert(time_s.size() == accel_mps2.size() && !time_s.empty());
  Accelerogram rec;
  rec.time_ = std::move(time_s);
  rec.accel_ = std::move(accel_mps2);
  rec.name_ = std::move(name);
  return rec;
}

double Accelerogram::at(double t) const {
  const std::size_t n = time_.size();
  if (n == 0 || t < time_.front() || t > time_.back()) return 0.0;
  if (n == 1) return accel_[0];
  std::size_t k;
  if (uniform_) {
    k = std::min(static_cast<std::size_t>((t - time_.front()) / dt_), n - 2);
  } else {
    k = static_cast<std::size_t>(std::upper_bound(time_.begin(), time_.end(), t) - time_.begin());
    k = std::min(k == 0 ? 0 : k - 1, n - 2);
  }
  const double s = (t - time_[k]) / (time_[k + 1] - time_[k]);
  return accel_[k] + s * (accel_[k + 1] - accel_[k]);
}

Accelerogram Accelerogram::scaled(double factor) const {
  Accelerogram rec = *this;
  for (double& a : rec.accel_) a *= factor;
  return rec;
}

Accelerogram Accelerogram::window(double t_start, double t_end) const {
  assert(t_start < t_end);
  std::vector<double> t, a;
  t.push_back(t_start);
  a.push_back(at(t_start));
  for (std::size_t k = 0; k < time_.size(); ++k) {
    if (time_[k] > t_start && time_[k] < t_end) {
      t.push_back(time_[k]);
      a.push_back(accel_[k]);
    }
  }
  // past the last sample the ground is at rest: the acceleration returns to zero over one
  // nominal sample spacing (a record's last sample is the end of its motion, not a step)
  if (t_end > time_.back() && !time_.empty()) {
    const double t_zero = time_.back() + (time_.size() > 1 ? info().dt : 0.0);
    if (t_zero < t_end && t_zero > t.back()) {
      t.push_back(t_zero);
      a.push_back(0.0);
    }
    t.push_back(t_end);
    a.push_back(t_end <= t_zero ? accel_.back() * (t_zero - t_end) / (t_zero - time_.back()) : 0.0);
  } else {
    t.push_back(t_end);
    a.push_back(at(t_end));
  }
  Accelerogram rec = sampled(std::move(t), std::move(a), name_);
  // Keep the fast uniform lookup when the window falls on the sample grid.
  if (uniform_) {
    const double off = (t_start - time_.front()) / dt_;
    const double len = (t_end - t_start) / dt_;
    if (std::abs(off - std::round(off)) < 1e-9 && std::abs(len - std::round(len)) < 1e-9) {
      rec.uniform_ = true;
      rec.dt_ = dt_;
    }
  }
  return rec;
}

RecordInfo Accelerogram::info() const {
  RecordInfo info;
  info.npts = accel_.size();
  if (accel_.empty()) return info;
  info.duration = time_.back() - time_.front();
  info.dt = uniform_ ? dt_ : (info.npts > 1 ? info.duration / double(info.npts - 1) : 0.0);
  for (std::size_t k = 0; k < accel_.size(); ++k) {
    if (std::abs(accel_[k]) > info.pga) {
      info.pga = std::abs(accel_[k]);
      info.pga_time = time_[k];
    }
  }
  info.pga_g = info.pga / kGravity;
  return info;
}

Accelerogram synthetic_accelerogram(double duration, double dt, double pga, unsigned seed) {
  assert(duration > 0.0 && dt > 0.0);
  const std::size_t n = static_cast<std::size_t>(std::floor(duration / dt + 1e-9)) + 1;
  constexpr int kWaves = 40;
  double freq[kWaves], phase[kWaves];
  std::uint64_t state = 0x9E3779B97F4A7C15ull ^ seed;
  auto uniform01 = [&state] {  // SplitMix64, fixed across platforms
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  for (int k = 0; k < kWaves; ++k) {
    freq[k] = 0.5 * std::pow(16.0, (k + uniform01()) / kWaves);  // 0.5 .. 8 Hz, log-spaced
    phase[k] = 2.0 * std::numbers::pi * uniform01();
  }
  const double t1 = 0.2 * duration, t2 = 0.5 * duration;
  std::vector<double> accel(n);
  double peak = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) * dt;
    const double envelope = t < t1 ? (t / t1) * (t / t1)
                                   : (t < t2 ? 1.0 : std::exp(-4.0 * (t - t2) / (duration - t2)));
    double a = 0.0;
    for (int k = 0; k < kWaves; ++k)
      a += std::sin(2.0 * std::numbers::pi * freq[k] * t + phase[k]) / std::sqrt(freq[k]);
    accel[i] = envelope * a;
    peak = std::max(peak, std::abs(accel[i]));
  }
  for (double& a : accel) a *= pga / peak;
  return Accelerogram::uniform(dt, std::move(accel), 0.0, "synthetic");
}

}  // namespace slosh::core
