#include "slosh/core/accelerogram.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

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
  t.push_back(t_end);
  a.push_back(at(t_end));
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

}  // namespace slosh::core
