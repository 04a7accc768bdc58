// Fault tests of sloshd, each against the real server started as a child process on loopback:
// kill -9 while a job runs and while its results are being written, a restart on the same data
// directory (every accepted job is there and runs to completion or keeps its finished result;
// no truncated or corrupt file is ever served, and what is served equals an uninterrupted run),
// and SIGTERM (new jobs answered 503 with a JSON error, the running job finished within
// --drain-seconds or queued again, exit status 0).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/sloshd_process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using slosh::test_support::Clock;
using slosh::test_support::make_temp_dir;
using slosh::test_support::read_file;
using slosh::test_support::SloshdProcess;

// ---- jobs

json tank() { return {{"length", 0.4}, {"height", 0.4}, {"fill_height", 0.1}}; }

json synthetic(double duration, int seed = 1) {
  return {{"synthetic", {{"duration", duration}, {"dt", 0.01}, {"pga_g", 0.2}, {"seed", seed}}}};
}

// 0.3 s of a coarse tank (24 x 6 particles): a fraction of a second to run
json quick_job(int seed = 1) {
  return {{"tank", tank()},
          {"excitation", {{"record", synthetic(1.0, seed)}, {"end", 0.3}}},
          {"numerics", {{"particles_x", 24}}},
          {"output", {{"interval", 0.02}, {"snapshots", {0.1, 0.2}}}}};
}

// 8 s of the coarse tank: one to three seconds of work, long enough to be interrupted
json medium_job() {
  return {{"tank", tank()},
          {"excitation", {{"record", synthetic(10.0)}, {"end", 8.0}}},
          {"numerics", {{"particles_x", 24}}},
          {"output", {{"interval", 0.05}}}};
}

// The paper's resolution (900 particles) over 0.25 s with a snapshot every 5 ms: under a second
// of work, but about ten megabytes of results, so that writing them takes a while
json heavy_write_job() {
  return {{"tank", tank()},
          {"excitation", {{"record", synthetic(1.0)}, {"end", 0.25}}},
          {"output", {{"interval", 0.005}, {"snapshots", {{"every", 0.005}}}}}};
}

// the paper case over 40 s: about a minute of work, always stopped by the tests
json long_job() { return {{"tank", tank()}, {"excitation", {{"record", synthetic(40.0)}}}}; }

// ---- requests

std::string submit(httplib::Client& c, const json& document) {
  const auto r = c.Post("/v1/jobs", document.dump(), "application/json");
  if (!r || r->status != 202)
    throw std::runtime_error("submit failed: " + (r ? r->body : httplib::to_string(r.error())));
  return json::parse(r->body).at("id").get<std::string>();
}

std::string status_of(httplib::Client& c, const std::string& id) {
  const auto r = c.Get("/v1/jobs/" + id);
  if (!r || r->status != 200) return "?";
  return json::parse(r->body).value("status", "?");
}

// Polls the job's status every 5 ms until it is one of want; the last status seen.
std::string wait_status(httplib::Client& c, const std::string& id,
                        const std::set<std::string>& want, double timeout_s = 60.0) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  std::string s;
  while (Clock::now() < deadline) {
    s = status_of(c, id);
    if (want.count(s)) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return s;
}

const std::set<std::string> kFinal = {"succeeded", "failed", "diverged", "cancelled"};

// ---- checking result files

bool has_hdf5_signature(const std::string& bytes) {
  return bytes.size() >= 8 && bytes.compare(0, 8, "\x89HDF\r\n\x1a\n") == 0;
}

// The length of /time in an HDF5 file, -1 when the file or the dataset cannot be opened.
long hdf5_time_length(const fs::path& path) {
  H5E_auto2_t old_func = nullptr;
  void* old_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  long n = -1;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file >= 0) {
    const hid_t d = H5Dopen2(file, "/time", H5P_DEFAULT);
    if (d >= 0) {
      const hid_t space = H5Dget_space(d);
      hsize_t dims[1] = {0};
      if (H5Sget_simple_extent_ndims(space) == 1 &&
          H5Sget_simple_extent_dims(space, dims, nullptr) == 1)
        n = long(dims[0]);
      H5Sclose(space);
      H5Dclose(d);
    }
    H5Fclose(file);
  }
  H5Eset_auto2(H5E_DEFAULT, old_func, old_data);
  return n;
}

// Data rows of a result CSV whose header is "t,...,force,kinetic_energy" and whose every row has
// as many numeric fields as the header; -1 when it is not such a file.
long csv_rows(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.rfind("t,", 0) != 0 ||
      line.find(",force,kinetic_energy") == std::string::npos)
    return -1;
  const auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  const long width = fields(line);
  long rows = 0;
  while (std::getline(in, line)) {
    if (fields(line) != width) return -1;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      char* end = nullptr;
      std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0') return -1;
    }
    ++rows;
  }
  return text.empty() || text.back() != '\n' ? -1 : rows;
}

// A job's results as served: the JSON document, the CSV text, the HDF5 bytes.
struct Served {
  json result;
  std::string csv;
  std::string h5;
};

// Fetches the three result forms of a succeeded job and checks that each parses completely and
// that they agree with one another (same number of samples); h5_copy is where the HDF5 file is
// written to be opened.
Served fetch_and_check(httplib::Client& c, const std::string& id, const fs::path& h5_copy) {
  SCOPED_TRACE("job " + id);
  Served s;
  const auto r = c.Get("/v1/jobs/" + id + "/result");
  const auto csv = c.Get("/v1/jobs/" + id + "/result.csv");
  const auto h5 = c.Get("/v1/jobs/" + id + "/result.h5");
  if (!r || !csv || !h5) {
    ADD_FAILURE() << "a result request got no answer";
    return s;
  }
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(csv->status, 200) << csv->body;
  EXPECT_EQ(h5->status, 200) << h5->body;
  s.result = json::parse(r->body);  // throws (the test fails) on a truncated document
  s.csv = csv->body;
  s.h5 = h5->body;
  EXPECT_EQ(s.result.value("status", ""), "succeeded");
  const long samples = long(s.result.at("time").size());
  EXPECT_GT(samples, 1);
  EXPECT_EQ(csv_rows(s.csv), samples) << s.csv.substr(0, 200);
  EXPECT_TRUE(has_hdf5_signature(s.h5));
  {
    std::ofstream out(h5_copy, std::ios::binary);
    out << s.h5;
  }
  EXPECT_EQ(hdf5_time_length(h5_copy), samples);
  fs::remove(h5_copy);
  return s;
}

// The parts of a result document that a deterministic re-run reproduces bit for bit (the
// diagnostics hold wall-clock times).
json reproducible(const json& result) {
  return {{"time", result.at("time")},
          {"probes", result.at("probes")},
          {"force", result.at("force")},
          {"peaks", result.at("peaks")},
          {"end_time", result.at("end_time")}};
}

// What a job directory held at the moment of a kill.
struct DiskState {
  std::string status;             // of status.json
  std::vector<std::string> tmp;   // temporary files (a write was in progress)
  std::set<std::string> results;  // result.* files in place
};

// Reads a job directory; every result file in place must be complete: result.json parses,
// result.csv has whole rows, result.h5 opens with a /time of the same length.
DiskState inspect(const fs::path& dir) {
  DiskState d;
  d.status = json::parse(read_file(dir / "status.json")).at("status").get<std::string>();
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos)
      d.tmp.push_back(name);
    else if (name.rfind("result.", 0) == 0)
      d.results.insert(name);
  }
  long samples = -1;
  if (d.results.count("result.json")) {
    const json r = json::parse(read_file(dir / "result.json"));
    samples = long(r.at("time").size());
  }
  if (d.results.count("result.csv")) {
    const long rows = csv_rows(read_file(dir / "result.csv"));
    EXPECT_GT(rows, 0) << dir;
    if (samples >= 0) {
      EXPECT_EQ(rows, samples) << dir;
    }
  }
  if (d.results.count("result.h5")) {
    EXPECT_TRUE(has_hdf5_signature(read_file(dir / "result.h5"))) << dir;
    const long n = hdf5_time_length(dir / "result.h5");
    EXPECT_GT(n, 0) << dir;
    if (samples >= 0) {
      EXPECT_EQ(n, samples) << dir;
    }
  }
  return d;
}

// Every result request for a job without results is 409 with a JSON error: nothing left over
// from an interrupted attempt is served.
void expect_no_results_served(httplib::Client& c, const std::string& id) {
  for (const char* form : {"/result", "/result.csv", "/result.h5"}) {
    const auto r = c.Get("/v1/jobs/" + id + form);
    ASSERT_TRUE(r) << form;
    EXPECT_EQ(r->status, 409) << form << ": " << r->body.substr(0, 200);
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json") << form;
  }
}

int count_lines_with(const std::string& log, const std::string& text) {
  int n = 0;
  for (std::size_t at = log.find(text); at != std::string::npos; at = log.find(text, at + 1)) ++n;
  return n;
}

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = make_temp_dir("slosh-faults");
    data_ = root_ / "var";
  }
  void TearDown() override {
    std::error_code ec;
    if (!HasFailure()) fs::remove_all(root_, ec);
  }
  std::unique_ptr<SloshdProcess> start(const std::vector<std::string>& args = {"--workers", "1"}) {
    return std::make_unique<SloshdProcess>(SLOSHD_PATH, data_, args, root_ / "sloshd.log");
  }
  fs::path job_dir(const std::string& id) const { return data_ / "jobs" / id; }

  fs::path root_, data_;
};

// ---- kill -9 while a job runs

TEST_F(Faults, KillDuringARunThenRestartFinishesEveryAcceptedJob) {
  std::string done, interrupted, waiting;
  Served before;
  {
    auto server = start();
    auto c = server->client();
    done = submit(c, quick_job());
    ASSERT_EQ(wait_status(c, done, kFinal), "succeeded");
    before = fetch_and_check(c, done, root_ / "copy.h5");
    interrupted = submit(c, medium_job());
    waiting = submit(c, quick_job());  // the same document as done
    ASSERT_EQ(wait_status(c, interrupted, {"running"}), "running");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    server->kill_now();
  }
  // on disk as the crash left it: the running job still says running, the waiting one queued
  EXPECT_EQ(inspect(job_dir(interrupted)).status, "running");
  EXPECT_EQ(inspect(job_dir(waiting)).status, "queued");
  EXPECT_EQ(inspect(job_dir(done)).status, "succeeded");

  auto server = start();
  auto c = server->client();
  const json list = json::parse(c.Get("/v1/jobs")->body);
  std::set<std::string> ids;
  for (const json& j : list.at("jobs")) ids.insert(j.at("id").get<std::string>());
  EXPECT_EQ(ids, (std::set<std::string>{done, interrupted, waiting}));

  // the finished job keeps its result, byte for byte
  const Served kept = fetch_and_check(c, done, root_ / "copy.h5");
  EXPECT_EQ(kept.result, before.result);
  EXPECT_EQ(kept.csv, before.csv);
  EXPECT_EQ(kept.h5, before.h5);

  // the other two run to completion, and equal uninterrupted runs of the same documents
  ASSERT_EQ(wait_status(c, interrupted, kFinal, 120.0), "succeeded");
  ASSERT_EQ(wait_status(c, waiting, kFinal, 60.0), "succeeded");
  const Served again = fetch_and_check(c, waiting, root_ / "copy.h5");
  EXPECT_EQ(reproducible(again.result), reproducible(before.result));
  EXPECT_EQ(again.csv, before.csv);
  const Served rerun = fetch_and_check(c, interrupted, root_ / "copy.h5");
  const std::string reference = submit(c, medium_job());
  ASSERT_EQ(wait_status(c, reference, kFinal, 120.0), "succeeded");
  const Served uninterrupted = fetch_and_check(c, reference, root_ / "copy.h5");
  EXPECT_EQ(reproducible(rerun.result), reproducible(uninterrupted.result));
  EXPECT_EQ(rerun.csv, uninterrupted.csv);

  server->signal(SIGTERM);
  EXPECT_EQ(server->wait(30.0), 0);
  const std::string log = read_file(server->log());
  EXPECT_NE(log.find("3 jobs, 2 queued"), std::string::npos) << log;
  // the interrupted job ran twice in all (once cut short by the kill), the others once each
  EXPECT_EQ(count_lines_with(log, "job " + interrupted + " running"), 2);
  EXPECT_EQ(count_lines_with(log, "job " + interrupted + " succeeded"), 1);
  EXPECT_EQ(count_lines_with(log, "job " + done + " running"), 1);
  EXPECT_EQ(count_lines_with(log, "job " + waiting + " running"), 1);
}

// ---- kill -9 while the results are being written

// Waits until the server's process has a temporary file in dir (named <file>.tmp.<pid>.<n>):
// a result write has begun. False if none appeared within timeout_s.
bool wait_for_write(SloshdProcess& server, const fs::path& dir, double timeout_s = 60.0) {
  const std::string mine = ".tmp." + std::to_string(server.pid()) + ".";
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < deadline && server.alive()) {
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
      if (e.path().filename().string().find(mine) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

TEST_F(Faults, KillDuringTheResultWriteNeverServesAPartialFile) {
  // the reference: one uninterrupted run of the job, which also measures how long the write
  // takes, from its first temporary file to the final status
  Served reference;
  double write_s = 0.0;
  {
    auto server = start();
    auto c = server->client();
    const std::string id = submit(c, heavy_write_job());
    ASSERT_TRUE(wait_for_write(*server, job_dir(id)));
    const auto began = Clock::now();
    ASSERT_EQ(wait_status(c, id, kFinal, 120.0), "succeeded");
    write_s = std::chrono::duration<double>(Clock::now() - began).count();
    reference = fetch_and_check(c, id, root_ / "copy.h5");
    c.Delete("/v1/jobs/" + id);
    server->signal(SIGTERM);
    ASSERT_EQ(server->wait(30.0), 0);
  }
  ASSERT_GT(reference.result.at("snapshot_count").get<int>(), 40);

  // each round: (re)start on the same data directory, submit the job unless one is pending,
  // watch its directory until the first temporary result file appears (the write has begun),
  // wait 0, 1 or 2 ms (inside the HDF5 write) in the first three rounds, then a fraction of the
  // measured write time that grows to 1.2 (the later files, the status and past it), and kill -9
  constexpr int kRounds = 10;
  std::vector<std::string> accepted;
  std::string pending;
  int mid_write = 0;  // a temporary file was there: killed inside a write
  int between = 0;    // some result files in place, status not final: between writes
  int after = 0;      // the status was final already
  for (int round = 0; round < kRounds; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    auto server = start();
    auto c = server->client();
    // whatever the last kill left, a job without results serves none, one with results serves
    // complete files equal to the reference
    for (const std::string& id : accepted) {
      const std::string s = status_of(c, id);
      if (s == "succeeded") {
        const Served got = fetch_and_check(c, id, root_ / "copy.h5");
        EXPECT_EQ(reproducible(got.result), reproducible(reference.result));
        EXPECT_EQ(got.csv, reference.csv);
      } else if (s == "queued" || s == "running") {
        expect_no_results_served(c, id);
      } else {
        ADD_FAILURE() << "job " << id << " is " << s;
      }
    }
    if (pending.empty() || status_of(c, pending) == "succeeded") {
      pending = submit(c, heavy_write_job());
      accepted.push_back(pending);
    }
    const fs::path dir = job_dir(pending);
    ASSERT_TRUE(wait_for_write(*server, dir)) << "the job never began to write its results";
    constexpr int kEarly = 3;
    std::this_thread::sleep_for(std::chrono::duration<double>(
        round < kEarly ? 1e-3 * round : write_s * 1.2 * (round - kEarly + 1) / (kRounds - kEarly)));
    server->kill_now();

    const DiskState d = inspect(dir);
    if (kFinal.count(d.status)) {
      EXPECT_EQ(d.status, "succeeded");
      EXPECT_EQ(d.results.size(), 4u);  // json, csv, h5, xmf
      ++after;
    } else if (!d.tmp.empty()) {
      ++mid_write;
    } else {
      ++between;
    }
  }
  std::printf(
      "[ kills    ] write %.0f ms; %d kills inside a file write, %d between files, %d "
      "after the status\n",
      1e3 * write_s, mid_write, between, after);
  EXPECT_GT(mid_write, 0) << "no kill landed inside a write";

  // the last start finishes whatever is left; every accepted job is there and succeeded, with
  // the reference's results, and no temporary file is left behind
  auto server = start();
  auto c = server->client();
  for (const std::string& id : accepted) {
    SCOPED_TRACE("job " + id);
    ASSERT_EQ(wait_status(c, id, kFinal, 120.0), "succeeded");
    const Served got = fetch_and_check(c, id, root_ / "copy.h5");
    EXPECT_EQ(reproducible(got.result), reproducible(reference.result));
    EXPECT_EQ(got.csv, reference.csv);
    EXPECT_TRUE(inspect(job_dir(id)).tmp.empty());
  }
  std::size_t dirs = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(data_ / "jobs"))
    if (e.is_directory()) ++dirs;
  EXPECT_EQ(dirs, accepted.size());
  server->signal(SIGTERM);
  EXPECT_EQ(server->wait(30.0), 0);
}

// ---- one process per data directory

TEST_F(Faults, ASecondSloshdOnTheSameDataDirectoryIsRefused) {
  auto server = start();
  auto c = server->client();
  const std::string id = submit(c, quick_job());
  // a second process would run the queued jobs a second time
  EXPECT_THROW(SloshdProcess(SLOSHD_PATH, data_, {"--workers", "1"}, root_ / "second.log"),
               std::runtime_error);
  const std::string log = read_file(root_ / "second.log");
  EXPECT_NE(log.find("is in use by another sloshd"), std::string::npos) << log;
  EXPECT_EQ(wait_status(c, id, kFinal), "succeeded");
  server->kill_now();
  // the kernel drops the lock of a killed process: the next start works
  auto next = start();
  auto c2 = next->client();
  EXPECT_EQ(status_of(c2, id), "succeeded");
  next->signal(SIGTERM);
  EXPECT_EQ(next->wait(30.0), 0);
}

// ---- SIGTERM

TEST_F(Faults, SigtermDrainsRefusesNewJobsWith503AndFinishesTheRunningOne) {
  auto server = start({"--workers", "1", "--drain-seconds", "60"});
  auto c = server->client();
  const std::string running = submit(c, medium_job());
  const std::string waiting = submit(c, quick_job());
  ASSERT_EQ(wait_status(c, running, {"running"}), "running");
  server->signal(SIGTERM);

  // while it drains the server answers: new jobs 503 with a JSON error, status as usual
  // (the signal may take a moment to arrive: a 202 before it is a job accepted in time)
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  auto refused = c.Post("/v1/jobs", quick_job().dump(), "application/json");
  int accepted_before = 0;
  while (refused && refused->status == 202 && Clock::now() < deadline) {
    ++accepted_before;
    refused = c.Post("/v1/jobs", quick_job().dump(), "application/json");
  }
  ASSERT_TRUE(refused) << "no answer while draining";
  EXPECT_EQ(refused->status, 503) << refused->body;
  EXPECT_EQ(refused->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(json::parse(refused->body).at("error").at("code"), "unavailable");
  EXPECT_EQ(status_of(c, running), "running");

  // the running job finishes, the queued one is not started, and the exit status is 0
  EXPECT_EQ(server->wait(60.0), 0);
  EXPECT_EQ(inspect(job_dir(running)).status, "succeeded");
  EXPECT_EQ(inspect(job_dir(running)).results.size(), 3u);  // json, csv, h5 (no snapshots)
  EXPECT_EQ(inspect(job_dir(waiting)).status, "queued");
  std::size_t dirs = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(data_ / "jobs"))
    if (e.is_directory()) ++dirs;
  EXPECT_EQ(dirs, 2u + std::size_t(accepted_before)) << "a refused job left a directory";
  const std::string log = read_file(server->log());
  EXPECT_NE(log.find("draining: waiting up to 60 s for 1 running job(s)"), std::string::npos)
      << log;

  // the queued job runs after a restart
  auto again = start();
  auto c2 = again->client();
  EXPECT_EQ(wait_status(c2, waiting, kFinal), "succeeded");
  EXPECT_EQ(wait_status(c2, running, kFinal), "succeeded");
  again->signal(SIGTERM);
  EXPECT_EQ(again->wait(30.0), 0);
}

TEST_F(Faults, SigtermWithoutDrainTimeOrTwiceQueuesTheRunningJobAgain) {
  // no drain time (the default): the running job is stopped and queued again at once
  std::string first, second;
  {
    auto server = start();
    auto c = server->client();
    first = submit(c, long_job());
    ASSERT_EQ(wait_status(c, first, {"running"}), "running");
    server->signal(SIGTERM);
    EXPECT_EQ(server->wait(20.0), 0);
    EXPECT_EQ(inspect(job_dir(first)).status, "queued");
  }
  // a drain time longer than the job, cut short by a second SIGTERM
  {
    auto server = start({"--workers", "1", "--drain-seconds", "600"});
    auto c = server->client();
    ASSERT_EQ(wait_status(c, first, {"running"}), "running");  // the re-queued job again
    server->signal(SIGTERM);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto r = c.Post("/v1/jobs", quick_job().dump(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 503) << r->body;
    server->signal(SIGTERM);
    EXPECT_EQ(server->wait(20.0), 0);
    EXPECT_EQ(inspect(job_dir(first)).status, "queued");
    const std::string log = read_file(server->log());
    EXPECT_NE(log.find("second signal: not waiting for the running jobs"), std::string::npos)
        << log;
    EXPECT_NE(log.find("job " + first + " interrupted by shutdown, queued again"),
              std::string::npos)
        << log;
  }
  // still there after both stops; cancelled here so that the test ends
  auto server = start();
  auto c = server->client();
  ASSERT_EQ(wait_status(c, first, {"running"}), "running");
  const auto r = c.Delete("/v1/jobs/" + first);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(status_of(c, first), "cancelled");
  server->signal(SIGTERM);
  EXPECT_EQ(server->wait(20.0), 0);
}

}  // namespace
