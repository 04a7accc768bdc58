// The service on a disk that fills up, without a server and without root: the Service in this
// process with a write function that fails as a full disk does (ENOSPC, after half of a file)
// for the files chosen. A job whose results cannot be written ends failed with the cause and no
// path, and leaves no result file; a record or a job that cannot be stored is refused with
// kInsufficientStorage (507 over HTTP) and leaves nothing; the rest is unaffected, and a restart
// finds a consistent data directory. tests/reliability/test_full_disk.cpp does the same through
// the real sloshd on a small file system, where it may mount one.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "slosh/api/job.hpp"
#include "slosh/io/atomic_files.hpp"
#include "slosh/server/service.hpp"
#include "support/files.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using slosh::server::JobState;
using slosh::server::JobStatus;
using slosh::server::ParsedRecord;
using slosh::server::RecordUpload;
using slosh::server::Service;
using slosh::server::ServiceError;
using slosh::server::ServiceOptions;

// The files whose writes fail while full is set: the final names ending in one of the names.
class FullDisk {
 public:
  std::atomic<bool> full{false};

  void fail_for(std::set<std::string> names) {
    std::lock_guard lock(mutex_);
    names_ = std::move(names);
  }
  slosh::io::WriteBytes writer() {
    return [this](int fd, std::string_view bytes, const std::string& path) {
      if (!full || !chosen(path)) return slosh::io::write_all(fd, bytes, path);
      slosh::io::write_all(fd, bytes.substr(0, bytes.size() / 2), path);
      throw slosh::io::WriteError(path, "cannot write the temporary file", ENOSPC);
    };
  }

 private:
  bool chosen(const std::string& path) {
    std::lock_guard lock(mutex_);
    return names_.count(fs::path(path).filename().string()) > 0;
  }
  std::mutex mutex_;
  std::set<std::string> names_;
};

// 1 s of 2 Hz shaking at 0.1 g, two-column CSV
std::string pulse_csv() {
  std::string text = "time,accel\n";
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    text += std::to_string(t) + "," + std::to_string(0.1 * std::sin(4.0 * M_PI * t)) + "\n";
  }
  return text;
}

// 0.3 s of a coarse SPH tank with two particle snapshots: a fraction of a second to run
json short_job(const std::string& record_id) {
  return {{"tank", {{"length", 0.4}, {"height", 0.4}, {"fill_height", 0.1}}},
          {"excitation", {{"record", {{"id", record_id}}}, {"end", 0.3}}},
          {"numerics", {{"particles_x", 24}}},
          {"output", {{"interval", 0.02}, {"snapshots", {0.1, 0.2}}}}};
}

// every file under dir, as paths relative to it
std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir).string());
  return out;
}

class ServiceStorage : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = slosh::test_support::make_temp_dir("sloshd-storage");
    data_ = root_ / "var";
    start();
  }
  void TearDown() override {
    service_.reset();
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  void start() {
    ServiceOptions options;
    options.data_dir = data_;
    options.workers = 1;
    options.write_bytes = disk_.writer();
    service_ = std::make_unique<Service>(options, [this](const std::string& line) {
      std::lock_guard lock(log_mutex_);
      log_ += line + "\n";
    });
    service_->start();
  }
  void restart() {
    service_.reset();
    start();
  }
  std::string add_record() {
    RecordUpload upload;
    upload.text = pulse_csv();
    upload.name = "pulse";
    return service_->add_record(service_->prepare_record(upload)).id;
  }
  std::string submit(const json& document) {
    const slosh::api::JobSpec spec = slosh::api::parse_job(document, service_->parse_context());
    return service_->submit(document, slosh::api::effective_parameters(spec), nullptr).id;
  }
  JobState wait_finished(const std::string& id) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
      const std::optional<JobState> state = service_->job(id);
      if (state && !slosh::server::is_active(state->status)) return *state;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "job " << id << " did not finish";
    return *service_->job(id);
  }

  FullDisk disk_;
  fs::path root_, data_;
  std::unique_ptr<Service> service_;
  std::mutex log_mutex_;
  std::string log_;
};

TEST_F(ServiceStorage, AJobWhoseResultsCannotBeWrittenFailsWithTheCauseAndLeavesNoResultFile) {
  const std::string record = add_record();
  const std::set<std::string> record_files = files_under(data_ / "records");
  disk_.fail_for({"result.csv"});  // the third of the four: the HDF5 pair is written by then
  disk_.full = true;
  const std::string failing = submit(short_job(record));
  const JobState failed = wait_finished(failing);

  EXPECT_EQ(failed.status, JobStatus::kFailed);
  EXPECT_EQ(failed.error, "the results could not be written: result.csv: no space left on device");
  EXPECT_EQ(failed.error.find('/'), std::string::npos) << "a path in: " << failed.error;
  EXPECT_EQ(files_under(data_ / "jobs" / failing),
            (std::set<std::string>{"job.json", "status.json"}));
  try {
    service_->result(failing);
    ADD_FAILURE() << "a failed job has no results";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.kind(), ServiceError::Kind::kNotReady);
  }

  // the record and the service are unaffected: the next job runs once there is room again
  disk_.full = false;
  EXPECT_EQ(files_under(data_ / "records"), record_files);
  ASSERT_TRUE(service_->parse_context().resolver(record).has_value());
  const std::string next = submit(short_job(record));
  EXPECT_EQ(wait_finished(next).status, JobStatus::kSucceeded) << log_;
  EXPECT_EQ(service_->result(next)->snapshots.size(), 2u);

  // a restart finds both as they ended, and nothing temporary
  restart();
  ASSERT_TRUE(service_->job(failing));
  EXPECT_EQ(service_->job(failing)->status, JobStatus::kFailed);
  EXPECT_EQ(service_->job(failing)->error, failed.error);
  EXPECT_EQ(service_->job(next)->status, JobStatus::kSucceeded);
  EXPECT_EQ(service_->records().size(), 1u);
  for (const std::string& file : files_under(data_))
    EXPECT_EQ(file.find(".tmp."), std::string::npos) << file;
}

TEST_F(ServiceStorage, ARecordThatCannotBeStoredIsRefusedAndLeavesNothing) {
  for (const char* name : {"record.txt", "meta.json"}) {
    disk_.fail_for({name});
    disk_.full = true;
    try {
      add_record();
      ADD_FAILURE() << "expected kInsufficientStorage at " << name;
    } catch (const ServiceError& e) {
      EXPECT_EQ(e.kind(), ServiceError::Kind::kInsufficientStorage);
      EXPECT_STREQ(e.what(), "the record could not be stored: no space left on device");
    }
    EXPECT_TRUE(service_->records().empty());
    EXPECT_TRUE(fs::is_empty(data_ / "records")) << name;
  }
  disk_.full = false;
  add_record();
  restart();
  EXPECT_EQ(service_->records().size(), 1u);
}

TEST_F(ServiceStorage, AJobThatCannotBeStoredIsRefusedAndLeavesNothing) {
  const std::string record = add_record();
  for (const char* name : {"job.json", "status.json"}) {
    disk_.fail_for({name});
    disk_.full = true;
    try {
      submit(short_job(record));
      ADD_FAILURE() << "expected kInsufficientStorage at " << name;
    } catch (const ServiceError& e) {
      EXPECT_EQ(e.kind(), ServiceError::Kind::kInsufficientStorage);
      EXPECT_STREQ(e.what(), "the job could not be stored: no space left on device");
    }
    EXPECT_TRUE(service_->jobs().empty());
    EXPECT_TRUE(fs::is_empty(data_ / "jobs")) << name;
  }
  disk_.full = false;
  EXPECT_EQ(wait_finished(submit(short_job(record))).status, JobStatus::kSucceeded);
}

}  // namespace
