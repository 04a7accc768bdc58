#pragma once
// The shaking of the step and pair-loop tests: a sine at 1.13 Hz, about the paper tank's first
// mode, sampled every millisecond.

#include <cmath>
#include <cstddef>
#include <vector>

#include "slosh/core/accelerogram.hpp"

namespace slosh::core {

/// amplitude sin(2 pi 1.13 t) in m/s^2 at t = 0, 0.001, ..., (samples - 1) 0.001 s.
inline Accelerogram first_mode_shaking(double amplitude, std::size_t samples) {
  std::vector<double> a(samples);
  for (std::size_t k = 0; k < samples; ++k) a[k] = amplitude * std::sin(2.0 * M_PI * 1.13 * 0.001 * double(k));
  return Accelerogram::uniform(0.001, a);
}

}  // namespace slosh::core
