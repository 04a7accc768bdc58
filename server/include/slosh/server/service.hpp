#pragma once
// The simulation service without HTTP: stored records, the job registry, the bounded queue, the
// worker threads and the data directory. The routes call it; it calls slosh::api to run jobs.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "slosh/api/job.hpp"
#include "slosh/core/result.hpp"
#include "slosh/io/atomic_files.hpp"
#include "slosh/server/executor.hpp"
#include "slosh/server/job_files.hpp"
#include "slosh/server/job_queue.hpp"
#include "slosh/server/jobs.hpp"
#include "slosh/server/records.hpp"

namespace slosh::server {

/// How the service is set up.
struct ServiceOptions {
  std::filesystem::path data_dir;  // holds records/ and jobs/
  int workers = 1;                 // worker threads
  std::size_t queue_size = 64;     // jobs waiting, at most
  api::Limits limits;              // applied to every job document
  // runs the jobs the workers take from the queue; nullptr: a LocalExecutor (in this process)
  std::shared_ptr<Executor> executor;
  // how the bytes of every file in the data directory are written; empty: io::write_all (tests
  // substitute one that fails like a full disk)
  io::WriteBytes write_bytes;
};

/// One line of log (no trailing newline); the caller decides where it goes.
using LogSink = std::function<void(const std::string& line)>;

/// A request the service cannot honour in the current state of things.
class ServiceError : public std::runtime_error {
 public:
  enum class Kind {
    kNotFound,             // no such record or job
    kConflict,             // e.g. deleting a record that queued or running jobs use
    kNotReady,             // results asked for before the job has any
    kQueueFull,            // the queue holds queue_size jobs already
    kUnavailable,          // shutting down
    kInsufficientStorage,  // the data directory cannot take what was to be stored (full disk)
  };
  ServiceError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

/// Queue depth and worker activity, for GET /healthz.
struct Health {
  std::size_t queue_depth = 0;
  int running = 0;
  int workers = 0;
};

/// The outcome of DELETE /v1/jobs/{id}.
enum class DeleteOutcome {
  kCancelled,   // it was queued or running and is now cancelled
  kCancelling,  // it was running and has not stopped yet (the worker was asked to)
  kDeleted,     // it had finished; it and its files are gone
};

/// The service. Construct, start(), use from any number of threads, shutdown() (or destroy).
class Service {
 public:
  Service(ServiceOptions options, LogSink log);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  /// Loads the records and jobs of the data directory (creating it if needed), queues again the
  /// jobs that were queued or running when the last process stopped (in creation order), and
  /// starts the workers. Throws std::runtime_error when the data directory is unusable or
  /// another process holds its lock (<data>/.lock, an flock kept while the service lives).
  void start();

  /// Stops taking jobs, cancels the running ones and marks them queued again (so the next start
  /// runs them), and joins the workers. Idempotent.
  void shutdown();

  /// The first step of a graceful stop: from now on submit() throws ServiceError kUnavailable
  /// and the workers start no queued job (those stay queued, on disk too, for the next start);
  /// running jobs go on. Everything else keeps working. Idempotent; shutdown() follows.
  void stop_accepting();

  const ServiceOptions& options() const { return options_; }

  // ---- records

  /// Parses an upload into a record with a new id, checking the limit on record samples.
  /// Throws io::RecordParseError, or api::ValidationError (field "record") over the limit.
  ParsedRecord prepare_record(const RecordUpload& upload) const;

  /// Stores a prepared record and returns its summary. Throws ServiceError kInsufficientStorage
  /// (the message names the cause, e.g. "no space left on device", and no path) when it cannot
  /// be written; nothing of it is then left.
  RecordMeta add_record(const ParsedRecord& record);

  std::vector<RecordMeta> records() const;
  std::optional<RecordMeta> record(const std::string& id) const;

  /// Deletes a record. Throws ServiceError kNotFound, or kConflict when queued or running jobs
  /// use it.
  void delete_record(const std::string& id);

  // ---- jobs

  /// The context api::parse_job needs here: the limits, no file paths, and {"id"} records
  /// resolved from the store; pending (if given) resolves too, before it is stored. The result
  /// refers to pending, which must outlive it.
  api::ParseContext parse_context(const ParsedRecord* pending = nullptr) const;

  /// Accepts a validated job: writes job.json and status.json and queues it. document is the job
  /// as submitted (with an uploaded record already replaced by {"id": pending->meta.id}),
  /// effective its api::effective_parameters, pending the record uploaded with it (stored
  /// here). Throws ServiceError kQueueFull or kUnavailable, kInsufficientStorage when its files
  /// cannot be written (nothing of it, or of pending, is then left), or api::ValidationError
  /// when the record it names was deleted meanwhile. A job whose results cannot be written
  /// later ends failed, with the cause in its error and no result file left.
  JobState submit(const nlohmann::json& document, const nlohmann::json& effective,
                  const ParsedRecord* pending);

  std::optional<JobState> job(const std::string& id) const;

  /// Every job, oldest first, optionally only those with the given status.
  std::vector<JobState> jobs(std::optional<JobStatus> status = std::nullopt) const;

  /// Cancels a queued or running job (waiting up to a few seconds for a running one to stop),
  /// or deletes a finished one with its files. Returns what happened and the job's state after
  /// it. Throws ServiceError kNotFound.
  std::pair<DeleteOutcome, JobState> delete_job(const std::string& id);

  /// The result of a job that succeeded or diverged. Throws ServiceError kNotFound, or kNotReady
  /// (with a message saying why) for a job without results.
  std::shared_ptr<const core::RunResult> result(const std::string& id);

  /// The path of one of the result files ("result.csv", "result.h5") of a job that has results;
  /// throws like result().
  std::filesystem::path result_file(const std::string& id, const std::string& file) const;

  Health health() const;

  /// Seconds a client turned away by a full queue should wait: the shortest estimated time left
  /// of the running jobs, between 1 and 60.
  int retry_after_seconds() const;

 private:
  struct Job;

  std::shared_ptr<Job> find(const std::string& id) const;
  void require_results(const std::string& id) const;
  void worker_loop();
  void run(Job& job);
  void persist(const JobState& state);
  nlohmann::json standalone_document(const std::string& id) const;
  void log(const std::string& line) const;
  std::string without_data_dir(std::string text) const;
  std::shared_ptr<const core::RunResult> cached_result(const std::string& id);
  void cache_result(const std::string& id, std::shared_ptr<const core::RunResult> result);
  void forget_result(const std::string& id);

  ServiceOptions options_;
  LogSink log_;
  RecordStore records_;
  JobFiles files_;
  JobQueue queue_;
  std::shared_ptr<Executor> executor_;

  // the registry; also serialises record deletion against job submission
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;

  // the few most recently used results, newest first
  std::mutex cache_mutex_;
  std::list<std::pair<std::string, std::shared_ptr<const core::RunResult>>> cache_;

  std::vector<std::thread> workers_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> draining_{false};  // stop_accepting() was called
  int lock_fd_ = -1;                   // holds the flock of <data>/.lock while the service lives
  std::atomic<int> running_{0};
  std::atomic<double> recent_job_seconds_{0.0};  // s, moving average of finished runs' wall time
};

}  // namespace slosh::server
