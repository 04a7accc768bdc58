#pragma once
// Running a validated job with the model it names.

#include "slosh/api/job.hpp"
#include "slosh/core/run.hpp"

namespace slosh::api {

/// Runs the job's model (SPH or linear) and returns its result. Numerical failures come back as
/// a result with status diverged, never as an exception.
core::RunResult run_job(const JobSpec& job, const core::RunControl& control = {});

}  // namespace slosh::api
