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

}  // namespace

void remove_temporary_files(const fs::path& dir) {
  std::vector<fs::path> stale;
  std::error_code ec;
  for (const fs::directory_entry& file : fs::directory_iterator(dir, ec))
    if (file.path().filename().string().find(".tmp.") != std::string::npos)
      stale.push_back(file.path());
  for (const fs::path& path : stale) fs::remove(path, ec);
}

namespace {

// the files of a job's results, as write_results puts them (io::write_results)
constexpr const char* kResultFiles[] = {"result.h5", "result.xmf", "result.csv", "result.json"};

}  // namespace

JobFiles::JobFiles(fs::path dir, io::WriteBytes write)
    : dir_(std::move(dir)), write_(write ? std::move(write) : io::WriteBytes(io::write_all)) {}

fs::path JobFiles::path(const std::string& id, const std::string& file) const {
  return dir_ / id / file;
}

void JobFiles::create(const std::string& id, const json& document) {
  fs::create_directories(dir_ / id);
  sync_directory(dir_);
  io::write_file_atomic(path(id, "job.json").string(), document.dump(2) + "\n", write_);
}

void JobFiles::write_status(const JobState& state) {
  io::write_file_atomic(path(state.id, "status.json").string(), state_to_json(state).dump(2) + "\n",
                        write_);
}

json JobFiles::read_document(const std::string& id) const {
  return json::parse(io::read_text_file(path(id, "job.json").string()));
}

void JobFiles::write_results(const std::string& id, const core::RunResult& result,
                             const json& effective, const core::Accelerogram& record) {
  try {
    io::write_results({path(id, "result.h5").string(), path(id, "result.csv").string(),
                       path(id, "result.json").string()},
                      result, effective, record, write_);
  } catch (...) {
    // what an earlier attempt left (one a crash cut short between its renames) belongs to no
    // finished run either
    remove_results(id);
    throw;
  }
}

void JobFiles::remove_results(const std::string& id) {
  std::error_code ec;
  for (const char* file : kResultFiles) fs::remove(path(id, file), ec);
}

core::RunResult JobFiles::read_result(const std::string& id) const {
  return io::result_from_json(json::parse(io::read_text_file(path(id, "result.json").string())));
}

std::vector<JobState> JobFiles::load(std::vector<std::string>& warnings) {
  fs::create_directories(dir_);
  std::vector<JobState> states;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir_)) {
    const std::string id = entry.path().filename().string();
    if (!entry.is_directory() || !is_valid_id(id)) continue;
    // a job of the Slurm executor (it has a slurm/ folder) may still be writing its results on
    // a node, which a restart of the service does not stop: its files are left alone
    if (!fs::exists(entry.path() / "slurm")) remove_temporary_files(entry.path());
    try {
      if (!fs::exists(entry.path() / "status.json"))
        throw std::runtime_error("no status.json (it was never accepted)");
      JobState state =
          state_from_json(json::parse(io::read_text_file((entry.path() / "status.json").string())));
      if (state.id != id) throw std::runtime_error("status.json names another id");
      if (!fs::exists(entry.path() / "job.json")) throw std::runtime_error("job.json is missing");
      // a job that ended without results has no result files: a crash may have cut short their
      // removal after a failed write
      if (!is_active(state.status) && !has_results(state.status) &&
          !fs::exists(entry.path() / "slurm"))
        remove_results(id);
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

}  // namespace slosh::server
