#include "slosh/server/records.hpp"

#include <algorithm>
#include <cmath>
#include <system_error>

#include "slosh/api/job.hpp"
#include "slosh/io/result_writer.hpp"
#include "slosh/server/ids.hpp"
#include "slosh/server/job_files.hpp"

namespace slosh::server {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double units_factor(const std::string& units) {
  if (units == "g") return core::kGravity;
  if (units == "m/s2" || units == "m/s^2") return 1.0;
  throw api::ValidationError("units", "must be \"g\" or \"m/s2\", got \"" + units + "\"");
}

core::Accelerogram parse_text(const std::string& text, io::RecordFormat format,
                              std::optional<double> dt, const std::string& units,
                              const std::string& name) {
  if (format == io::RecordFormat::kAt2) return io::parse_at2(text, name);
  return io::parse_csv(text, dt, units_factor(units), name);
}

RecordMeta meta_from_json(const json& j) {
  RecordMeta m;
  m.id = j.at("id").get<std::string>();
  m.name = j.at("name").get<std::string>();
  m.created = j.at("created").get<std::string>();
  const auto format = io::parse_record_format(j.at("format").get<std::string>());
  if (!format) throw std::runtime_error("unknown record format in meta.json");
  m.format = *format;
  m.info.npts = j.at("npts").get<std::size_t>();
  m.info.dt = j.at("dt").get<double>();
  m.info.duration = j.at("duration").get<double>();
  m.info.pga_g = j.at("pga_g").get<double>();
  m.info.pga = m.info.pga_g * core::kGravity;
  m.info.pga_time = j.at("pga_time").get<double>();
  m.units = j.value("units", "g");
  if (j.contains("csv_dt") && !j["csv_dt"].is_null()) m.dt = j["csv_dt"].get<double>();
  return m;
}

}  // namespace

json record_to_json(const RecordMeta& m) {
  return json{{"id", m.id},
              {"name", m.name},
              {"format", io::to_string(m.format)},
              {"npts", m.info.npts},
              {"dt", m.info.dt},
              {"duration", m.info.duration},
              {"pga_g", m.info.pga_g},
              {"pga_time", m.info.pga_time},
              {"created", m.created},
              {"units", m.units},
              {"csv_dt", m.dt ? json(*m.dt) : json(nullptr)}};
}

RecordStore::RecordStore(fs::path dir, io::WriteBytes write)
    : dir_(std::move(dir)), write_(write ? std::move(write) : io::WriteBytes(io::write_all)) {}

std::vector<std::string> RecordStore::load() {
  std::vector<std::string> warnings;
  fs::create_directories(dir_);
  std::map<std::string, RecordMeta> index;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir_)) {
    const std::string id = entry.path().filename().string();
    if (!entry.is_directory() || !is_valid_id(id)) continue;
    remove_temporary_files(entry.path());
    try {
      RecordMeta meta =
          meta_from_json(json::parse(io::read_text_file((entry.path() / "meta.json").string())));
      if (meta.id != id) throw std::runtime_error("meta.json names another id");
      if (!fs::exists(entry.path() / "record.txt"))
        throw std::runtime_error("record.txt is missing");
      index.emplace(id, std::move(meta));
    } catch (const std::exception& e) {
      warnings.push_back("record " + id + " left out: " + e.what());
    }
  }
  std::lock_guard lock(mutex_);
  index_ = std::move(index);
  return warnings;
}

ParsedRecord RecordStore::parse(const RecordUpload& upload) {
  ParsedRecord r;
  r.text = upload.text;
  r.meta.id = new_id();
  r.meta.name = upload.name.empty() ? "record" : upload.name;
  r.meta.created = utc_now();
  r.meta.format = upload.format ? *upload.format : io::detect_record_format(upload.text);
  if (r.meta.format == io::RecordFormat::kCsv) {
    units_factor(upload.units);  // validates
    r.meta.units = upload.units == "m/s^2" ? "m/s2" : upload.units;
    r.meta.dt = upload.dt;
  }
  r.accel = parse_text(r.text, r.meta.format, r.meta.dt, r.meta.units, r.meta.name);
  r.meta.info = r.accel.info();
  return r;
}

void RecordStore::save(const ParsedRecord& record) {
  const fs::path dir = dir_ / record.meta.id;
  try {
    fs::create_directories(dir);
    io::FileGroup group(write_);
    group.add((dir / "record.txt").string(), record.text);
    group.add((dir / "meta.json").string(), record_to_json(record.meta).dump(2) + "\n");
    group.commit();
  } catch (...) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    throw;
  }
  std::lock_guard lock(mutex_);
  index_[record.meta.id] = record.meta;
}

std::optional<RecordMeta> RecordStore::find(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = index_.find(id);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

std::vector<RecordMeta> RecordStore::list() const {
  std::vector<RecordMeta> out;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, meta] : index_) out.push_back(meta);
  }
  std::sort(out.begin(), out.end(), [](const RecordMeta& a, const RecordMeta& b) {
    return a.created != b.created ? a.created < b.created : a.id < b.id;
  });
  return out;
}

bool RecordStore::remove(const std::string& id) {
  {
    std::lock_guard lock(mutex_);
    if (index_.erase(id) == 0) return false;
  }
  std::error_code ec;
  fs::remove_all(dir_ / id, ec);
  return true;
}

std::optional<core::Accelerogram> RecordStore::accelerogram(const std::string& id) const {
  const std::optional<RecordMeta> meta = find(id);
  if (!meta) return std::nullopt;
  try {
    const std::string text = io::read_text_file((dir_ / id / "record.txt").string());
    return parse_text(text, meta->format, meta->dt, meta->units, meta->name);
  } catch (const std::exception&) {
    return std::nullopt;  // removed meanwhile, or damaged on disk
  }
}

}  // namespace slosh::server
