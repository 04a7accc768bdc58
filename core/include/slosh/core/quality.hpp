#pragma once
// A verdict on every SPH result: checks of the run against the premises of the method, each
// with its limit and where the limit comes from (docs/quality.md).

#include "slosh/core/params.hpp"
#include "slosh/core/result.hpp"

namespace slosh::core {

/// The checks of an SPH result (sets result.quality):
///   density_deviation  max |rho/rho0 - 1| <= 0.01: the weakly compressible premise, a Mach
///                      number of at most 0.1, for which the density varies by about M^2
///                      (Monaghan 1994, J. Comput. Phys. 110);
///   wave_height        the largest elevation at the gauges, in particle spacings dy, at least
///                      h / dy: a wave lower than the smoothing length is smoothed over by
///                      the kernel, not resolved;
///   particles_outside  particles outside the tank at the end: 0 (a particle that left has
///                      escaped the wall treatment; mass is lost);
///   ensemble_error     with an ensemble: the standard error of the ensemble-mean peak
///                      elevation and base shear (sd / sqrt(n)) over the mean, at most 0.05
///                      (the default tolerance of "resolution": "auto").
/// A run that did not succeed gets no verdict beyond its status.
void assess_quality(const SimParams& params, RunResult& result);

}  // namespace slosh::core
