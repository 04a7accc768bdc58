#include "campaign.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "slosh/io/process.hpp"
#include "slosh/api/job.hpp"
#include "slosh/io/record_reader.hpp"
#include "slosh/io/result_writer.hpp"

namespace slosh::cli {

namespace fs = std::filesystem;
using io::CommandResult;
using io::exit_status;
using io::run_command;
using io::shell_quote;
using io::spawn_logged;
using nlohmann::json;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInvalid = 1;
constexpr int kExitUsage = 2;
constexpr int kExitIncomplete = 3;
constexpr int kExitIo = 4;
constexpr double kRoofTolerance = 1e-9;  // m: a peak this close to the freeboard reaches it
constexpr std::size_t kMaxTasks = 100000;

// a spec that cannot be planned; what() names the field
class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// a usage error; what() says what was wrong
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void usage(std::FILE* out) {
  std::fprintf(
      out,
      "usage: slosh campaign plan SPEC.json -o DIR\n"
      "       slosh campaign slurm DIR [--partition P] [--time T] [--cpus-per-task N]\n"
      "                          [--account A] [--setup FILE] [--sbatch-option ARG]...\n"
      "                          [--max-running K] [--missing] [--slosh PATH] [--dry-run]\n"
      "                          [--wait] [--poll S]\n"
      "       slosh campaign run DIR [-j N] [--missing] [--slosh PATH]\n"
      "       slosh campaign collect DIR\n"
      "\n"
      "plan     expands the grid of SPEC.json (tank_lengths x fill_heights x freeboards x\n"
      "         records x pga_g or scales, over the job document \"base\") into "
      "DIR/jobs/NNNN.json,\n"
      "         validating every document; record files are copied into DIR/records. A base\n"
      "         without \"model\" gets \"model\": \"auto\" (linear, potential flow or SPH, each\n"
      "         tank the least model it needs).\n"
      "slurm    writes DIR/campaign.sbatch, one Slurm job array with a task per document, each\n"
      "         running `slosh run` into DIR/results, and submits it with sbatch (--dry-run:\n"
      "         write only). DIR and this program must be on a filesystem the nodes share, or\n"
      "         --slosh names the program as the nodes see it and --setup adds shell lines\n"
      "         (module loads) before it runs. --wait follows the array with squeue until it\n"
      "         has left the queue, then collects.\n"
      "run      runs the same tasks here, N at a time (default 1), then collects.\n"
      "collect  gathers DIR/results into DIR/campaign.csv and DIR/campaign.json: per task the\n"
      "         peak sloshing height at each probe and overall, the max base shear, the\n"
      "         freeboard verdict (pass: succeeded and peak < freeboard; fail: peak >=\n"
      "         freeboard), status and wall time; reports missing, failed and diverged tasks.\n"
      "--missing  only the tasks that have no result yet.\n"
      "\n"
      "Exit status: 0 done (collect: every task succeeded), 1 invalid spec, 2 usage,\n"
      "3 some tasks missing, failed or diverged, 4 files or Slurm failed. See docs/slurm.md.\n");
}

// ---- small helpers

std::string read_file(const fs::path& path) { return io::read_text_file(path.string()); }

json read_json(const fs::path& path) { return json::parse(read_file(path)); }

void write_file(const fs::path& path, const std::string& text) {
  io::write_file_atomic(path.string(), text);
}

std::string number(double v) { return json(v).dump(); }

std::string task_name(std::size_t index, int width) {
  std::string digits = std::to_string(index);
  if (int(digits.size()) < width) digits.insert(0, std::size_t(width) - digits.size(), '0');
  return digits;
}

// digits of the task names: at least 4, enough for the last index
int task_width(std::size_t tasks) {
  int width = 4;
  for (std::size_t n = tasks > 0 ? tasks - 1 : 0; n >= 10000; n /= 10) ++width;
  return width;
}

// the path of this program, for the tasks to run
std::string self_path() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("slosh") : p.string();
}

// values of a spec field that is a non-empty list of positive numbers
std::vector<double> positive_list(const json& spec, const std::string& key, bool required) {
  if (!spec.contains(key)) {
    if (required) throw SpecError(key + ": is required (a list of numbers)");
    return {};
  }
  const json& v = spec[key];
  if (!v.is_array() || v.empty()) throw SpecError(key + ": must be a non-empty list of numbers");
  std::vector<double> out;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!v[k].is_number() || !std::isfinite(v[k].get<double>()) || v[k].get<double>() <= 0.0)
      throw SpecError(key + "[" + std::to_string(k) + "]: must be a positive number, got " +
                      v[k].dump());
    out.push_back(v[k].get<double>());
  }
  return out;
}

// ---- plan

// One record of the grid: the form the job documents use, and its name in the table.
struct PlannedRecord {
  json validate_form;     // as parse_job sees it while planning (absolute paths)
  json document_form;     // as written into the job documents (paths into DIR/records)
  std::string name;       // the record's name in the table
  fs::path source, copy;  // a record file to copy into DIR/records, if any
};

std::vector<PlannedRecord> plan_records(const json& spec, const fs::path& spec_dir,
                                        const fs::path& out_dir) {
  if (!spec.contains("records") || !spec["records"].is_array() || spec["records"].empty())
    throw SpecError("records: is required (a non-empty list of excitation.record objects)");
  std::vector<PlannedRecord> out;
  std::map<std::string, fs::path> copies;  // basename -> source
  for (std::size_t k = 0; k < spec["records"].size(); ++k) {
    const std::string field = "records[" + std::to_string(k) + "]";
    const json& r = spec["records"][k];
    if (!r.is_object()) throw SpecError(field + ": must be an excitation.record object");
    PlannedRecord p;
    p.validate_form = p.document_form = r;
    if (r.contains("path")) {
      if (!r["path"].is_string()) throw SpecError(field + ".path: must be a string");
      fs::path src = r["path"].get<std::string>();
      if (src.is_relative()) src = spec_dir / src;
      std::error_code ec;
      src = fs::weakly_canonical(src, ec);
      if (!fs::is_regular_file(src))
        throw SpecError(field + ".path: no such file: " + src.string());
      const std::string base = src.filename().string();
      const auto [it, fresh] = copies.emplace(base, src);
      if (!fresh && it->second != src)
        throw SpecError(field + ".path: another record file is also named " + base);
      p.validate_form["path"] = src.string();
      p.document_form["path"] = "../records/" + base;
      p.name = base;
      p.source = src;
      p.copy = out_dir / "records" / base;
    } else if (r.contains("synthetic")) {
      p.name = "synthetic";
      if (r["synthetic"].is_object() && r["synthetic"].contains("seed"))
        p.name += "(seed=" + r["synthetic"]["seed"].dump() + ")";
    } else {
      p.name = r.value("name", "inline");
    }
    out.push_back(std::move(p));
  }
  return out;
}

int plan(const std::string& spec_path, const std::string& out) {
  json spec;
  try {
    spec = read_json(spec_path);
  } catch (const json::parse_error& e) {
    std::fprintf(stderr, "slosh: %s is not valid JSON: %s\n", spec_path.c_str(), e.what());
    return kExitInvalid;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh: %s\n", e.what());
    return kExitInvalid;
  }
  const fs::path out_dir = fs::absolute(out);
  if (fs::exists(out_dir / "plan.json")) {
    std::fprintf(stderr, "slosh: %s already holds a plan; remove it or choose another -o\n",
                 out_dir.c_str());
    return kExitUsage;
  }

  struct Task {
    json document, validate;
    json row;
  };
  std::vector<Task> tasks;
  std::vector<PlannedRecord> records;
  try {
    if (!spec.is_object()) throw SpecError("the spec must be a JSON object");
    static const std::set<std::string> kKeys = {
        "name", "base", "tank_lengths", "fill_heights", "freeboards", "records", "pga_g", "scales"};
    for (const auto& [key, value] : spec.items())
      if (!kKeys.count(key))
        throw SpecError(key +
                        ": unknown key (expected name, base, tank_lengths, fill_heights, "
                        "freeboards, records, pga_g, scales)");
    const json base = spec.value("base", json::object());
    if (!base.is_object()) throw SpecError("base: must be a job document object");
    if (base.contains("tank") && !base["tank"].is_object())
      throw SpecError("base.tank: must be an object");
    if (base.contains("excitation") && !base["excitation"].is_object())
      throw SpecError("base.excitation: must be an object");
    const std::vector<double> lengths = positive_list(spec, "tank_lengths", true);
    const std::vector<double> fills = positive_list(spec, "fill_heights", true);
    const std::vector<double> freeboards = positive_list(spec, "freeboards", true);
    const std::vector<double> pgas = positive_list(spec, "pga_g", false);
    const std::vector<double> scales = positive_list(spec, "scales", false);
    if (!pgas.empty() && !scales.empty()) throw SpecError("pga_g, scales: give one, not both");
    const json base_excitation = base.value("excitation", json::object());
    if ((!pgas.empty() || !scales.empty()) &&
        (base_excitation.contains("scale") || base_excitation.contains("scale_to_pga")))
      throw SpecError(
          "base.excitation: no scale or scale_to_pga when the grid gives pga_g or "
          "scales");
    if (base_excitation.contains("record"))
      throw SpecError("base.excitation.record: the records come from the grid's \"records\"");
    records = plan_records(spec, fs::absolute(spec_path).parent_path(), out_dir);

    // one scaling "as given" when the grid has none
    struct Scaling {
      std::optional<double> pga_g, scale;
    };
    std::vector<Scaling> scalings;
    for (double p : pgas) scalings.push_back({p, std::nullopt});
    for (double s : scales) scalings.push_back({std::nullopt, s});
    if (scalings.empty()) scalings.push_back({});
    const std::size_t count =
        records.size() * scalings.size() * lengths.size() * fills.size() * freeboards.size();
    if (count > kMaxTasks)
      throw SpecError("the grid has " + std::to_string(count) + " tasks, more than " +
                      std::to_string(kMaxTasks));

    // records x scalings x lengths x fills x freeboards, the last varying fastest
    for (const PlannedRecord& rec : records)
      for (const Scaling& sc : scalings)
        for (double length : lengths)
          for (double fill : fills)
            for (double freeboard : freeboards) {
              Task t;
              t.document = base;
              // a campaign screens many tanks: unless the base names a model, each task gets
              // the automatic choice (linear, potential flow, SPH: docs/physics.md, "Choosing
              // the model"), which runs SPH only for the tanks that need it
              if (!t.document.contains("model")) t.document["model"] = "auto";
              json& tank = t.document["tank"];
              if (!tank.is_object()) tank = json::object();
              tank["length"] = length;
              tank["fill_height"] = fill;
              tank["height"] = fill + freeboard;
              json& ex = t.document["excitation"];
              if (!ex.is_object()) ex = json::object();
              if (sc.pga_g) ex["scale_to_pga"] = *sc.pga_g;
              if (sc.scale) ex["scale"] = *sc.scale;
              t.validate = t.document;
              ex["record"] = rec.document_form;
              t.validate["excitation"]["record"] = rec.validate_form;
              const double breadth = tank.value("breadth", 1.0);
              t.row = {{"record", rec.name},
                       {"pga_g", sc.pga_g ? json(*sc.pga_g) : json(nullptr)},
                       {"scale", sc.scale ? json(*sc.scale) : json(nullptr)},
                       {"tank_length", length},
                       {"fill_height", fill},
                       {"freeboard", freeboard},
                       {"tank_height", fill + freeboard},
                       {"breadth", breadth}};
              tasks.push_back(std::move(t));
            }
  } catch (const SpecError& e) {
    std::fprintf(stderr, "slosh: %s: %s\n", spec_path.c_str(), e.what());
    return kExitInvalid;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh: %s: %s\n", spec_path.c_str(), e.what());
    return kExitInvalid;
  }

  // every document is checked before anything is written
  const int width = task_width(tasks.size());
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    try {
      const api::JobSpec job = api::parse_job(tasks[k].validate);
      tasks[k].row["model"] = api::to_string(job.model);
    } catch (const api::ValidationError& e) {
      std::fprintf(stderr, "slosh: task %s (%s): invalid job: %s\n", task_name(k, width).c_str(),
                   tasks[k].row.dump().c_str(), e.what());
      return kExitInvalid;
    }
  }

  json plan_doc = {{"version", 1},
                   {"spec", spec},
                   {"spec_path", fs::absolute(spec_path).string()},
                   {"width", width},
                   {"tasks", json::array()}};
  try {
    for (const char* sub : {"jobs", "results", "logs", "records"})
      fs::create_directories(out_dir / sub);
    for (const PlannedRecord& rec : records)
      if (!rec.source.empty()) write_file(rec.copy, read_file(rec.source));
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      const std::string name = task_name(k, width);
      write_file(out_dir / "jobs" / (name + ".json"), tasks[k].document.dump(2) + "\n");
      json row = tasks[k].row;
      row["task"] = name;
      row["job"] = "jobs/" + name + ".json";
      plan_doc["tasks"].push_back(row);
    }
    write_file(out_dir / "plan.json", plan_doc.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh: %s\n", e.what());
    return kExitIo;
  }
  std::printf("slosh: planned %zu tasks in %s\n", tasks.size(), out_dir.c_str());
  return kExitOk;
}

// ---- the plan as read back

struct Plan {
  fs::path dir;
  int width = 4;
  json tasks;  // the rows of plan.json
};

Plan read_plan(const std::string& dir) {
  Plan p;
  p.dir = fs::absolute(dir);
  json doc;
  try {
    doc = read_json(p.dir / "plan.json");
  } catch (const std::exception& e) {
    throw std::invalid_argument(p.dir.string() +
                     " holds no readable plan.json (slosh campaign plan "
                     "writes it): " +
                     e.what());
  }
  p.width = doc.value("width", 4);
  p.tasks = doc.at("tasks");
  return p;
}

fs::path result_path(const Plan& p, const std::string& task, const std::string& ext) {
  return p.dir / "results" / (task + ext);
}

// the task names to run: all, or those without a result document
std::vector<std::string> selected_tasks(const Plan& p, bool missing_only) {
  std::vector<std::string> out;
  for (const json& row : p.tasks) {
    const std::string task = row.at("task").get<std::string>();
    if (missing_only && fs::exists(result_path(p, task, ".json"))) continue;
    out.push_back(task);
  }
  return out;
}

// `slosh run` for one task; the batch script runs the same command line
std::vector<std::string> task_command(const std::string& slosh, const Plan& p,
                                      const std::string& task) {
  return {slosh,
          "run",
          (p.dir / "jobs" / (task + ".json")).string(),
          "-o",
          result_path(p, task, ".h5").string(),
          "--json",
          result_path(p, task, ".json").string(),
          "--csv",
          result_path(p, task, ".csv").string()};
}

// stale results of a task that is about to run again
void clear_results(const Plan& p, const std::string& task) {
  std::error_code ec;
  for (const char* ext : {".json", ".csv", ".h5", ".xmf", ".exit"})
    fs::remove(result_path(p, task, ext), ec);
}

// ---- collect

int collect(const Plan& p) {
  // probe names in the order they first appear
  std::vector<std::string> probes;
  std::vector<json> rows;
  std::vector<std::string> missing, failed, diverged;
  int pass = 0, fail = 0;
  for (const json& planned : p.tasks) {
    const std::string task = planned.at("task").get<std::string>();
    json row = planned;
    row["status"] = "missing";
    row["peaks"] = json::object();
    row["peak"] = nullptr;
    row["peak_probe"] = nullptr;
    row["base_shear_max_per_m"] = nullptr;
    row["base_shear_max"] = nullptr;
    row["freeboard_verdict"] = "n/a";
    row["margin"] = nullptr;
    row["wall_seconds"] = nullptr;
    row["reason"] = nullptr;
    row["members"] = nullptr;
    row["quality"] = nullptr;  // "ok" or "suspect" (SPH), with the checks that failed
    row["quality_failed"] = nullptr;
    row["ensemble_peaks"] = json::object();  // probe: {"mean", "sd"} of the members' maxima
    row["base_shear_max_mean_per_m"] = nullptr;
    row["moment_ebp_max_abs_per_m"] = nullptr;  // N m/m, docs/loads.md
    row["moment_ibp_max_abs_per_m"] = nullptr;
    row["roof_force_max_per_m"] = nullptr;      // N/m
    row["base_shear_max_sd_per_m"] = nullptr;
    const fs::path result_file = result_path(p, task, ".json");
    const fs::path exit_file = result_path(p, task, ".exit");
    if (fs::exists(result_file)) {
      try {
        const json r = read_json(result_file);
        row["status"] = r.at("status");
        row["model"] = r.at("model");
        if (!r["reason"].is_null()) row["reason"] = r["reason"];
        double peak = -1e300;
        std::string peak_probe;
        // probes in the job's order (JSON objects do not keep it)
        std::vector<std::string> names;
        const json& effective = r.value("effective", json::object());
        if (effective.contains("output") && effective["output"].contains("probes"))
          for (const json& probe : effective["output"]["probes"])
            names.push_back(probe.at("name").get<std::string>());
        else
          for (const auto& [name, pk] : r.at("peaks").at("probes").items()) names.push_back(name);
        for (const std::string& name : names) {
          const json& pk = r.at("peaks").at("probes").at(name);
          if (std::find(probes.begin(), probes.end(), name) == probes.end()) probes.push_back(name);
          const double v = pk.at("max").is_number() ? pk["max"].get<double>() : NAN;
          row["peaks"][name] = pk["max"];
          if (v > peak) {
            peak = v;
            peak_probe = name;
          }
        }
        const json& force = r.at("peaks").at("force").at("max_abs");
        row["base_shear_max_per_m"] = force;
        if (force.is_number())
          row["base_shear_max"] = force.get<double>() * row["breadth"].get<double>();
        // the design loads (absent from results written before they existed)
        const json& pk = r.at("peaks");
        if (pk.contains("moment")) {
          row["moment_ebp_max_abs_per_m"] = pk["moment"].at("ebp").at("max_abs");
          row["moment_ibp_max_abs_per_m"] = pk["moment"].at("ibp").at("max_abs");
        }
        if (pk.contains("roof_force")) row["roof_force_max_per_m"] = pk["roof_force"].at("max");
        row["wall_seconds"] = r.at("diagnostics").at("wall_seconds");
        if (r.contains("quality") && r["quality"].is_object()) {
          row["quality"] = r["quality"].at("verdict");
          std::string failed;
          for (const json& c : r["quality"].at("checks"))
            if (!c.at("ok").get<bool>()) failed += (failed.empty() ? "" : " ") + c.at("name").get<std::string>();
          row["quality_failed"] = failed;
        }
        // an ensemble: the mean and sd of the members' peaks beside member 0's
        if (r.contains("ensemble") && r["ensemble"].is_object()) {
          const json& e = r["ensemble"];
          row["members"] = e.at("members");
          for (const std::string& name : names) {
            const json& st = e.at("peaks").at("probes").at(name).at("max");
            row["ensemble_peaks"][name] = {{"mean", st.at("mean")}, {"sd", st.at("sd")}};
          }
          const json& st = e.at("peaks").at("force").at("max_abs");
          row["base_shear_max_mean_per_m"] = st.at("mean");
          row["base_shear_max_sd_per_m"] = st.at("sd");
        }
        const double freeboard = row["freeboard"].get<double>();
        if (!peak_probe.empty()) {
          row["peak"] = peak;
          row["peak_probe"] = peak_probe;
          row["margin"] = freeboard - peak;
          if (peak >= freeboard - kRoofTolerance)
            row["freeboard_verdict"] = "fail";
          else if (row["status"] == "succeeded")
            row["freeboard_verdict"] = "pass";
        }
      } catch (const std::exception& e) {
        row["status"] = "failed";
        row["reason"] = std::string("unreadable result: ") + e.what();
      }
    } else if (fs::exists(exit_file)) {
      row["status"] = "failed";
      std::string why = "slosh run exited with status " + read_file(exit_file);
      while (!why.empty() && std::isspace(static_cast<unsigned char>(why.back()))) why.pop_back();
      // the last line of the task's log says why
      try {
        std::string log = read_file(p.dir / "logs" / (task + ".log"));
        while (!log.empty() && log.back() == '\n') log.pop_back();
        const std::size_t nl = log.rfind('\n');
        if (!log.empty()) why += ": " + log.substr(nl == std::string::npos ? 0 : nl + 1);
      } catch (const std::exception&) {
      }
      row["reason"] = why;
    }
    const std::string status = row["status"].get<std::string>();
    if (status == "missing")
      missing.push_back(task);
    else if (status == "failed")
      failed.push_back(task + ": " + row["reason"].get<std::string>());
    else if (status == "diverged")
      diverged.push_back(task + ": " + row["reason"].get<std::string>());
    if (row["freeboard_verdict"] == "pass") ++pass;
    if (row["freeboard_verdict"] == "fail") ++fail;
    rows.push_back(std::move(row));
  }

  // the CSV: one column per probe
  const auto cell = [](const json& v) -> std::string {
    if (v.is_null()) return "";
    if (v.is_string()) {
      const std::string s = v.get<std::string>();
      if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
      std::string q = "\"";
      for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
      return q + "\"";
    }
    if (v.is_number_integer()) return v.dump();
    return v.is_number() ? number(v.get<double>()) : v.dump();
  };
  std::string csv =
      "task,record,pga_g,scale,tank_length_m,fill_height_m,freeboard_m,"
      "tank_height_m,breadth_m,model,status";
  for (const std::string& name : probes) csv += ",peak_" + name + "_m";
  csv +=
      ",peak_m,peak_probe,base_shear_max_N_per_m,base_shear_max_N,moment_ebp_max_abs_N_m_per_m,"
      "moment_ibp_max_abs_N_m_per_m,roof_force_max_N_per_m,freeboard,margin_m,wall_seconds,members";
  for (const std::string& name : probes) csv += ",peak_" + name + "_mean_m,peak_" + name + "_sd_m";
  csv += ",base_shear_max_mean_N_per_m,base_shear_max_sd_N_per_m,quality,quality_failed,reason\n";
  for (const json& r : rows) {
    std::string line = cell(r["task"]);
    for (const char* key : {"record", "pga_g", "scale", "tank_length", "fill_height", "freeboard",
                            "tank_height", "breadth", "model", "status"}) {
      line += ',';
      line += cell(r.value(key, json(nullptr)));
    }
    for (const std::string& name : probes) {
      line += ',';
      line += cell(r["peaks"].value(name, json(nullptr)));
    }
    for (const char* key : {"peak", "peak_probe", "base_shear_max_per_m", "base_shear_max",
                            "moment_ebp_max_abs_per_m", "moment_ibp_max_abs_per_m",
                            "roof_force_max_per_m", "freeboard_verdict", "margin", "wall_seconds",
                            "members"}) {
      line += ',';
      line += cell(r[key]);
    }
    for (const std::string& name : probes) {
      const json st = r["ensemble_peaks"].value(name, json::object());
      line += ',' + cell(st.value("mean", json(nullptr))) + ',' + cell(st.value("sd", json(nullptr)));
    }
    for (const char* key : {"base_shear_max_mean_per_m", "base_shear_max_sd_per_m", "quality",
                            "quality_failed", "reason"}) {
      line += ',';
      line += cell(r[key]);
    }
    csv += line + "\n";
  }
  const json summary = {
      {"tasks", rows.size()},
      {"succeeded", rows.size() - missing.size() - failed.size() - diverged.size()},
      {"diverged", diverged.size()},
      {"failed", failed.size()},
      {"missing", missing.size()},
      {"freeboard_pass", pass},
      {"freeboard_fail", fail}};
  const json table = {{"summary", summary}, {"probes", probes}, {"tasks", rows},
                      {"missing", missing}, {"failed", failed}, {"diverged", diverged}};
  try {
    write_file(p.dir / "campaign.csv", csv);
    write_file(p.dir / "campaign.json", table.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh: %s\n", e.what());
    return kExitIo;
  }
  std::printf(
      "slosh: %zu tasks: %s succeeded, %zu diverged, %zu failed, %zu missing; freeboard "
      "%d pass, %d fail; table in %s\n",
      rows.size(), summary["succeeded"].dump().c_str(), diverged.size(), failed.size(),
      missing.size(), pass, fail, (p.dir / "campaign.csv").c_str());
  if (!missing.empty()) {
    std::string list;
    for (const std::string& t : missing) list += " " + t;
    std::fprintf(stderr, "slosh: missing (no result yet):%s\n", list.c_str());
  }
  for (const std::string& t : failed) std::fprintf(stderr, "slosh: failed %s\n", t.c_str());
  for (const std::string& t : diverged) std::fprintf(stderr, "slosh: diverged %s\n", t.c_str());
  return missing.empty() && failed.empty() && diverged.empty() ? kExitOk : kExitIncomplete;
}

// ---- run locally

int run_local(const Plan& p, int jobs, bool missing_only, const std::string& slosh) {
  const std::vector<std::string> todo = selected_tasks(p, missing_only);
  std::map<pid_t, std::string> running;
  std::size_t next = 0, done = 0;
  bool spawn_failed = false;
  while (next < todo.size() || !running.empty()) {
    while (!spawn_failed && next < todo.size() && int(running.size()) < jobs) {
      const std::string& task = todo[next++];
      clear_results(p, task);
      const fs::path log = p.dir / "logs" / (task + ".log");
      std::error_code ec;
      fs::remove(log, ec);
      const pid_t pid = spawn_logged(task_command(slosh, p, task), log.string());
      if (pid < 0) {
        std::fprintf(stderr, "slosh: cannot run %s: %s\n", slosh.c_str(), std::strerror(errno));
        spawn_failed = true;
        break;
      }
      running.emplace(pid, task);
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::string task = it->second;
    running.erase(it);
    const int code = exit_status(status);
    try {
      write_file(result_path(p, task, ".exit"), std::to_string(code) + "\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "slosh: %s\n", e.what());
    }
    ++done;
    std::fprintf(stderr, "slosh: task %s %s (%zu/%zu)\n", task.c_str(),
                 code == 0   ? "succeeded"
                 : code == 3 ? "diverged or out of range"
                             : "failed",
                 done, todo.size());
  }
  if (spawn_failed) return kExitIo;
  return collect(p);
}

// ---- Slurm

struct SlurmOptions {
  std::string partition, time, account, setup_file, slosh;
  std::vector<std::string> extra;
  int cpus_per_task = 1;
  int max_running = 0;
  bool missing_only = false, dry_run = false, wait = false;
  double poll = 2.0;  // s between squeue calls with --wait
};

// the --array list: ranges of consecutive indices
std::string array_spec(const std::vector<std::string>& tasks) {
  std::vector<long> idx;
  for (const std::string& t : tasks) idx.push_back(std::stol(t));
  std::string out;
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j + 1 < idx.size() && idx[j + 1] == idx[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(idx[i]);
    if (j > i) {
      out += '-';
      out += std::to_string(idx[j]);
    }
    i = j + 1;
  }
  return out;
}

std::string batch_script(const Plan& p, const SlurmOptions& o, const std::string& array,
                         const std::string& setup) {
  const std::string dir = p.dir.string();
  const std::string w = std::to_string(p.width);
  std::string s =
      "#!/bin/bash\n"
      "# A slosh campaign as one Slurm job array (written by slosh campaign slurm):\n"
      "# task N runs `slosh run` on jobs/N.json into results/, its stderr in logs/.\n";
  s += "#SBATCH --job-name=slosh-campaign\n";
  s += "#SBATCH --array=" + array + (o.max_running > 0 ? "%" + std::to_string(o.max_running) : "") +
       "\n";
  s += "#SBATCH --output=" + dir + "/logs/%" + w + "a.log\n";
  s += "#SBATCH --chdir=" + dir + "\n";
  s += "#SBATCH --ntasks=1\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.account.empty()) s += "#SBATCH --account=" + o.account + "\n";
  if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
  for (const std::string& e : o.extra) s += "#SBATCH " + e + "\n";
  s += "set -u\n";
  if (!setup.empty()) {
    s += "# --setup\n" + setup;
    if (setup.back() != '\n') s += "\n";
  }
  s += "dir=" + shell_quote(dir) + "\n";
  s += "task=$(printf '%0" + w + "d' \"$SLURM_ARRAY_TASK_ID\")\n";
  s += "rm -f \"$dir/results/$task\".{json,csv,h5,xmf,exit}\n";
  s += shell_quote(o.slosh) +
       " run \"$dir/jobs/$task.json\" -o \"$dir/results/$task.h5\" \\\n"
       "    --json \"$dir/results/$task.json\" --csv \"$dir/results/$task.csv\"" +
       // the task's cores: an ensemble's members at once, or the pair loop's second thread
       (o.cpus_per_task > 1 ? " --threads " + std::to_string(std::min(o.cpus_per_task, 64)) : "") +
       "\n";
  s += "status=$?\n"
       "echo \"$status\" > \"$dir/results/$task.exit.tmp\" && "
       "mv \"$dir/results/$task.exit.tmp\" \"$dir/results/$task.exit\"\n"
       "exit \"$status\"\n";
  return s;
}

int slurm(const Plan& p, SlurmOptions o) {
  if (o.slosh.empty()) o.slosh = self_path();
  const std::vector<std::string> tasks = selected_tasks(p, o.missing_only);
  if (tasks.empty()) {
    std::printf("slosh: every task has a result; nothing to submit\n");
    return collect(p);
  }
  std::string setup;
  if (!o.setup_file.empty()) {
    try {
      setup = read_file(o.setup_file);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "slosh: --setup: %s\n", e.what());
      return kExitUsage;
    }
  }
  const fs::path script = p.dir / "campaign.sbatch";
  try {
    write_file(script, batch_script(p, o, array_spec(tasks), setup));
    fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh: %s\n", e.what());
    return kExitIo;
  }
  if (o.dry_run) {
    std::printf("slosh: wrote %s (%zu tasks); submit it with: sbatch %s\n", script.c_str(),
                tasks.size(), script.c_str());
    return kExitOk;
  }
  for (const std::string& t : tasks) clear_results(p, t);
  const CommandResult r = run_command({"sbatch", "--parsable", script.string()});
  std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    std::fprintf(stderr, "slosh: sbatch failed (status %d): %s%s\n", r.status, r.err.c_str(),
                 r.out.c_str());
    return kExitIo;
  }
  try {
    write_file(p.dir / "slurm_job_id", id + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh: %s\n", e.what());
  }
  std::printf("slosh: submitted %zu tasks as Slurm job array %s (%s)\n", tasks.size(), id.c_str(),
              script.c_str());
  std::fflush(stdout);
  if (!o.wait) return kExitOk;

  // squeue lists the array while any of its tasks is pending, running or completing
  for (;;) {
    const CommandResult q = run_command({"squeue", "-h", "-j", id, "-o", "%i %T"});
    if (q.status == 0 && q.out.find_first_not_of(" \n") == std::string::npos) break;
    if (q.status != 0 && q.err.find("Invalid job id") != std::string::npos) break;
    if (q.status != 0)
      std::fprintf(stderr, "slosh: squeue failed (status %d): %s", q.status, q.err.c_str());
    std::this_thread::sleep_for(std::chrono::duration<double>(o.poll));
  }
  std::printf("slosh: Slurm job array %s has left the queue\n", id.c_str());
  return collect(p);
}

// ---- the command line

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> values;
  std::set<std::string> flags;
};

Args parse(int argc, char** argv, const std::set<std::string>& with_value,
           const std::set<std::string>& without_value) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      usage(stdout);
      std::exit(kExitOk);
    }
    if (arg.size() > 1 && arg[0] == '-') {
      std::string value;
      bool inline_value = false;
      const std::size_t eq = arg.find('=');
      if (arg.rfind("--", 0) == 0 && eq != std::string::npos) {
        value = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
        inline_value = true;
      }
      if (with_value.count(arg)) {
        if (!inline_value) {
          if (i + 1 >= argc) throw UsageError(arg + " needs a value");
          value = argv[++i];
        }
        a.values[arg].push_back(value);
      } else if (without_value.count(arg) && !inline_value) {
        a.flags.insert(arg);
      } else {
        throw UsageError("unknown option " + arg);
      }
    } else {
      a.positional.push_back(arg);
    }
  }
  return a;
}

std::string last(const Args& a, const std::string& key, const std::string& fallback = "") {
  const auto it = a.values.find(key);
  return it == a.values.end() ? fallback : it->second.back();
}

int integer(const Args& a, const std::string& key, int fallback, int lo, int hi) {
  const std::string text = last(a, key);
  if (text.empty()) return fallback;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (*end != '\0' || v < lo || v > hi)
    throw UsageError(key + " must be an integer from " + std::to_string(lo) + " to " +
                     std::to_string(hi) + ", got '" + text + "'");
  return int(v);
}

std::string one_dir(const Args& a, const char* command) {
  if (a.positional.size() != 1)
    throw UsageError(std::string("campaign ") + command + " takes one campaign directory");
  return a.positional[0];
}

}  // namespace

int campaign_main(int argc, char** argv) {
  if (argc < 1) {
    usage(stderr);
    return kExitUsage;
  }
  const std::string command = argv[0];
  try {
    if (command == "-h" || command == "--help") {
      usage(stdout);
      return kExitOk;
    }
    if (command == "plan") {
      const Args a = parse(argc, argv, {"-o", "--out"}, {});
      const std::string out = last(a, "-o", last(a, "--out"));
      if (a.positional.size() != 1 || out.empty())
        throw UsageError("campaign plan takes one SPEC.json and -o DIR");
      return plan(a.positional[0], out);
    }
    if (command == "collect") {
      const Args a = parse(argc, argv, {}, {});
      return collect(read_plan(one_dir(a, "collect")));
    }
    if (command == "run") {
      const Args a = parse(argc, argv, {"-j", "--jobs", "--slosh"}, {"--missing"});
      const int jobs = integer(a, "-j", integer(a, "--jobs", 1, 1, 1024), 1, 1024);
      const Plan p = read_plan(one_dir(a, "run"));
      return run_local(p, jobs, a.flags.count("--missing") > 0, last(a, "--slosh", self_path()));
    }
    if (command == "slurm") {
      const Args a = parse(argc, argv,
                           {"--partition", "--time", "--cpus-per-task", "--account", "--setup",
                            "--sbatch-option", "--max-running", "--slosh", "--poll"},
                           {"--missing", "--dry-run", "--wait"});
      SlurmOptions o;
      o.partition = last(a, "--partition");
      o.time = last(a, "--time");
      o.account = last(a, "--account");
      o.setup_file = last(a, "--setup");
      o.slosh = last(a, "--slosh");
      o.cpus_per_task = integer(a, "--cpus-per-task", 1, 1, 1024);
      o.max_running = integer(a, "--max-running", 0, 1, 1000000);
      if (a.values.count("--sbatch-option")) o.extra = a.values.at("--sbatch-option");
      for (const std::string& e : o.extra)
        if (e.rfind("-", 0) != 0 || e.find('\n') != std::string::npos)
          throw UsageError("--sbatch-option must be one sbatch option, e.g. --qos=short, got '" +
                           e + "'");
      for (const std::string* v : {&o.partition, &o.time, &o.account})
        if (v->find_first_of(" \n") != std::string::npos)
          throw UsageError("Slurm option values must not hold spaces, got '" + *v + "'");
      o.missing_only = a.flags.count("--missing") > 0;
      o.dry_run = a.flags.count("--dry-run") > 0;
      o.wait = a.flags.count("--wait") > 0;
      const std::string poll = last(a, "--poll");
      if (!poll.empty()) {
        char* end = nullptr;
        o.poll = std::strtod(poll.c_str(), &end);
        if (*end != '\0' || !(o.poll > 0.0) || o.poll > 3600.0)
          throw UsageError("--poll must be seconds between 0 and 3600, got '" + poll + "'");
      }
      return slurm(read_plan(one_dir(a, "slurm")), o);
    }
    throw UsageError("unknown campaign command '" + command + "'");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "slosh: %s\n", e.what());
    usage(stderr);
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "slosh: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh: %s\n", e.what());
    return kExitIo;
  }
}

}  // namespace slosh::cli
