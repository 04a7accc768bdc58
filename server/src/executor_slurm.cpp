#include "slosh/server/executor_slurm.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <optional>
#include <thread>

#include "slosh/io/process.hpp"
#include "slosh/io/record_reader.hpp"
#include "slosh/io/result_writer.hpp"

namespace slosh::server {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr auto kCancelCheck = std::chrono::milliseconds(50);  // cancel flag polled this often
constexpr double kCancelPoll = 0.25;        // s between squeue calls once scancel was sent
constexpr double kCancelTimeout = 30.0;     // s to wait for a cancelled job to end in Slurm
constexpr double kForgottenTimeout = 60.0;  // s a job may be unknown to squeue and sacct

// ---- child processes (slosh/io/process.hpp)

using io::CommandResult;
using io::run_command;
using io::shell_quote;

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t start = 0;
  while (start < s.size() && std::isspace(static_cast<unsigned char>(s[start]))) ++start;
  return s.substr(start);
}

std::string number_text(double v) { return json(v).dump(); }

// ---- what Slurm says about a job

struct SlurmState {
  bool reachable = true;  // false: neither squeue nor sacct answered (controller down?)
  std::string state;      // empty: Slurm does not know the job (any more)
  std::string error;      // what squeue said when it was not reachable
};

SlurmState query(const std::string& job_id) {
  SlurmState s;
  // squeue --states=all keeps finished jobs for MinJobAge (300 s by default)
  const CommandResult q = run_command({"squeue", "-h", "-j", job_id, "--states=all", "-o", "%T"});
  if (q.status == 0) {
    s.state = trim(q.out.substr(0, q.out.find('\n')));
    if (!s.state.empty()) return s;
  }
  const bool forgotten = q.status == 0 || q.err.find("Invalid job id") != std::string::npos;
  // then the accounting database, when the cluster has one
  const CommandResult a = run_command({"sacct", "-n", "-X", "-P", "-j", job_id, "-o", "State"});
  if (a.status == 0) {
    s.state = trim(a.out.substr(0, a.out.find('\n')));
    s.state = s.state.substr(0, s.state.find(' '));  // "CANCELLED by 0"
    return s;
  }
  s.reachable = forgotten;
  s.error = trim(q.err.empty() ? q.out : q.err);
  return s;
}

// the last non-empty line of a file, empty if none or unreadable
std::string last_line(const fs::path& path) {
  try {
    std::string text = trim(io::read_text_file(path.string()));
    const std::size_t nl = text.rfind('\n');
    return nl == std::string::npos ? text : text.substr(nl + 1);
  } catch (const std::exception&) {
    return {};
  }
}

std::optional<int> read_exit_status(const fs::path& path) {
  try {
    const std::string text = trim(io::read_text_file(path.string()));
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
      return std::nullopt;
    return std::stoi(text);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// sleeps for seconds, returning early (true) when cancel becomes true
bool sleep_unless_cancelled(double seconds, const std::atomic<bool>* cancel) {
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < until) {
    if (cancel && cancel->load()) return true;
    std::this_thread::sleep_for(kCancelCheck);
  }
  return cancel && cancel->load();
}

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

SlurmPhase slurm_phase(const std::string& state_text) {
  const std::string state = state_text.substr(0, state_text.find(' '));
  static const char* const kWaiting[] = {"PENDING",     "CONFIGURING",  "REQUEUED",
                                         "REQUEUE_FED", "REQUEUE_HOLD", "RESV_DEL_HOLD",
                                         "SUSPENDED",   "STOPPED",      "RESIZING"};
  static const char* const kRunning[] = {"RUNNING", "COMPLETING", "STAGE_OUT", "SIGNALING"};
  static const char* const kEnded[] = {"COMPLETED", "FAILED",    "CANCELLED",   "TIMEOUT",
                                       "NODE_FAIL", "BOOT_FAIL", "DEADLINE",    "OUT_OF_MEMORY",
                                       "PREEMPTED", "REVOKED",   "SPECIAL_EXIT"};
  for (const char* s : kWaiting)
    if (state == s) return SlurmPhase::kWaiting;
  for (const char* s : kRunning)
    if (state == s) return SlurmPhase::kRunning;
  for (const char* s : kEnded)
    if (state == s) return SlurmPhase::kEnded;
  return SlurmPhase::kUnknown;
}

std::string slurm_batch_script(const SlurmOptions& o, const std::string& id,
                               const std::string& dir, int cpus) {
  std::string s =
      "#!/bin/bash\n"
      "# slosh job " +
      id + ", written by sloshd --executor slurm\n";
  s += "#SBATCH --job-name=slosh-" + id.substr(0, 12) + "\n";
  s += "#SBATCH --output=" + dir + "/slurm/out.log\n";
  s += "#SBATCH --chdir=" + dir + "\n";
  s += "#SBATCH --ntasks=1\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(cpus) + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.account.empty()) s += "#SBATCH --account=" + o.account + "\n";
  if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
  for (const std::string& option : o.sbatch_options) s += "#SBATCH " + option + "\n";
  s += "set -u\n";
  if (!o.setup.empty()) {
    s += "# --slurm-setup\n" + o.setup;
    if (o.setup.back() != '\n') s += "\n";
  }
  s += "dir=" + shell_quote(dir) + "\n";
  s += shell_quote(o.slosh) + " run \"$dir/slurm/job.json\" -o \"$dir/result.h5\" \\\n" +
       "    --json \"$dir/result.json\" --csv \"$dir/result.csv\" \\\n" +
       "    --progress \"$dir/slurm/progress.json\" --quiet --threads " + std::to_string(cpus) +
       " \\\n" + "    --max-particles " +
       std::to_string(o.limits.max_particles) + " --max-duration " +
       number_text(o.limits.max_duration) + " --max-steps " + std::to_string(o.limits.max_steps) +
       " --max-record-points " + std::to_string(o.limits.max_record_points) + "\n";
  s += "status=$?\n"
       "echo \"$status\" > \"$dir/slurm/exit_status.tmp\" && "
       "mv \"$dir/slurm/exit_status.tmp\" \"$dir/slurm/exit_status\"\n"
       "exit \"$status\"\n";
  return s;
}

int slurm_cpus_for(const api::JobSpec& spec) {
  return spec.ensemble ? std::min(spec.ensemble->members, kMaxSlurmEnsembleCpus) : 1;
}

SlurmExecutor::SlurmExecutor(SlurmOptions options, ExecutorLog log)
    : options_(std::move(options)), log_(std::move(log)) {}

void SlurmExecutor::log(const std::string& line) const {
  if (log_) log_(line);
}

ExecutionOutcome SlurmExecutor::execute(const ExecutionRequest& request) {
  ExecutionOutcome outcome;
  const std::string& id = request.id;
  const fs::path dir = request.dir;
  const fs::path sdir = dir / "slurm";
  const fs::path id_file = sdir / "job_id";
  const fs::path exit_file = sdir / "exit_status";
  const fs::path progress_file = sdir / "progress.json";
  std::error_code ec;
  fs::create_directories(sdir);

  // a Slurm job left running when the service last stopped is followed again
  std::string slurm_id;
  if (fs::exists(id_file)) {
    std::string previous;
    try {
      previous = trim(io::read_text_file(id_file.string()));
    } catch (const std::exception&) {
    }
    const SlurmState s = previous.empty() ? SlurmState{} : query(previous);
    if (!previous.empty() && (!s.state.empty() || fs::exists(exit_file))) {
      slurm_id = previous;
      log("job " + id + " follows Slurm job " + slurm_id + " again (" +
          (s.state.empty() ? std::string("finished") : s.state) + ")");
    }
  }

  if (slurm_id.empty()) {
    for (const char* f : {"result.json", "result.csv", "result.h5", "result.xmf"})
      fs::remove(dir / f, ec);
    for (const fs::path& f : {exit_file, progress_file, sdir / "out.log", id_file})
      fs::remove(f, ec);
    const fs::path script = sdir / "job.sbatch";
    try {
      io::write_file_atomic((sdir / "job.json").string(),
                            request.standalone_document().dump(2) + "\n");
      io::write_file_atomic(script.string(), slurm_batch_script(options_, id, dir.string(),
                                                   slurm_cpus_for(*request.spec)));
    } catch (const std::exception& e) {
      outcome.failure = std::string("the Slurm job could not be written: ") + e.what();
      return outcome;
    }
    const CommandResult r = run_command({"sbatch", "--parsable", script.string()});
    slurm_id = trim(r.out.substr(0, r.out.find_first_of(";\n")));
    if (r.status != 0 || slurm_id.empty() ||
        slurm_id.find_first_not_of("0123456789") != std::string::npos) {
      outcome.failure = "sbatch did not accept the job (exit status " + std::to_string(r.status) +
                        "): " + trim(r.err + r.out);
      return outcome;
    }
    try {
      io::write_file_atomic(id_file.string(), slurm_id + "\n");
    } catch (const std::exception& e) {
      log("warning: job " + id + ": " + e.what());
    }
    log("job " + id + " submitted to Slurm as job " + slurm_id);
  }

  // follow it
  bool started = false, cancel_sent = false;
  double sim_time = 0.0;
  std::string state, logged_state;
  bool warned = false;
  Clock::time_point cancel_time{}, forgotten_since{};
  bool forgotten = false;
  const auto start = [&] {
    if (started) return;
    started = true;
    if (request.on_started) request.on_started();
  };
  bool first = true;
  for (;;) {
    const double interval = cancel_sent ? kCancelPoll : options_.poll_seconds;
    if (!first) sleep_unless_cancelled(interval, cancel_sent ? nullptr : request.cancel);
    first = false;
    if (!cancel_sent && request.cancel && request.cancel->load()) {
      if (request.detach && request.detach()) {
        log("job " + id + ": Slurm job " + slurm_id +
            " is left to go on; the next start of the service follows it again");
        outcome.result.status = core::RunStatus::kCancelled;
        outcome.result.end_time = sim_time;
        return outcome;
      }
      const CommandResult c = run_command({"scancel", slurm_id});
      if (c.status != 0) log("warning: job " + id + ": scancel " + slurm_id + ": " + trim(c.err));
      cancel_sent = true;
      cancel_time = Clock::now();
      log("job " + id + ": Slurm job " + slurm_id + " cancelled with scancel");
    }
    const SlurmState s = query(slurm_id);
    if (!s.reachable) {
      if (!warned) log("warning: job " + id + ": Slurm does not answer: " + s.error);
      warned = true;
      continue;
    }
    warned = false;
    SlurmPhase phase = slurm_phase(s.state);
    state = s.state;
    if (s.state.empty()) {
      // forgotten by squeue and unknown to sacct: the exit status file says how it ended
      if (const std::optional<int> code = read_exit_status(exit_file)) {
        state = *code == 0 ? "COMPLETED" : "FAILED";
        phase = SlurmPhase::kEnded;
      } else {
        if (!forgotten) forgotten_since = Clock::now();
        forgotten = true;
        if (seconds_since(forgotten_since) > kForgottenTimeout) {
          outcome.failure = "Slurm no longer knows job " + slurm_id +
                            ", and it left no exit status in " + exit_file.string();
          fs::remove(id_file, ec);
          return outcome;
        }
        continue;
      }
    }
    forgotten = false;
    if (state != logged_state) {
      log("job " + id + ": Slurm job " + slurm_id + " is " + state);
      logged_state = state;
    }
    if (phase == SlurmPhase::kRunning && !cancel_sent) {
      start();
      try {
        const json p = json::parse(io::read_text_file(progress_file.string()));
        core::Progress progress;
        progress.fraction = p.at("fraction").get<double>();
        progress.sim_time = p.at("sim_time").get<double>();
        progress.steps_per_second = p.at("steps_per_second").get<double>();
        progress.eta_seconds = p.at("eta_seconds").get<double>();
        progress.steps = p.value("steps", std::int64_t(0));
        sim_time = progress.sim_time;
        if (request.on_progress) request.on_progress(progress);
      } catch (const std::exception&) {
        // not written yet, or being replaced
      }
    }
    if (phase == SlurmPhase::kEnded) break;
    if (cancel_sent && seconds_since(cancel_time) > kCancelTimeout) {
      log("warning: job " + id + ": Slurm job " + slurm_id + " is still " + state + " " +
          number_text(kCancelTimeout) + " s after scancel");
      break;
    }
  }

  if (cancel_sent) {
    fs::remove(id_file, ec);
    outcome.result.status = core::RunStatus::kCancelled;
    outcome.result.end_time = sim_time;
    return outcome;
  }

  // it ended: the exit status and result files, which a network filesystem may show late
  const std::string ended = state.substr(0, state.find(' '));
  std::optional<int> code = read_exit_status(exit_file);
  if (ended == "COMPLETED" || ended == "FAILED") {
    const auto since = Clock::now();
    while (!code && seconds_since(since) < options_.file_grace_seconds) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      code = read_exit_status(exit_file);
    }
  }
  fs::remove(id_file, ec);
  if (code && (*code == 0 || *code == 3)) {
    start();
    std::string error;
    const auto since = Clock::now();
    do {
      try {
        outcome.result =
            io::result_from_json(json::parse(io::read_text_file((dir / "result.json").string())));
        return outcome;
      } catch (const std::exception& e) {
        error = e.what();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    } while (seconds_since(since) < options_.file_grace_seconds);
    outcome.failure =
        "Slurm job " + slurm_id + " ended " + ended + " but its result cannot be read: " + error;
    return outcome;
  }
  if (code) start();
  const std::string output = last_line(sdir / "out.log");
  if (ended == "CANCELLED")
    outcome.failure = "Slurm job " + slurm_id + " was cancelled outside the service";
  else if (ended == "TIMEOUT")
    outcome.failure = "Slurm job " + slurm_id + " reached its time limit" +
                      (options_.time.empty() ? std::string() : " (" + options_.time + ")") +
                      " at t = " + number_text(sim_time) + " s";
  else if (code)
    outcome.failure =
        "slosh run exited with status " + std::to_string(*code) + " in Slurm job " + slurm_id;
  else
    outcome.failure = "Slurm job " + slurm_id + " ended " + ended;
  if (!output.empty()) outcome.failure += ": " + output;
  return outcome;
}

}  // namespace slosh::server
