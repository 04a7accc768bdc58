#pragma once
// Running a validated job with the model it names.

#include "slosh/api/job.hpp"
#include "slosh/core/run.hpp"

namespace slosh::api {

/// Runs the job's model (SPH, linear, or the one choose_model() picks for "auto") and returns
/// its result; for "auto" the result's model_choice says which ran and why. Numerical failures
/// come back as a result with status diverged, never as an exception.
core::RunResult run_job(const JobSpec& job, const core::RunControl& control = {});

}  // namespace slosh::api
