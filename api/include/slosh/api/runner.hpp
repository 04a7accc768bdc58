#pragma once
// Running a validated job with the model it names.

#include "slosh/api/job.hpp"
#include "slosh/core/run.hpp"

namespace slosh::api {

/// Runs the job's model (SPH, linear, potential) and returns its result. For "auto": linear when
/// choose_model() keeps it; otherwise the potential-flow model, kept when it runs the whole
/// record; SPH (the whole record) where potential flow stops out of range or fails. The
/// result's model_choice lists each model tried, its figures and why it was kept or left. Numerical failures
/// come back as a result with status diverged, never as an exception. A single SPH run of fewer
/// than kShareableParticles particles runs on one thread whatever control.threads asks: its
/// steps are too short to share (docs/performance.md, "Two threads"); an ensemble runs its
/// members on control.threads threads.
core::RunResult run_job(const JobSpec& job, const core::RunControl& control = {});

/// The smallest particle count whose SPH steps two threads run faster than one, on the 2-core
/// machine of docs/performance.md: `fast` (240 particles) ran 0.72-0.93 times as fast on two
/// threads, `paper` (900) 1.01-1.70 times and `accurate` (1 600) 1.12-1.51 times; the bound
/// lies between the first two.
inline constexpr int kShareableParticles = 500;

}  // namespace slosh::api
