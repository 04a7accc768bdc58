// Result writer tests: the JSON document (keys, values, thinning, non-finite numbers), the CSV
// time series, atomic replacement, the HDF5 + XDMF pair read back with the HDF5 C API, and
// write failures (a full disk, injected or /dev/full): the cause reported, nothing left behind.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/result.hpp"
#include "slosh/io/result_writer.hpp"

namespace slosh::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// 2 probes, 5 output times, 1 snapshot of 3 particles; peaks set by hand so that a thinned
// document which recomputed them would differ.
core::RunResult make_result() {
  core::RunResult r;
  r.model = "sph";
  r.status = core::RunStatus::kSucceeded;
  r.end_time = 0.4;
  r.time = {0.0, 0.1, 0.2, 0.3, 0.4};
  core::ProbeSeries left;
  left.probe = {"left", 0.05};
  left.elevation = {0.0, 0.01, 0.02, -0.01, 0.005};
  left.peak = {0.02, 0.2, -0.01, 0.3};
  core::ProbeSeries right;
  right.probe = {"right", 0.95};
  right.elevation = {0.0, -0.01, -0.02, 0.01, -0.005};
  right.peak = {0.01, 0.3, -0.02, 0.2};
  r.probes = {left, right};
  r.force = {0.0, 1.5, -3.0, 2.0, 0.5};
  r.force_max_abs = 3.0;
  r.force_t_max = 0.2;
  core::Snapshot s;
  s.t = 0.2;
  s.position = {{0.1, 0.2}, {0.3, 0.4}, {0.5, 0.6}};
  s.velocity = {{1.0, -1.0}, {2.0, -2.0}, {3.0, -3.0}};
  s.density = {1000.0, 1001.0, 999.5};
  s.pressure = {10.0, 20.0, -5.0};
  s.surface = {{0.0, 0.5}, {1.0, 0.52}};
  r.snapshots = {s};
  r.diagnostics.steps = 1234;
  r.diagnostics.wall_seconds = 0.75;
  r.diagnostics.max_density_deviation = 0.012;
  r.diagnostics.max_speed = 4.5;
  r.diagnostics.bounce_events = 7;
  r.diagnostics.bounced_particles = 3;
  r.diagnostics.mass_initial = 500.0;
  r.diagnostics.mass_final = 499.9;
  r.diagnostics.kinetic_energy = {0.0, 0.1, 0.4, 0.3, 0.2};
  r.diagnostics.potential_energy = {0.0, 0.2, 0.3, 0.5, 0.4};
  r.diagnostics.elastic_energy = {0.0, 0.01, 0.02, 0.01, 0.0};
  r.diagnostics.ground_work = {0.0, 0.4, 0.8, 0.9, 1.0};
  r.diagnostics.bounced_repeatedly = 2;
  r.diagnostics.bounce_force_max_abs = 1.5;
  core::PressureSeries gauge;
  gauge.probe = {"wall_a", core::Wall::kLeft, 0.02};
  gauge.pressure = {100.0, 110.0, 120.0, 90.0, 95.0};
  gauge.max = 120.0;
  gauge.t_max = 0.2;
  r.pressure_probes = {gauge};
  r.loads.moment_ebp = {0.0, 0.5, -1.0, 0.25, 0.125};
  r.loads.moment_ibp = {0.0, 1.5, -2.0, 0.75, 0.375};
  r.loads.roof_force = {0.0, 0.0, 0.0, 4.0, 0.0};
  r.loads.moment_ebp_max_abs = 1.0;
  r.loads.moment_ebp_t_max = 0.2;
  r.loads.moment_ibp_max_abs = 2.0;
  r.loads.moment_ibp_t_max = 0.2;
  r.loads.roof_force_max = 4.0;
  r.loads.roof_force_t_max = 0.3;
  r.loads.filter = "a test filter";
  return r;
}

// make_result() as member 0 of a 3-member ensemble, member 2 diverged.
core::RunResult make_ensemble_result() {
  core::RunResult r = make_result();
  core::EnsembleResult e;
  e.members = 3;
  e.seed = 42;
  e.succeeded = 2;
  e.probe_max = {{0.025, 0.005, 0.02, 0.03, 0.029}, {0.012, 0.002, 0.01, 0.014, 0.0137}};
  e.probe_min = {{-0.015, 0.005, -0.02, -0.01, -0.0108}, {-0.021, 0.001, -0.022, -0.02, -0.0202}};
  e.force_max_abs = {3.5, 0.5, 3.0, 4.0, 3.9};
  e.moment_ebp_max_abs = {1.5, 0.25, 1.25, 1.75, 1.7};
  e.moment_ibp_max_abs = {2.5, 0.5, 2.0, 3.0, 2.9};
  for (int k = 0; k < 3; ++k) {
    core::EnsembleMember m;
    m.member = k;
    m.status = k == 2 ? core::RunStatus::kDiverged : core::RunStatus::kSucceeded;
    m.reason = k == 2 ? "density deviation 0.2 at t = 0.3 s" : "";
    m.end_time = k == 2 ? 0.3 : 0.4;
    m.probes = {{0.02 + 0.01 * k, 0.2, -0.01 - 0.005 * k, 0.3}, {0.01 + 0.004 * k, 0.3, -0.02, 0.2}};
    m.force_max_abs = 3.0 + k;
    m.force_t_max = 0.1 * (k + 1);
    m.moment_ebp_max_abs = 1.25 + 0.25 * k;
    m.moment_ibp_max_abs = 2.0 + 0.5 * k;
    m.elevation = {{0.0, 0.01 * k, 0.02}, {0.0, -0.01, -0.02 * k}};
    m.force = {0.0, 1.5 * k, -3.0};
    e.member.push_back(m);
  }
  e.elevation_low = {{0.0, 0.0, 0.01, -0.02, 0.0}, {0.0, -0.02, -0.03, 0.0, -0.01}};
  e.elevation_high = {{0.0, 0.02, 0.03, 0.0, 0.01}, {0.0, 0.0, -0.01, 0.02, 0.0}};
  e.force_low = {0.0, 1.0, -3.5, 1.0, 0.0};
  e.force_high = {0.0, 2.0, -2.5, 3.0, 1.0};
  r.ensemble = e;
  return r;
}

json make_effective() {
  return json{{"tank", {{"length", 1.0}, {"fill", 0.5}}},
              {"particles", 1200},
              {"kernel", "wendland"},
              {"xsph", true},
              {"snapshot_times", {0.2, 0.4}},
              {"probes", json::array({{{"name", "left"}, {"x", 0.05}}})},
              {"note", nullptr}};
}

core::Accelerogram make_record() {
  return core::Accelerogram::uniform(0.01, {0.0, 0.5, -0.5, 0.25}, 0.0, "test record");
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "slosh_result_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(path_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  fs::path path_;
};

// ---------------------------------------------------------------------------------------------
// JSON

TEST(ResultJson, HasEveryKeyAndTheValuesRoundTrip) {
  const core::RunResult r = make_result();
  const json effective = make_effective();
  const json doc = json::parse(result_to_json(r, effective).dump());

  for (const char* key : {"status", "model", "reason", "end_time", "effective", "time", "probes",
                          "force", "peaks", "snapshots", "diagnostics"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  EXPECT_EQ(doc["status"], "succeeded");
  EXPECT_EQ(doc["model"], "sph");
  EXPECT_TRUE(doc["reason"].is_null());
  EXPECT_DOUBLE_EQ(doc["end_time"].get<double>(), 0.4);
  EXPECT_EQ(doc["effective"], effective);
  EXPECT_EQ(doc["time"].get<std::vector<double>>(), r.time);
  EXPECT_DOUBLE_EQ(doc["probes"]["left"]["x"].get<double>(), 0.05);
  EXPECT_EQ(doc["probes"]["left"]["elevation"].get<std::vector<double>>(), r.probes[0].elevation);
  EXPECT_EQ(doc["probes"]["right"]["elevation"].get<std::vector<double>>(), r.probes[1].elevation);
  EXPECT_EQ(doc["force"].get<std::vector<double>>(), r.force);

  const json& peaks = doc["peaks"];
  EXPECT_DOUBLE_EQ(peaks["probes"]["left"]["max"].get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(peaks["probes"]["left"]["t_max"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(peaks["probes"]["right"]["min"].get<double>(), -0.02);
  EXPECT_DOUBLE_EQ(peaks["probes"]["right"]["t_min"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(peaks["force"]["max_abs"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(peaks["force"]["t"].get<double>(), 0.2);

  // wall pressure and loads (docs/loads.md)
  EXPECT_EQ(doc["pressure_probes"]["wall_a"]["wall"], "left");
  EXPECT_DOUBLE_EQ(doc["pressure_probes"]["wall_a"]["at"].get<double>(), 0.02);
  EXPECT_EQ(doc["pressure_probes"]["wall_a"]["pressure"].get<std::vector<double>>(),
            r.pressure_probes[0].pressure);
  EXPECT_EQ(doc["moment"]["ebp"].get<std::vector<double>>(), r.loads.moment_ebp);
  EXPECT_EQ(doc["moment"]["ibp"].get<std::vector<double>>(), r.loads.moment_ibp);
  EXPECT_EQ(doc["roof_force"].get<std::vector<double>>(), r.loads.roof_force);
  EXPECT_EQ(doc["pressure_filter"], "a test filter");
  EXPECT_DOUBLE_EQ(peaks["pressure_probes"]["wall_a"]["max"].get<double>(), 120.0);
  EXPECT_DOUBLE_EQ(peaks["pressure_probes"]["wall_a"]["t"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(peaks["moment"]["ebp"]["max_abs"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(peaks["moment"]["ibp"]["max_abs"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(peaks["moment"]["ibp"]["t"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(peaks["roof_force"]["max"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(peaks["roof_force"]["t"].get<double>(), 0.3);

  ASSERT_EQ(doc["snapshots"].size(), 1u);
  const json& s = doc["snapshots"][0];
  EXPECT_DOUBLE_EQ(s["t"].get<double>(), 0.2);
  EXPECT_EQ(s["position"], json::parse("[[0.1,0.2],[0.3,0.4],[0.5,0.6]]"));
  EXPECT_EQ(s["velocity"], json::parse("[[1.0,-1.0],[2.0,-2.0],[3.0,-3.0]]"));
  EXPECT_EQ(s["density"].get<std::vector<double>>(), r.snapshots[0].density);
  EXPECT_EQ(s["pressure"].get<std::vector<double>>(), r.snapshots[0].pressure);
  EXPECT_EQ(s["surface"], json::parse("[[0.0,0.5],[1.0,0.52]]"));
  EXPECT_EQ(snapshot_to_json(r.snapshots[0]), s);

  const json& d = doc["diagnostics"];
  EXPECT_EQ(d["steps"].get<std::int64_t>(), 1234);
  EXPECT_DOUBLE_EQ(d["wall_seconds"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(d["max_density_deviation"].get<double>(), 0.012);
  EXPECT_DOUBLE_EQ(d["max_speed"].get<double>(), 4.5);
  EXPECT_EQ(d["bounce_events"].get<std::int64_t>(), 7);
  EXPECT_EQ(d["bounced_particles"].get<std::int64_t>(), 3);
  EXPECT_DOUBLE_EQ(d["mass_initial"].get<double>(), 500.0);
  EXPECT_DOUBLE_EQ(d["mass_final"].get<double>(), 499.9);
  EXPECT_EQ(d["kinetic_energy"].get<std::vector<double>>(), r.diagnostics.kinetic_energy);
  EXPECT_EQ(d["potential_energy"].get<std::vector<double>>(), r.diagnostics.potential_energy);
  EXPECT_EQ(d["elastic_energy"].get<std::vector<double>>(), r.diagnostics.elastic_energy);
  EXPECT_EQ(d["ground_work"].get<std::vector<double>>(), r.diagnostics.ground_work);
  EXPECT_EQ(d["bounced_repeatedly"].get<std::int64_t>(), 2);
  EXPECT_DOUBLE_EQ(d["bounce_force_max_abs"].get<double>(), 1.5);
}

TEST(ResultJson, FailedRunCarriesStatusAndReason) {
  core::RunResult r = make_result();
  r.status = core::RunStatus::kDiverged;
  r.reason = "density blow-up at t = 0.3 s";
  const json doc = result_to_json(r, json::object());
  EXPECT_EQ(doc["status"], "diverged");
  EXPECT_EQ(doc["reason"], "density blow-up at t = 0.3 s");
}

TEST(ResultJson, ThinsEverySeriesAlikeAndKeepsWholeRunPeaks) {
  const core::RunResult r = make_result();
  JsonOptions options;
  options.every = 2;
  options.t0 = 0.05;
  options.t1 = 0.4;
  const json doc = result_to_json(r, json::object(), options);

  // inside the window: samples 1..4; every second of those: 1 and 3
  EXPECT_EQ(doc["time"].get<std::vector<double>>(), (std::vector<double>{0.1, 0.3}));
  EXPECT_EQ(doc["probes"]["left"]["elevation"].get<std::vector<double>>(),
            (std::vector<double>{0.01, -0.01}));
  EXPECT_EQ(doc["probes"]["right"]["elevation"].get<std::vector<double>>(),
            (std::vector<double>{-0.01, 0.01}));
  EXPECT_EQ(doc["force"].get<std::vector<double>>(), (std::vector<double>{1.5, 2.0}));
  EXPECT_EQ(doc["diagnostics"]["kinetic_energy"].get<std::vector<double>>(),
            (std::vector<double>{0.1, 0.3}));
  // the peak at t = 0.2 is not among the kept samples but is still reported
  EXPECT_DOUBLE_EQ(doc["peaks"]["force"]["max_abs"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(doc["peaks"]["force"]["t"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(doc["peaks"]["probes"]["left"]["max"].get<double>(), 0.02);
  EXPECT_EQ(doc["snapshots"].size(), 1u);  // t = 0.2 lies in the window

  JsonOptions every_only;
  every_only.every = 2;
  EXPECT_EQ(result_to_json(r, json::object(), every_only)["time"].get<std::vector<double>>(),
            (std::vector<double>{0.0, 0.2, 0.4}));

  JsonOptions late;
  late.t0 = 0.25;
  const json late_doc = result_to_json(r, json::object(), late);
  EXPECT_EQ(late_doc["time"].get<std::vector<double>>(), (std::vector<double>{0.3, 0.4}));
  EXPECT_TRUE(late_doc["snapshots"].empty());  // t = 0.2 lies before the window
}

TEST(ResultJson, SnapshotsCanBeLeftOut) {
  JsonOptions options;
  options.snapshots = false;
  const json doc = result_to_json(make_result(), json::object(), options);
  ASSERT_TRUE(doc["snapshots"].is_array());
  EXPECT_TRUE(doc["snapshots"].empty());
}

TEST(ResultJson, NonFiniteNumbersBecomeNull) {
  core::RunResult r = make_result();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  r.probes[0].elevation[2] = nan;
  r.force[1] = inf;
  r.force[3] = -inf;
  r.snapshots[0].density[1] = nan;
  r.snapshots[0].position[0].x = inf;
  r.probes[0].peak.max = nan;
  r.diagnostics.max_speed = inf;
  r.diagnostics.kinetic_energy[4] = nan;

  const json built = result_to_json(r, json::object());
  const std::string text = built.dump();
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
  const json doc = json::parse(text);  // throws if the text is not JSON
  EXPECT_TRUE(doc["probes"]["left"]["elevation"][2].is_null());
  EXPECT_DOUBLE_EQ(doc["probes"]["left"]["elevation"][1].get<double>(), 0.01);
  EXPECT_TRUE(doc["force"][1].is_null());
  EXPECT_TRUE(doc["force"][3].is_null());
  EXPECT_TRUE(doc["snapshots"][0]["density"][1].is_null());
  EXPECT_TRUE(doc["snapshots"][0]["position"][0][0].is_null());
  EXPECT_TRUE(doc["peaks"]["probes"]["left"]["max"].is_null());
  EXPECT_TRUE(doc["diagnostics"]["max_speed"].is_null());
  EXPECT_TRUE(doc["diagnostics"]["kinetic_energy"][4].is_null());
  // null in memory too, not only in the text
  EXPECT_TRUE(built["force"][1].is_null());
}

TEST(ResultJson, WriteFileAtomicReplacesTheFileAndLeavesNoTemporary) {
  const TempDir dir;
  const fs::path path = dir.path() / "result.json";
  write_file_atomic(path.string(), "first");
  write_file_atomic(path.string(), "{\"second\": true}\n");
  EXPECT_EQ(read_text(path), "{\"second\": true}\n");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"result.json"}));
}

TEST(ResultJson, WriteFileAtomicNamesThePathOnFailure) {
  const TempDir dir;
  const std::string path = (dir.path() / "missing" / "result.json").string();
  try {
    write_file_atomic(path, "text");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_TRUE(dir.entries().empty());
}

// ---------------------------------------------------------------------------------------------
// CSV

TEST(ResultCsv, HeaderAndOneRowPerSample) {
  const core::RunResult r = make_result();
  const std::vector<std::string> lines = lines_of(result_to_csv(r));
  ASSERT_EQ(lines.size(), 1 + r.time.size());
  EXPECT_EQ(lines[0],
            "t,left,right,force,kinetic_energy,moment_ebp,moment_ibp,roof_force,pressure_wall_a");
  EXPECT_EQ(lines[2], "0.1,0.01,-0.01,1.5,0.1,0.5,1.5,0,110");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> fields = fields_of(lines[i]);
    ASSERT_EQ(fields.size(), 9u) << lines[i];
    EXPECT_EQ(std::strtod(fields[6].c_str(), nullptr), r.loads.moment_ibp[i - 1]);
    EXPECT_EQ(std::strtod(fields[8].c_str(), nullptr), r.pressure_probes[0].pressure[i - 1]);
    // shortest round-trip formatting: the text reads back to the very same double
    EXPECT_EQ(std::strtod(fields[0].c_str(), nullptr), r.time[i - 1]);
    EXPECT_EQ(std::strtod(fields[1].c_str(), nullptr), r.probes[0].elevation[i - 1]);
    EXPECT_EQ(std::strtod(fields[3].c_str(), nullptr), r.force[i - 1]);
    EXPECT_EQ(std::strtod(fields[4].c_str(), nullptr), r.diagnostics.kinetic_energy[i - 1]);
  }
}

TEST(ResultCsv, FullPrecisionAndMissingValues) {
  core::RunResult r = make_result();
  r.time[1] = 0.1 + 0.2;                   // 0.30000000000000004: needs 17 digits
  r.diagnostics.kinetic_energy.resize(3);  // cut short: the last rows have an empty field
  const std::vector<std::string> lines = lines_of(result_to_csv(r));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(std::strtod(fields_of(lines[2])[0].c_str(), nullptr), 0.1 + 0.2);
  EXPECT_EQ(fields_of(lines[5]).size(), 9u);
  EXPECT_EQ(fields_of(lines[5])[4], "");
}

TEST(ResultCsv, QuotesNamesPerRfc4180) {
  core::RunResult r = make_result();
  r.probes[0].probe.name = "a,b";
  r.probes[1].probe.name = "say \"hi\"";
  r.pressure_probes[0].probe.name = "c,d";
  EXPECT_EQ(lines_of(result_to_csv(r))[0],
            "t,\"a,b\",\"say \"\"hi\"\"\",force,kinetic_energy,moment_ebp,moment_ibp,roof_force,"
            "\"pressure_c,d\"");
}

TEST(ResultCsv, NoSamplesGivesTheHeaderOnly) {
  core::RunResult r;
  EXPECT_EQ(result_to_csv(r), "t,force,kinetic_energy,moment_ebp,moment_ibp,roof_force\n");
}

// ---------------------------------------------------------------------------------------------
// HDF5 + XDMF, read back with the C API

class H5 {
 public:
  H5(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  H5(const H5&) = delete;
  H5& operator=(const H5&) = delete;
  ~H5() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

struct Array {
  std::vector<hsize_t> dims;
  std::vector<double> values;
};

Array read_dataset(hid_t file, const std::string& name) {
  Array out;
  const H5 set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.ok()) throw std::runtime_error("no dataset " + name);
  const H5 space(H5Dget_space(set.get()), H5Sclose);
  out.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space.get())));
  H5Sget_simple_extent_dims(space.get(), out.dims.data(), nullptr);
  out.values.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())));
  if (!out.values.empty()) {
    H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data());
  }
  return out;
}

// A numeric attribute as doubles, whatever its stored number type.
std::vector<double> read_numbers(hid_t object, const std::string& name) {
  const H5 attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) throw std::runtime_error("no attribute " + name);
  const H5 space(H5Aget_space(attr.get()), H5Sclose);
  std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())));
  if (!values.empty()) H5Aread(attr.get(), H5T_NATIVE_DOUBLE, values.data());
  return values;
}

double read_number(hid_t object, const std::string& name) {
  const std::vector<double> values = read_numbers(object, name);
  if (values.size() != 1) throw std::runtime_error("not a scalar: " + name);
  return values[0];
}

H5T_class_t attribute_class(hid_t object, const std::string& name) {
  const H5 attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  const H5 type(H5Aget_type(attr.get()), H5Tclose);
  return H5Tget_class(type.get());
}

std::string read_string(hid_t object, const std::string& name) {
  const H5 attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) throw std::runtime_error("no attribute " + name);
  const H5 type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) <= 0) {
    throw std::runtime_error("not a variable-length string: " + name);
  }
  char* text = nullptr;
  H5Aread(attr.get(), type.get(), &text);
  std::string out = text != nullptr ? text : "";
  H5free_memory(text);
  return out;
}

class ResultHdf5 : public ::testing::Test {
 protected:
  void SetUp() override { write_hdf5(h5_path(), make_result(), make_effective(), make_record()); }
  std::string h5_path() const { return (dir_.path() / "run.h5").string(); }

  TempDir dir_;
};

TEST_F(ResultHdf5, SeriesRoundTrip) {
  const H5 file(H5Fopen(h5_path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok());
  const core::RunResult r = make_result();

  const Array time = read_dataset(file.get(), "/time");
  EXPECT_EQ(time.dims, (std::vector<hsize_t>{5}));
  EXPECT_EQ(time.values, r.time);

  const Array left = read_dataset(file.get(), "/probes/left");
  EXPECT_EQ(left.values, r.probes[0].elevation);
  const H5 left_set(H5Dopen2(file.get(), "/probes/left", H5P_DEFAULT), H5Dclose);
  EXPECT_DOUBLE_EQ(read_number(left_set.get(), "x"), 0.05);
  EXPECT_EQ(read_string(left_set.get(), "units"), "m");
  EXPECT_EQ(read_dataset(file.get(), "/probes/right").values, r.probes[1].elevation);

  EXPECT_EQ(read_dataset(file.get(), "/force").values, r.force);
  // wall pressure and loads (docs/loads.md)
  EXPECT_EQ(read_dataset(file.get(), "/pressure_probes/wall_a").values,
            r.pressure_probes[0].pressure);
  const H5 gauge(H5Dopen2(file.get(), "/pressure_probes/wall_a", H5P_DEFAULT), H5Dclose);
  EXPECT_EQ(read_string(gauge.get(), "wall"), "left");
  EXPECT_DOUBLE_EQ(read_number(gauge.get(), "at"), 0.02);
  EXPECT_EQ(read_string(gauge.get(), "units"), "Pa");
  EXPECT_EQ(read_dataset(file.get(), "/moment/ebp").values, r.loads.moment_ebp);
  EXPECT_EQ(read_dataset(file.get(), "/moment/ibp").values, r.loads.moment_ibp);
  EXPECT_EQ(read_dataset(file.get(), "/roof_force").values, r.loads.roof_force);
  {
    const H5 peaks(H5Gopen2(file.get(), "/peaks", H5P_DEFAULT), H5Gclose);
    EXPECT_DOUBLE_EQ(read_number(peaks.get(), "pressure_probes.wall_a.max"), 120.0);
    EXPECT_DOUBLE_EQ(read_number(peaks.get(), "moment.ibp.max_abs"), 2.0);
    EXPECT_DOUBLE_EQ(read_number(peaks.get(), "roof_force.t"), 0.3);
  }
  EXPECT_EQ(read_dataset(file.get(), "/diagnostics/kinetic_energy").values,
            r.diagnostics.kinetic_energy);
  EXPECT_EQ(read_dataset(file.get(), "/diagnostics/ground_work").values,
            r.diagnostics.ground_work);

  EXPECT_EQ(read_dataset(file.get(), "/record/time").values,
            (std::vector<double>{0.0, 0.01, 0.02, 0.03}));
  EXPECT_EQ(read_dataset(file.get(), "/record/accel").values,
            (std::vector<double>{0.0, 0.5, -0.5, 0.25}));
  const H5 accel(H5Dopen2(file.get(), "/record/accel", H5P_DEFAULT), H5Dclose);
  EXPECT_EQ(read_string(accel.get(), "units"), "m/s^2");
}

TEST_F(ResultHdf5, SnapshotShapesAndTime) {
  const H5 file(H5Fopen(h5_path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok());
  const Array position = read_dataset(file.get(), "/snapshots/0/position");
  EXPECT_EQ(position.dims, (std::vector<hsize_t>{3, 2}));
  EXPECT_EQ(position.values, (std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5, 0.6}));
  const Array velocity = read_dataset(file.get(), "/snapshots/0/velocity");
  EXPECT_EQ(velocity.dims, (std::vector<hsize_t>{3, 2}));
  EXPECT_EQ(velocity.values, (std::vector<double>{1.0, -1.0, 2.0, -2.0, 3.0, -3.0}));
  EXPECT_EQ(read_dataset(file.get(), "/snapshots/0/density").values,
            (std::vector<double>{1000.0, 1001.0, 999.5}));
  EXPECT_EQ(read_dataset(file.get(), "/snapshots/0/pressure").dims, (std::vector<hsize_t>{3}));
  EXPECT_EQ(read_dataset(file.get(), "/snapshots/0/surface").dims, (std::vector<hsize_t>{2, 2}));
  EXPECT_EQ(read_dataset(file.get(), "/snapshots/0/connectivity").values,
            (std::vector<double>{0, 1, 2}));
  const H5 group(H5Gopen2(file.get(), "/snapshots/0", H5P_DEFAULT), H5Gclose);
  ASSERT_TRUE(group.ok());
  EXPECT_DOUBLE_EQ(read_number(group.get(), "t"), 0.2);
}

TEST_F(ResultHdf5, ParametersPeaksDiagnosticsAndStatus) {
  const H5 file(H5Fopen(h5_path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok());
  EXPECT_EQ(read_string(file.get(), "status"), "succeeded");
  EXPECT_EQ(read_string(file.get(), "model"), "sph");
  EXPECT_EQ(read_string(file.get(), "reason"), "");
  EXPECT_EQ(json::parse(read_string(file.get(), "effective_json")), make_effective());

  const H5 parameters(H5Gopen2(file.get(), "/parameters", H5P_DEFAULT), H5Gclose);
  ASSERT_TRUE(parameters.ok());
  const hid_t p = parameters.get();
  EXPECT_DOUBLE_EQ(read_number(p, "tank.length"), 1.0);
  EXPECT_EQ(attribute_class(p, "tank.length"), H5T_FLOAT);
  EXPECT_DOUBLE_EQ(read_number(p, "tank.fill"), 0.5);
  EXPECT_EQ(read_number(p, "particles"), 1200.0);
  EXPECT_EQ(attribute_class(p, "particles"), H5T_INTEGER);
  EXPECT_EQ(read_string(p, "kernel"), "wendland");
  EXPECT_EQ(read_number(p, "xsph"), 1.0);
  EXPECT_EQ(read_numbers(p, "snapshot_times"), (std::vector<double>{0.2, 0.4}));
  EXPECT_EQ(json::parse(read_string(p, "probes")), make_effective()["probes"]);
  EXPECT_GT(H5Aexists(p, "note"), 0);  // null: an attribute with an empty dataspace

  const H5 peaks(H5Gopen2(file.get(), "/peaks", H5P_DEFAULT), H5Gclose);
  EXPECT_DOUBLE_EQ(read_number(peaks.get(), "left.max"), 0.02);
  EXPECT_DOUBLE_EQ(read_number(peaks.get(), "right.t_min"), 0.2);
  EXPECT_DOUBLE_EQ(read_number(peaks.get(), "force.max_abs"), 3.0);
  EXPECT_DOUBLE_EQ(read_number(peaks.get(), "force.t"), 0.2);

  const H5 diagnostics(H5Gopen2(file.get(), "/diagnostics", H5P_DEFAULT), H5Gclose);
  EXPECT_EQ(read_number(diagnostics.get(), "steps"), 1234.0);
  EXPECT_EQ(attribute_class(diagnostics.get(), "steps"), H5T_INTEGER);
  EXPECT_DOUBLE_EQ(read_number(diagnostics.get(), "mass_final"), 499.9);
  EXPECT_EQ(read_number(diagnostics.get(), "bounce_events"), 7.0);
}

TEST_F(ResultHdf5, LeavesNoTemporaryFiles) {
  EXPECT_EQ(dir_.entries(), (std::vector<std::string>{"run.h5", "run.xmf"}));
  // writing again replaces both files
  write_hdf5(h5_path(), make_result(), make_effective(), make_record());
  EXPECT_EQ(dir_.entries(), (std::vector<std::string>{"run.h5", "run.xmf"}));
}

// The file is built in memory in blocks; what is written ends where the file's data ends (its
// end-of-allocation address), with no padding of the last block.
TEST_F(ResultHdf5, TheFileEndsWhereItsDataEnds) {
  const H5 file(H5Fopen(h5_path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok());
  haddr_t eoa = 0;
  ASSERT_GE(H5Fget_eoa(file.get(), &eoa), 0);
  EXPECT_EQ(fs::file_size(h5_path()), eoa);
  EXPECT_LT(eoa, 65536u);  // far less than one block of the in-memory file
}

TEST_F(ResultHdf5, XdmfDescribesTheSnapshotsByBaseName) {
  const fs::path xmf = dir_.path() / "run.xmf";
  ASSERT_TRUE(fs::exists(xmf));
  const std::string text = read_text(xmf);
  EXPECT_NE(text.find("<Xdmf"), std::string::npos);
  EXPECT_NE(text.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(text.find("TopologyType=\"Polyvertex\""), std::string::npos);
  EXPECT_NE(text.find("GeometryType=\"XY\""), std::string::npos);
  EXPECT_NE(text.find("<Time Value=\"0.2\"/>"), std::string::npos);
  EXPECT_NE(text.find(">run.h5:/snapshots/0/position<"), std::string::npos);
  EXPECT_NE(text.find("Name=\"density\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"pressure\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"velocity\""), std::string::npos);
  EXPECT_EQ(text.find(dir_.path().string()), std::string::npos);  // base name, not the path

  // every opened element is closed, in order
  std::vector<std::string> open;
  for (std::size_t at = text.find('<'); at != std::string::npos; at = text.find('<', at + 1)) {
    const std::size_t end = text.find('>', at);
    ASSERT_NE(end, std::string::npos);
    const std::string tag = text.substr(at + 1, end - at - 1);
    if (tag[0] == '?' || tag[0] == '!' || tag.back() == '/') continue;
    if (tag[0] == '/') {
      ASSERT_FALSE(open.empty()) << tag;
      EXPECT_EQ(open.back(), tag.substr(1));
      open.pop_back();
    } else {
      open.push_back(tag.substr(0, tag.find(' ')));
    }
  }
  EXPECT_TRUE(open.empty());
}

TEST_F(ResultHdf5, XdmfNameWithoutH5Extension) {
  const TempDir dir;
  write_hdf5((dir.path() / "run.hdf").string(), make_result(), json::object(), make_record());
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"run.hdf", "run.hdf.xmf"}));
  EXPECT_NE(read_text(dir.path() / "run.hdf.xmf").find(">run.hdf:/snapshots/0/"),
            std::string::npos);
}

TEST_F(ResultHdf5, RunWithoutSnapshotsAndLongParameterArrays) {
  // a linear-model run: no probes, no snapshots, no samples; and a parameter array over 64 KiB
  const TempDir dir;
  core::RunResult r;
  r.model = "linear";
  json effective = {{"record", {{"accel", std::vector<double>(20000, 0.125)}}}};
  const std::string path = (dir.path() / "linear.h5").string();
  write_hdf5(path, r, effective, core::Accelerogram());
  const H5 file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok());
  EXPECT_TRUE(read_dataset(file.get(), "/time").values.empty());
  EXPECT_TRUE(read_dataset(file.get(), "/record/accel").values.empty());
  const H5 parameters(H5Gopen2(file.get(), "/parameters", H5P_DEFAULT), H5Gclose);
  EXPECT_EQ(read_numbers(parameters.get(), "record.accel").size(), 20000u);
  // nothing for ParaView to show: no XDMF file, and a stale one from an earlier run goes
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"linear.h5"}));
  const std::string again = (dir.path() / "run.h5").string();
  write_hdf5(again, make_result(), json::object(), make_record());
  ASSERT_TRUE(fs::exists(dir.path() / "run.xmf"));
  write_hdf5(again, r, json::object(), core::Accelerogram());
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"linear.h5", "run.h5"}));
}

TEST_F(ResultHdf5, FailureNamesPathAndObjectAndLeavesNothing) {
  const TempDir dir;
  core::RunResult r = make_result();
  r.probes[1].probe.name = "left";  // a second dataset of the same name cannot be created
  const std::string path = (dir.path() / "dup.h5").string();
  try {
    write_hdf5(path, r, json::object(), make_record());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("/probes/left"), std::string::npos) << what;
  }
  EXPECT_TRUE(dir.entries().empty());

  const std::string missing = (dir.path() / "no" / "such" / "dir.h5").string();
  try {
    write_hdf5(missing, make_result(), json::object(), make_record());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slosh::io

namespace slosh::io {
namespace {

// result_from_json inverts result_to_json: every series, peak, snapshot and diagnostic comes
// back, probes in the order the effective parameters give (JSON objects sort their keys).
TEST(ResultJsonRead, RoundTripsTheResultDocument) {
  core::RunResult r = make_result();
  std::swap(r.probes[0], r.probes[1]);  // "right" first: not the alphabetical order
  json effective = make_effective();
  effective["output"] = {{"probes", {{{"name", "right"}, {"x", 0.95}}, {{"name", "left"}, {"x", 0.05}}}}};
  const core::RunResult back = result_from_json(result_to_json(r, effective));
  EXPECT_EQ(back.model, r.model);
  EXPECT_EQ(back.status, r.status);
  EXPECT_EQ(back.time, r.time);
  EXPECT_EQ(back.force, r.force);
  ASSERT_EQ(back.probes.size(), 2u);
  EXPECT_EQ(back.probes[0].probe.name, "right");
  EXPECT_EQ(back.probes[0].elevation, r.probes[0].elevation);
  EXPECT_EQ(back.probes[1].peak.t_min, r.probes[1].peak.t_min);
  EXPECT_EQ(back.force_max_abs, r.force_max_abs);
  ASSERT_EQ(back.snapshots.size(), 1u);
  EXPECT_EQ(back.snapshots[0].density, r.snapshots[0].density);
  EXPECT_EQ(back.snapshots[0].position[2].y, r.snapshots[0].position[2].y);
  EXPECT_EQ(back.diagnostics.steps, r.diagnostics.steps);
  EXPECT_EQ(back.diagnostics.kinetic_energy, r.diagnostics.kinetic_energy);
  EXPECT_EQ(back.diagnostics.ground_work, r.diagnostics.ground_work);
  EXPECT_EQ(back.diagnostics.bounce_force_max_abs, r.diagnostics.bounce_force_max_abs);
  ASSERT_EQ(back.pressure_probes.size(), 1u);
  EXPECT_EQ(back.pressure_probes[0].probe.name, "wall_a");
  EXPECT_EQ(back.pressure_probes[0].probe.wall, core::Wall::kLeft);
  EXPECT_EQ(back.pressure_probes[0].pressure, r.pressure_probes[0].pressure);
  EXPECT_EQ(back.pressure_probes[0].t_max, r.pressure_probes[0].t_max);
  EXPECT_EQ(back.loads.moment_ibp, r.loads.moment_ibp);
  EXPECT_EQ(back.loads.roof_force, r.loads.roof_force);
  EXPECT_EQ(back.loads.moment_ebp_max_abs, r.loads.moment_ebp_max_abs);
  EXPECT_EQ(back.loads.roof_force_t_max, r.loads.roof_force_t_max);
  EXPECT_EQ(back.loads.filter, r.loads.filter);
  EXPECT_THROW(result_from_json(json{{"status", "maybe"}}), std::exception);
}

// A potential-flow run that stopped out of range: the status, the reason and the surface-only
// snapshot (no particles) come back.
TEST(ResultJsonRead, RoundTripsAnOutOfRangePotentialRun) {
  core::RunResult r = make_result();
  r.model = "potential";
  r.status = core::RunStatus::kOutOfRange;
  r.reason = "surface slope 1.01 above 1 at x = 0.33 m at t = 2.3433 s";
  core::Snapshot s;
  s.t = 0.1;
  s.surface = {{0.0, 0.1}, {0.2, 0.101}, {0.4, 0.099}};
  r.snapshots = {s};
  const json doc = result_to_json(r, make_effective());
  EXPECT_EQ(doc["status"], "out_of_range");
  const core::RunResult back = result_from_json(doc);
  EXPECT_EQ(back.model, "potential");
  EXPECT_EQ(back.status, core::RunStatus::kOutOfRange);
  EXPECT_EQ(back.reason, r.reason);
  ASSERT_EQ(back.snapshots.size(), 1u);
  EXPECT_TRUE(back.snapshots[0].position.empty());
  ASSERT_EQ(back.snapshots[0].surface.size(), 3u);
  EXPECT_EQ(back.snapshots[0].surface[1].y, 0.101);
}

TEST(ResultJsonRead, RoundTripsAnEnsemble) {
  const core::RunResult r = make_ensemble_result();
  const json doc = result_to_json(r, make_effective());
  const json& e = doc.at("ensemble");
  EXPECT_EQ(e.at("members"), 3);
  EXPECT_EQ(e.at("seed"), 42);
  EXPECT_EQ(e.at("succeeded"), 2);
  EXPECT_EQ(e.at("peaks").at("probes").at("left").at("max").at("p84"), 0.029);
  EXPECT_EQ(e.at("peaks").at("force").at("max_abs").at("sd"), 0.5);
  EXPECT_EQ(e.at("peaks").at("moment").at("ibp").at("max_abs").at("p84"), 2.9);
  EXPECT_EQ(e.at("member_peaks")[1].at("moment").at("ebp").at("max_abs"), 1.5);
  ASSERT_EQ(e.at("member_peaks").size(), 3u);
  EXPECT_EQ(e.at("member_peaks")[2].at("status"), "diverged");
  EXPECT_EQ(e.at("member_peaks")[1].at("probes").at("right").at("max"), 0.014);
  EXPECT_TRUE(result_to_json(make_result(), make_effective()).at("ensemble").is_null());

  const core::RunResult back = result_from_json(doc);
  ASSERT_TRUE(back.ensemble);
  EXPECT_EQ(back.ensemble->seed, 42u);
  EXPECT_EQ(back.ensemble->probe_min[1].min, -0.022);
  EXPECT_EQ(back.ensemble->force_max_abs.mean, 3.5);
  EXPECT_EQ(back.ensemble->moment_ebp_max_abs.min, 1.25);
  EXPECT_EQ(back.ensemble->moment_ibp_max_abs.max, 3.0);
  EXPECT_EQ(back.ensemble->member[2].moment_ibp_max_abs, 3.0);
  ASSERT_EQ(back.ensemble->member.size(), 3u);
  EXPECT_EQ(back.ensemble->member[2].reason, r.ensemble->member[2].reason);
  EXPECT_EQ(back.ensemble->member[1].probes[0].max, 0.03);
  EXPECT_EQ(back.ensemble->member[2].force_t_max, r.ensemble->member[2].force_t_max);
  EXPECT_EQ(back.ensemble->elevation_high[1], r.ensemble->elevation_high[1]);
  EXPECT_EQ(back.ensemble->force_low, r.ensemble->force_low);
  // the envelope is thinned like the series
  JsonOptions every_other;
  every_other.every = 2;
  const json thin = result_to_json(r, make_effective(), every_other);
  EXPECT_EQ(thin.at("ensemble").at("envelope").at("force").at("high"), json({0.0, -2.5, 1.0}));
  EXPECT_EQ(thin.at("ensemble").at("envelope").at("probes").at("left").at("low").size(),
            thin.at("time").size());
  EXPECT_FALSE(result_from_json(result_to_json(make_result(), make_effective())).ensemble);
}

TEST(ResultJsonRead, RoundTripsTheQualityVerdict) {
  core::RunResult r = make_result();
  r.quality = core::Quality{"suspect", {{"density_deviation", 0.02, 0.01, false, "premise"},
                                        {"wave_height", 5.0, 2.0, true, "resolved"}}};
  const json doc = result_to_json(r, make_effective());
  EXPECT_EQ(doc.at("quality").at("verdict"), "suspect");
  EXPECT_EQ(doc.at("quality").at("checks")[0].at("name"), "density_deviation");
  EXPECT_EQ(doc.at("quality").at("checks")[0].at("ok"), false);
  const core::RunResult back = result_from_json(doc);
  ASSERT_TRUE(back.quality);
  EXPECT_EQ(back.quality->verdict, "suspect");
  ASSERT_EQ(back.quality->checks.size(), 2u);
  EXPECT_EQ(back.quality->checks[1].limit, 2.0);
  EXPECT_EQ(back.quality->checks[1].why, "resolved");
  EXPECT_TRUE(result_to_json(make_result(), make_effective()).at("quality").is_null());

  TempDir dir;
  const std::string path = (dir.path() / "quality.h5").string();
  write_hdf5(path, r, make_effective(), make_record());
  const H5 file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  const H5 group(H5Gopen2(file.get(), "/quality", H5P_DEFAULT), H5Gclose);
  ASSERT_TRUE(group.ok());
  EXPECT_EQ(read_string(group.get(), "verdict"), "suspect");
  EXPECT_EQ(read_number(group.get(), "density_deviation.value"), 0.02);
  EXPECT_EQ(read_string(group.get(), "wave_height.why"), "resolved");
}

TEST(ResultHdf5Ensemble, HoldsEveryMembersSeriesAndTheStatistics) {
  TempDir dir;
  const std::string path = (dir.path() / "ensemble.h5").string();
  const core::RunResult r = make_ensemble_result();
  write_hdf5(path, r, make_effective(), make_record());
  const H5 file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok());
  const H5 group(H5Gopen2(file.get(), "/ensemble", H5P_DEFAULT), H5Gclose);
  ASSERT_TRUE(group.ok());
  EXPECT_EQ(read_number(group.get(), "members"), 3.0);
  EXPECT_EQ(read_number(group.get(), "seed"), 42.0);
  EXPECT_EQ(read_number(group.get(), "left.max.p84"), 0.029);
  EXPECT_EQ(read_number(group.get(), "force.max_abs.mean"), 3.5);
  for (int k = 0; k < 3; ++k) {
    const std::string where = "/ensemble/members/" + std::to_string(k);
    EXPECT_EQ(read_dataset(file.get(), where + "/force").values, r.ensemble->member[k].force);
    EXPECT_EQ(read_dataset(file.get(), where + "/probes/right").values,
              r.ensemble->member[k].elevation[1]);
    const H5 member(H5Gopen2(file.get(), where.c_str(), H5P_DEFAULT), H5Gclose);
    ASSERT_TRUE(member.ok());
    EXPECT_EQ(read_string(member.get(), "status"), k == 2 ? "diverged" : "succeeded");
    EXPECT_EQ(read_number(member.get(), "left.max"), r.ensemble->member[k].probes[0].max);
  }
  // the CSV keeps member 0
  EXPECT_EQ(result_to_csv(r), result_to_csv(make_result()));
}

}  // namespace
}  // namespace slosh::io

// ---------------------------------------------------------------------------------------------
// Write failures: the cause is reported, and a group of files is written all or nothing

namespace slosh::io {
namespace {

bool ends_with(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() &&
         text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

// A WriteBytes that fails as a full disk does (ENOSPC) on the file whose final name ends in
// name, after half of its bytes, and writes every other file as write_all does.
WriteBytes full_disk_at(const std::string& name) {
  return [name](int fd, std::string_view bytes, const std::string& path) {
    if (!ends_with(path, "/" + name)) return write_all(fd, bytes, path);
    write_all(fd, bytes.substr(0, bytes.size() / 2), path);
    throw WriteError(path, "cannot write the temporary file", ENOSPC);
  };
}

std::map<std::string, std::string> contents(const TempDir& dir) {
  std::map<std::string, std::string> out;
  for (const std::string& name : dir.entries()) out[name] = read_text(dir.path() / name);
  return out;
}

// /dev/full answers every write with ENOSPC: the real system call, on any Linux machine
TEST(WriteAll, AFullDeviceGivesTheCauseWithoutTheDirectory) {
  const int fd = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
  if (fd < 0) GTEST_SKIP() << "no /dev/full here";
  const std::string path = "/some/server/dir/result.csv";
  try {
    write_all(fd, std::string(100000, 'x'), path);
    ::close(fd);
    FAIL() << "expected WriteError";
  } catch (const WriteError& e) {
    ::close(fd);
    EXPECT_EQ(e.error(), ENOSPC);
    EXPECT_EQ(e.reason(), "no space left on device");
    EXPECT_EQ(e.brief(), "result.csv: no space left on device");
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

class WriteResultsFullDisk : public ::testing::TestWithParam<std::string> {};

// The disk fills up at one of the four files: the error names that file and the cause, none of
// the four is left in a fresh directory, and the results of an earlier run stay as they were.
TEST_P(WriteResultsFullDisk, LeavesNoneOfTheFilesAndKeepsTheEarlierOnes) {
  const std::string failing = GetParam();
  const TempDir dir;
  const ResultPaths paths{(dir.path() / "result.h5").string(), (dir.path() / "result.csv").string(),
                          (dir.path() / "result.json").string()};
  const auto expect_full_disk = [&](const core::RunResult& r) {
    try {
      write_results(paths, r, make_effective(), make_record(), full_disk_at(failing));
      ADD_FAILURE() << "expected WriteError";
    } catch (const WriteError& e) {
      EXPECT_EQ(e.error(), ENOSPC);
      EXPECT_EQ(e.brief(), failing + ": no space left on device");
      EXPECT_EQ(e.path(), (dir.path() / failing).string());
    }
  };

  expect_full_disk(make_result());
  EXPECT_TRUE(dir.entries().empty()) << ::testing::PrintToString(dir.entries());

  write_results(paths, make_result(), make_effective(), make_record());
  const std::map<std::string, std::string> earlier = contents(dir);
  ASSERT_EQ(earlier.size(), 4u);  // .h5, .xmf, .csv, .json
  core::RunResult later = make_result();
  later.force[1] = 42.0;
  later.snapshots[0].pressure[0] = 42.0;
  expect_full_disk(later);
  EXPECT_EQ(contents(dir), earlier);
}

INSTANTIATE_TEST_SUITE_P(EveryFile, WriteResultsFullDisk,
                         ::testing::Values("result.h5", "result.xmf", "result.csv", "result.json"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

TEST(FileGroup, OneDestroyedBeforeCommitLeavesNothing) {
  const TempDir dir;
  {
    FileGroup group;
    group.add((dir.path() / "a.txt").string(), "a");
    group.add((dir.path() / "b.txt").string(), "b");
    EXPECT_EQ(dir.entries().size(), 2u);  // the two temporaries
  }
  EXPECT_TRUE(dir.entries().empty()) << ::testing::PrintToString(dir.entries());
}

// The second rename fails (its final name is a directory): the first file, already renamed,
// goes too, and the directory is untouched.
TEST(FileGroup, ARenameThatFailsRemovesTheFilesAlreadyRenamed) {
  const TempDir dir;
  fs::create_directory(dir.path() / "b.txt");
  std::ofstream(dir.path() / "b.txt" / "inside") << "kept";
  FileGroup group;
  group.add((dir.path() / "a.txt").string(), "a");
  group.add((dir.path() / "b.txt").string(), "b");
  try {
    group.commit();
    FAIL() << "expected WriteError";
  } catch (const WriteError& e) {
    EXPECT_EQ(e.path(), (dir.path() / "b.txt").string());
    EXPECT_EQ(e.error(), EISDIR) << e.what();
  }
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"b.txt"}));
  EXPECT_EQ(read_text(dir.path() / "b.txt" / "inside"), "kept");
}

TEST(FileGroup, CommitPutsEveryFileInPlace) {
  const TempDir dir;
  std::ofstream(dir.path() / "stale.xmf") << "old";
  FileGroup group;
  group.add((dir.path() / "a.txt").string(), "a");
  group.add((dir.path() / "b.txt").string(), "b");
  group.remove_on_commit((dir.path() / "stale.xmf").string());
  group.remove_on_commit((dir.path() / "never-there.xmf").string());
  group.commit();
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.txt", "b.txt"}));
  EXPECT_EQ(read_text(dir.path() / "b.txt"), "b");
}

}  // namespace
}  // namespace slosh::io
