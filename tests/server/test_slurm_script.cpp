// The batch script of the Slurm executor asks for an ensemble's cores and runs its members on
// them (docs/slurm.md); without an ensemble, one core as before.
#include <gtest/gtest.h>

#include <string>

#include "slosh/api/job.hpp"
#include "slosh/server/executor_slurm.hpp"

namespace slosh::server {
namespace {

using nlohmann::json;

api::JobSpec job_with(const json& ensemble) {
  json doc = {{"tank", {{"length", 0.4}, {"height", 0.4}, {"fill_height", 0.1}}},
              {"excitation", {{"record", {{"dt", 0.01}, {"accel", {0.0, 0.1, 0.0}}}}}},
              {"numerics", {{"particles_x", 20}}}};
  if (!ensemble.is_null()) doc["ensemble"] = ensemble;
  return api::parse_job(doc);
}

TEST(SlurmScript, AnEnsembleAsksForItsMembersCores) {
  EXPECT_EQ(slurm_cpus_for(job_with(nullptr)), 1);
  EXPECT_EQ(slurm_cpus_for(job_with({{"members", 4}})), 4);
  EXPECT_EQ(slurm_cpus_for(job_with({{"members", 40}})), kMaxSlurmEnsembleCpus);

  const SlurmOptions o;
  const std::string one = slurm_batch_script(o, "0123456789abcdef", "/data/jobs/x");
  EXPECT_NE(one.find("#SBATCH --cpus-per-task=1\n"), std::string::npos) << one;
  EXPECT_NE(one.find("--threads 1 "), std::string::npos) << one;
  const std::string four = slurm_batch_script(o, "0123456789abcdef", "/data/jobs/x", 4);
  EXPECT_NE(four.find("#SBATCH --cpus-per-task=4\n"), std::string::npos) << four;
  EXPECT_NE(four.find("--threads 4 "), std::string::npos) << four;
}

}  // namespace
}  // namespace slosh::server
