#pragma once
// Running a whole job: time stepping, output sampling, progress, cancellation.

#include <atomic>
#include <cstdint>
#include <functional>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/params.hpp"
#include "slosh/core/result.hpp"

namespace slosh::core {

/// Progress of a run, reported periodically to RunControl::on_progress.
struct Progress {
  double fraction = 0.0;         // 0..1 of the simulated span
  double sim_time = 0.0;         // s, current simulated time (record time base)
  double steps_per_second = 0.0; // wall-clock rate since the start
  double eta_seconds = 0.0;      // estimated wall time left
  std::int64_t steps = 0;
};

/// How a caller observes and stops a run. Both members are optional.
struct RunControl {
  std::function<void(const Progress&)> on_progress;  // called about every progress_interval
  const std::atomic<bool>* cancel = nullptr;         // set to true to stop the run
  double progress_interval = 0.5;                    // s of wall time between reports
  int threads = 1;  // threads of the SPH pair loop (1 or 2); results do not depend on it
  // 0: the paper's lattice; otherwise the initial positions are perturbed by up to 1e-6 of the
  // spacing, drawn from this seed (make_initial_state(), sph.hpp): an ensemble member
  std::uint64_t perturbation_seed = 0;
};

/// Runs the SPH model over the whole record (from its first to its last sample time, so window
/// the record first) and returns the series, peaks, snapshots and diagnostics. A numerical
/// failure ends the run with status kDiverged and the reason; a cancellation with kCancelled.
/// With numerics.settle_time > 0 the liquid first settles at rest (settle(), sph.hpp), which is
/// neither sampled nor cancellable; a failure there ends the run as kDiverged at the start.
/// The motion's vertical component, when given, adds to gravity: the liquid feels -(g + a_v)
/// along y in the tank frame.
RunResult run_sph(const SimParams& params, const GroundMotion& motion, const OutputSpec& output,
                  const RunControl& control = {});

}  // namespace slosh::core
