#pragma once
// A job's state as the service reports it and keeps it in status.json.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace slosh::server {

/// Where a job is in its life: queued -> running -> one of the four final states.
// kOutOfRange: the model stopped where its premises stop (core::RunStatus::kOutOfRange); the
// results hold what was computed until then, as for kDiverged.
enum class JobStatus { kQueued, kRunning, kSucceeded, kFailed, kDiverged, kCancelled, kOutOfRange };

const char* to_string(JobStatus status);

/// Parses "queued", "running", ...; nullopt for anything else.
std::optional<JobStatus> parse_job_status(std::string_view text);

/// True for queued and running jobs, which hold their record and may still change.
bool is_active(JobStatus status);

/// True when the job has results to serve: succeeded, or diverged (partial results).
bool has_results(JobStatus status);

/// Everything the service knows about a job besides its document and result files.
struct JobState {
  std::string id;
  JobStatus status = JobStatus::kQueued;
  double progress = 0.0;          // 0..1 of the simulated span
  double sim_time = 0.0;          // s, simulated time reached (record time base)
  double steps_per_second = 0.0;  // time steps per wall-clock second
  double eta_seconds = 0.0;       // s of wall time left, estimated
  std::string created;            // ISO 8601 UTC
  std::string started;            // ISO 8601 UTC, empty until it runs
  std::string finished;           // ISO 8601 UTC, empty until it ends
  nlohmann::json effective;       // api::effective_parameters of the job
  std::string error;              // failed: what went wrong
  std::string reason;             // diverged or cancelled: why the run ended early
  std::string record_id;          // the stored record the job uses, empty if none
  std::string vertical_record_id; // the stored record of excitation.vertical, empty if none
};

/// {id, status, progress, sim_time, steps_per_second, eta_seconds, created, started, finished,
/// effective, error, reason, record_id}, with null for empty strings, and vertical_record_id
/// when there is one. with_effective = false
/// leaves out the (long) effective parameters, as the job list does.
nlohmann::json state_to_json(const JobState& state, bool with_effective = true);

/// The inverse of state_to_json. Throws std::runtime_error when a field is missing or invalid.
JobState state_from_json(const nlohmann::json& j);

}  // namespace slosh::server
