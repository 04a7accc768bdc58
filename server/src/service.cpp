#include "slosh/server/service.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>

#include "slosh/api/runner.hpp"
#include "slosh/core/run.hpp"
#include "slosh/io/record_reader.hpp"
#include "slosh/server/ids.hpp"

namespace slosh::server {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::size_t kCachedResults = 4;               // results kept in memory
constexpr auto kCancelWait = std::chrono::seconds(10);  // DELETE waits this long at most

// the record object of a (validated) job document: excitation.record, or with vertical
// excitation.vertical.record; null when absent
const json* record_object(const json& document, bool vertical) {
  if (!document.is_object() || !document.contains("excitation")) return nullptr;
  const json* at = &document["excitation"];
  if (vertical) {
    if (!at->is_object() || !at->contains("vertical")) return nullptr;
    at = &(*at)["vertical"];
  }
  if (!at->is_object() || !at->contains("record")) return nullptr;
  return &(*at)["record"];
}

// the stored record a (validated) job document names by id, empty if none
std::string referenced_record(const json& document, bool vertical = false) {
  const json* record = record_object(document, vertical);
  if (!record || !record->is_object() || !record->contains("id") || !(*record)["id"].is_string())
    return {};
  return (*record)["id"].get<std::string>();
}

// Rethrows the exception being handled, a write to the data directory that failed, as the
// service answers it: kInsufficientStorage with what could not be stored and the cause, and no
// path. Other exceptions pass unchanged.
[[noreturn]] void rethrow_as_storage_error(const std::string& what) {
  try {
    throw;
  } catch (const io::WriteError& e) {
    throw ServiceError(ServiceError::Kind::kInsufficientStorage, what + ": " + e.reason());
  } catch (const fs::filesystem_error& e) {
    std::string cause = e.code().message();
    if (!cause.empty()) cause[0] = char(std::tolower(static_cast<unsigned char>(cause[0])));
    throw ServiceError(ServiceError::Kind::kInsufficientStorage, what + ": " + cause);
  }
}

std::string percent(double fraction) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * fraction);
  return buf;
}

}  // namespace

// A job in the registry: its state under a mutex (shared by the worker and the handlers), the
// cancel flag the engine polls, and a condition variable signalled on every state change.
struct Service::Job {
  mutable std::mutex mutex;
  std::condition_variable changed;
  JobState state;
  std::atomic<bool> cancel{false};  // read by the engine every few hundred steps
  bool cancel_requested = false;    // by a client; a cancel without it is a shutdown
  bool executing = false;           // a worker holds it (for Slurm, maybe still queued there)
};

Service::Service(ServiceOptions options, LogSink log)
    : options_(std::move(options)),
      log_(std::move(log)),
      records_(options_.data_dir / "records", options_.write_bytes),
      files_(options_.data_dir / "jobs", options_.write_bytes),
      queue_(options_.queue_size),
      executor_(options_.executor ? options_.executor : std::make_shared<LocalExecutor>(
                                                     ensemble_threads_for(options_.workers))) {}

Service::~Service() {
  shutdown();
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void Service::log(const std::string& line) const {
  if (log_) log_(line);
}

// Texts served to clients name no directory of the server: the data directory's part of a path
// is cut (an executor's message, a read error), leaving the path inside it (jobs/<id>/...).
std::string Service::without_data_dir(std::string text) const {
  std::error_code ec;
  for (fs::path dir : {options_.data_dir, fs::absolute(options_.data_dir, ec),
                       fs::weakly_canonical(options_.data_dir, ec)}) {
    std::string prefix = dir.lexically_normal().string();
    if (prefix.empty() || prefix == "." || prefix == "/") continue;
    if (prefix.back() != '/') prefix += '/';
    for (std::size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at))
      text.erase(at, prefix.size());
  }
  return text;
}

void Service::start() {
  fs::create_directories(options_.data_dir);
  // one process per data directory: a second one would run the same queued jobs again and
  // remove the other's temporary files; the kernel drops the lock when the process dies
  const fs::path lock_path = options_.data_dir / ".lock";
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
    throw std::runtime_error(options_.data_dir.string() +
                             " is in use by another sloshd (it holds " + lock_path.string() + ")");
  for (const std::string& w : records_.load()) log("warning: " + w);
  std::vector<std::string> warnings;
  std::vector<JobState> states = files_.load(warnings);
  for (const std::string& w : warnings) log("warning: " + w);
  std::sort(states.begin(), states.end(), [](const JobState& a, const JobState& b) {
    return a.created != b.created ? a.created < b.created : a.id < b.id;
  });

  // jobs interrupted by the last stop run again, oldest first, before anything new
  std::size_t requeued = 0;
  for (JobState& state : states) {
    auto job = std::make_shared<Job>();
    if (is_active(state.status)) {
      if (state.status == JobStatus::kRunning) {
        state.status = JobStatus::kQueued;
        state.started.clear();
        state.progress = state.sim_time = state.steps_per_second = state.eta_seconds = 0.0;
        files_.write_status(state);
      }
      queue_.push_unbounded(state.id);
      ++requeued;
    }
    job->state = std::move(state);
    std::lock_guard lock(mutex_);
    jobs_.emplace(job->state.id, std::move(job));
  }
  log("data directory " + options_.data_dir.string() + ": " +
      std::to_string(records_.list().size()) + " records, " + std::to_string(states.size()) +
      " jobs, " + std::to_string(requeued) + " queued");

  workers_.reserve(std::size_t(options_.workers));
  for (int i = 0; i < options_.workers; ++i) workers_.emplace_back([this] { worker_loop(); });
}

void Service::shutdown() {
  if (stopping_.exchange(true)) return;
  queue_.close();
  {
    std::lock_guard lock(mutex_);
    for (auto& [id, job] : jobs_) {
      std::lock_guard job_lock(job->mutex);
      if (job->state.status == JobStatus::kRunning || job->executing) job->cancel = true;
    }
  }
  for (std::thread& t : workers_) t.join();
  workers_.clear();
}

void Service::stop_accepting() { draining_ = true; }

// ---- records

ParsedRecord Service::prepare_record(const RecordUpload& upload) const {
  ParsedRecord record = RecordStore::parse(upload);
  if (record.meta.info.npts > options_.limits.max_record_points)
    throw api::ValidationError("record", "has " + std::to_string(record.meta.info.npts) +
                                             " samples, more than the limit max_record_points = " +
                                             std::to_string(options_.limits.max_record_points));
  return record;
}

RecordMeta Service::add_record(const ParsedRecord& record) {
  try {
    records_.save(record);
  } catch (const std::exception& e) {
    log("record " + record.meta.id + " not stored: " + e.what());
    rethrow_as_storage_error("the record could not be stored");
  }
  log("record " + record.meta.id + " stored (" + record.meta.name + ", " +
      std::to_string(record.meta.info.npts) + " samples)");
  return record.meta;
}

std::vector<RecordMeta> Service::records() const { return records_.list(); }

std::optional<RecordMeta> Service::record(const std::string& id) const { return records_.find(id); }

void Service::delete_record(const std::string& id) {
  std::lock_guard lock(mutex_);
  if (!records_.find(id))
    throw ServiceError(ServiceError::Kind::kNotFound, "no record with id " + id);
  std::vector<std::string> users;
  for (const auto& [job_id, job] : jobs_) {
    std::lock_guard job_lock(job->mutex);
    if ((job->state.record_id == id || job->state.vertical_record_id == id) &&
        is_active(job->state.status))
      users.push_back(job_id);
  }
  if (!users.empty()) {
    std::string list;
    for (const std::string& u : users) list += (list.empty() ? "" : ", ") + u;
    throw ServiceError(ServiceError::Kind::kConflict,
                       "record " + id + " is used by " + std::to_string(users.size()) +
                           " queued or running job(s): " + list +
                           "; cancel them or wait until they finish");
  }
  records_.remove(id);
  log("record " + id + " deleted");
}

// ---- jobs

api::ParseContext Service::parse_context(const ParsedRecord* pending) const {
  api::ParseContext ctx;
  ctx.limits = options_.limits;
  ctx.allow_paths = false;
  ctx.resolver = [this, pending](const std::string& id) -> std::optional<core::Accelerogram> {
    if (pending && id == pending->meta.id) return pending->accel;
    if (!is_valid_id(id)) return std::nullopt;
    return records_.accelerogram(id);
  };
  return ctx;
}

JobState Service::submit(const json& document, const json& effective, const ParsedRecord* pending) {
  if (stopping_ || draining_)
    throw ServiceError(ServiceError::Kind::kUnavailable, "the server is shutting down");
  const auto queue_full = [this] {
    return ServiceError(ServiceError::Kind::kQueueFull,
                        "the queue is full: " + std::to_string(queue_.capacity()) +
                            " jobs are waiting (the limit queue_size = " +
                            std::to_string(queue_.capacity()) + "); retry later");
  };
  if (queue_.full()) throw queue_full();

  auto job = std::make_shared<Job>();
  JobState& state = job->state;
  state.id = new_id();
  state.status = JobStatus::kQueued;
  state.created = utc_now();
  state.effective = effective;
  state.record_id = pending ? pending->meta.id : referenced_record(document);
  state.vertical_record_id = referenced_record(document, true);

  // files first: a job is visible (and can run) only once it is on disk
  if (pending) add_record(*pending);
  const auto undo = [&] {
    files_.remove(state.id);
    if (pending) records_.remove(pending->meta.id);
  };
  try {
    files_.create(state.id, document);
    files_.write_status(state);
  } catch (const std::exception& e) {
    log("job " + state.id + " not stored: " + e.what());
    undo();
    rethrow_as_storage_error("the job could not be stored");
  }
  // the state as accepted: once queued, a worker may start it at any moment
  const JobState accepted = state;
  {
    std::lock_guard lock(mutex_);
    // the record may have been deleted since the document was validated
    if (!state.record_id.empty() && !records_.find(state.record_id)) {
      undo();
      throw api::ValidationError("excitation.record.id",
                                 "no record with id \"" + state.record_id + "\"");
    }
    if (!state.vertical_record_id.empty() && !records_.find(state.vertical_record_id)) {
      undo();
      throw api::ValidationError("excitation.vertical.record.id",
                                 "no record with id \"" + state.vertical_record_id + "\"");
    }
    if (!queue_.try_push(state.id)) {
      undo();
      throw queue_full();
    }
    jobs_.emplace(accepted.id, job);
    // logged before a worker can find it, so that the log keeps the order of events
    log("job " + accepted.id + " queued (" + effective.value("model", std::string("?")) + ")");
  }
  return accepted;
}

std::shared_ptr<Service::Job> Service::find(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

std::optional<JobState> Service::job(const std::string& id) const {
  const auto job = find(id);
  if (!job) return std::nullopt;
  std::lock_guard lock(job->mutex);
  return job->state;
}

std::vector<JobState> Service::jobs(std::optional<JobStatus> status) const {
  std::vector<std::shared_ptr<Job>> all;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, job] : jobs_) all.push_back(job);
  }
  std::vector<JobState> out;
  for (const auto& job : all) {
    std::lock_guard lock(job->mutex);
    if (!status || job->state.status == *status) out.push_back(job->state);
  }
  std::sort(out.begin(), out.end(), [](const JobState& a, const JobState& b) {
    return a.created != b.created ? a.created < b.created : a.id < b.id;
  });
  return out;
}

void Service::persist(const JobState& state) {
  try {
    files_.write_status(state);
  } catch (const std::exception& e) {
    log("error: job " + state.id + ": " + e.what());
  }
}

std::pair<DeleteOutcome, JobState> Service::delete_job(const std::string& id) {
  const auto job = find(id);
  if (!job) throw ServiceError(ServiceError::Kind::kNotFound, "no job with id " + id);
  std::unique_lock lock(job->mutex);
  JobState& state = job->state;
  if (state.status == JobStatus::kQueued) {
    job->cancel_requested = true;
    job->cancel = true;
    state.status = JobStatus::kCancelled;
    state.finished = utc_now();
    state.reason = "cancelled by request before it started";
    persist(state);
    const JobState copy = state;
    lock.unlock();
    queue_.remove(id);
    job->changed.notify_all();
    log("job " + id + " cancelled (was queued)");
    return {DeleteOutcome::kCancelled, copy};
  }
  if (state.status == JobStatus::kRunning) {
    job->cancel_requested = true;
    job->cancel = true;
    log("job " + id + " cancel requested");
    const bool stopped = job->changed.wait_for(
        lock, kCancelWait, [&] { return job->state.status != JobStatus::kRunning; });
    return {stopped ? DeleteOutcome::kCancelled : DeleteOutcome::kCancelling, state};
  }
  const JobState copy = state;
  lock.unlock();
  {
    std::lock_guard registry(mutex_);
    jobs_.erase(id);
  }
  forget_result(id);
  files_.remove(id);
  log("job " + id + " deleted");
  return {DeleteOutcome::kDeleted, copy};
}

void Service::require_results(const std::string& id) const {
  const std::optional<JobState> state = job(id);
  if (!state) throw ServiceError(ServiceError::Kind::kNotFound, "no job with id " + id);
  if (has_results(state->status)) return;
  std::string why;
  switch (state->status) {
    case JobStatus::kQueued:
      why = "job " + id + " is queued; results are available once it has succeeded";
      break;
    case JobStatus::kRunning:
      why = "job " + id + " is running (" + percent(state->progress) +
            " done); results are available once it has succeeded";
      break;
    case JobStatus::kFailed:
      why = "job " + id + " failed, so it has no results: " + state->error;
      break;
    case JobStatus::kCancelled:
      why = "job " + id + " was cancelled, so it has no results";
      break;
    default:
      break;
  }
  throw ServiceError(ServiceError::Kind::kNotReady, why);
}

std::shared_ptr<const core::RunResult> Service::result(const std::string& id) {
  require_results(id);
  if (auto cached = cached_result(id)) return cached;
  std::shared_ptr<const core::RunResult> loaded;
  try {
    loaded = std::make_shared<const core::RunResult>(files_.read_result(id));
  } catch (const std::exception& e) {
    if (!find(id)) throw ServiceError(ServiceError::Kind::kNotFound, "no job with id " + id);
    throw std::runtime_error("job " + id + ": cannot read its result: " + e.what());
  }
  cache_result(id, loaded);
  return loaded;
}

fs::path Service::result_file(const std::string& id, const std::string& file) const {
  require_results(id);
  return files_.path(id, file);
}

std::shared_ptr<const core::RunResult> Service::cached_result(const std::string& id) {
  std::lock_guard lock(cache_mutex_);
  for (auto it = cache_.begin(); it != cache_.end(); ++it) {
    if (it->first != id) continue;
    cache_.splice(cache_.begin(), cache_, it);  // most recently used first
    return cache_.front().second;
  }
  return nullptr;
}

void Service::cache_result(const std::string& id, std::shared_ptr<const core::RunResult> result) {
  std::lock_guard lock(cache_mutex_);
  cache_.remove_if([&](const auto& entry) { return entry.first == id; });
  cache_.emplace_front(id, std::move(result));
  while (cache_.size() > kCachedResults) cache_.pop_back();
}

void Service::forget_result(const std::string& id) {
  std::lock_guard lock(cache_mutex_);
  cache_.remove_if([&](const auto& entry) { return entry.first == id; });
}

Health Service::health() const { return Health{queue_.size(), running_.load(), options_.workers}; }

int Service::retry_after_seconds() const {
  // the shortest ETA of the running jobs; before any reports one (linear jobs, jobs just
  // started), the recent runs' typical wall time, or 1 s when nothing has run yet
  const double recent = recent_job_seconds_.load(std::memory_order_relaxed);
  double shortest = recent > 0.0 ? recent : 1.0;
  bool any = false;
  for (const JobState& s : jobs(JobStatus::kRunning)) {
    if (s.eta_seconds <= 0.0) continue;
    shortest = any ? std::min(shortest, s.eta_seconds) : s.eta_seconds;
    any = true;
  }
  return std::clamp(int(std::ceil(shortest)), 1, 60);
}

// ---- workers

void Service::worker_loop() {
  while (const std::optional<std::string> id = queue_.pop()) {
    if (const auto job = find(*id)) run(*job);
  }
}

void Service::run(Job& job) {
  std::string id;
  json effective;
  {
    std::lock_guard lock(job.mutex);
    id = job.state.id;
    effective = job.state.effective;
    // cancelled while it waited, or the server is stopping: it stays as it is
    if (job.state.status != JobStatus::kQueued || stopping_ || draining_) return;
    job.executing = true;
  }

  // queued -> running: at once for the local executor, when Slurm starts it for the slurm one
  bool started = false;
  const auto mark_started = [&] {
    {
      std::lock_guard lock(job.mutex);
      if (started || job.state.status != JobStatus::kQueued) return;
      job.state.status = JobStatus::kRunning;
      job.state.started = utc_now();
      persist(job.state);
      started = true;
    }
    ++running_;
    job.changed.notify_all();
    log("job " + id + " running");
  };
  if (executor_->starts_immediately()) mark_started();

  // the document is validated again against the stored records: the same path for new jobs and
  // for jobs recovered after a restart
  std::string failure;
  api::JobSpec spec;
  try {
    spec = api::parse_job(files_.read_document(id), parse_context());
  } catch (const std::exception& e) {
    failure = std::string("the job can no longer be prepared: ") + e.what();
  }
  ExecutionOutcome outcome;
  if (failure.empty()) {
    ExecutionRequest request;
    request.id = id;
    request.spec = &spec;
    request.effective = effective;
    request.dir = fs::absolute(options_.data_dir) / "jobs" / id;
    request.files = &files_;
    request.standalone_document = [this, &id] { return standalone_document(id); };
    request.cancel = &job.cancel;
    request.detach = [this, &job] {
      std::lock_guard lock(job.mutex);
      return stopping_.load() && !job.cancel_requested;
    };
    request.on_started = mark_started;
    request.on_progress = [&job](const core::Progress& p) {
      std::lock_guard lock(job.mutex);
      job.state.progress = std::clamp(p.fraction, 0.0, 1.0);
      job.state.sim_time = p.sim_time;
      job.state.steps_per_second = p.steps_per_second;
      job.state.eta_seconds = p.eta_seconds;
    };
    try {
      outcome = executor_->execute(request);
    } catch (const std::exception& e) {
      outcome.failure = e.what();
    }
    failure = outcome.failure;
  }
  core::RunResult& result = outcome.result;

  // a cancellation nobody asked for is a shutdown: the job runs again after the restart
  bool requeue = false;
  const bool cancelled = failure.empty() && result.status == core::RunStatus::kCancelled;
  if (cancelled) {
    std::lock_guard lock(job.mutex);
    requeue = !job.cancel_requested;
  }

  // the executor wrote the result files; the status comes last
  std::string line;
  {
    std::lock_guard lock(job.mutex);
    JobState& s = job.state;
    job.executing = false;
    if (s.status == JobStatus::kCancelled) {
      // cancelled by DELETE before it started (it was waiting in Slurm): already final
      line = "job " + id + " cancelled before it started";
    } else if (requeue) {
      s.status = JobStatus::kQueued;
      s.started.clear();
      s.progress = s.sim_time = s.steps_per_second = s.eta_seconds = 0.0;
      line = "job " + id + " interrupted by shutdown, queued again";
    } else {
      s.finished = utc_now();
      s.eta_seconds = 0.0;
      if (!failure.empty()) {
        s.status = JobStatus::kFailed;
        s.error = without_data_dir(failure);
        line = "job " + id + " failed: " + failure;
      } else {
        s.sim_time = result.end_time;
        if (result.diagnostics.wall_seconds > 0.0 && result.diagnostics.steps > 0)
          s.steps_per_second = double(result.diagnostics.steps) / result.diagnostics.wall_seconds;
        if (result.status == core::RunStatus::kSucceeded) {
          s.status = JobStatus::kSucceeded;
          s.progress = 1.0;
          line = "job " + id + " succeeded";
        } else if (result.status == core::RunStatus::kDiverged) {
          s.status = JobStatus::kDiverged;
          s.reason = result.reason;
          line = "job " + id + " diverged: " + result.reason;
        } else if (result.status == core::RunStatus::kOutOfRange) {
          s.status = JobStatus::kOutOfRange;
          s.reason = result.reason;
          line = "job " + id + " out of range: " + result.reason;
        } else {
          s.status = JobStatus::kCancelled;
          s.reason = "cancelled by request at t = " + std::to_string(result.end_time) + " s";
          line = "job " + id + " cancelled";
        }
      }
    }
    persist(s);
  }
  if (failure.empty() && !cancelled) {
    const double wall = result.diagnostics.wall_seconds;
    const double recent = recent_job_seconds_.load(std::memory_order_relaxed);
    recent_job_seconds_.store(recent > 0.0 ? 0.7 * recent + 0.3 * wall : wall,
                              std::memory_order_relaxed);
    cache_result(id, std::make_shared<const core::RunResult>(std::move(result)));
  }
  if (started) --running_;
  job.changed.notify_all();
  log(line);
}

// job.json as `slosh run` reads it on its own: a stored record ({"id": ...}) becomes its text
// inline, with the name, format and options it is parsed with here, so that both validate into
// the same JobSpec
json Service::standalone_document(const std::string& id) const {
  json document = files_.read_document(id);
  for (const bool vertical : {false, true}) {
    const std::string record_id = referenced_record(document, vertical);
    if (record_id.empty()) continue;
    const std::optional<RecordMeta> meta = records_.find(record_id);
    if (!meta) throw std::runtime_error("record " + record_id + " is gone");
    json inline_record = {
        {"format", io::to_string(meta->format)},
        {"data", io::read_text_file((options_.data_dir / "records" / record_id / "record.txt").string())},
        {"name", meta->name}};
    if (meta->format == io::RecordFormat::kCsv) {
      inline_record["units"] = meta->units;
      if (meta->dt) inline_record["dt"] = *meta->dt;
    }
    json& excitation = document["excitation"];
    (vertical ? excitation["vertical"]["record"] : excitation["record"]) = std::move(inline_record);
  }
  return document;
}

}  // namespace slosh::server
