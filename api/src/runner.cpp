#include "slosh/api/runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "slosh/core/linear_model.hpp"
#include "slosh/core/potential_model.hpp"

namespace slosh::api {

namespace {

// The linear prediction at both walls, sampled at the job's output interval.
core::RunResult linear_at_walls(const JobSpec& job) {
  core::OutputSpec walls;
  walls.interval = job.output.interval;
  walls.probes = {{"left", 0.0}, {"right", job.tank.length}};
  return core::run_linear(job.tank, job.fluid, job.linear, ground_motion(job), walls);
}

}  // namespace

ModelChoice choose_model(const JobSpec& job) {
  // validity limits of linear theory (THEORY.md section 5; the header states them)
  constexpr double kMaxAmplitudeOverDepth = 0.1;
  constexpr double kMaxSlope = 0.1;
  constexpr double kMinDepthOverLength = 0.1;
  constexpr double kMaxFreeboardShare = 0.5;
  // a vertical peak above this (g) sends the job to SPH: the effective gravity g + a_v then
  // varies by 30 %, fifteen times the 4 zeta g (0.02 g at 0.5 %) above which a mode can grow
  // parametrically (THEORY.md 3.4), which the linear model ignores
  constexpr double kMaxVerticalPeak = 0.3;
  const core::RunResult lin = linear_at_walls(job);
  double peak = 0.0;
  for (const core::ProbeSeries& s : lin.probes)
    peak = std::max({peak, std::abs(s.peak.max), std::abs(s.peak.min)});
  const double h = job.tank.fill_height, L = job.tank.length;
  const double freeboard = job.tank.height - h;
  const double slope = std::numbers::pi / L * peak;
  ModelChoice choice;
  choice.linear_peak = peak;
  char buf[256];
  if (lin.status != core::RunStatus::kSucceeded) {
    choice.model = Model::kSph;
    choice.reason = "the linear model failed: " + lin.reason;
  } else if (job.vertical && job.vertical->info().pga_g > kMaxVerticalPeak) {
    std::snprintf(buf, sizeof buf,
                  "vertical peak %.3g g > %.3g g (parametric sloshing, which the linear model "
                  "ignores)",
                  job.vertical->info().pga_g, kMaxVerticalPeak);
    choice.reason = buf;
  } else if (h / L < kMinDepthOverLength) {
    std::snprintf(buf, sizeof buf, "shallow water: h/L = %.3g < %.3g (bores)", h / L,
                  kMinDepthOverLength);
    choice.reason = buf;
  } else if (peak / h > kMaxAmplitudeOverDepth) {
    std::snprintf(buf, sizeof buf, "linear peak %.4g m is %.3g of the depth (> %.3g)", peak,
                  peak / h, kMaxAmplitudeOverDepth);
    choice.reason = buf;
  } else if (slope > kMaxSlope) {
    std::snprintf(buf, sizeof buf, "linear wave slope k1 eta = %.3g > %.3g", slope, kMaxSlope);
    choice.reason = buf;
  } else if (peak > kMaxFreeboardShare * freeboard) {
    std::snprintf(buf, sizeof buf, "linear peak %.4g m exceeds %.3g of the freeboard %.4g m",
                  peak, kMaxFreeboardShare, freeboard);
    choice.reason = buf;
  } else {
    choice.model = Model::kLinear;
    std::snprintf(buf, sizeof buf,
                  "linear: peak %.4g m = %.3g of the depth (<= %.3g), slope %.3g (<= %.3g), "
                  "h/L = %.3g (>= %.3g), %.3g of the freeboard (<= %.3g)",
                  peak, peak / h, kMaxAmplitudeOverDepth, slope, kMaxSlope, h / L,
                  kMinDepthOverLength, peak / freeboard, kMaxFreeboardShare);
    choice.reason = buf;
  }
  return choice;
}

core::RunResult run_job(const JobSpec& job, const core::RunControl& control) {
  Model model = job.model;
  std::string why;
  core::RunResult result;
  bool ran = false;
  if (model == Model::kAuto) {
    // linear where its prediction stays within the limits of linear theory; otherwise the
    // fully nonlinear potential flow, kept when it runs the whole record; SPH only where
    // potential flow stops out of range (or fails), and then SPH runs the whole record
    const ModelChoice choice = choose_model(job);
    if (choice.model == Model::kLinear) {
      model = Model::kLinear;
      why = choice.reason;
    } else if (!job.potential_skipped.empty() || job.vertical) {
      const std::string skipped =
          job.vertical ? "it takes no vertical excitation" : job.potential_skipped;
      why = "linear left: " + choice.reason + "; potential flow skipped (" + skipped +
            "); SPH runs the whole record";
      model = Model::kSph;
    } else {
      why = "linear left: " + choice.reason;
      result = core::run_potential(job.tank, job.fluid, job.potential, job.record, job.output, control);
      char buf[256];
      if (result.status == core::RunStatus::kSucceeded) {
        double peak = 0.0;
        for (const core::ProbeSeries& s : result.probes)
          peak = std::max({peak, std::abs(s.peak.max), std::abs(s.peak.min)});
        std::snprintf(buf, sizeof buf,
                      "; potential flow kept: it ran the whole record within its limits "
                      "(peak %.4g m at the probes, %.3g s wall)",
                      peak, result.diagnostics.wall_seconds);
        why += buf;
        model = Model::kPotential;
        ran = true;
        if (job.ensemble)
          why += "; no ensemble: the potential model is deterministic, its members would be identical";
      } else if (result.status == core::RunStatus::kCancelled) {
        result.model_choice = why + "; potential flow cancelled";
        return result;
      } else {
        std::snprintf(buf, sizeof buf, "; potential flow left: %s after %.3g s wall: ",
                      core::to_string(result.status), result.diagnostics.wall_seconds);
        why += buf + result.reason + "; SPH runs the whole record";
        model = Model::kSph;
      }
    }
  }
  if (ran) {
    // the potential result of the automatic choice
  } else if (model == Model::kLinear) {
    result = core::run_linear(job.tank, job.fluid, job.linear, ground_motion(job), job.output);
    if (job.ensemble)
      why += "; no ensemble: the linear model is deterministic, its members would be identical";
  } else if (model == Model::kPotential) {
    result = core::run_potential(job.tank, job.fluid, job.potential, job.record, job.output, control);
  } else if (job.ensemble) {
    result = core::run_ensemble(sim_params(job), ground_motion(job), job.output, *job.ensemble, control);
  } else {
    const core::SimParams params = sim_params(job);
    core::RunControl run_control = control;
    if (params.particles < kShareableParticles) run_control.threads = 1;
    result = core::run_sph(params, ground_motion(job), job.output, run_control);
  }
  result.model_choice = why;
  return result;
}

}  // namespace slosh::api
