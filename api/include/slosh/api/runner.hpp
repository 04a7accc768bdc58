#pragma once
// Running a validated job with the model it names.

#include "slosh/api/job.hpp"
#include "slosh/core/run.hpp"

namespace slosh::api {

/// Runs the job's model (SPH, linear, potential) and returns its result. For "auto": linear when
/// choose_model() keeps it; otherwise the potential-flow model, kept when it runs the whole
/// record; SPH (the whole record) where potential flow stops out of range or fails. The
/// result's model_choice lists each model tried, its figures and why it was kept or left. Numerical failures
/// come back as a result with status diverged, never as an exception.
core::RunResult run_job(const JobSpec& job, const core::RunControl& control = {});

}  // namespace slosh::api
