#pragma once
// Records made from a function of time, shared by the core tests.

#include <cmath>
#include <utility>
#include <vector>

#include "slosh/core/accelerogram.hpp"

namespace slosh::core::test {

// A record sampled every 1 ms from a function of time over [0, duration].
template <class F>
Accelerogram record_of(double duration, F accel) {
  const double dt = 0.001;
  const int n = static_cast<int>(std::lround(duration / dt));
  std::vector<double> a(n + 1);
  for (int k = 0; k <= n; ++k) a[k] = accel(k * dt);
  return Accelerogram::uniform(dt, std::move(a));
}

}  // namespace slosh::core::test
