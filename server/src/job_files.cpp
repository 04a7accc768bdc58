#include "slosh/server/job_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "slosh/io/record_reader.hpp"
#include "slosh/io/result_writer.hpp"
#include "slosh/server/ids.hpp"

namespace slosh::server {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// makes a new directory entry durable: fsync of the directory that holds it (best effort)
void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

double number(const json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

std::vector<double> numbers(const json& j) {
  std::vector<double> out;
  out.reserve(j.size());
  for (const json& v : j) out.push_back(number(v));
  return out;
}

std::vector<core::Vec2> points(const json& j) {
  std::vector<core::Vec2> out;
  out.reserve(j.size());
  for (const json& p : j) out.push_back({number(p.at(0)), number(p.at(1))});
  return out;
}

core::RunStatus run_status(const std::string& text) {
  if (text == "succeeded") return core::RunStatus::kSucceeded;
  if (text == "diverged") return core::RunStatus::kDiverged;
  if (text == "cancelled") return core::RunStatus::kCancelled;
  throw std::runtime_error("result.json: unknown status \"" + text + "\"");
}

}  // namespace

JobFiles::JobFiles(fs::path dir) : dir_(std::move(dir)) {}

fs::path JobFiles::path(const std::string& id, const std::string& file) const {
  return dir_ / id / file;
}

void JobFiles::create(const std::string& id, const json& document) {
  fs::create_directories(dir_ / id);
  sync_directory(dir_);
  io::write_file_atomic(path(id, "job.json").string(), document.dump(2) + "\n");
}

void JobFiles::write_status(const JobState& state) {
  io::write_file_atomic(path(state.id, "status.json").string(),
                        state_to_json(state).dump(2) + "\n");
}

json JobFiles::read_document(const std::string& id) const {
  return json::parse(io::read_text_file(path(id, "job.json").string()));
}

void JobFiles::write_results(const std::string& id, const core::RunResult& result,
                             const json& effective, const core::Accelerogram& record) {
  io::write_hdf5(path(id, "result.h5").string(), result, effective, record);
  io::write_file_atomic(path(id, "result.csv").string(), io::result_to_csv(result));
  io::write_file_atomic(path(id, "result.json").string(),
                        io::result_to_json(result, effective).dump() + "\n");
}

core::RunResult JobFiles::read_result(const std::string& id) const {
  return result_from_json(json::parse(io::read_text_file(path(id, "result.json").string())));
}

std::vector<JobState> JobFiles::load(std::vector<std::string>& warnings) {
  fs::create_directories(dir_);
  std::vector<JobState> states;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir_)) {
    const std::string id = entry.path().filename().string();
    if (!entry.is_directory() || !is_valid_id(id)) continue;
    try {
      if (!fs::exists(entry.path() / "status.json"))
        throw std::runtime_error("no status.json (it was never accepted)");
      JobState state =
          state_from_json(json::parse(io::read_text_file((entry.path() / "status.json").string())));
      if (state.id != id) throw std::runtime_error("status.json names another id");
      if (!fs::exists(entry.path() / "job.json")) throw std::runtime_error("job.json is missing");
      states.push_back(std::move(state));
    } catch (const std::exception& e) {
      warnings.push_back("job " + id + " left out: " + e.what());
    }
  }
  return states;
}

void JobFiles::remove(const std::string& id) {
  std::error_code ec;
  fs::remove_all(dir_ / id, ec);
  if (ec) throw std::runtime_error((dir_ / id).string() + ": cannot remove: " + ec.message());
}

core::RunResult result_from_json(const json& doc) {
  core::RunResult r;
  r.model = doc.at("model").get<std::string>();
  r.status = run_status(doc.at("status").get<std::string>());
  r.reason = doc.at("reason").is_null() ? std::string() : doc.at("reason").get<std::string>();
  r.end_time = number(doc.at("end_time"));
  r.time = numbers(doc.at("time"));
  r.force = numbers(doc.at("force"));

  // probes in the order the job gave them (JSON objects do not keep it)
  const json& probes = doc.at("probes");
  const json& peaks = doc.at("peaks");
  std::vector<std::string> names;
  const json* given = nullptr;
  if (doc.contains("effective") && doc["effective"].contains("output") &&
      doc["effective"]["output"].contains("probes"))
    given = &doc["effective"]["output"]["probes"];
  if (given && given->is_array() && given->size() == probes.size()) {
    for (const json& p : *given) names.push_back(p.at("name").get<std::string>());
  } else {
    for (auto it = probes.begin(); it != probes.end(); ++it) names.push_back(it.key());
  }
  for (const std::string& name : names) {
    const json& p = probes.at(name);
    core::ProbeSeries series;
    series.probe = {name, number(p.at("x"))};
    series.elevation = numbers(p.at("elevation"));
    const json& peak = peaks.at("probes").at(name);
    series.peak = {number(peak.at("max")), number(peak.at("t_max")), number(peak.at("min")),
                   number(peak.at("t_min"))};
    r.probes.push_back(std::move(series));
  }
  r.force_max_abs = number(peaks.at("force").at("max_abs"));
  r.force_t_max = number(peaks.at("force").at("t"));

  for (const json& s : doc.at("snapshots")) {
    core::Snapshot snap;
    snap.t = number(s.at("t"));
    snap.position = points(s.at("position"));
    snap.velocity = points(s.at("velocity"));
    snap.density = numbers(s.at("density"));
    snap.pressure = numbers(s.at("pressure"));
    snap.surface = points(s.at("surface"));
    r.snapshots.push_back(std::move(snap));
  }

  const json& d = doc.at("diagnostics");
  r.diagnostics.steps = d.at("steps").get<std::int64_t>();
  r.diagnostics.wall_seconds = number(d.at("wall_seconds"));
  r.diagnostics.max_density_deviation = number(d.at("max_density_deviation"));
  r.diagnostics.max_speed = number(d.at("max_speed"));
  r.diagnostics.bounce_events = d.at("bounce_events").get<std::int64_t>();
  r.diagnostics.bounced_particles = d.at("bounced_particles").get<std::int64_t>();
  r.diagnostics.mass_initial = number(d.at("mass_initial"));
  r.diagnostics.mass_final = number(d.at("mass_final"));
  r.diagnostics.kinetic_energy = numbers(d.at("kinetic_energy"));
  return r;
}

}  // namespace slosh::server
