#include "slosh/server/executor.hpp"

#include <algorithm>
#include <thread>

#include "slosh/api/runner.hpp"
#include "slosh/io/atomic_files.hpp"

namespace slosh::server {

namespace {

constexpr double kProgressInterval = 0.5;  // s between progress reports

}  // namespace

int ensemble_threads_for(int workers) {
  return std::max(1, int(std::thread::hardware_concurrency()) / std::max(1, workers));
}

ExecutionOutcome LocalExecutor::execute(const ExecutionRequest& request) {
  ExecutionOutcome outcome;
  if (request.on_started) request.on_started();
  core::RunControl control;
  control.cancel = request.cancel;
  control.progress_interval = kProgressInterval;
  // one thread per job: a second pair-loop thread gained 17% on short runs but lost 30% over
  // the full paper case on a shared 2-core machine (docs/physics.md, Benchmark); workers scale instead
  control.threads = request.spec->ensemble ? ensemble_threads_ : 1;
  control.on_progress = request.on_progress;
  try {
    outcome.result = api::run_job(*request.spec, control);
  } catch (const std::exception& e) {
    outcome.failure = e.what();
    return outcome;
  }
  // result files before the service reports the final state
  if (outcome.result.status != core::RunStatus::kCancelled) {
    try {
      request.files->write_results(request.id, outcome.result, request.effective,
                                   request.spec->record);
    } catch (const io::WriteError& e) {
      // the cause and the file's name; the directory is the server's business
      outcome.failure = "the results could not be written: " + e.brief();
    } catch (const std::exception& e) {
      outcome.failure = std::string("the results could not be written: ") + e.what();
    }
  }
  return outcome;
}

}  // namespace slosh::server
