#pragma once
// Stored earthquake records: uploaded once, reused by many jobs. Each record lives in
// <data>/records/<id>/ as record.txt (the text as uploaded) and meta.json (its summary); the text
// is parsed again whenever a job uses it.

#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "slosh/core/accelerogram.hpp"
#include "slosh/io/atomic_files.hpp"
#include "slosh/io/record_reader.hpp"

namespace slosh::server {

/// A record file as it arrives, with the options that say how to read it.
struct RecordUpload {
  std::string text;                        // the file's text, stored as given
  std::string name;                        // shown to users (the file name); may be empty
  std::optional<io::RecordFormat> format;  // nullopt: io::detect_record_format
  std::optional<double> dt;                // s, sample spacing of a one-column CSV
  std::string units = "g";                 // CSV acceleration units: "g" or "m/s2"
};

/// The summary of a stored record and how its text is read back.
struct RecordMeta {
  std::string id;
  std::string name;
  std::string created;  // ISO 8601 UTC
  io::RecordFormat format = io::RecordFormat::kCsv;
  core::RecordInfo info;     // npts, dt (s), duration (s), pga_g, pga_time (s)
  std::optional<double> dt;  // s, the dt option the text is read with (one-column CSV)
  std::string units = "g";   // "g" or "m/s2" (AT2 records are always in g)
};

/// {id, name, format, npts, dt, duration, pga_g, pga_time, created, units}: the answer to
/// GET /v1/records/{id} and the content of meta.json (which also keeps the dt option).
nlohmann::json record_to_json(const RecordMeta& meta);

/// A record parsed and given an id, not yet stored.
struct ParsedRecord {
  RecordMeta meta;
  std::string text;
  core::Accelerogram accel;  // m/s^2
};

/// The record directory and an in-memory index of it. All members are safe to call from several
/// threads.
class RecordStore {
 public:
  /// dir: <data>/records, created by load() if missing; write: how every file's bytes are
  /// written (io::write_all; tests substitute one that fails like a full disk).
  explicit RecordStore(std::filesystem::path dir, io::WriteBytes write = io::write_all);

  /// Reads the index from disk (every <id>/meta.json). Returns a warning for each directory that
  /// could not be read; those records are left out. Removes the temporary files of writes a
  /// crash interrupted.
  std::vector<std::string> load();

  /// Parses an upload and gives it a new id. Throws io::RecordParseError (naming the line) when
  /// the text is not a record, api::ValidationError(field "units") for unknown units.
  static ParsedRecord parse(const RecordUpload& upload);

  /// Stores a parsed record (record.txt and meta.json, written as one io::FileGroup) and adds it
  /// to the index. When writing fails throws (io::WriteError naming the file, or
  /// std::filesystem::filesystem_error for the directory) and leaves nothing of the record.
  void save(const ParsedRecord& record);

  /// The summary of a record, nullopt when there is none with that id.
  std::optional<RecordMeta> find(const std::string& id) const;

  /// Every stored record, oldest first.
  std::vector<RecordMeta> list() const;

  /// Removes a record and its files; false when there was none with that id.
  bool remove(const std::string& id);

  /// The stored text parsed again, named after the record; nullopt when there is no such record
  /// or it can no longer be read.
  std::optional<core::Accelerogram> accelerogram(const std::string& id) const;

 private:
  std::filesystem::path dir_;
  io::WriteBytes write_;
  mutable std::mutex mutex_;
  std::map<std::string, RecordMeta> index_;
};

}  // namespace slosh::server
