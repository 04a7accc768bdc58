#pragma once
// How the service runs a job once a worker thread has taken it from the queue. The queue, the
// workers, the registry and the status files stay in Service; an executor only turns a validated
// job into result files: in this process (LocalExecutor), or on a Slurm cluster
// (SlurmExecutor, executor_slurm.hpp). The engine is deterministic, so both give the same
// results bit for bit.

#include <atomic>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "slosh/api/job.hpp"
#include "slosh/core/result.hpp"
#include "slosh/core/run.hpp"
#include "slosh/server/job_files.hpp"

namespace slosh::server {

/// One line of an executor's log (no trailing newline).
using ExecutorLog = std::function<void(const std::string& line)>;

/// What an executor is given for one job. Everything it points to outlives execute().
struct ExecutionRequest {
  std::string id;                      // the job's id
  const api::JobSpec* spec = nullptr;  // the job, validated against the stored records
  nlohmann::json effective;            // its api::effective_parameters, echoed in results
  std::filesystem::path dir;           // absolute: <data>/jobs/<id>, job.json inside
  JobFiles* files = nullptr;           // the jobs directory
  // job.json with a stored record ({"id": ...}) replaced by its text inline: a document that
  // `slosh run` reads on its own and validates into the same JobSpec
  std::function<nlohmann::json()> standalone_document;
  const std::atomic<bool>* cancel = nullptr;  // becomes true on DELETE or when the service stops
  // asked when cancel is seen: true when the service is stopping rather than a client
  // cancelling, so that work that goes on elsewhere may be left running and picked up again
  std::function<bool()> detach;
  std::function<void()> on_started;  // call once, when the job starts running (queued -> running)
  std::function<void(const core::Progress&)> on_progress;  // call as it advances (any thread)
};

/// How a job ended. Either failure says why it failed, or result holds the run: succeeded or
/// diverged (the result files are then in the job's directory, written before execute returns)
/// or cancelled (no files).
struct ExecutionOutcome {
  std::string failure;
  core::RunResult result;
};

/// Runs jobs. execute() is called from the worker threads, one job per call, several at once.
class Executor {
 public:
  virtual ~Executor() = default;

  /// "local" or "slurm", for the log and /healthz.
  virtual std::string name() const = 0;

  /// True when a job starts running as soon as execute() is called (the service then marks it
  /// running before it prepares it); false when execute() calls on_started later.
  virtual bool starts_immediately() const = 0;

  /// Runs one job to its end and returns how it ended; blocks the calling thread meanwhile.
  /// Stops soon after *request.cancel becomes true (a result with status cancelled). Failures
  /// come back as ExecutionOutcome::failure; exceptions count as failures too.
  virtual ExecutionOutcome execute(const ExecutionRequest& request) = 0;
};

/// The default: the job runs in the calling worker thread (api::run_job, one pair-loop thread),
/// and its result files are written with JobFiles::write_results. An ensemble runs
/// ensemble_threads members at once: the cores of one job, the machine's hardware threads
/// shared among the workers (ensemble_threads_for()).
class LocalExecutor : public Executor {
 public:
  explicit LocalExecutor(int ensemble_threads = 1) : ensemble_threads_(ensemble_threads) {}
  std::string name() const override { return "local"; }
  bool starts_immediately() const override { return true; }
  ExecutionOutcome execute(const ExecutionRequest& request) override;

 private:
  int ensemble_threads_;
};

/// The threads of one job's ensemble when `workers` jobs run at once: the hardware threads
/// divided among them, at least 1.
int ensemble_threads_for(int workers);

}  // namespace slosh::server
