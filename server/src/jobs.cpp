#include "slosh/server/jobs.hpp"

#include <stdexcept>

namespace slosh::server {

using nlohmann::json;

namespace {

constexpr JobStatus kAll[] = {JobStatus::kQueued, JobStatus::kRunning,  JobStatus::kSucceeded,
                              JobStatus::kFailed, JobStatus::kDiverged, JobStatus::kCancelled,
                              JobStatus::kOutOfRange};

json text_or_null(const std::string& s) { return s.empty() ? json(nullptr) : json(s); }

std::string text_of(const json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return {};
  return j[key].get<std::string>();
}

}  // namespace

const char* to_string(JobStatus status) {
  switch (status) {
    case JobStatus::kQueued:
      return "queued";
    case JobStatus::kRunning:
      return "running";
    case JobStatus::kSucceeded:
      return "succeeded";
    case JobStatus::kFailed:
      return "failed";
    case JobStatus::kDiverged:
      return "diverged";
    case JobStatus::kCancelled:
      return "cancelled";
    case JobStatus::kOutOfRange:
      return "out_of_range";
  }
  return "?";
}

std::optional<JobStatus> parse_job_status(std::string_view text) {
  for (JobStatus s : kAll)
    if (text == to_string(s)) return s;
  return std::nullopt;
}

bool is_active(JobStatus status) {
  return status == JobStatus::kQueued || status == JobStatus::kRunning;
}

bool has_results(JobStatus status) {
  return status == JobStatus::kSucceeded || status == JobStatus::kDiverged ||
         status == JobStatus::kOutOfRange;
}

json state_to_json(const JobState& s, bool with_effective) {
  json j = {{"id", s.id},
            {"status", to_string(s.status)},
            {"progress", s.progress},
            {"sim_time", s.sim_time},
            {"steps_per_second", s.steps_per_second},
            {"eta_seconds", s.eta_seconds},
            {"created", s.created},
            {"started", text_or_null(s.started)},
            {"finished", text_or_null(s.finished)},
            {"error", text_or_null(s.error)},
            {"reason", text_or_null(s.reason)},
            {"record_id", text_or_null(s.record_id)}};
  if (!s.vertical_record_id.empty()) j["vertical_record_id"] = s.vertical_record_id;
  if (with_effective) j["effective"] = s.effective;
  return j;
}

JobState state_from_json(const json& j) {
  JobState s;
  try {
    s.id = j.at("id").get<std::string>();
    const auto status = parse_job_status(j.at("status").get<std::string>());
    if (!status) throw std::runtime_error("unknown status " + j.at("status").dump());
    s.status = *status;
    s.progress = j.at("progress").get<double>();
    s.sim_time = j.at("sim_time").get<double>();
    s.steps_per_second = j.at("steps_per_second").get<double>();
    s.eta_seconds = j.at("eta_seconds").get<double>();
    s.created = j.at("created").get<std::string>();
    s.started = text_of(j, "started");
    s.finished = text_of(j, "finished");
    s.error = text_of(j, "error");
    s.reason = text_of(j, "reason");
    s.record_id = text_of(j, "record_id");
    s.vertical_record_id = j.contains("vertical_record_id") ? text_of(j, "vertical_record_id") : "";
    s.effective = j.at("effective");
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("status.json: ") + e.what());
  }
  return s;
}

}  // namespace slosh::server
