// Service tests: the real sloshd started as a child process on 127.0.0.1 with an ephemeral port
// and a fresh data directory, driven through httplib::Client. Records, JSON and multipart jobs
// run to completion, every result form (JSON, CSV, HDF5 opened with the HDF5 C API, snapshots),
// cancellation, deletion, a restart on the same data directory, every error answer (400, 401,
// 404, 405, 409, 413, 422, 429) with its JSON body, and the bearer token (SLOSH_TOKEN,
// --token-file).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <httplib.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "slosh/api/job.hpp"
#include "slosh/api/numerics_table.hpp"
#include "slosh/server/http_server.hpp"
#include "support/sloshd_process.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;
using slosh::test_support::read_file;

constexpr double kPi = 3.14159265358979323846;

// ---- the server process

fs::path make_temp_dir() { return slosh::test_support::make_temp_dir("sloshd-test"); }

// The sloshd of these tests (SLOSHD_PATH) on data_dir, its log next to it (data_dir.log): a
// SloshdProcess that is stopped gracefully (SIGTERM, waitpid) by stop() or, if the test has not,
// by the destructor.
class Sloshd : public slosh::test_support::SloshdProcess {
 public:
  explicit Sloshd(const fs::path& data_dir, const std::vector<std::string>& extra_args = {},
                  const std::vector<std::string>& extra_env = {})
      : SloshdProcess(SLOSHD_PATH, data_dir, extra_args, data_dir.string() + ".log", extra_env) {}
  ~Sloshd() { stop(); }
  Sloshd(const Sloshd&) = delete;
  Sloshd& operator=(const Sloshd&) = delete;
};

// Runs sloshd with args to its end (for command lines that make it exit at once); its exit
// status, with what it printed on stdout and stderr.
int run_sloshd(const std::vector<std::string>& args, std::string& output) {
  const fs::path out =
      fs::temp_directory_path() / ("sloshd-run-" + std::to_string(getpid()) + ".txt");
  std::vector<std::string> all = {SLOSHD_PATH};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, SLOSHD_PATH, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  output = read_file(out);
  fs::remove(out);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// ---- requests and answers

json body_of(const httplib::Result& r) {
  if (!r) throw std::runtime_error("no answer (" + httplib::to_string(r.error()) + ")");
  return json::parse(r->body);
}

// The answer is status with a JSON error body of the given code; field is its "field" (null when
// empty). Returns the message.
std::string expect_error(const httplib::Result& r, int status, const std::string& code,
                         const std::string& field = {}) {
  if (!r) {
    ADD_FAILURE() << "no answer (" << httplib::to_string(r.error()) << ")";
    return {};
  }
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(r->get_header_value("X-Content-Type-Options"), "nosniff");
  const json j = json::parse(r->body);
  EXPECT_TRUE(j.contains("error")) << r->body;
  const json& e = j["error"];
  EXPECT_EQ(e.value("code", ""), code) << r->body;
  EXPECT_FALSE(e.value("message", "").empty()) << r->body;
  EXPECT_TRUE(e.contains("field")) << r->body;
  if (field.empty()) {
    EXPECT_TRUE(e["field"].is_null()) << r->body;
  } else {
    EXPECT_EQ(e["field"], field) << r->body;
  }
  return e.value("message", "");
}

// Polls GET /v1/jobs/{id} until done(job) holds; fails after timeout_s.
json wait_for(httplib::Client& client, const std::string& id,
              const std::function<bool(const json&)>& done, double timeout_s = 60.0) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  json job;
  while (Clock::now() < deadline) {
    const auto r = client.Get("/v1/jobs/" + id);
    if (r && r->status == 200) {
      job = json::parse(r->body);
      if (done(job)) return job;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  ADD_FAILURE() << "job " << id << " did not get there in " << timeout_s << " s: " << job.dump();
  return job;
}

bool finished(const json& job) {
  const std::string s = job.value("status", "");
  return s != "queued" && s != "running";
}
bool running(const json& job) { return job.value("status", "") == "running"; }

std::string submit(httplib::Client& client, const json& document) {
  const auto r = client.Post("/v1/jobs", document.dump(), "application/json");
  if (!r || r->status != 202)
    throw std::runtime_error("submit failed: " + (r ? r->body : httplib::to_string(r.error())));
  return json::parse(r->body).at("id").get<std::string>();
}

// ---- test data

// 1 s of 2 Hz shaking at 0.1 g, two-column CSV with a header
std::string pulse_csv() {
  std::string text = "time,accel\n";
  char line[64];
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    std::snprintf(line, sizeof line, "%.2f,%.6f\n", t, 0.1 * std::sin(2.0 * kPi * 2.0 * t));
    text += line;
  }
  return text;
}

const char* kSmallAt2 =
    "PEER STRONG MOTION DATABASE RECORD\n"
    "TEST RECORD, SYNTHETIC\n"
    "ACCELERATION TIME HISTORY IN UNITS OF G\n"
    "NPTS=     8, DT= .01000 SEC\n"
    "  .0000000E+00  .1000000E-01  .2000000E-01  .1000000E-01  .0000000E+00\n"
    " -.1000000E-01 -.2000000E-01 -.1000000E-01\n";

const fs::path kElCentro = fs::path(SLOSH_SHARED_DIR) / "data/ground_motions/I-ELC180.AT2";

json tank() { return {{"length", 0.4}, {"height", 0.4}, {"fill_height", 0.1}}; }

// 0.3 s of a coarse SPH tank (24 x 6 particles, 6000 steps): a fraction of a second to run
json short_job(const json& record) {
  return {{"tank", tank()},
          {"excitation", {{"record", record}, {"end", 0.3}}},
          {"numerics", {{"particles_x", 24}}},
          {"output", {{"interval", 0.02}, {"snapshots", {0.1, 0.2}}}}};
}
constexpr std::size_t kShortSamples = 16;  // 0, 0.02, ..., 0.3

json synthetic(double duration) {
  return {{"synthetic", {{"duration", duration}, {"dt", 0.01}, {"pga_g", 0.2}}}};
}

// the paper's resolution over 40 s: about a minute of work, always cancelled by the tests
json long_job() {
  return {{"tank", tank()},
          {"excitation", {{"record", synthetic(40.0)}}},
          {"output", {{"interval", 0.05}}}};
}

// about 1-3 s of work: long enough to be interrupted while running
json medium_job() {
  return {{"tank", tank()},
          {"excitation", {{"record", synthetic(10.0)}, {"end", 8.0}}},
          {"numerics", {{"particles_x", 24}}},
          {"output", {{"interval", 0.05}}}};
}

std::string upload_pulse(httplib::Client& client) {
  const auto r = client.Post("/v1/records?format=csv&name=pulse", pulse_csv(), "text/plain");
  if (!r || r->status != 201) throw std::runtime_error("upload failed");
  return json::parse(r->body).at("id").get<std::string>();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The length of a 1-D (or the first dimension of an n-D) HDF5 dataset; 0 if absent.
hsize_t dataset_length(hid_t file, const char* name) {
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) return 0;
  const hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  if (d < 0) return 0;
  const hid_t space = H5Dget_space(d);
  hsize_t dims[4] = {0, 0, 0, 0};
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank >= 1 && rank <= 4) H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(d);
  return dims[0];
}

const std::regex kIsoTime(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d+Z)");

// ---- a fresh server per test

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = make_temp_dir();
    data_ = root_ / "var";
    server_.emplace(data_, std::vector<std::string>{"--workers", "2"});
  }
  void TearDown() override {
    if (server_) {
      EXPECT_EQ(server_->stop(), 0) << read_file(server_->log());
    }
    server_.reset();
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  httplib::Client client() { return server_->client(); }

  fs::path root_, data_;
  std::optional<Sloshd> server_;
};

// ---- the service endpoints

TEST_F(ServerTest, HealthVersionOpenApiAndUnknownRoutes) {
  auto c = client();
  auto r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(r->get_header_value("X-Content-Type-Options"), "nosniff");
  const json health = json::parse(r->body);
  EXPECT_EQ(health["status"], "ok");
  EXPECT_EQ(health["queue_depth"], 0);
  EXPECT_EQ(health["running"], 0);
  EXPECT_EQ(health["workers"], 2);

  r = c.Get("/v1/version");
  ASSERT_TRUE(r);
  EXPECT_EQ(json::parse(r->body), json({{"version", "0.1.0"}, {"api", "v1"}}));

  r = c.Get("/v1/openapi.yaml");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/yaml");
  EXPECT_EQ(r->body, read_file(fs::path(SLOSH_SOURCE_DIR) / "api/openapi.yaml"));
  EXPECT_EQ(r->body.rfind("openapi: 3.0", 0), 0u);
  for (const char* path :
       {"/v1/records:", "/v1/records/{id}:", "/v1/jobs:", "/v1/jobs/{id}:", "/v1/jobs/{id}/result:",
        "/v1/jobs/{id}/result.csv:", "/v1/jobs/{id}/result.h5:", "/v1/jobs/{id}/snapshots:",
        "/v1/jobs/{id}/snapshots/{index}:", "/healthz:", "/v1/version:"})
    EXPECT_NE(r->body.find(path), std::string::npos) << path;

  expect_error(c.Get("/v1/nothing"), 404, "not_found");
  expect_error(c.Get("/v1"), 404, "not_found");
  expect_error(c.Put("/v1/nothing", "{}", "application/json"), 404, "not_found");
}

// A method the resource does not have: 405 with the methods it has in Allow (RFC 9110,
// 15.5.6), for every kind of route, before any body is read; an unknown path stays 404.
TEST_F(ServerTest, AMethodTheResourceDoesNotHaveIs405WithAllow) {
  auto c = client();
  const std::string id(32, 'a');  // a well-formed id: the route matches, whether or not it exists
  const std::string body(4096, 'x');
  struct Case {
    std::function<httplib::Result()> request;
    std::string what, allow;
  };
  const std::vector<Case> cases = {
      {[&] { return c.Post("/healthz", body, "text/plain"); }, "POST /healthz", "GET, HEAD"},
      {[&] { return c.Delete("/v1/version"); }, "DELETE /v1/version", "GET, HEAD"},
      {[&] { return c.Put("/v1/openapi.yaml", body, "text/plain"); }, "PUT /v1/openapi.yaml",
       "GET, HEAD"},
      {[&] { return c.Post("/", body, "text/plain"); }, "POST /", "GET, HEAD"},
      {[&] { return c.Delete("/web/app.js"); }, "DELETE /web/app.js", "GET, HEAD"},
      {[&] { return c.Put("/v1/records", body, "text/plain"); }, "PUT /v1/records",
       "GET, HEAD, POST"},
      {[&] { return c.Patch("/v1/records/" + id, body, "application/json"); },
       "PATCH /v1/records/{id}", "GET, HEAD, DELETE"},
      {[&] { return c.Post("/v1/records/" + id + "/samples", body, "text/plain"); },
       "POST /v1/records/{id}/samples", "GET, HEAD"},
      {[&] { return c.Delete("/v1/jobs"); }, "DELETE /v1/jobs", "GET, HEAD, POST"},
      {[&] { return c.Put("/v1/jobs/" + id, body, "application/json"); }, "PUT /v1/jobs/{id}",
       "GET, HEAD, DELETE"},
      {[&] { return c.Post("/v1/jobs/" + id, body, "application/json"); }, "POST /v1/jobs/{id}",
       "GET, HEAD, DELETE"},
      {[&] { return c.Delete("/v1/jobs/" + id + "/result.csv"); }, "DELETE .../result.csv",
       "GET, HEAD"},
      {[&] { return c.Post("/v1/jobs/" + id + "/snapshots/0", body, "text/plain"); },
       "POST .../snapshots/0", "GET, HEAD"},
      {[&] { return c.Options("/v1/jobs/" + id + "/frames"); }, "OPTIONS .../frames", "GET, HEAD"},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.what);
    const httplib::Result r = k.request();
    const std::string message = expect_error(r, 405, "method_not_allowed");
    if (!r) continue;
    EXPECT_EQ(r->get_header_value("Allow"), k.allow);
    EXPECT_NE(message.find(k.allow), std::string::npos) << message;
  }
  const auto head = c.Head("/v1/jobs/" + id);
  ASSERT_TRUE(head);
  EXPECT_EQ(head->status, 404);  // the route has HEAD; that job does not exist
  const auto health = c.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

// The numerics block of the served document is the table (api/numerics_table.hpp), row by row:
// every field with its type, range, choices and defaults, no other field, and no other key
// accepted. The block is JSON (a YAML flow mapping) between two marker lines, so it is read here
// with the JSON parser.
TEST_F(ServerTest, OpenApiNumericsSchemaIsTheTable) {
  namespace api = slosh::api;
  auto c = client();
  auto r = c.Get("/v1/openapi.yaml");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const std::string& yaml = r->body;
  const std::size_t job_document = yaml.find("\n    JobDocument:\n");
  const std::size_t begin = yaml.find(api::kSchemaBegin);
  const std::size_t end = yaml.find(api::kSchemaEnd);
  ASSERT_NE(job_document, std::string::npos);
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  ASSERT_LT(job_document, begin);
  ASSERT_LT(begin, end);
  // the block is the value of JobDocument's "numerics" key, on the line before the marker
  const std::size_t key = yaml.rfind("\n", yaml.rfind("\n", begin) - 1);
  EXPECT_EQ(yaml.substr(key, yaml.rfind("\n", begin) - key), "\n        numerics:");
  const std::size_t from = yaml.find('\n', begin) + 1;
  const json schema = json::parse(yaml.substr(from, yaml.rfind('\n', end) - from));

  EXPECT_EQ(schema["type"], "object");
  EXPECT_EQ(schema["additionalProperties"], false);
  const json& properties = schema["properties"];
  ASSERT_TRUE(properties.is_object());
  EXPECT_EQ(properties.size(), api::numerics_fields().size());
  for (const auto& [name, property] : properties.items())
    EXPECT_NE(api::find_numerics_field(name), nullptr) << "served, not in the table: " << name;
  const std::string default_preset =
      api::find_numerics_field("preset")->selector_default.get<std::string>();
  for (const api::NumericsField& f : api::numerics_fields()) {
    SCOPED_TRACE(f.name);
    ASSERT_TRUE(properties.contains(f.name));
    const json& p = properties[f.name];
    // the type, and the range of numbers
    json typed = p;
    if (f.alternative) {
      ASSERT_TRUE(p.contains("oneOf"));
      ASSERT_EQ(p["oneOf"].size(), 2u);
      EXPECT_EQ(p["oneOf"][1], json({{"type", "string"}, {"enum", {f.alternative}}}));
      typed = p["oneOf"][0];
    }
    switch (f.type) {
      case api::FieldType::kNumber: EXPECT_EQ(typed["type"], "number"); break;
      case api::FieldType::kInteger: EXPECT_EQ(typed["type"], "integer"); break;
      case api::FieldType::kBoolean: EXPECT_EQ(typed["type"], "boolean"); break;
      case api::FieldType::kChoice:
        EXPECT_EQ(typed["type"], "string");
        EXPECT_EQ(typed["enum"], json(f.choices));
        break;
    }
    if (f.type == api::FieldType::kNumber || f.type == api::FieldType::kInteger) {
      EXPECT_EQ(typed["minimum"], f.range.min);
      EXPECT_EQ(typed["maximum"], f.range.max);
      EXPECT_EQ(typed.value("exclusiveMinimum", false), f.range.min_exclusive);
      EXPECT_EQ(typed.value("exclusiveMaximum", false), f.range.max_exclusive);
    } else {
      EXPECT_FALSE(typed.contains("minimum") || typed.contains("maximum")) << typed.dump();
    }
    // the default: a selector's own, a member's from the default preset, and each preset's
    // where they differ
    if (f.is_selector()) {
      EXPECT_EQ(p.contains("default"), !f.selector_default.is_null());
      if (!f.selector_default.is_null()) {
        EXPECT_EQ(p["default"], f.selector_default);
      }
    } else {
      EXPECT_EQ(p["default"], f.get(*api::preset_numerics(default_preset)));
      bool differ = false;
      for (const std::string& preset : api::preset_names())
        differ = differ || f.get(*api::preset_numerics(preset)) != p["default"];
      ASSERT_EQ(p.contains("x-preset-defaults"), differ);
      for (const std::string& preset : api::preset_names()) {
        if (differ) {
          EXPECT_EQ(p["x-preset-defaults"][preset], f.get(*api::preset_numerics(preset)));
        }
      }
    }
    EXPECT_EQ(p["description"].get<std::string>().rfind(f.doc, 0), 0u);
  }
  // and the generator's whole output, so that nothing else differs either
  const json patch = json::diff(schema, json(api::numerics_schema()));
  EXPECT_TRUE(patch.empty()) << "served against the table: " << patch.dump()
                             << "\napi/openapi.yaml is stale: cmake --build build --target "
                                "openapi_numerics";
}

// ---- records

TEST_F(ServerTest, UploadsListsAndDeletesRecords) {
  auto c = client();

  // two-column CSV with a header, format and name given
  auto r = c.Post("/v1/records?format=csv&name=pulse", pulse_csv(), "text/plain");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const json csv = json::parse(r->body);
  const std::string csv_id = csv["id"];
  EXPECT_TRUE(std::regex_match(csv_id, std::regex("[0-9a-f]{32}")));
  EXPECT_EQ(r->get_header_value("Location"), "/v1/records/" + csv_id);
  EXPECT_EQ(csv["name"], "pulse");
  EXPECT_EQ(csv["format"], "csv");
  EXPECT_EQ(csv["npts"], 101);
  EXPECT_NEAR(csv["dt"].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(csv["duration"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(csv["pga_g"].get<double>(), 0.1, 1e-3);
  EXPECT_NEAR(csv["pga_time"].get<double>(), 0.125, 0.006);
  EXPECT_TRUE(std::regex_match(csv["created"].get<std::string>(), kIsoTime));

  // one column with ?dt= and ?units=m/s2
  r = c.Post("/v1/records?dt=0.02&units=m/s2", "0\n0.981\n-1.962\n0\n", "text/plain");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const json column = json::parse(r->body);
  EXPECT_EQ(column["format"], "csv");
  EXPECT_EQ(column["npts"], 4);
  EXPECT_NEAR(column["dt"].get<double>(), 0.02, 1e-12);
  EXPECT_NEAR(column["pga_g"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(column["pga_time"].get<double>(), 0.04, 1e-12);
  EXPECT_EQ(column["units"], "m/s2");

  // an AT2 text, format detected, sent the way curl --data-binary sends it
  r = c.Post("/v1/records", kSmallAt2, "application/x-www-form-urlencoded");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const json at2 = json::parse(r->body);
  EXPECT_EQ(at2["format"], "at2");
  EXPECT_EQ(at2["npts"], 8);
  EXPECT_NEAR(at2["dt"].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(at2["pga_g"].get<double>(), 0.02, 1e-12);

  // multipart: the file name becomes the name
  r = c.Post("/v1/records",
             httplib::MultipartFormDataItems{{"file", kSmallAt2, "tiny.AT2", "text/plain"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const json multipart = json::parse(r->body);
  EXPECT_EQ(multipart["name"], "tiny.AT2");
  EXPECT_EQ(multipart["npts"], 8);

  // stored as uploaded
  EXPECT_EQ(read_file(data_ / "records" / csv_id / "record.txt"), pulse_csv());
  const json meta = json::parse(read_file(data_ / "records" / csv_id / "meta.json"));
  EXPECT_EQ(meta["npts"], 101);

  // list (oldest first) and get
  r = c.Get("/v1/records");
  ASSERT_TRUE(r);
  const json list = json::parse(r->body);
  ASSERT_EQ(list["count"], 4);
  EXPECT_EQ(list["records"][0]["id"], csv_id);
  EXPECT_EQ(list["records"][1]["id"], column["id"]);
  EXPECT_EQ(list["records"][2]["id"], at2["id"]);
  r = c.Get("/v1/records/" + csv_id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(json::parse(r->body), csv);

  // delete
  r = c.Delete("/v1/records/" + csv_id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 204);
  EXPECT_FALSE(fs::exists(data_ / "records" / csv_id));
  expect_error(c.Get("/v1/records/" + csv_id), 404, "not_found");
  expect_error(c.Delete("/v1/records/" + csv_id), 404, "not_found");
  EXPECT_EQ(body_of(c.Get("/v1/records"))["count"], 3);
}

TEST_F(ServerTest, UploadsTheElCentroRecordAsMultipart) {
  if (!fs::exists(kElCentro)) {
    GTEST_SKIP() << kElCentro << " is not there";
  }
  auto c = client();
  const auto r =
      c.Post("/v1/records",
             httplib::MultipartFormDataItems{{"file", read_file(kElCentro), "I-ELC180.AT2", ""}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const json rec = json::parse(r->body);
  EXPECT_EQ(rec["name"], "I-ELC180.AT2");
  EXPECT_EQ(rec["format"], "at2");
  EXPECT_EQ(rec["npts"], 4000);
  EXPECT_NEAR(rec["dt"].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(rec["duration"].get<double>(), 39.99, 1e-9);
  EXPECT_GT(rec["pga_g"].get<double>(), 0.2);
  EXPECT_LT(rec["pga_g"].get<double>(), 0.5);
}

TEST_F(ServerTest, UnreadableRecordsAre422NamingTheLine) {
  auto c = client();
  std::string message =
      expect_error(c.Post("/v1/records?format=csv", "time,accel\n0,0.1\n0.01,abc\n", "text/plain"),
                   422, "invalid_record");
  EXPECT_NE(message.find("line 3"), std::string::npos) << message;

  std::string at2 = kSmallAt2;
  at2.replace(at2.find("NPTS=     8"), 11, "NPTS=    10");
  message = expect_error(c.Post("/v1/records", at2, "text/plain"), 422, "invalid_record");
  EXPECT_NE(message.find("10"), std::string::npos) << message;

  expect_error(c.Post("/v1/records?format=xml", pulse_csv(), "text/plain"), 400,
               "invalid_parameter", "format");
  expect_error(c.Post("/v1/records?dt=-1", "0\n1\n", "text/plain"), 400, "invalid_parameter", "dt");
  expect_error(c.Post("/v1/records?units=ft", pulse_csv(), "text/plain"), 400, "invalid_parameter",
               "units");
  expect_error(c.Post("/v1/records", httplib::MultipartFormDataItems{{"data", "0,0\n", "", ""}}),
               400, "invalid_multipart", "file");
  EXPECT_EQ(body_of(c.Get("/v1/records"))["count"], 0);
}

// ---- jobs and their results

TEST_F(ServerTest, JsonJobRunsAndServesEveryResultForm) {
  auto c = client();
  const std::string record = upload_pulse(c);

  auto r = c.Post("/v1/jobs", short_job({{"id", record}}).dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const json accepted = json::parse(r->body);
  const std::string id = accepted["id"];
  EXPECT_TRUE(std::regex_match(id, std::regex("[0-9a-f]{32}")));
  EXPECT_EQ(accepted["status"], "queued");
  EXPECT_EQ(r->get_header_value("Location"), "/v1/jobs/" + id);
  const std::string base = "/v1/jobs/" + id;
  EXPECT_EQ(accepted["links"], json({{"self", base},
                                     {"result", base + "/result"},
                                     {"result_csv", base + "/result.csv"},
                                     {"result_h5", base + "/result.h5"},
                                     {"snapshots", base + "/snapshots"}}));

  const json job = wait_for(c, id, finished);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["progress"], 1.0);
  EXPECT_NEAR(job["sim_time"].get<double>(), 0.3, 1e-6);
  EXPECT_GT(job["steps_per_second"].get<double>(), 0.0);
  EXPECT_TRUE(std::regex_match(job["created"].get<std::string>(), kIsoTime));
  EXPECT_TRUE(std::regex_match(job["started"].get<std::string>(), kIsoTime));
  EXPECT_TRUE(std::regex_match(job["finished"].get<std::string>(), kIsoTime));
  EXPECT_LE(job["created"].get<std::string>(), job["started"].get<std::string>());
  EXPECT_LE(job["started"].get<std::string>(), job["finished"].get<std::string>());
  EXPECT_TRUE(job["error"].is_null());
  EXPECT_TRUE(job["reason"].is_null());
  EXPECT_EQ(job["record_id"], record);
  const json& effective = job["effective"];
  EXPECT_EQ(effective["model"], "sph");
  EXPECT_EQ(effective["numerics"]["particles_x"], 24);
  EXPECT_EQ(effective["excitation"]["record"], "pulse");
  const std::size_t particles = effective["particles"];
  EXPECT_EQ(particles, 24u * 6u);

  // files in the data directory
  for (const char* file :
       {"job.json", "status.json", "result.json", "result.csv", "result.h5", "result.xmf"})
    EXPECT_TRUE(fs::exists(data_ / "jobs" / id / file)) << file;
  EXPECT_EQ(json::parse(read_file(data_ / "jobs" / id / "status.json"))["status"], "succeeded");
  EXPECT_EQ(json::parse(read_file(data_ / "jobs" / id / "job.json")), short_job({{"id", record}}));

  // the JSON result, without snapshots
  r = c.Get(base + "/result");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const json result = json::parse(r->body);
  for (const char* key : {"status", "model", "reason", "end_time", "effective", "time", "probes",
                          "force", "peaks", "snapshots", "snapshot_count", "diagnostics"})
    EXPECT_TRUE(result.contains(key)) << key;
  EXPECT_EQ(result["status"], "succeeded");
  EXPECT_EQ(result["time"].size(), kShortSamples);
  EXPECT_EQ(result["force"].size(), kShortSamples);
  EXPECT_EQ(result["diagnostics"]["kinetic_energy"].size(), kShortSamples);
  ASSERT_EQ(result["probes"].size(), 3u);
  for (const char* probe : {"left", "centre", "right"}) {
    EXPECT_EQ(result["probes"][probe]["elevation"].size(), kShortSamples) << probe;
    EXPECT_TRUE(result["peaks"]["probes"].contains(probe)) << probe;
  }
  EXPECT_TRUE(result["snapshots"].empty());
  EXPECT_EQ(result["snapshot_count"], 2);
  EXPECT_EQ(result["effective"], effective);
  EXPECT_EQ(result["diagnostics"]["steps"], 6000);

  // thinned
  const json every = body_of(c.Get(base + "/result?every=5"));
  EXPECT_EQ(every["time"].size(), 4u);  // samples 0, 5, 10, 15
  EXPECT_EQ(every["probes"]["left"]["elevation"].size(), 4u);
  EXPECT_EQ(every["time"][1], result["time"][5]);
  EXPECT_EQ(every["peaks"], result["peaks"]);
  const json window = body_of(c.Get(base + "/result?t0=0.1&t1=0.2"));
  EXPECT_GE(window["time"].size(), 4u);
  EXPECT_LE(window["time"].size(), 6u);
  for (const json& t : window["time"]) {
    EXPECT_GE(t.get<double>(), 0.1);
    EXPECT_LE(t.get<double>(), 0.2);
  }
  EXPECT_EQ(window["force"].size(), window["time"].size());
  expect_error(c.Get(base + "/result?every=0"), 400, "invalid_parameter", "every");
  expect_error(c.Get(base + "/result?t0=soon"), 400, "invalid_parameter", "t0");
  expect_error(c.Get(base + "/result?t0=2&t1=1"), 400, "invalid_parameter", "t1");

  // CSV
  r = c.Get(base + "/result.csv");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/csv");
  EXPECT_EQ(r->get_header_value("X-Content-Type-Options"), "nosniff");
  const std::vector<std::string> rows = lines_of(r->body);
  ASSERT_EQ(rows.size(), kShortSamples + 1);
  EXPECT_EQ(rows[0], "t,left,centre,right,force,kinetic_energy,moment_ebp,moment_ibp,roof_force");
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_EQ(std::count(rows[i].begin(), rows[i].end(), ','), 8) << rows[i];
  EXPECT_EQ(std::stod(rows[2].substr(0, rows[2].find(','))), result["time"][1].get<double>());

  // HDF5, saved and opened
  r = c.Get(base + "/result.h5");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/x-hdf5");
  EXPECT_EQ(r->get_header_value("Content-Disposition"), "attachment; filename=\"" + id + ".h5\"");
  EXPECT_EQ(r->body, read_file(data_ / "jobs" / id / "result.h5"));
  const fs::path h5 = root_ / "download.h5";
  {
    std::ofstream out(h5, std::ios::binary);
    out << r->body;
  }
  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(dataset_length(file, "/time"), kShortSamples);
  EXPECT_EQ(dataset_length(file, "/force"), kShortSamples);
  for (const char* probe : {"/probes/left", "/probes/centre", "/probes/right"})
    EXPECT_EQ(dataset_length(file, probe), kShortSamples) << probe;
  EXPECT_EQ(dataset_length(file, "/snapshots/0/density"), particles);
  EXPECT_EQ(dataset_length(file, "/record/accel"), dataset_length(file, "/record/time"));
  EXPECT_GT(dataset_length(file, "/record/accel"), 0u);
  H5Fclose(file);

  // snapshots
  const json snapshots = body_of(c.Get(base + "/snapshots"));
  ASSERT_EQ(snapshots["count"], 2);
  ASSERT_EQ(snapshots["snapshots"].size(), 2u);
  EXPECT_EQ(snapshots["snapshots"][0]["index"], 0);
  EXPECT_NEAR(snapshots["snapshots"][0]["t"].get<double>(), 0.1, 1e-6);
  EXPECT_NEAR(snapshots["snapshots"][1]["t"].get<double>(), 0.2, 1e-6);
  EXPECT_EQ(snapshots["snapshots"][1]["particles"], particles);
  r = c.Get(base + "/snapshots/1");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const json snap = json::parse(r->body);
  EXPECT_EQ(snap["index"], 1);
  EXPECT_NEAR(snap["t"].get<double>(), 0.2, 1e-6);
  EXPECT_EQ(snap["position"].size(), particles);
  EXPECT_EQ(snap["velocity"].size(), particles);
  EXPECT_EQ(snap["density"].size(), particles);
  EXPECT_EQ(snap["pressure"].size(), particles);
  EXPECT_EQ(snap["position"][0].size(), 2u);
  EXPECT_FALSE(snap["surface"].empty());
  expect_error(c.Get(base + "/snapshots/2"), 404, "not_found");
  expect_error(c.Get(base + "/snapshots/first"), 404, "not_found");

  // listed, filtered
  json list = body_of(c.Get("/v1/jobs"));
  ASSERT_EQ(list["count"], 1);
  EXPECT_EQ(list["jobs"][0]["id"], id);
  EXPECT_FALSE(list["jobs"][0].contains("effective"));
  EXPECT_EQ(list["jobs"][0]["links"]["self"], base);
  EXPECT_EQ(body_of(c.Get("/v1/jobs?status=succeeded"))["count"], 1);
  EXPECT_EQ(body_of(c.Get("/v1/jobs?status=queued"))["count"], 0);
  expect_error(c.Get("/v1/jobs?status=done"), 400, "invalid_parameter", "status");

  // one log line per request and per change of state
  const std::string log = read_file(server_->log());
  EXPECT_NE(log.find("sloshd: POST /v1/jobs 202 "), std::string::npos) << log;
  EXPECT_NE(log.find("sloshd: GET " + base + "/result.csv 200 "), std::string::npos) << log;
  EXPECT_NE(log.find("sloshd: GET " + base + "/snapshots/2 404 "), std::string::npos) << log;
  for (const char* state : {" queued", " running", " succeeded"})
    EXPECT_NE(log.find("sloshd: job " + id + state), std::string::npos) << state << "\n" << log;

  // deleted with its files; the record stays
  r = c.Delete(base);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 204);
  EXPECT_FALSE(fs::exists(data_ / "jobs" / id));
  expect_error(c.Get(base), 404, "not_found");
  expect_error(c.Get(base + "/result"), 404, "not_found");
  expect_error(c.Delete(base), 404, "not_found");
  EXPECT_EQ(body_of(c.Get("/v1/records/" + record))["id"], record);
}

TEST_F(ServerTest, MultipartJobStoresItsRecordAndRuns) {
  auto c = client();
  json document = short_job({{"format", "csv"}, {"name", "pulse upload"}});
  const auto r = c.Post("/v1/jobs", httplib::MultipartFormDataItems{
                                        {"job", document.dump(), "job.json", "application/json"},
                                        {"record", pulse_csv(), "pulse.csv", "text/csv"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const std::string id = json::parse(r->body)["id"];

  const json job = wait_for(c, id, finished);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  const std::string record = job["record_id"];
  const json rec = body_of(c.Get("/v1/records/" + record));
  EXPECT_EQ(rec["name"], "pulse upload");
  EXPECT_EQ(rec["format"], "csv");
  EXPECT_EQ(rec["npts"], 101);
  EXPECT_EQ(read_file(data_ / "records" / record / "record.txt"), pulse_csv());

  // the stored job refers to the stored record
  const json stored = json::parse(read_file(data_ / "jobs" / id / "job.json"));
  EXPECT_EQ(stored["excitation"]["record"], json({{"id", record}}));
  EXPECT_EQ(body_of(c.Get("/v1/jobs/" + id + "/result"))["time"].size(), kShortSamples);

  // a record part without any record options in the job: the format is detected, the file name
  // is the name
  json bare = short_job(nullptr);
  bare["excitation"].erase("record");
  const auto r2 =
      c.Post("/v1/jobs", httplib::MultipartFormDataItems{{"job", bare.dump(), "", ""},
                                                         {"record", pulse_csv(), "pulse.csv", ""}});
  ASSERT_TRUE(r2);
  ASSERT_EQ(r2->status, 202) << r2->body;
  const json job2 = wait_for(c, json::parse(r2->body)["id"], finished);
  EXPECT_EQ(job2["status"], "succeeded");
  EXPECT_EQ(body_of(c.Get("/v1/records/" + job2["record_id"].get<std::string>()))["name"],
            "pulse.csv");
}

TEST_F(ServerTest, LinearModelJob) {
  auto c = client();
  const json document = {{"model", "linear"},
                         {"tank", tank()},
                         {"excitation", {{"record", synthetic(10.0)}}},
                         {"output", {{"interval", 0.01}}}};
  const std::string id = submit(c, document);
  const json job = wait_for(c, id, finished);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["effective"]["model"], "linear");

  const json result = body_of(c.Get("/v1/jobs/" + id + "/result"));
  EXPECT_EQ(result["model"], "linear");
  EXPECT_EQ(result["time"].size(), 1001u);
  EXPECT_EQ(result["probes"]["left"]["elevation"].size(), 1001u);
  EXPECT_EQ(result["snapshot_count"], 0);
  EXPECT_EQ(body_of(c.Get("/v1/jobs/" + id + "/snapshots"))["count"], 0);
  expect_error(c.Get("/v1/jobs/" + id + "/snapshots/0"), 404, "not_found");
  const auto csv = c.Get("/v1/jobs/" + id + "/result.csv");
  ASSERT_TRUE(csv);
  EXPECT_EQ(lines_of(csv->body).size(), 1002u);
  const auto h5 = c.Get("/v1/jobs/" + id + "/result.h5");
  ASSERT_TRUE(h5);
  EXPECT_EQ(h5->status, 200);
  EXPECT_EQ(h5->body.substr(0, 4), "\x89HDF");

  // El Centro submitted in one multipart request
  if (!fs::exists(kElCentro)) {
    GTEST_SKIP() << kElCentro << " is not there";
  }
  const json elc = {
      {"model", "linear"},
      {"tank", {{"length", 0.4}, {"breadth", 0.3}, {"height", 0.4}, {"fill_height", 0.1}}},
      {"excitation", {{"record", {{"format", "at2"}}}, {"scale_to_pga", 0.2457}}}};
  const auto r = c.Post("/v1/jobs", httplib::MultipartFormDataItems{
                                        {"job", elc.dump(), "job.json", "application/json"},
                                        {"record", read_file(kElCentro), "I-ELC180.AT2", ""}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const json done = wait_for(c, json::parse(r->body)["id"], finished);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  EXPECT_EQ(done["effective"]["excitation"]["npts"], 4000);
  EXPECT_EQ(done["effective"]["excitation"]["record"], "I-ELC180.AT2");
  EXPECT_NEAR(done["effective"]["excitation"]["pga_g"].get<double>(), 0.2457, 1e-9);
}

TEST_F(ServerTest, EnsembleJobServesItsStatisticsAndEveryMembersSeries) {
  auto c = client();
  json document = short_job(synthetic(1.0));
  document["ensemble"] = {{"members", 3}, {"seed", 5}};
  const std::string id = submit(c, document);
  const json job = wait_for(c, id, finished);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["effective"]["ensemble"]["members"], 3);

  const json result = body_of(c.Get("/v1/jobs/" + id + "/result"));
  const json& e = result.at("ensemble");
  EXPECT_EQ(e["members"], 3);
  EXPECT_EQ(e["seed"], 5);
  EXPECT_EQ(e["succeeded"], 3);
  ASSERT_EQ(e["member_peaks"].size(), 3u);
  const double mean = e["peaks"]["force"]["max_abs"]["mean"].get<double>();
  double sum = 0.0;
  for (const json& m : e["member_peaks"]) sum += m["force"]["max_abs"].get<double>();
  EXPECT_NEAR(mean, sum / 3.0, 1e-12 * sum);
  // member 0's series are the result's
  EXPECT_EQ(e["member_peaks"][0]["force"]["max_abs"], result["peaks"]["force"]["max_abs"]);
  EXPECT_EQ(result["time"].size(), kShortSamples);

  const auto h5 = c.Get("/v1/jobs/" + id + "/result.h5");
  ASSERT_TRUE(h5);
  ASSERT_EQ(h5->status, 200);
  const fs::path path = root_ / "ensemble.h5";
  std::ofstream(path, std::ios::binary) << h5->body;
  const hid_t file = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  for (const char* name : {"/ensemble/members/0/force", "/ensemble/members/2/force",
                           "/ensemble/members/2/probes/left"})
    EXPECT_EQ(dataset_length(file, name), kShortSamples) << name;
  H5Fclose(file);
  // the CSV keeps member 0: the columns of a run without an ensemble
  const auto csv = c.Get("/v1/jobs/" + id + "/result.csv");
  ASSERT_TRUE(csv);
  EXPECT_EQ(lines_of(csv->body).size(), kShortSamples + 1);
  EXPECT_EQ(lines_of(csv->body)[0], "t,left,centre,right,force,kinetic_energy,moment_ebp,moment_ibp,roof_force");
}

TEST_F(ServerTest, DivergedJobServesItsPartialResults) {
  auto c = client();
  json document = short_job(synthetic(1.0));
  document["numerics"]["max_density_deviation"] = 0.006;  // exceeded within 0.02 s
  const std::string id = submit(c, document);
  const json job = wait_for(c, id, finished);
  ASSERT_EQ(job["status"], "diverged") << job.dump();
  const std::string reason = job["reason"];
  EXPECT_NE(reason.find("density deviation"), std::string::npos) << reason;
  EXPECT_TRUE(job["error"].is_null());
  EXPECT_LT(job["sim_time"].get<double>(), 0.3);

  const json result = body_of(c.Get("/v1/jobs/" + id + "/result"));
  EXPECT_EQ(result["status"], "diverged");
  EXPECT_EQ(result["reason"], reason);
  EXPECT_LT(result["time"].size(), kShortSamples);
  EXPECT_EQ(result["force"].size(), result["time"].size());
  const auto csv = c.Get("/v1/jobs/" + id + "/result.csv");
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->status, 200);
  EXPECT_EQ(lines_of(csv->body).size(), result["time"].size() + 1);
  const auto h5 = c.Get("/v1/jobs/" + id + "/result.h5");
  ASSERT_TRUE(h5);
  EXPECT_EQ(h5->status, 200);
  EXPECT_EQ(body_of(c.Get("/v1/jobs/" + id + "/snapshots"))["count"], result["snapshot_count"]);
  EXPECT_EQ(body_of(c.Get("/v1/jobs?status=diverged"))["count"], 1);
}

TEST_F(ServerTest, CancelsARunningJobQuicklyThenDeletesIt) {
  auto c = client();
  const std::string id = submit(c, long_job());
  const std::string base = "/v1/jobs/" + id;
  const json running_job = wait_for(c, id, running);
  ASSERT_EQ(running_job["status"], "running");
  EXPECT_TRUE(std::regex_match(running_job["started"].get<std::string>(), kIsoTime));

  // no results while it runs
  for (const char* form : {"/result", "/result.csv", "/result.h5", "/snapshots", "/snapshots/0"}) {
    const std::string message = expect_error(c.Get(base + form), 409, "not_ready");
    EXPECT_NE(message.find("running"), std::string::npos) << message;
  }

  // progress becomes visible
  const json progressing = wait_for(c, id, [](const json& j) { return j["progress"] > 0.0; });
  EXPECT_GT(progressing["sim_time"].get<double>(), 0.0);
  EXPECT_GT(progressing["steps_per_second"].get<double>(), 0.0);
  EXPECT_GT(progressing["eta_seconds"].get<double>(), 0.0);

  const auto t0 = Clock::now();
  auto r = c.Delete(base);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json cancelled = json::parse(r->body);
  EXPECT_EQ(cancelled["status"], "cancelled");
  EXPECT_FALSE(cancelled["reason"].is_null());
  EXPECT_TRUE(std::regex_match(cancelled["finished"].get<std::string>(), kIsoTime));
  EXPECT_LT(cancelled["progress"].get<double>(), 0.5);
  EXPECT_LT(seconds, 5.0);  // the engine checks every 256 steps: a fraction of a second
  EXPECT_EQ(json::parse(read_file(data_ / "jobs" / id / "status.json"))["status"], "cancelled");
  EXPECT_EQ(body_of(c.Get("/healthz"))["running"], 0);

  const std::string message = expect_error(c.Get(base + "/result"), 409, "not_ready");
  EXPECT_NE(message.find("cancelled"), std::string::npos) << message;

  // a second DELETE removes it
  r = c.Delete(base);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 204);
  expect_error(c.Get(base), 404, "not_found");
  EXPECT_FALSE(fs::exists(data_ / "jobs" / id));
}

TEST_F(ServerTest, RecordInUseCannotBeDeleted) {
  auto c = client();
  const std::string record = upload_pulse(c);
  json document = long_job();
  document["excitation"] = {{"record", {{"id", record}}}, {"end", 20.0}};  // at rest after 1 s
  const std::string id = submit(c, document);
  wait_for(c, id, running);
  const std::string message = expect_error(c.Delete("/v1/records/" + record), 409, "conflict");
  EXPECT_NE(message.find(id), std::string::npos) << message;

  ASSERT_EQ(body_of(c.Delete("/v1/jobs/" + id))["status"], "cancelled");
  const auto r = c.Delete("/v1/records/" + record);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 204);
}

// A stored record used as excitation.vertical is in use too, and an unknown one is 422 naming
// the vertical record's field.
TEST_F(ServerTest, VerticalRecordByIdIsInUseAndMustExist) {
  auto c = client();
  const std::string record = upload_pulse(c);
  json document = long_job();
  document["excitation"]["vertical"] = {{"record", {{"id", record}}}, {"scale_to_pga", 0.1}};
  const std::string id = submit(c, document);
  wait_for(c, id, running);
  const json job = body_of(c.Get("/v1/jobs/" + id));
  EXPECT_EQ(job["vertical_record_id"], record);
  EXPECT_NEAR(job["effective"]["excitation"]["vertical"]["pga_g"].get<double>(), 0.1, 1e-12);
  const std::string message = expect_error(c.Delete("/v1/records/" + record), 409, "conflict");
  EXPECT_NE(message.find(id), std::string::npos) << message;
  ASSERT_EQ(body_of(c.Delete("/v1/jobs/" + id))["status"], "cancelled");

  json unknown = long_job();
  unknown["excitation"]["vertical"] = {{"record", {{"id", std::string(32, 'a')}}}};
  const auto r = c.Post("/v1/jobs", unknown.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(json::parse(r->body)["error"]["field"], "excitation.vertical.record.id") << r->body;
}

// ---- error answers

TEST_F(ServerTest, MalformedRequestsAre400) {
  auto c = client();
  expect_error(c.Post("/v1/jobs", R"({"tank": {"length": 0.4,)", "application/json"), 400,
               "invalid_json");
  expect_error(c.Post("/v1/jobs", "", "application/json"), 400, "invalid_json");

  // a multipart body that stops before its closing boundary
  const std::string truncated =
      "--XyZ\r\nContent-Disposition: form-data; name=\"job\"; filename=\"job.json\"\r\n"
      "Content-Type: application/json\r\n\r\n" +
      short_job(synthetic(1.0)).dump() +
      "\r\n--XyZ\r\nContent-Disposition: form-data; name=\"record\"";
  expect_error(c.Post("/v1/jobs", truncated, "multipart/form-data; boundary=XyZ"), 400,
               "invalid_multipart");
  expect_error(c.Post("/v1/records", truncated, "multipart/form-data; boundary=XyZ"), 400,
               "invalid_multipart");
  expect_error(c.Post("/v1/jobs", truncated, "multipart/form-data"), 400, "invalid_multipart");

  // parts missing, unknown or malformed
  expect_error(
      c.Post("/v1/jobs", httplib::MultipartFormDataItems{{"record", pulse_csv(), "p.csv", ""}}),
      400, "invalid_multipart", "job");
  expect_error(c.Post("/v1/jobs", httplib::MultipartFormDataItems{{"job", "{}", "", ""},
                                                                  {"extra", "1", "", ""}}),
               400, "invalid_multipart", "extra");
  expect_error(c.Post("/v1/jobs", httplib::MultipartFormDataItems{{"job", "{nope", "", ""}}), 400,
               "invalid_json", "job");
  EXPECT_EQ(body_of(c.Get("/v1/jobs"))["count"], 0);
  EXPECT_EQ(body_of(c.Get("/v1/records"))["count"], 0);
}

TEST_F(ServerTest, UnknownAndPathLikeIdsAre404) {
  auto c = client();
  const std::string unknown = "0123456789abcdef0123456789abcdef";
  expect_error(c.Get("/v1/jobs/" + unknown), 404, "not_found");
  expect_error(c.Delete("/v1/jobs/" + unknown), 404, "not_found");
  expect_error(c.Get("/v1/jobs/" + unknown + "/result"), 404, "not_found");
  expect_error(c.Get("/v1/jobs/" + unknown + "/result.csv"), 404, "not_found");
  expect_error(c.Get("/v1/jobs/" + unknown + "/result.h5"), 404, "not_found");
  expect_error(c.Get("/v1/jobs/" + unknown + "/snapshots"), 404, "not_found");
  expect_error(c.Get("/v1/jobs/" + unknown + "/snapshots/0"), 404, "not_found");
  expect_error(c.Get("/v1/records/" + unknown), 404, "not_found");
  expect_error(c.Delete("/v1/records/" + unknown), 404, "not_found");

  // ids that are not 32 lowercase hex digits never reach the file system
  for (const std::string& bad : std::vector<std::string>{
           "..%2F..%2Fetc%2Fpasswd", "..%2F..%2F..%2F..%2F..%2F..%2Fetc%2Fpasswd", "..", "%2e%2e",
           "0123456789ABCDEF0123456789ABCDEF", "0123456789abcdef0123456789abcdef0", "short",
           "0123456789abcdef0123456789abcde%00"}) {
    for (const std::string& path :
         std::vector<std::string>{"/v1/jobs/" + bad, "/v1/jobs/" + bad + "/result",
                                  "/v1/jobs/" + bad + "/result.h5", "/v1/records/" + bad}) {
      SCOPED_TRACE(path);
      const std::string message = expect_error(c.Get(path), 404, "not_found");
      if (bad.find("%2F") == std::string::npos) {  // the others match no route at all
        EXPECT_NE(message.find("32 lowercase hexadecimal digits"), std::string::npos) << message;
      }
      // jobs and records have DELETE (the id is then refused: 404); results have none (405),
      // whatever the id, where the path is one of theirs ([^/]+ in place of the id)
      const bool result_route =
          path.find("/result") != std::string::npos && bad.find("%2F") == std::string::npos;
      if (result_route) {
        expect_error(c.Delete(path), 405, "method_not_allowed");
      } else {
        expect_error(c.Delete(path), 404, "not_found");
      }
    }
  }
  expect_error(c.Get("/v1/jobs/../../etc/passwd"), 404, "not_found");

  // a record id in a job document is checked the same way
  for (const std::string& bad : std::vector<std::string>{"../../etc/passwd", unknown}) {
    const std::string message =
        expect_error(c.Post("/v1/jobs", short_job({{"id", bad}}).dump(), "application/json"), 422,
                     "invalid_field", "excitation.record.id");
    EXPECT_NE(message.find("no record"), std::string::npos) << message;
  }
  EXPECT_TRUE(fs::exists("/etc/passwd"));
}

TEST_F(ServerTest, InvalidValuesAre422WithTheField) {
  auto c = client();
  json bad = short_job(synthetic(1.0));
  bad["tank"]["fill_height"] = 0.45;
  std::string message = expect_error(c.Post("/v1/jobs", bad.dump(), "application/json"), 422,
                                     "invalid_field", "tank.fill_height");
  EXPECT_NE(message.find("tank.height"), std::string::npos) << message;

  bad = short_job(synthetic(1.0));
  bad["tnak"] = bad["tank"];
  expect_error(c.Post("/v1/jobs", bad.dump(), "application/json"), 422, "invalid_field", "tnak");

  bad = short_job(synthetic(1.0));
  bad["output"]["probes"] = {{{"name", "outside"}, {"x", 0.5}}};
  expect_error(c.Post("/v1/jobs", bad.dump(), "application/json"), 422, "invalid_field",
               "output.probes[0].x");

  // files on the server are not for clients to name
  message = expect_error(
      c.Post("/v1/jobs", short_job({{"format", "at2"}, {"path", "/etc/passwd"}}).dump(),
             "application/json"),
      422, "invalid_field", "excitation.record.path");
  EXPECT_NE(message.find("upload"), std::string::npos) << message;

  expect_error(c.Post("/v1/jobs", "[1, 2]", "application/json"), 422, "invalid_field",
               "(document)");
  message = expect_error(
      c.Post("/v1/jobs", short_job({{"format", "csv"}, {"data", "time,accel\n0,x\n"}}).dump(),
             "application/json"),
      422, "invalid_field", "excitation.record.data");
  EXPECT_NE(message.find("line 2"), std::string::npos) << message;

  // a record part that is not a record, and record options that contradict the part
  message = expect_error(
      c.Post("/v1/jobs", httplib::MultipartFormDataItems{{"job", short_job(nullptr).dump(), "", ""},
                                                         {"record", "time,accel\n0,0\n0.01,zz\n",
                                                          "r.csv", ""}}),
      422, "invalid_record", "record");
  EXPECT_NE(message.find("line 3"), std::string::npos) << message;
  expect_error(
      c.Post("/v1/jobs",
             httplib::MultipartFormDataItems{{"job", short_job(synthetic(1.0)).dump(), "", ""},
                                             {"record", pulse_csv(), "r.csv", ""}}),
      422, "invalid_field", "excitation.record.synthetic");
  EXPECT_EQ(body_of(c.Get("/v1/jobs"))["count"], 0);
  EXPECT_EQ(body_of(c.Get("/v1/records"))["count"], 0);
}

// ---- limits

TEST(ServerLimits, OverTheLimitsIs413Or422NamingTheLimit) {
  const fs::path root = make_temp_dir();
  {
    Sloshd server(root / "var", {"--workers", "1", "--max-body-bytes", "20000", "--max-particles",
                                 "500", "--max-duration", "5", "--max-record-points", "1000"});
    auto c = server.client();

    // the body
    const std::string big(30000, '0');
    std::string message = expect_error(c.Post("/v1/records", big, "text/plain"), 413, "too_large");
    EXPECT_NE(message.find("max_body_bytes = 20000"), std::string::npos) << message;
    json padded = short_job(synthetic(1.0));
    padded["excitation"]["record"] = {{"dt", 0.01}, {"accel", std::vector<double>(5000, 0.001)}};
    message = expect_error(c.Post("/v1/jobs", padded.dump(), "application/json"), 413, "too_large");
    EXPECT_NE(message.find("max_body_bytes"), std::string::npos) << message;
    expect_error(c.Post("/v1/jobs",
                        httplib::MultipartFormDataItems{{"job", short_job(nullptr).dump(), "", ""},
                                                        {"record", big, "big.csv", ""}}),
                 413, "too_large");

    // particles, simulated duration, record samples
    json job = short_job(synthetic(1.0));
    job["numerics"]["particles_x"] = 60;  // 60 x 15 = 900
    message = expect_error(c.Post("/v1/jobs", job.dump(), "application/json"), 422, "invalid_field",
                           "numerics.particles_x");
    EXPECT_NE(message.find("max_particles = 500"), std::string::npos) << message;
    job = short_job({{"dt", 0.01}, {"accel", std::vector<double>(700, 0.001)}});
    job["excitation"].erase("end");  // the whole 7 s
    message = expect_error(c.Post("/v1/jobs", job.dump(), "application/json"), 422, "invalid_field",
                           "excitation.end");
    EXPECT_NE(message.find("max_duration"), std::string::npos) << message;
    std::string column;
    for (int k = 0; k < 1200; ++k) column += "0.01\n";
    message = expect_error(c.Post("/v1/records?dt=0.01", column, "text/plain"), 422,
                           "invalid_field", "record");
    EXPECT_NE(message.find("max_record_points = 1000"), std::string::npos) << message;

    // under the limits all is well
    const auto r = c.Post("/v1/jobs", short_job(synthetic(1.0)).dump(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 202) << r->body;
    EXPECT_EQ(server.stop(), 0);
  }
  fs::remove_all(root);
}

TEST(ServerLimits, FullQueueIs429WithRetryAfter) {
  const fs::path root = make_temp_dir();
  {
    Sloshd server(root / "var", {"--workers", "1", "--queue-size", "1"});
    auto c = server.client();
    const std::string first = submit(c, long_job());
    wait_for(c, first, running);
    const std::string second = submit(c, long_job());  // waits in the queue

    const auto r = c.Post("/v1/jobs", long_job().dump(), "application/json");
    const std::string message = expect_error(r, 429, "queue_full");
    EXPECT_NE(message.find("queue_size = 1"), std::string::npos) << message;
    ASSERT_TRUE(r->has_header("Retry-After"));
    const int retry = std::stoi(r->get_header_value("Retry-After"));
    EXPECT_GE(retry, 1);
    EXPECT_LE(retry, 60);
    const json health = body_of(c.Get("/healthz"));
    EXPECT_EQ(health["queue_depth"], 1);
    EXPECT_EQ(health["running"], 1);
    EXPECT_EQ(body_of(c.Get("/v1/jobs"))["count"], 2);

    // a queued job is cancelled at once and frees its place
    const json cancelled = body_of(c.Delete("/v1/jobs/" + second));
    EXPECT_EQ(cancelled["status"], "cancelled");
    EXPECT_TRUE(cancelled["started"].is_null());
    EXPECT_EQ(body_of(c.Get("/healthz"))["queue_depth"], 0);
    const std::string third = submit(c, long_job());
    EXPECT_EQ(body_of(c.Get("/v1/jobs/" + third))["status"], "queued");

    EXPECT_EQ(body_of(c.Delete("/v1/jobs/" + first))["status"], "cancelled");
    EXPECT_EQ(server.stop(), 0);
  }
  fs::remove_all(root);
}

// ---- restart

TEST(ServerRestart, FindsEverythingAgainAndFinishesInterruptedJobs) {
  const fs::path root = make_temp_dir();
  const fs::path data = root / "var";
  std::string record, done, interrupted, waiting, csv;
  json result;
  {
    Sloshd server(data, {"--workers", "1"});
    auto c = server.client();
    record = upload_pulse(c);
    done = submit(c, short_job({{"id", record}}));
    ASSERT_EQ(wait_for(c, done, finished)["status"], "succeeded");
    result = body_of(c.Get("/v1/jobs/" + done + "/result"));
    csv = c.Get("/v1/jobs/" + done + "/result.csv")->body;

    interrupted = submit(c, medium_job());
    waiting = submit(c, short_job({{"id", record}}));
    ASSERT_EQ(wait_for(c, interrupted, running)["status"], "running");
    EXPECT_EQ(server.stop(), 0) << read_file(server.log());
  }
  // on disk: the running job is queued again, the waiting one still queued
  EXPECT_EQ(json::parse(read_file(data / "jobs" / interrupted / "status.json"))["status"],
            "queued");
  EXPECT_EQ(json::parse(read_file(data / "jobs" / waiting / "status.json"))["status"], "queued");
  {
    Sloshd server(data, {"--workers", "1"});
    auto c = server.client();
    const json records = body_of(c.Get("/v1/records"));
    ASSERT_EQ(records["count"], 1);
    EXPECT_EQ(records["records"][0]["id"], record);
    EXPECT_EQ(records["records"][0]["npts"], 101);

    const json old = body_of(c.Get("/v1/jobs/" + done));
    EXPECT_EQ(old["status"], "succeeded");
    EXPECT_EQ(body_of(c.Get("/v1/jobs/" + done + "/result")), result);
    EXPECT_EQ(c.Get("/v1/jobs/" + done + "/result.csv")->body, csv);
    EXPECT_EQ(c.Get("/v1/jobs/" + done + "/result.h5")->status, 200);
    EXPECT_EQ(body_of(c.Get("/v1/jobs/" + done + "/snapshots"))["count"], 2);
    EXPECT_EQ(body_of(c.Get("/v1/jobs/" + done + "/snapshots/0"))["position"].size(),
              old["effective"]["particles"].get<std::size_t>());

    // both interrupted jobs run to completion, in their order
    const json second = wait_for(c, interrupted, finished, 120.0);
    EXPECT_EQ(second["status"], "succeeded") << second.dump();
    EXPECT_EQ(second["progress"], 1.0);
    const json third = wait_for(c, waiting, finished, 60.0);
    EXPECT_EQ(third["status"], "succeeded") << third.dump();
    EXPECT_LE(second["finished"].get<std::string>(), third["started"].get<std::string>());
    EXPECT_EQ(body_of(c.Get("/v1/jobs/" + waiting + "/result"))["time"], result["time"]);
    EXPECT_EQ(body_of(c.Get("/v1/jobs?status=succeeded"))["count"], 3);
    EXPECT_EQ(server.stop(), 0);
    EXPECT_NE(read_file(server.log()).find("3 jobs, 2 queued"), std::string::npos)
        << read_file(server.log());
  }
  fs::remove_all(root);
}

// ---- configuration

TEST(ServerCommandLine, EnvironmentMirrorsTheFlagsAndFlagsWin) {
  const fs::path root = make_temp_dir();
  {
    // SLOSH_PORT would be refused (a privileged port is not ours); --port 0 wins over it
    Sloshd server(root / "ignored", {"--port", "0"},
                  {"SLOSH_WORKERS=3", "SLOSH_DATA_DIR=" + (root / "from-env").string(),
                   "SLOSH_PORT=1", "SLOSH_HOST=127.0.0.1"});
    auto c = server.client();
    EXPECT_EQ(body_of(c.Get("/healthz"))["workers"], 3);
    EXPECT_EQ(server.stop(), 0);
  }
  EXPECT_TRUE(fs::exists(root / "ignored" / "jobs"));  // --data-dir won as well
  EXPECT_FALSE(fs::exists(root / "from-env"));
  {
    Sloshd server(root / "var", {"--workers", "2"}, {"SLOSH_WORKERS=3"});
    EXPECT_EQ(body_of(server.client().Get("/healthz"))["workers"], 2);
  }
  fs::remove_all(root);
}

TEST(ServerCommandLine, BadFlagsExitWithUsage) {
  std::string output;
  EXPECT_EQ(run_sloshd({"--help"}, output), 0);
  EXPECT_NE(output.find("usage: sloshd"), std::string::npos) << output;
  EXPECT_NE(output.find("--token-file PATH"), std::string::npos) << output;
  EXPECT_EQ(run_sloshd({"--bogus", "1"}, output), 2);
  EXPECT_NE(output.find("unknown option --bogus"), std::string::npos) << output;
  EXPECT_EQ(run_sloshd({"--workers", "0"}, output), 2);
  EXPECT_NE(output.find("--workers"), std::string::npos) << output;
  EXPECT_EQ(run_sloshd({"--port", "http"}, output), 2);
  EXPECT_EQ(run_sloshd({"--max-duration"}, output), 2);
  EXPECT_NE(output.find("needs a value"), std::string::npos) << output;

  // the connection limits: each flag in --help, a bad value named, the share within the whole
  for (const char* flag : {"--header-timeout S", "--body-timeout S", "--max-connections N",
                           "--max-connections-per-client N"}) {
    EXPECT_EQ(run_sloshd({"--help"}, output), 0);
    EXPECT_NE(output.find(flag), std::string::npos) << flag;
  }
  EXPECT_EQ(run_sloshd({"--header-timeout", "0"}, output), 2);
  EXPECT_NE(output.find("--header-timeout must be a positive number, got '0'"), std::string::npos)
      << output;
  EXPECT_EQ(run_sloshd({"--body-timeout", "1e9"}, output), 2);
  EXPECT_NE(output.find("--body-timeout must be at most 86400 s"), std::string::npos) << output;
  EXPECT_EQ(run_sloshd({"--max-connections", "0"}, output), 2);
  EXPECT_NE(output.find("--max-connections must be in [1, 100000]"), std::string::npos) << output;
  EXPECT_EQ(run_sloshd({"--max-connections", "16", "--max-connections-per-client", "32"}, output),
            2);
  EXPECT_NE(output.find("--max-connections-per-client (32) must not exceed --max-connections (16)"),
            std::string::npos)
      << output;
}

// Each connection limit is stated with its flag and its default where users look: the command
// line of docs/usage.md, OpenAPI's x-connection-limits and --help.
TEST(ServerCommandLine, ConnectionLimitsAreStatedWithTheirDefaults) {
  const slosh::server::ConnectionLimits defaults;
  const std::string readme = read_file(fs::path(SLOSH_SOURCE_DIR) / "docs/usage.md");
  const std::string openapi = read_file(fs::path(SLOSH_SOURCE_DIR) / "api/openapi.yaml");
  std::string help;
  ASSERT_EQ(run_sloshd({"--help"}, help), 0);
  const auto text = [](double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  };
  const std::pair<std::string, std::string> limits[] = {
      {"--header-timeout", text(defaults.header_timeout)},
      {"--body-timeout", text(defaults.body_timeout)},
      {"--max-connections", text(defaults.max_connections)},
      {"--max-connections-per-client", text(defaults.max_connections_per_client)}};
  for (const auto& [flag, value] : limits) {
    EXPECT_NE(readme.find("[" + flag + " " + value + "]"), std::string::npos) << flag;
    EXPECT_NE(openapi.find("{flag: " + flag + ", default: " + value), std::string::npos) << flag;
    const std::size_t at = help.find("  " + flag + " ");
    ASSERT_NE(at, std::string::npos) << flag;
    EXPECT_NE(help.find("(" + value + (flag == "--max-connections-per-client" ? ";" : ")"), at),
              std::string::npos)
        << flag << " in --help:\n"
        << help;
  }
}

// --executor slurm without Slurm's tools on PATH stops at start, saying why, instead of taking
// jobs that would all fail.
TEST(SloshdCommandLine, SlurmExecutorWithoutSbatchStopsAtStart) {
  const fs::path data = make_temp_dir();
  const char* path = std::getenv("PATH");
  const std::string saved = path ? path : "";
  setenv("PATH", "/nonexistent", 1);
  std::string output;
  const int status = run_sloshd(
      {"--port", "0", "--data-dir", data.string(), "--executor", "slurm"}, output);
  setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(status, 1) << output;
  EXPECT_NE(output.find("sbatch --version failed"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(data / "jobs")) << "nothing is written before the check";
  fs::remove_all(data);
}

// ---- authentication

// The answer is 401 unauthorized with the JSON error body and a Bearer challenge.
void expect_unauthorized(const httplib::Result& r, const std::string& what) {
  SCOPED_TRACE(what);
  expect_error(r, 401, "unauthorized");
  if (r) {
    EXPECT_EQ(r->get_header_value("WWW-Authenticate").rfind("Bearer", 0), 0u);
  }
}

httplib::Headers authorization(const std::string& value) {
  if (value.empty()) return {};
  return {{"Authorization", value}};
}

TEST(ServerAuth, TokenFromTheEnvironmentGuardsEveryEndpointButHealthz) {
  const fs::path root = make_temp_dir();
  const std::string token = "t0ken-Of-the-env";
  std::string record_id;
  {
    Sloshd server(root / "var", {}, {"SLOSH_TOKEN=" + token});
    auto c = server.client();  // one client: a 401 must not spoil its next request

    // the liveness probe stays open, with or without a token
    for (const char* header : {"", "Bearer wrong"}) {
      const auto r = c.Get("/healthz", authorization(header));
      ASSERT_TRUE(r);
      EXPECT_EQ(r->status, 200) << header;
      EXPECT_EQ(body_of(r)["status"], "ok");
    }

    const std::string refused[] = {"",
                                   "Bearer wrong-token-of-the-env",
                                   "Bearer " + token.substr(0, token.size() - 1),  // a prefix
                                   "Bearer " + token + "x",                        // an extension
                                   "Bearer ",
                                   token,                             // no scheme
                                   "Basic dDBrZW4tT2YtdGhlLWVudg==",  // the token, base64
                                   "Basic " + token};
    for (const std::string& header : refused) {
      const std::string what = "Authorization: '" + header + "'";
      expect_unauthorized(c.Get("/v1/version", authorization(header)), "GET /v1/version " + what);
      expect_unauthorized(c.Get("/v1/jobs", authorization(header)), "GET /v1/jobs " + what);
      expect_unauthorized(
          c.Post("/v1/records?format=csv", authorization(header), pulse_csv(), "text/plain"),
          "POST /v1/records " + what);
    }
    // nothing was stored by the refused uploads
    const std::string bearer = "Bearer " + token;
    auto r = c.Get("/v1/records", authorization(bearer));
    ASSERT_TRUE(r);
    EXPECT_EQ(body_of(r)["count"], 0);
    // the other routes, unknown ones too (so that they cannot be probed), and other methods
    expect_unauthorized(c.Get("/v1/openapi.yaml"), "GET /v1/openapi.yaml");
    expect_unauthorized(c.Get("/v1/records"), "GET /v1/records");
    expect_unauthorized(c.Get("/v1/nothing"), "GET /v1/nothing");
    expect_unauthorized(c.Delete("/v1/jobs/00000000000000000000000000000000"), "DELETE a job");
    expect_unauthorized(c.Post("/v1/jobs", short_job(synthetic(1.0)).dump(), "application/json"),
                        "POST /v1/jobs");
    expect_unauthorized(c.Post("/healthz", "{}", "application/json"), "POST /healthz");
    expect_unauthorized(c.Put("/v1/jobs", "{}", "application/json"), "PUT /v1/jobs");
    // with the token, a method the resource lacks is 405 (the token is checked first)
    const auto lacking =
        c.Put("/v1/jobs", authorization("Bearer " + token), "{}", "application/json");
    expect_error(lacking, 405, "method_not_allowed");
    if (lacking) {
      EXPECT_EQ(lacking->get_header_value("Allow"), "GET, HEAD, POST");
    }

    // the right token
    r = c.Get("/v1/version", authorization(bearer));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(body_of(r)["api"], "v1");
    r = c.Get("/v1/jobs", authorization(bearer));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(body_of(r)["count"], 0);
    r = c.Post("/v1/records?format=csv&name=pulse", authorization(bearer), pulse_csv(),
               "text/plain");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 201) << r->body;
    record_id = body_of(r).value("id", "");
    r = c.Get("/v1/records/" + record_id, authorization("bearer " + token));  // any case
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    // a wrong one after the right one is still refused
    expect_unauthorized(c.Get("/v1/records/" + record_id, authorization("Bearer nope")),
                        "GET /v1/records/{id}, wrong token");
    EXPECT_EQ(server.stop(), 0);

    // the log has every request but never the token
    const std::string log = read_file(server.log());
    EXPECT_NE(log.find("GET /v1/version 401"), std::string::npos) << log;
    EXPECT_NE(log.find("GET /v1/version 200"), std::string::npos) << log;
    EXPECT_NE(log.find("POST /v1/records 201"), std::string::npos) << log;
    EXPECT_EQ(log.find(token), std::string::npos) << log;
    EXPECT_EQ(log.find("Authorization"), std::string::npos) << log;
    EXPECT_EQ(log.find("Bearer wrong"), std::string::npos) << log;
  }
  fs::remove_all(root);
}

TEST(ServerAuth, TokenFileWinsOverTheEnvironment) {
  const fs::path root = make_temp_dir();
  const fs::path token_file = root / "token";
  std::ofstream(token_file) << "t0ken-of-the-file \r\nnot part of it\n";
  {
    Sloshd server(root / "var", {"--token-file", token_file.string()},
                  {"SLOSH_TOKEN=t0ken-of-the-env"});
    auto c = server.client();
    expect_unauthorized(c.Get("/v1/version", authorization("Bearer t0ken-of-the-env")),
                        "the environment's token");
    expect_unauthorized(c.Get("/v1/version", authorization("Bearer t0ken-of-the-fil")),
                        "a prefix of the file's token");
    expect_unauthorized(c.Get("/v1/version"), "no token");
    auto r = c.Get("/v1/version", authorization("Bearer t0ken-of-the-file"));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    r = c.Post("/v1/records?format=csv", authorization("Bearer t0ken-of-the-file"), pulse_csv(),
               "text/plain");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 201) << r->body;
    r = c.Get("/healthz");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(server.stop(), 0);
    EXPECT_EQ(read_file(server.log()).find("t0ken-of-the-file"), std::string::npos);
  }
  {
    // --token-file=PATH as well, without SLOSH_TOKEN
    Sloshd server(root / "var", {"--token-file=" + token_file.string()});
    auto c = server.client();
    expect_unauthorized(c.Get("/v1/records"), "no token");
    const auto r = c.Get("/v1/records", authorization("Bearer t0ken-of-the-file"));
    ASSERT_TRUE(r);
    EXPECT_EQ(body_of(r)["count"], 1);  // the record of the first run
  }
  fs::remove_all(root);
}

TEST(ServerAuth, WithoutATokenEverythingIsOpen) {
  const fs::path root = make_temp_dir();
  {
    // an empty SLOSH_TOKEN sets no token; an Authorization header is then ignored
    Sloshd server(root / "var", {}, {"SLOSH_TOKEN="});
    auto c = server.client();
    for (const char* header : {"", "Bearer anything", "Basic Zm9vOmJhcg=="}) {
      const auto r = c.Get("/v1/version", authorization(header));
      ASSERT_TRUE(r);
      EXPECT_EQ(r->status, 200) << header;
    }
    const auto r = c.Post("/v1/records?format=csv", pulse_csv(), "text/plain");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 201) << r->body;
  }
  fs::remove_all(root);
}

TEST(ServerAuth, AnEmptyOrUnreadableTokenFileExits2NamingIt) {
  const fs::path root = make_temp_dir();
  const fs::path data = root / "var";
  std::string output;
  for (const std::string& text : {std::string(), std::string("\n"), std::string("  \n"),
                                  std::string("\nt0ken-on-the-second-line\n")}) {
    const fs::path token_file = root / "empty-token";
    std::ofstream(token_file, std::ios::trunc) << text;
    EXPECT_EQ(run_sloshd(
                  {"--port", "0", "--data-dir", data.string(), "--token-file", token_file.string()},
                  output),
              2)
        << output;
    EXPECT_NE(output.find(token_file.string()), std::string::npos) << output;
    EXPECT_NE(output.find("empty"), std::string::npos) << output;
    EXPECT_EQ(output.find("listening"), std::string::npos) << output;
  }
  const fs::path missing = root / "no-such-token";
  EXPECT_EQ(
      run_sloshd({"--port", "0", "--data-dir", data.string(), "--token-file", missing.string()},
                 output),
      2)
      << output;
  EXPECT_NE(output.find(missing.string()), std::string::npos) << output;
  EXPECT_EQ(run_sloshd({"--token-file", ""}, output), 2) << output;
  EXPECT_NE(output.find("--token-file"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(data));  // it stopped before touching the data directory
  fs::remove_all(root);
}

TEST(ServerRestart, JobsOverTighterLimitsFailWithTheReason) {
  const fs::path root = make_temp_dir();
  const fs::path data = root / "var";
  std::string id, blocker_id;
  {
    Sloshd server(data, {"--workers", "1"});
    auto c = server.client();
    const std::string blocker = submit(c, long_job());
    wait_for(c, blocker, running);
    id = submit(c, short_job(synthetic(1.0)));  // 144 particles, queued behind the blocker
    EXPECT_EQ(server.stop(), 0);
    blocker_id = blocker;
  }
  {
    Sloshd server(data, {"--workers", "1", "--max-particles", "100"});
    auto c = server.client();
    const json blocker = wait_for(c, blocker_id, finished);
    EXPECT_EQ(blocker["status"], "failed") << blocker.dump();
    const json job = wait_for(c, id, finished);
    ASSERT_EQ(job["status"], "failed") << job.dump();
    const std::string error = job["error"];
    EXPECT_NE(error.find("max_particles = 100"), std::string::npos) << error;
    const std::string message = expect_error(c.Get("/v1/jobs/" + id + "/result"), 409, "not_ready");
    EXPECT_NE(message.find("failed"), std::string::npos) << message;
    EXPECT_EQ(server.stop(), 0);
  }
  fs::remove_all(root);
}

}  // namespace

// ---- hostile and broken input, table-driven (issue 5)

namespace {

struct Hostile {
  const char* name;
  const char* method;  // POST or GET or DELETE
  std::string path;
  std::string content_type;
  std::string body;
  int status;
  const char* code;
  std::string field;  // empty: not checked
};

// A job document with one value replaced (path of keys; the last may be new).
std::string job_with(const std::vector<std::string>& keys, const json& value) {
  json doc = short_job(synthetic(1.0));
  json* at = &doc;
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) at = &(*at)[keys[k]];
  (*at)[keys.back()] = value;
  return doc.dump();
}

std::string nested(int depth) {
  return std::string(static_cast<std::size_t>(depth), '[') +
         std::string(static_cast<std::size_t>(depth), ']');
}

std::string csv_record(const std::string& rows) { return "time,accel\n" + rows; }

}  // namespace

TEST_F(ServerTest, HostileInputsGetTheRight4xxAndChangeNothing) {
  auto c = client();
  // something stored beforehand, which must survive unchanged
  const json record = body_of(c.Post("/v1/records?format=csv", pulse_csv(), "text/plain"));
  const std::string before_records = c.Get("/v1/records")->body;
  const std::string before_jobs = c.Get("/v1/jobs")->body;
  const std::string j = "application/json", t = "text/plain";
  const std::vector<Hostile> table = {
      // malformed and deeply nested JSON
      {"truncated json", "POST", "/v1/jobs", j, R"({"tank": {"length": 0.4)", 400, "invalid_json", ""},
      {"trailing garbage", "POST", "/v1/jobs", j, short_job(synthetic(1.0)).dump() + "}}", 400, "invalid_json", ""},
      {"nested 10000 deep", "POST", "/v1/jobs", j, nested(10000), 422, "invalid_field", "(document)"},
      {"not an object", "POST", "/v1/jobs", j, "42", 422, "invalid_field", "(document)"},
      {"NaN literal", "POST", "/v1/jobs", j, R"({"tank": {"length": NaN}})", 400, "invalid_json", ""},
      {"Infinity literal", "POST", "/v1/jobs", j, R"({"tank": {"length": Infinity}})", 400, "invalid_json", ""},
      {"empty body", "POST", "/v1/jobs", j, "", 400, "invalid_json", ""},
      // wrong types, non-finite and out-of-range numbers
      {"length as string", "POST", "/v1/jobs", j, job_with({"tank", "length"}, "0.4"), 422, "invalid_field", "tank.length"},
      {"length null", "POST", "/v1/jobs", j, job_with({"tank", "length"}, nullptr), 422, "invalid_field", "tank.length"},
      {"tank as array", "POST", "/v1/jobs", j, job_with({"tank"}, json::array({1, 2})), 422, "invalid_field", "tank"},
      {"huge number", "POST", "/v1/jobs", j, job_with({"tank", "length"}, 1e308), 422, "invalid_field", "tank.length"},
      {"negative length", "POST", "/v1/jobs", j, job_with({"tank", "length"}, -0.4), 422, "invalid_field", "tank.length"},
      {"zero height", "POST", "/v1/jobs", j, job_with({"tank", "height"}, 0), 422, "invalid_field", "tank.height"},
      {"zero fill", "POST", "/v1/jobs", j, job_with({"tank", "fill_height"}, 0), 422, "invalid_field", "tank.fill_height"},
      {"fill at the height", "POST", "/v1/jobs", j, job_with({"tank", "fill_height"}, 0.4), 422, "invalid_field", "tank.fill_height"},
      {"fill above the height", "POST", "/v1/jobs", j, job_with({"tank", "fill_height"}, 0.45), 422, "invalid_field", "tank.fill_height"},
      {"negative density", "POST", "/v1/jobs", j, job_with({"fluid", "density"}, -1000), 422, "invalid_field", "fluid.density"},
      {"absurd particles", "POST", "/v1/jobs", j, job_with({"numerics", "particles_x"}, 100000), 422, "invalid_field", "numerics.particles_x"},
      {"fractional particles", "POST", "/v1/jobs", j, job_with({"numerics", "particles_x"}, 24.5), 422, "invalid_field", "numerics.particles_x"},
      {"zero dt", "POST", "/v1/jobs", j, job_with({"numerics", "dt"}, 0), 422, "invalid_field", "numerics.dt"},
      {"absurd duration", "POST", "/v1/jobs", j, job_with({"excitation", "record"}, synthetic(1e9)), 422, "invalid_field", "excitation.record.synthetic.duration"},
      {"end before start", "POST", "/v1/jobs", j, job_with({"excitation", "end"}, -1), 422, "invalid_field", "excitation.end"},
      {"unknown top-level field", "POST", "/v1/jobs", j, job_with({"tnak"}, 1), 422, "invalid_field", "tnak"},
      {"unknown numerics field", "POST", "/v1/jobs", j, job_with({"numerics", "warp_drive"}, true), 422, "invalid_field", "numerics.warp_drive"},
      {"unknown model", "POST", "/v1/jobs", j, job_with({"model"}, "cfd"), 422, "invalid_field", "model"},
      {"probe outside", "POST", "/v1/jobs", j, job_with({"output", "probes"}, json::array({{{"name", "p"}, {"x", 9}}})), 422, "invalid_field", "output.probes[0].x"},
      {"probe name with slash", "POST", "/v1/jobs", j, job_with({"output", "probes"}, json::array({{{"name", "../x"}, {"x", 0.1}}})), 422, "invalid_field", "output.probes[0].name"},
      {"server path record", "POST", "/v1/jobs", j, job_with({"excitation", "record"}, {{"format", "at2"}, {"path", "../../etc/passwd"}}), 422, "invalid_field", "excitation.record.path"},
      {"path-like record id", "POST", "/v1/jobs", j, job_with({"excitation", "record"}, {{"id", "../../etc/passwd"}}), 422, "invalid_field", "excitation.record.id"},
      // records with NaN, text, too few points, a non-monotonic time, a zero DT, a giant header
      {"record with NaN", "POST", "/v1/records?format=csv", t, csv_record("0,0\n0.01,nan\n0.02,0\n"), 422, "invalid_record", ""},
      {"record with text", "POST", "/v1/records?format=csv", t, csv_record("0,0\n0.01,abc\n"), 422, "invalid_record", ""},
      {"record of one point", "POST", "/v1/records?format=csv", t, csv_record("0,0\n"), 422, "invalid_record", ""},
      {"non-monotonic time", "POST", "/v1/records?format=csv", t, csv_record("0,0\n0.02,0.1\n0.01,0\n"), 422, "invalid_record", ""},
      {"AT2 with DT zero", "POST", "/v1/records?format=at2", t, "a\nb\nc\nNPTS=  3, DT= 0.0 SEC\n 0 0.1 0\n", 422, "invalid_record", ""},
      {"AT2 giant header", "POST", "/v1/records?format=at2", t, std::string(100000, 'x') + "\nb\nc\nNPTS=  3, DT= .01 SEC\n 0 0.1 0\n", 422, "invalid_record", ""},
      {"empty record", "POST", "/v1/records?format=csv", t, "", 422, "invalid_record", ""},
      {"unknown record format", "POST", "/v1/records?format=xls", t, pulse_csv(), 400, "invalid_parameter", "format"},
      // truncated multipart, wrong content types
      {"truncated multipart", "POST", "/v1/jobs", "multipart/form-data; boundary=B", "--B\r\nContent-Disposition: form-data; name=\"job\"\r\n\r\n{", 400, "invalid_multipart", ""},
      {"multipart without boundary", "POST", "/v1/records", "multipart/form-data", "--B\r\n", 400, "invalid_multipart", ""},
      {"xml job", "POST", "/v1/jobs", "application/xml", "<job/>", 415, "unsupported_media_type", "Content-Type"},
      {"image job", "POST", "/v1/jobs", "image/png", "\x89PNG", 415, "unsupported_media_type", "Content-Type"},
      // path-like and malformed ids, bad query parameters
      {"path-like job id", "GET", "/v1/jobs/..%2F..%2Fetc%2Fpasswd", "", "", 404, "not_found", ""},
      {"path-like record id", "GET", "/v1/records/..%2F..%2Fetc%2Fpasswd", "", "", 404, "not_found", ""},
      {"delete path-like id", "DELETE", "/v1/jobs/..%2Fvar", "", "", 404, "not_found", ""},
      {"upper-case hex id", "GET", "/v1/jobs/" + std::string(32, 'A'), "", "", 404, "not_found", ""},
      {"bad status filter", "GET", "/v1/jobs?status=exploded", "", "", 400, "invalid_parameter", "status"},
  };
  ASSERT_GE(table.size(), 40u);
  for (const Hostile& h : table) {
    SCOPED_TRACE(h.name);
    httplib::Result r = std::string(h.method) == "POST"   ? c.Post(h.path, h.body, h.content_type)
                        : std::string(h.method) == "GET" ? c.Get(h.path)
                                                         : c.Delete(h.path);
    expect_error(r, h.status, h.code, h.field.empty() ? std::string() : h.field);
    // the server is still healthy after every one of them
    ASSERT_EQ(c.Get("/healthz")->status, 200);
  }
  // nothing stored changed
  EXPECT_EQ(c.Get("/v1/records")->body, before_records);
  EXPECT_EQ(c.Get("/v1/jobs")->body, before_jobs);
  EXPECT_EQ(body_of(c.Get("/v1/records/" + record["id"].get<std::string>()))["npts"], record["npts"]);
}
