#pragma once
// A job's files in <data>/jobs/<id>/: job.json (the submitted document), status.json (its
// state), and once it has results result.json, result.csv, result.h5 and result.xmf. Every file
// is written atomically (temporary file, fsync, rename), the result files all or none.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/result.hpp"
#include "slosh/io/atomic_files.hpp"
#include "slosh/server/jobs.hpp"

namespace slosh::server {

/// Removes the files in dir whose names mark them as temporary (io::FileGroup writes
/// <file>.tmp.<pid>.<n> and renames it): what a crash left of interrupted writes. Only while no
/// other process writes there (the service holds the data directory's lock). Errors are ignored.
void remove_temporary_files(const std::filesystem::path& dir);

/// The jobs directory. Ids must have passed is_valid_id(); nothing here checks them again.
/// Safe to use from several threads for different jobs.
class JobFiles {
 public:
  /// dir: <data>/jobs, created by load() if missing; write: how every file's bytes are written
  /// (io::write_all; tests substitute one that fails like a full disk).
  explicit JobFiles(std::filesystem::path dir, io::WriteBytes write = io::write_all);

  /// The path of one of a job's files ("status.json", "result.h5", ...).
  std::filesystem::path path(const std::string& id, const std::string& file) const;

  /// Creates the job's directory and writes job.json.
  void create(const std::string& id, const nlohmann::json& document);

  /// Writes status.json from the state.
  void write_status(const JobState& state);

  /// Reads job.json back.
  nlohmann::json read_document(const std::string& id) const;

  /// Writes result.h5 (with result.xmf beside it when there are particle snapshots),
  /// result.csv and result.json, all or none (io::write_results). Call before write_status
  /// reports the final state. On failure throws (io::WriteError when a file could not be
  /// written) and leaves no result file of the job, not even one of an earlier attempt.
  void write_results(const std::string& id, const core::RunResult& result,
                     const nlohmann::json& effective, const core::Accelerogram& record);

  /// Removes the job's result files, if any (errors are ignored).
  void remove_results(const std::string& id);

  /// Reads result.json back into a RunResult (io::result_from_json).
  core::RunResult read_result(const std::string& id) const;

  /// The state of every job with a readable status.json, in no particular order; a warning for
  /// each job directory that could not be read (the job is left out). Removes the temporary
  /// files of writes a crash interrupted, and the result files of jobs that ended without
  /// results (failed, cancelled), except in the directories of Slurm jobs (with a slurm/
  /// folder), whose results are written on the nodes.
  std::vector<JobState> load(std::vector<std::string>& warnings);

  /// Removes the job's directory and everything in it.
  void remove(const std::string& id);

 private:
  std::filesystem::path dir_;
  io::WriteBytes write_;
};

}  // namespace slosh::server
