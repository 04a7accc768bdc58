#pragma once
// The job document: one JSON schema for the command line and the HTTP API. parse_job() turns a
// document into a validated, typed JobSpec once, at the boundary; nothing past it re-validates.

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/ensemble.hpp"
#include "slosh/core/linear_model.hpp"
#include "slosh/core/params.hpp"
#include "slosh/core/potential_model.hpp"
#include "slosh/core/result.hpp"

namespace slosh::api {

/// A document that is well-formed JSON but has an invalid or missing value. field is the path
/// of the offending value ("tank.fill_height", "output.probes[1].x"); what() reads
/// "<field>: <reason>".
class ValidationError : public std::runtime_error {
 public:
  ValidationError(std::string field, const std::string& reason);
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string field_;
  std::string reason_;
};

/// Configurable limits, enforced by parse_job() with errors that name the limit.
struct Limits {
  std::int64_t max_particles = 200000;      // fluid particles of an SPH run
  double max_duration = 600.0;              // s of simulated time (record window)
  std::int64_t max_steps = 50'000'000;      // time steps of an SPH run; output samples of any run
  std::size_t max_record_points = 2'000'000;
  std::size_t max_snapshots = 2000;
  std::size_t max_probes = 64;
};

enum class Model { kSph, kLinear, kAuto, kPotential };
const char* to_string(Model model);

/// How "numerics": {"resolution": "auto", "tolerance": e} chose the particle spacing.
struct ResolutionChoice {
  double tolerance = 0.05;      // asked relative error on the peak elevation
  double expected_error = 0.0;  // expected relative error of the chosen spacing
  std::string reason;           // the measured figure it rests on
};

/// A validated job: the engine's specifications, the prepared record (scaled and windowed) and
/// what to output.
struct JobSpec {
  Model model = Model::kSph;
  std::string preset = "paper";
  core::TankSpec tank;
  core::FluidSpec fluid;
  core::NumericsSpec numerics;
  core::LinearSpec linear;
  // "potential": {"cells_x", "cells_y", "cfl" or "dt", "damping_ratio"}; damping_ratio defaults
  // to the laminar estimate core::laminar_damping_ratio() of the tank and liquid
  core::PotentialSpec potential;
  std::string potential_skipped;   // "auto": why the potential step is left out (a limit); else empty
  core::OutputSpec output;
  core::Accelerogram record;       // m/s^2, scaled and windowed: what the run sees
  core::RecordInfo record_source;  // the record as given, before scaling and windowing
  std::string record_name;
  double scale = 1.0;              // factor applied to the record
  double start = 0.0, end = 0.0;   // s, the window in the record's time base
  // "excitation.vertical": a second record, positive up, scaled on its own and windowed like
  // the horizontal one (m/s^2); none = horizontal shaking only
  std::optional<core::Accelerogram> vertical;
  core::RecordInfo vertical_source;  // the vertical record as given
  std::string vertical_name;
  double vertical_scale = 1.0;
  std::optional<ResolutionChoice> resolution;  // set when the resolution was chosen by "auto"
  std::optional<core::EnsembleSpec> ensemble;  // "ensemble": {"members", "seed"}; SPH only
};

/// The run parameters of a job's SPH model (core::derive_params with the record's peak
/// acceleration, which an automatic time step needs; with a vertical record, the peak whose
/// body force hypot(g, peak) equals the largest hypot(a_h, g + a_v) of the two peaks).
core::SimParams sim_params(const JobSpec& job);

/// The ground motion of a job: its record and, when given, its vertical record.
core::GroundMotion ground_motion(const JobSpec& job);

/// Looks up a stored record by id (the service's records); nullopt when unknown.
using RecordResolver = std::function<std::optional<core::Accelerogram>(const std::string& id)>;

/// Where parse_job() may find records referenced by the document.
struct ParseContext {
  Limits limits;
  bool allow_paths = true;        // accept {"path": ...} records (the CLI; not the service)
  std::string base_dir;           // relative record paths are resolved against it
  RecordResolver resolver;        // {"id": ...} records; unset = not accepted
};

/// Validates a job document and prepares its record. Unknown keys are rejected (they are
/// usually typos). Throws ValidationError naming the field and the reason.
JobSpec parse_job(const nlohmann::json& document, const ParseContext& context = {});

/// The effective parameters of a job: every input after defaults, and everything derived
/// (particles, dx, dy, h, mass, c0, B, dt, steps), as echoed in results.
nlohmann::json effective_parameters(const JobSpec& job);

/// The model "auto" picks, and why. The linear prediction (the job's linear settings) is valid
/// when its peak wall elevation eta stays within all of (THEORY.md section 5):
///   eta / h_l <= 0.1        small amplitude relative to depth;
///   k_1 eta   <= 0.1        small slope, k_1 = pi / L;
///   h_l / L   >= 0.1        not shallow water (bores and hydraulic jumps below);
///   eta       <= 0.5 (H - h_l)   well clear of the roof;
/// and, with a vertical record, its peak at most 0.3 g (parametric sloshing, THEORY.md 3.4).
struct ModelChoice {
  Model model = Model::kSph;  // kLinear, or kSph: beyond linear theory (run_job() then tries the
                              // potential-flow model first, and SPH where it stops)
  std::string reason;         // the figures and the limit that decided
  double linear_peak = 0.0;   // m, the linear prediction's peak |eta| at the walls
};
ModelChoice choose_model(const JobSpec& job);

/// The numerics of a named preset, or nullopt for an unknown name:
///   "paper"     the seed paper's method and numbers (the NumericsSpec defaults);
///   "accurate"  the most accurate configuration measured (docs/accuracy.md);
///   "fast"      the cheapest configuration whose measured error stays within 5 %.
std::optional<core::NumericsSpec> preset_numerics(const std::string& name);

/// The names preset_numerics() knows, for error messages and documentation.
const std::vector<std::string>& preset_names();

/// The acoustic time h_l / c0 of a tank and numerics over the paper's (h_l = 0.1 m,
/// b_coefficient 200: 7.1 ms), sqrt((h_l / 0.1 m) (200 / b_coefficient)); exactly 1 in the
/// paper's tank. The sloshing time sqrt(h_l / g) scales by the same sqrt(h_l / 0.1 m) (Froude
/// similarity). The defaults that are times in the paper's tank scale by it: the force window
/// (kPaperForceWindow) and the presets' settle_time and settle_damping_time, so that a tank
/// and its Froude-scaled model give the same answer in scaled units.
double acoustic_time_ratio(const core::TankSpec& tank, const core::NumericsSpec& numerics);

/// s, the default output.force_window in the paper's tank: 1.4 acoustic crossings of its depth.
inline constexpr double kPaperForceWindow = 0.01;

/// The coarsest particles_x whose expected relative error on the peak elevation, for the
/// numerics' family (kernel, beta, density diffusion), meets the tolerance (api/src/
/// resolution.cpp holds the measurements): the largest error measured at that resolution or
/// any finer one, in the gentle regime against linear theory (docs/accuracy.md, section 7) and,
/// when the linear prediction's peak at the walls (m) exceeds a tenth of the depth (the limit of
/// linear theory, THEORY.md section 5), also in the violent regime against the converged
/// reference (docs/convergence.md). Throws ValidationError at "numerics.resolution" when the
/// family has no measurements (for the regime) and at "numerics.tolerance" when none meets it.
int resolution_for(double tolerance, const core::TankSpec& tank, const core::NumericsSpec& numerics,
                   double linear_peak, ResolutionChoice& choice);

}  // namespace slosh::api
