// sloshd with its data directory on a small file system that fills up: a tmpfs of 3 MiB that the
// test mounts, so it runs only as root (or with CAP_SYS_ADMIN) and is skipped with a message
// elsewhere; tests/server/test_storage.cpp covers the same ground everywhere with an injected
// write failure. A job whose results do not fit ends failed with the cause and no path, and
// leaves no result file; a record or a job that does not fit is answered 507 and leaves
// nothing; the record, the next job and the service are unaffected, and a restart finds the
// data directory as it was.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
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

constexpr const char* kDiskSize = "3m";  // the tmpfs: far less than the big job's results

json tank() { return {{"length", 0.4}, {"height", 0.4}, {"fill_height", 0.1}}; }

// The paper's resolution (900 particles) over 0.25 s with a snapshot every 5 ms: about ten
// megabytes of results, which do not fit
json big_results_job(const std::string& record) {
  return {{"tank", tank()},
          {"excitation", {{"record", {{"id", record}}}, {"end", 0.25}}},
          {"output", {{"interval", 0.005}, {"snapshots", {{"every", 0.005}}}}}};
}

// 0.3 s of a coarse tank, two small snapshots: some kilobytes of results
json small_job(const std::string& record) {
  return {{"tank", tank()},
          {"excitation", {{"record", {{"id", record}}}, {"end", 0.3}}},
          {"numerics", {{"particles_x", 24}}},
          {"output", {{"interval", 0.02}, {"snapshots", {0.1, 0.2}}}}};
}

// seconds of a 2 Hz sine at 0.1 g sampled every 0.01 s, as a two-column CSV
std::string sine_csv(double seconds) {
  std::string text = "time,accel\n";
  char line[64];
  for (long k = 0; k * 0.01 <= seconds; ++k) {
    std::snprintf(line, sizeof line, "%.2f,%.6f\n", 0.01 * double(k),
                  0.1 * std::sin(4.0 * M_PI * 0.01 * double(k)));
    text += line;
  }
  return text;
}

std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir).string());
  return out;
}

// Fills the file system of dir to the last byte with a file of zeros; returns its path.
fs::path fill_up(const fs::path& dir) {
  const fs::path filler = dir / "filler";
  const int fd = ::open(filler.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const std::vector<char> zeros(4096, 0);
  while (fd >= 0 && ::write(fd, zeros.data(), zeros.size()) > 0) {
  }
  for (std::size_t n = 512; fd >= 0 && n > 0; n /= 2)
    while (::write(fd, zeros.data(), n) > 0) {
    }
  if (fd >= 0) ::close(fd);
  return filler;
}

class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = make_temp_dir("sloshd-full-disk");
    disk_ = root_ / "disk";
    fs::create_directory(disk_);
    const std::string options = std::string("size=") + kDiskSize + ",mode=0700";
    if (::mount("tmpfs", disk_.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, options.c_str()) != 0) {
      const int err = errno;
      fs::remove_all(root_);
      GTEST_SKIP() << "cannot mount a " << kDiskSize << " tmpfs for the full-disk test ("
                   << std::strerror(err) << "; it needs root or CAP_SYS_ADMIN); "
                   << "tests/server/test_storage.cpp covers it with an injected failure";
    }
    mounted_ = true;
    data_ = disk_ / "var";
  }
  void TearDown() override {
    if (server_) {
      EXPECT_EQ(server_->stop(), 0) << read_file(server_->log());
    }
    server_.reset();
    if (mounted_) ::umount2(disk_.c_str(), MNT_DETACH);
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  void start() {
    server_.emplace(SLOSHD_PATH, data_, std::vector<std::string>{}, root_ / "sloshd.log");
  }

  json wait_finished(httplib::Client& c, const std::string& id) {
    const auto deadline = Clock::now() + std::chrono::seconds(120);
    json job;
    while (Clock::now() < deadline) {
      const auto r = c.Get("/v1/jobs/" + id);
      if (r && r->status == 200) {
        job = json::parse(r->body);
        if (job["status"] != "queued" && job["status"] != "running") return job;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ADD_FAILURE() << "job " << id << " did not finish: " << job.dump();
    return job;
  }
  std::string submit(httplib::Client& c, const json& document) {
    const auto r = c.Post("/v1/jobs", document.dump(), "application/json");
    EXPECT_TRUE(r && r->status == 202) << (r ? r->body : httplib::to_string(r.error()));
    return r && r->status == 202 ? json::parse(r->body).value("id", "") : "";
  }
  // The answer is 507 insufficient_storage, naming the cause and no path of the server.
  void expect_insufficient_storage(const httplib::Result& r, const std::string& what) {
    ASSERT_TRUE(r) << what;
    EXPECT_EQ(r->status, 507) << what << ": " << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    const json e = json::parse(r->body).at("error");
    EXPECT_EQ(e.at("code"), "insufficient_storage") << r->body;
    const std::string message = e.at("message");
    EXPECT_NE(message.find("no space left on device"), std::string::npos) << message;
    EXPECT_EQ(message.find(root_.string()), std::string::npos) << message;
  }

  fs::path root_, disk_, data_;
  bool mounted_ = false;
  std::optional<SloshdProcess> server_;
};

TEST_F(FullDisk, WhatDoesNotFitFailsWithTheCauseLeavesNothingAndTheRestStaysWhole) {
  start();
  auto c = server_->client();
  auto r = c.Post("/v1/records?format=csv&name=sine", sine_csv(2.0), "text/plain");
  ASSERT_TRUE(r && r->status == 201);
  const std::string record = json::parse(r->body).at("id");
  const std::set<std::string> record_files = files_under(data_ / "records");

  // a job whose results do not fit
  const std::string big = submit(c, big_results_job(record));
  const json failed = wait_finished(c, big);
  EXPECT_EQ(failed["status"], "failed") << failed.dump();
  const std::string error = failed.value("error", "");
  EXPECT_NE(error.find("the results could not be written: "), std::string::npos) << error;
  EXPECT_NE(error.find("no space left on device"), std::string::npos) << error;
  EXPECT_EQ(error.find('/'), std::string::npos) << "a path in the error: " << error;
  EXPECT_EQ(files_under(data_ / "jobs" / big), (std::set<std::string>{"job.json", "status.json"}));
  r = c.Get("/v1/jobs/" + big + "/result.h5");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409);

  // the record is whole and the next job runs
  EXPECT_EQ(files_under(data_ / "records"), record_files);
  r = c.Get("/v1/records/" + record + "/samples");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  const std::string small = submit(c, small_job(record));
  EXPECT_EQ(wait_finished(c, small)["status"], "succeeded");
  r = c.Get("/v1/jobs/" + small + "/result.h5");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);

  // a record larger than the whole disk (300 000 samples, 4 MB of text): 507, nothing stored
  expect_insufficient_storage(c.Post("/v1/records?format=csv", sine_csv(3000.0), "text/plain"),
                              "a 3000 s record");
  // a full disk: a job document cannot be stored either
  const fs::path filler = fill_up(disk_);
  expect_insufficient_storage(c.Post("/v1/jobs", small_job(record).dump(), "application/json"),
                              "a job on a full disk");
  fs::remove(filler);
  r = c.Get("/v1/records");
  ASSERT_TRUE(r);
  EXPECT_EQ(json::parse(r->body).at("count"), 1);
  r = c.Get("/v1/jobs");
  ASSERT_TRUE(r);
  EXPECT_EQ(json::parse(r->body).at("count"), 2);
  r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);

  // a restart finds the same: two jobs as they ended, one record, nothing temporary
  EXPECT_EQ(server_->stop(), 0);
  const std::set<std::string> before = files_under(data_);
  start();
  auto again = server_->client();
  EXPECT_EQ(wait_finished(again, big).value("error", ""), error);
  EXPECT_EQ(wait_finished(again, small)["status"], "succeeded");
  r = again.Get("/v1/records");
  ASSERT_TRUE(r);
  EXPECT_EQ(json::parse(r->body).at("count"), 1);
  EXPECT_EQ(files_under(data_), before);
  for (const std::string& file : before) EXPECT_EQ(file.find(".tmp."), std::string::npos) << file;
  EXPECT_EQ(before.count("jobs/" + small + "/result.h5"), 1u);
}

}  // namespace
