// libFuzzer target: job-document validation (api/job.hpp) on arbitrary bytes read as JSON, and a
// bounded run of every document that validates. The contract: parse_job() either throws a
// ValidationError naming a field, or returns a JobSpec that satisfies what the engine assumes
// (the preconditions of derive_params(), run_sph() and run_linear()); the effective parameters,
// the run and its JSON and CSV results then work without an exception, and a run ends
// succeeded or diverged, never with a NaN time axis.
//
// So that each input costs milliseconds, the limits are tiny (at most 64 particles, 200 time
// steps, 2 s of record window, 4096 record samples) and the harness caps the linear model at
// 16 modes (its cost is modes x samples; the document may ask for 10000). Record paths are not
// accepted (a fuzzer must not read files); the id "fuzz-record" resolves to a small stored
// record, any other id to none. With SLOSH_FUZZ_VERBOSE set, each input's outcome (the
// validation error, or the run's status and sample count) goes to stderr, to check seeds.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_check.hpp"
#include "slosh/api/job.hpp"
#include "slosh/api/runner.hpp"
#include "slosh/core/accelerogram.hpp"
#include "slosh/core/run.hpp"
#include "slosh/io/result_writer.hpp"

namespace {

namespace api = slosh::api;
namespace core = slosh::core;
using nlohmann::json;

constexpr int kMaxLinearModes = 16;

bool verbose() {
  static const bool on = std::getenv("SLOSH_FUZZ_VERBOSE") != nullptr;
  return on;
}

api::ParseContext fuzz_context() {
  api::ParseContext ctx;
  ctx.limits.max_particles = 64;
  ctx.limits.max_duration = 2.0;
  ctx.limits.max_steps = 200;
  ctx.limits.max_record_points = 4096;
  ctx.limits.max_snapshots = 4;
  ctx.limits.max_probes = 8;
  ctx.allow_paths = false;
  ctx.resolver = [](const std::string& id) -> std::optional<core::Accelerogram> {
    if (id != "fuzz-record") return std::nullopt;
    return core::Accelerogram::uniform(0.01, {0.0, 0.5, -0.8, 0.3, 0.0}, 0.0, "fuzz-record");
  };
  return ctx;
}

void check_spec(const api::JobSpec& job, const api::Limits& limits) {
  const core::TankSpec& t = job.tank;
  SLOSH_FUZZ_CHECK(t.length > 0.0 && t.height > 0.0 && t.breadth > 0.0, "positive tank");
  SLOSH_FUZZ_CHECK(t.fill_height > 0.0 && t.fill_height < t.height, "0 < fill < height");
  SLOSH_FUZZ_CHECK(job.fluid.density > 0.0 && job.fluid.viscosity >= 0.0, "fluid");
  SLOSH_FUZZ_CHECK(job.numerics.particles_x >= 4 && job.numerics.dt > 0.0, "numerics");
  SLOSH_FUZZ_CHECK(job.numerics.beta > 0.0, "beta");
  SLOSH_FUZZ_CHECK(std::isfinite(job.scale), "finite scale");
  SLOSH_FUZZ_CHECK(std::isfinite(job.start) && job.end > job.start, "window");
  SLOSH_FUZZ_CHECK(job.end - job.start <= limits.max_duration, "max_duration");
  SLOSH_FUZZ_CHECK(job.output.interval > 0.0, "positive output interval");
  SLOSH_FUZZ_CHECK((job.end - job.start) / job.output.interval <= double(limits.max_steps),
                   "output samples bounded by max_steps");
  SLOSH_FUZZ_CHECK(job.output.probes.size() <= limits.max_probes, "max_probes");
  SLOSH_FUZZ_CHECK(job.output.snapshot_times.size() <= limits.max_snapshots, "max_snapshots");
  for (const core::Probe& p : job.output.probes) {
    SLOSH_FUZZ_CHECK(p.x >= 0.0 && p.x <= t.length, "probe inside the tank");
  }
  const auto& time = job.record.time();
  const auto& accel = job.record.accel();
  SLOSH_FUZZ_CHECK(!accel.empty() && time.size() == accel.size(), "a record");
  SLOSH_FUZZ_CHECK(accel.size() <= limits.max_record_points + 2, "max_record_points");
  for (std::size_t k = 0; k < accel.size(); ++k) {
    SLOSH_FUZZ_CHECK(std::isfinite(time[k]) && std::isfinite(accel[k]), "finite record");
    SLOSH_FUZZ_CHECK(k == 0 || time[k] > time[k - 1], "increasing record time");
  }
}

void check_result(const core::RunResult& result, const api::Limits& limits) {
  SLOSH_FUZZ_CHECK(result.time.size() <= std::size_t(limits.max_steps) + 2, "bounded output");
  SLOSH_FUZZ_CHECK(result.status == core::RunStatus::kSucceeded ||
                       result.status == core::RunStatus::kDiverged ||
                       result.status == core::RunStatus::kOutOfRange,
                   "succeeded, diverged or out of range");
  SLOSH_FUZZ_CHECK(result.status == core::RunStatus::kSucceeded || !result.reason.empty(),
                   "a divergence has a reason");
  for (const core::ProbeSeries& s : result.probes) {
    SLOSH_FUZZ_CHECK(s.elevation.size() == result.time.size(), "one elevation per time");
  }
  SLOSH_FUZZ_CHECK(result.force.size() == result.time.size(), "one force per time");
  for (std::size_t k = 0; k < result.time.size(); ++k) {
    SLOSH_FUZZ_CHECK(std::isfinite(result.time[k]), "finite output time");
    SLOSH_FUZZ_CHECK(k == 0 || result.time[k] > result.time[k - 1], "increasing output time");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const json doc = json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) {
    if (verbose()) std::fprintf(stderr, "fuzz_job: not JSON\n");
    return 0;
  }

  static const api::ParseContext ctx = fuzz_context();
  std::optional<api::JobSpec> job;
  try {
    job = api::parse_job(doc, ctx);
  } catch (const api::ValidationError& e) {
    SLOSH_FUZZ_CHECK(!e.field().empty() && !e.reason().empty(), "an error names a field");
    if (verbose()) std::fprintf(stderr, "fuzz_job: invalid: %s\n", e.what());
    return 0;
  }
  check_spec(*job, ctx.limits);

  const json effective = api::effective_parameters(*job);
  (void)effective.dump();
  job->linear.modes = std::min(job->linear.modes, kMaxLinearModes);
  const core::RunResult result = api::run_job(*job);
  check_result(result, ctx.limits);
  if (verbose()) {
    std::fprintf(stderr, "fuzz_job: %s %s, %zu samples, %lld steps\n", result.model.c_str(),
                 core::to_string(result.status), result.time.size(),
                 static_cast<long long>(result.diagnostics.steps));
  }
  (void)slosh::io::result_to_json(result, effective).dump();
  (void)slosh::io::result_to_csv(result);
  return 0;
}
