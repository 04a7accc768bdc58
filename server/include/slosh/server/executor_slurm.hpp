#pragma once
// The Slurm executor (sloshd --executor slurm, docs/slurm.md): each job becomes one Slurm batch
// job that runs `slosh run` on a compute node. The data directory must be on a filesystem that
// the nodes share with the service, because the job's files are exchanged through it:
//   <data>/jobs/<id>/slurm/job.json       the job document with its record inline
//   <data>/jobs/<id>/slurm/job.sbatch     the batch script handed to sbatch
//   <data>/jobs/<id>/slurm/job_id         the Slurm job id
//   <data>/jobs/<id>/slurm/progress.json  written by `slosh run --progress` as it advances
//   <data>/jobs/<id>/slurm/exit_status    the exit status of `slosh run`
//   <data>/jobs/<id>/slurm/out.log        the batch job's output
//   <data>/jobs/<id>/result.{json,csv,h5,xmf}   the results, as the local executor writes them

#include <string>
#include <vector>

#include "slosh/api/job.hpp"
#include "slosh/server/executor.hpp"

namespace slosh::server {

/// How jobs are handed to Slurm.
struct SlurmOptions {
  std::string slosh = "slosh";              // the CLI program as the compute nodes see it
  std::string partition;                    // --partition; empty: the cluster's default
  std::string account;                      // --account; empty: the user's default
  std::string time;                         // --time limit, e.g. "2:00:00"; empty: the partition's
  std::vector<std::string> sbatch_options;  // more #SBATCH lines, e.g. "--qos=short"
  std::string setup;                 // shell lines run before slosh (module loads), may be empty
  double poll_seconds = 2.0;         // s between squeue calls for one job
  double file_grace_seconds = 60.0;  // s to wait for result files to appear after Slurm says
                                     // the job ended (attribute caching of network filesystems)
  api::Limits limits;                // passed to `slosh run`, which checks the document again
};

/// Where a Slurm job state (squeue %T, sacct State) puts a job.
enum class SlurmPhase {
  kWaiting,  // PENDING, CONFIGURING, REQUEUED, SUSPENDED, ...: the job stays queued
  kRunning,  // RUNNING, COMPLETING, STAGE_OUT, SIGNALING: the job is running
  kEnded,    // COMPLETED, FAILED, CANCELLED, TIMEOUT, NODE_FAIL, ...: it has ended
  kUnknown,  // an empty or unrecognised state
};

/// The phase of a Slurm state name; sacct's "CANCELLED by 0" counts as CANCELLED.
SlurmPhase slurm_phase(const std::string& state);

/// The cores one job asks of Slurm: an ensemble's members, at most kMaxSlurmEnsembleCpus (a
/// request for more cores than a node has never starts); 1 without an ensemble.
constexpr int kMaxSlurmEnsembleCpus = 16;
int slurm_cpus_for(const api::JobSpec& spec);

/// The batch script for one job: #SBATCH directives from the options, the setup lines, then
/// `slosh run` on dir/slurm/job.json into dir/result.*, its exit status into
/// dir/slurm/exit_status. dir must be absolute. cpus is the job's --cpus-per-task and the
/// run's --threads (an ensemble's members at once; 1 otherwise).
std::string slurm_batch_script(const SlurmOptions& options, const std::string& id,
                               const std::string& dir, int cpus = 1);

/// Submits each job with sbatch, follows it with squeue (sacct, then the exit status file, once
/// squeue has forgotten it), maps its Slurm state onto the job's status, cancels it with
/// scancel, and reads its results from the shared data directory. When the service stops, the
/// Slurm jobs are left running and the service's jobs queued; after a restart execute() finds
/// the Slurm job by its job_id file and follows it again instead of submitting a new one.
class SlurmExecutor : public Executor {
 public:
  SlurmExecutor(SlurmOptions options, ExecutorLog log);
  std::string name() const override { return "slurm"; }
  bool starts_immediately() const override { return false; }
  ExecutionOutcome execute(const ExecutionRequest& request) override;
  const SlurmOptions& options() const { return options_; }

 private:
  void log(const std::string& line) const;

  SlurmOptions options_;
  ExecutorLog log_;
};

}  // namespace slosh::server
