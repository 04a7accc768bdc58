#include "slosh/api/runner.hpp"

#include "slosh/core/linear_model.hpp"

namespace slosh::api {

core::RunResult run_job(const JobSpec& job, const core::RunControl& control) {
  if (job.model == Model::kLinear)
    return core::run_linear(job.tank, job.fluid, job.linear, job.record, job.output);
  const core::SimParams params = core::derive_params(job.tank, job.fluid, job.numerics);
  return core::run_sph(params, job.record, job.output, control);
}

}  // namespace slosh::api
