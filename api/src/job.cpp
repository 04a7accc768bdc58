#include "slosh/api/job.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "slosh/api/numerics_table.hpp"
#include "slosh/api/runner.hpp"
#include "slosh/core/code_check.hpp"
#include "slosh/io/record_reader.hpp"
#include "text.hpp"

namespace slosh::api {

using nlohmann::json;

ValidationError::ValidationError(std::string field, const std::string& reason)
    : std::runtime_error(field + ": " + reason), field_(std::move(field)), reason_(reason) {}

const char* to_string(Model model) {
  switch (model) {
    case Model::kSph: return "sph";
    case Model::kLinear: return "linear";
    case Model::kAuto: return "auto";
    case Model::kPotential: return "potential";
  }
  return "?";
}

std::optional<core::NumericsSpec> preset_numerics(const std::string& name) {
  if (name == "paper") return core::NumericsSpec{};  // the defaults are the seed paper's
  // Both: Wendland C2 (stable at rest once settled, SphRest), the symplectic integrator with
  // the automatic step (4-5 times AB4's stable step), settled 0.5 s. Measured in the paper's tank
  // (docs/accuracy.md, sections 5-7): first-mode frequency error against linear theory and the
  // error of the forced (harmonic) peak elevation, and the CPU time of that free decay.
  auto beyond_the_paper = [](int particles_x, double beta) {
    core::NumericsSpec n;
    n.kernel = core::KernelType::kWendlandC2;
    n.integrator = core::Integrator::kSymplectic;
    n.time_step = core::TimeStepMode::kAuto;
    n.particles_x = particles_x;
    n.beta = beta;
    n.settle_time = 0.5;
    return n;
  };
  // beta 4, 80 across: frequency 0.33 %, forced peak 0.67 %, 3.4 s; the most accurate measured
  if (name == "accurate") return beyond_the_paper(80, 4.0);
  // beta 3, 30 across, with the hydrostatic density diffusion (delta 0.1, Fourtakas et al. 2019):
  // in the gentle regime frequency 0.32 %, forced peak 3.1 %; in the violent one (docs/
  // convergence.md, case (i), 8-member ensembles) -14.5 % on the wall peaks and +0.3 % on the
  // max base shear, where without the diffusion it gave -24.4 % and +52 % (docs/accuracy.md,
  // section 9); the cheapest point of the violent front within 15 % on both
  if (name == "fast") {
    core::NumericsSpec n = beyond_the_paper(30, 3.0);
    n.density_diffusion = 0.1;
    n.diffusion_form = core::DiffusionForm::kFourtakas;
    return n;
  }
  return std::nullopt;
}

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = {"paper", "accurate", "fast"};
  return names;
}

double acoustic_time_ratio(const core::TankSpec& tank, const core::NumericsSpec& numerics) {
  // h_l / c0 with c0 = sqrt(gamma B / rho0) = sqrt(b g h_l) (seed eq. 13): sqrt(h_l / (b g))
  return std::sqrt(tank.fill_height / 0.1 * (200.0 / numerics.b_coefficient));
}

core::SimParams sim_params(const JobSpec& job) {
  double peak = job.record.info().pga;  // m/s^2
  if (job.vertical) {
    const double g = core::kGravity, v = g + job.vertical->info().pga;
    peak = std::sqrt(std::max(0.0, peak * peak + v * v - g * g));
  }
  return core::derive_params(job.tank, job.fluid, job.numerics, peak);
}

core::GroundMotion ground_motion(const JobSpec& job) {
  return {job.record, job.vertical ? &*job.vertical : nullptr};
}

namespace {

// A JSON object at a path, read field by field; finish() rejects the keys nobody asked for.
class Fields {
 public:
  Fields(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j.is_object())
      throw ValidationError(path_.empty() ? "(document)" : path_,
                            "must be an object, got " + type_name(j));
  }

  std::string at(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const std::string& key) {
    used_.insert(key);
    return j_.contains(key) && !j_[key].is_null();
  }
  const json& raw(const std::string& key) {
    used_.insert(key);
    return j_.at(key);
  }

  double number(const std::string& key) {
    if (!has(key)) throw ValidationError(at(key), "is required");
    const json& v = j_[key];
    if (!v.is_number()) throw ValidationError(at(key), "must be a number, got " + type_name(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw ValidationError(at(key), "must be finite");
    return d;
  }
  double number(const std::string& key, double fallback) {
    return has(key) ? number(key) : fallback;
  }
  // A number with lo < v (or lo <= v when closed) and v <= hi; required when fallback is empty.
  double bounded(const std::string& key, std::optional<double> fallback, double lo, double hi,
                 bool lo_open) {
    const double v = fallback ? number(key, *fallback) : number(key);
    if ((lo_open ? v <= lo : v < lo) || v > hi)
      throw ValidationError(at(key), std::string("must be in ") + (lo_open ? "(" : "[") + fmt(lo) +
                                         ", " + fmt(hi) + "], got " + fmt(v));
    return v;
  }
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi) {
    if (!has(key)) return fallback;
    const json& v = j_[key];
    if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()))
      throw ValidationError(at(key), "must be an integer, got " + v.dump());
    const double d = v.get<double>();
    if (d < double(lo) || d > double(hi))
      throw ValidationError(at(key), "must be in [" + std::to_string(lo) + ", " +
                                         std::to_string(hi) + "], got " + v.dump());
    return static_cast<std::int64_t>(d);
  }
  std::string string(const std::string& key, const std::string& fallback) {
    if (!has(key)) return fallback;
    const json& v = j_[key];
    if (!v.is_string()) throw ValidationError(at(key), "must be a string, got " + type_name(v));
    return v.get<std::string>();
  }
  std::string required_string(const std::string& key) {
    if (!has(key)) throw ValidationError(at(key), "is required");
    return string(key, "");
  }

  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!used_.count(it.key())) throw ValidationError(at(it.key()), "unknown field");
  }

 private:
  const json& j_;
  std::string path_;
  std::set<std::string> used_;
};

double units_factor(Fields& f, const std::string& fallback) {
  const std::string units = f.string("units", fallback);
  if (units == "g") return core::kGravity;
  if (units == "m/s2" || units == "m/s^2") return 1.0;
  throw ValidationError(f.at("units"), "must be \"g\" or \"m/s2\", got \"" + units + "\"");
}

std::string basename(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

core::Accelerogram parse_text_record(const std::string& text,
                                     const std::optional<io::RecordFormat>& format,
                                     std::optional<double> dt, double to_mps2,
                                     const std::string& name, const std::string& where) {
  const io::RecordFormat fmt_used = format ? *format : io::detect_record_format(text);
  try {
    if (fmt_used == io::RecordFormat::kAt2) return io::parse_at2(text, name);
    return io::parse_csv(text, dt, to_mps2, name);
  } catch (const io::RecordParseError& e) {
    throw ValidationError(where, std::string(io::to_string(fmt_used)) + " record, " + e.what());
  }
}

// excitation.record (or the record at `where`) in any of its forms: a path, inline text, an
// array, or a stored id
core::Accelerogram parse_record(const json& j, const ParseContext& ctx, std::string& name,
                                const std::string& where = "excitation.record") {
  Fields f(j, where);
  std::optional<io::RecordFormat> format;
  if (f.has("format")) {
    const std::string s = f.string("format", "");
    format = io::parse_record_format(s);
    if (!format) throw ValidationError(f.at("format"), "must be \"at2\" or \"csv\", got \"" + s + "\"");
  }
  const int forms = int(f.has("path")) + int(f.has("data")) + int(f.has("accel")) +
                    int(f.has("id")) + int(f.has("synthetic"));
  if (forms != 1)
    throw ValidationError(where, "needs exactly one of \"path\", \"data\", "
                                 "\"accel\", \"id\" or \"synthetic\"");
  std::optional<double> dt;
  if (f.has("dt")) dt = f.bounded("dt", std::nullopt, 0.0, 10.0, true);

  core::Accelerogram rec;
  if (f.has("synthetic")) {
    Fields sf(f.raw("synthetic"), f.at("synthetic"));
    const double duration = sf.bounded("duration", 20.0, 0.0, ctx.limits.max_duration, true);
    const double sdt = sf.bounded("dt", 0.01, 0.0, 1.0, true);
    const double pga_g = sf.bounded("pga_g", 0.2, 0.0, 10.0, true);
    const auto seed = static_cast<unsigned>(sf.integer("seed", 1, 0, 1000000));
    sf.finish();
    if (duration / sdt > double(ctx.limits.max_record_points))
      throw ValidationError(sf.at("dt"), "gives more samples than the limit max_record_points = " +
                                             std::to_string(ctx.limits.max_record_points));
    rec = core::synthetic_accelerogram(duration, sdt, pga_g * core::kGravity, seed);
    name = "synthetic(seed=" + std::to_string(seed) + ")";
    rec.set_name(name);
  } else if (f.has("id")) {
    const std::string id = f.required_string("id");
    if (!ctx.resolver) throw ValidationError(f.at("id"), "stored records are not available here");
    auto found = ctx.resolver(id);
    if (!found) throw ValidationError(f.at("id"), "no record with id \"" + id + "\"");
    rec = std::move(*found);
    name = rec.name().empty() ? id : rec.name();
  } else if (f.has("path")) {
    const std::string path = f.required_string("path");
    if (!ctx.allow_paths)
      throw ValidationError(f.at("path"), "file paths are not accepted here; upload the record");
    const std::filesystem::path full =
        ctx.base_dir.empty() || std::filesystem::path(path).is_absolute()
            ? std::filesystem::path(path)
            : std::filesystem::path(ctx.base_dir) / path;
    std::string text;
    try {
      text = io::read_text_file(full.string());
    } catch (const std::exception& e) {
      throw ValidationError(f.at("path"), e.what());
    }
    name = basename(path);
    rec = parse_text_record(text, format, dt, units_factor(f, "g"), name,
                            f.at("path"));
  } else if (f.has("data")) {
    const json& data = f.raw("data");
    if (!data.is_string()) throw ValidationError(f.at("data"), "must be a string of file text");
    name = f.string("name", "inline");
    rec = parse_text_record(data.get<std::string>(), format, dt,
                            units_factor(f, "g"), name, f.at("data"));
  } else {
    const json& accel = f.raw("accel");
    if (!accel.is_array()) throw ValidationError(f.at("accel"), "must be an array of numbers");
    if (!dt) throw ValidationError(f.at("dt"), "is required with \"accel\"");
    if (accel.size() < 2) throw ValidationError(f.at("accel"), "needs at least 2 samples");
    if (accel.size() > ctx.limits.max_record_points)
      throw ValidationError(f.at("accel"), "has " + std::to_string(accel.size()) +
                                               " samples, more than the limit max_record_points = " +
                                               std::to_string(ctx.limits.max_record_points));
    const double factor = units_factor(f, "g");
    std::vector<double> values;
    values.reserve(accel.size());
    for (std::size_t k = 0; k < accel.size(); ++k) {
      // finite also once converted to m/s^2 (1e308 g is not)
      if (!accel[k].is_number() || !std::isfinite(accel[k].get<double>() * factor))
        throw ValidationError(f.at("accel") + "[" + std::to_string(k) + "]",
                              "must be a finite number, got " + accel[k].dump());
      values.push_back(accel[k].get<double>() * factor);
    }
    name = f.string("name", "inline");
    rec = core::Accelerogram::uniform(*dt, std::move(values), 0.0, name);
  }
  f.string("name", "");
  f.finish();
  if (rec.accel().size() > ctx.limits.max_record_points)
    throw ValidationError(where, "has " + std::to_string(rec.accel().size()) +
                                     " samples, more than the limit max_record_points = " +
                                     std::to_string(ctx.limits.max_record_points));
  return rec;
}

// The factor of "scale_to_pga" (g) or "scale" in the object f, at most one of them, for a
// record whose peak is pga (m/s^2); 1 when neither. The scaled peak bounds every scaled sample,
// so it must be finite (a denormal PGA scaled to 1 g needs an infinite factor).
double parse_scale(Fields& f, double pga) {
  if (f.has("scale_to_pga") && f.has("scale"))
    throw ValidationError(f.at("scale"), "give either scale or scale_to_pga, not both");
  double scale = 1.0;
  if (f.has("scale_to_pga")) {
    const double target = f.bounded("scale_to_pga", std::nullopt, 0.0, 100.0, true);
    if (!(pga > 0.0))
      throw ValidationError(f.at("scale_to_pga"), "the record's PGA is zero, it cannot be scaled");
    scale = target * core::kGravity / pga;
  } else if (f.has("scale")) {
    scale = f.bounded("scale", 1.0, -1000.0, 1000.0, false);
  }
  if (!std::isfinite(pga * scale))
    throw ValidationError(f.at(f.has("scale_to_pga") ? "scale_to_pga" : "scale"),
                          "the scaled record's peak is out of range (scale " + fmt(scale) +
                              ", record PGA " + fmt(pga) + " m/s^2)");
  return scale;
}

// The numerics block, read through its table (numerics_table.hpp): the preset gives the
// defaults, then each field present overrides its member. A "resolution": "auto" request is
// returned in tolerance (the particle spacing is chosen once the tank is known).
core::NumericsSpec parse_numerics(const json* j, std::string& preset,
                                  std::optional<double>& tolerance) {
  const NumericsField& preset_field = *find_numerics_field("preset");
  preset = preset_field.selector_default.get<std::string>();
  if (!j) return *preset_numerics(preset);
  Fields f(*j, "numerics");
  // the selectors
  preset = f.string("preset", preset);
  auto base = preset_numerics(preset);
  if (!base) {
    std::string known;
    for (const std::string& name : preset_field.choices) known += (known.empty() ? "" : ", ") + name;
    throw ValidationError(f.at("preset"), "unknown preset \"" + preset + "\" (known: " + known + ")");
  }
  const NumericsField& resolution = *find_numerics_field("resolution");
  const NumericsField& tolerance_field = *find_numerics_field("tolerance");
  if (f.has("resolution")) {
    const json& r = f.raw("resolution");
    if (!r.is_string() || r.get<std::string>() != resolution.choices.front())
      throw ValidationError(f.at("resolution"), "must be \"auto\" (or absent, for particles_x)");
    if (f.has("particles_x"))
      throw ValidationError(f.at("particles_x"), "give either particles_x or resolution \"auto\", not both");
    tolerance = f.has("tolerance") ? validate_numerics_value(tolerance_field, f.raw("tolerance"),
                                                             f.at("tolerance"))
                                         .get<double>()
                                   : tolerance_field.selector_default.get<double>();
  } else if (f.has("tolerance")) {
    throw ValidationError(f.at("tolerance"), "applies only with \"resolution\": \"auto\"");
  }
  // the members, over the preset's values
  core::NumericsSpec n = *base;
  for (const NumericsField& field : numerics_fields())
    if (!field.is_selector() && f.has(field.name))
      field.set(n, validate_numerics_value(field, f.raw(field.name), f.at(field.name)));
  f.finish();
  return n;
}

std::vector<double> parse_snapshots(const json& j, double start, double end, const Limits& limits) {
  std::vector<double> times;
  if (j.is_array()) {
    for (std::size_t k = 0; k < j.size(); ++k) {
      const std::string at = "output.snapshots[" + std::to_string(k) + "]";
      if (!j[k].is_number()) throw ValidationError(at, "must be a time in s");
      const double t = j[k].get<double>();
      if (!(t >= start - 1e-9 && t <= end + 1e-9))
        throw ValidationError(at, "must be within the excitation window [" + fmt(start) + ", " +
                                      fmt(end) + "] s, got " + fmt(t));
      times.push_back(t);
    }
  } else if (j.is_object()) {
    Fields f(j, "output.snapshots");
    const double every = f.bounded("every", std::nullopt, 0.0, 1e6, true);
    const double t0 = f.bounded("start", start, start, end, false);
    const double t1 = f.bounded("end", end, t0, end, false);
    f.finish();
    const double count = std::floor((t1 - t0) / every + 1e-9) + 1;
    if (count > double(limits.max_snapshots))
      throw ValidationError("output.snapshots.every",
                            "gives " + fmt(count) + " snapshots, more than the limit max_snapshots = " +
                                std::to_string(limits.max_snapshots));
    for (int k = 0; k < int(count); ++k) times.push_back(t0 + k * every);
  } else {
    throw ValidationError("output.snapshots", "must be a list of times or {\"every\": s}");
  }
  if (times.size() > limits.max_snapshots)
    throw ValidationError("output.snapshots", std::to_string(times.size()) +
                                                  " snapshots exceed the limit max_snapshots = " +
                                                  std::to_string(limits.max_snapshots));
  std::sort(times.begin(), times.end());
  return times;
}

}  // namespace

JobSpec parse_job(const json& doc, const ParseContext& ctx) {
  Fields top(doc, "");
  JobSpec job;

  const std::string model = top.string("model", "sph");
  if (model == "sph") job.model = Model::kSph;
  else if (model == "linear") job.model = Model::kLinear;
  else if (model == "auto") job.model = Model::kAuto;
  else if (model == "potential") job.model = Model::kPotential;
  else throw ValidationError("model", "must be \"sph\", \"linear\", \"potential\" or \"auto\", got \"" +
                                          model + "\"");

  // tank
  if (!top.has("tank")) throw ValidationError("tank", "is required");
  {
    Fields f(top.raw("tank"), "tank");
    job.tank.length = f.bounded("length", std::nullopt, 0.001, 1000.0, false);
    job.tank.height = f.bounded("height", std::nullopt, 0.001, 1000.0, false);
    job.tank.breadth = f.bounded("breadth", 1.0, 0.0, 1000.0, true);
    job.tank.fill_height = f.number("fill_height");
    if (!(job.tank.fill_height > 0.0))
      throw ValidationError("tank.fill_height", "must be positive, got " + fmt(job.tank.fill_height));
    if (!(job.tank.fill_height < job.tank.height))
      throw ValidationError("tank.fill_height", "must be below tank.height (" +
                                                    fmt(job.tank.height) + " m), got " +
                                                    fmt(job.tank.fill_height));
    f.finish();
  }

  // fluid
  if (top.has("fluid")) {
    Fields f(top.raw("fluid"), "fluid");
    job.fluid.density = f.bounded("density", job.fluid.density, 0.0, 1e5, true);
    job.fluid.viscosity = f.bounded("viscosity", job.fluid.viscosity, 0.0, 1e3, false);
    f.finish();
  }

  // numerics and the linear model's settings
  std::optional<double> tolerance;
  const json* numerics_doc = top.has("numerics") ? &top.raw("numerics") : nullptr;
  job.numerics = parse_numerics(numerics_doc, job.preset, tolerance);
  // The settling times of a preset that settles are the paper's tank's; scaled to this tank's
  // acoustic time unless given (acoustic_time_ratio: 1 in the paper's tank).
  const double time_ratio = acoustic_time_ratio(job.tank, job.numerics);
  if (job.numerics.settle_time > 0.0)
    for (auto [key, member] : {std::pair{"settle_time", &core::NumericsSpec::settle_time},
                               std::pair{"settle_damping_time", &core::NumericsSpec::settle_damping_time}})
      if (!(numerics_doc && numerics_doc->is_object() && numerics_doc->contains(key)))
        job.numerics.*member *= time_ratio;
  if (top.has("linear")) {
    Fields f(top.raw("linear"), "linear");
    job.linear.damping_ratio = f.bounded("damping_ratio", job.linear.damping_ratio, 0.0, 0.99, false);
    job.linear.modes = int(f.integer("modes", job.linear.modes, 1, 10000));
    f.finish();
  }
  job.potential.damping_ratio = core::laminar_damping_ratio(job.tank, job.fluid);
  if (top.has("potential")) {
    Fields f(top.raw("potential"), "potential");
    job.potential.cells_x = int(f.integer("cells_x", job.potential.cells_x, 4, 4000));
    job.potential.cells_y = int(f.integer("cells_y", job.potential.cells_y, 2, 400));
    if (f.has("cfl") && f.has("dt"))
      throw ValidationError("potential.dt", "give either dt or cfl, not both");
    job.potential.cfl = f.bounded("cfl", job.potential.cfl, 0.0, 0.9, true);
    job.potential.dt = f.has("dt") ? f.bounded("dt", std::nullopt, 0.0, 1.0, true) : 0.0;
    job.potential.damping_ratio =
        f.bounded("damping_ratio", job.potential.damping_ratio, 0.0, 0.99, false);
    f.finish();
  }

  // excitation: record, scaling, window
  if (!top.has("excitation")) throw ValidationError("excitation", "is required");
  {
    Fields f(top.raw("excitation"), "excitation");
    if (!f.has("record")) throw ValidationError("excitation.record", "is required");
    core::Accelerogram rec = parse_record(f.raw("record"), ctx, job.record_name);
    job.record_source = rec.info();
    job.scale = parse_scale(f, job.record_source.pga);
    const double rec_start = rec.start_time(), rec_end = rec.end_time();
    job.start = f.number("start", rec_start);
    job.end = f.number("end", rec_end);
    if (job.start < rec_start - 1e-9 || job.start >= rec_end)
      throw ValidationError("excitation.start", "must be within the record [" + fmt(rec_start) +
                                                    ", " + fmt(rec_end) + ") s, got " + fmt(job.start));
    if (job.end <= job.start)
      throw ValidationError("excitation.end", "must be after excitation.start (" + fmt(job.start) +
                                                  " s), got " + fmt(job.end));
    if (job.end - job.start > ctx.limits.max_duration)
      throw ValidationError("excitation.end", "a window of " + fmt(job.end - job.start) +
                                                  " s exceeds the limit max_duration = " +
                                                  fmt(ctx.limits.max_duration) + " s");
    // a vertical record, positive up, scaled on its own, on the same window (THEORY.md 3.4)
    std::optional<core::Accelerogram> vertical;
    if (f.has("vertical")) {
      Fields vf(f.raw("vertical"), f.at("vertical"));
      if (!vf.has("record")) throw ValidationError(vf.at("record"), "is required");
      vertical = parse_record(vf.raw("record"), ctx, job.vertical_name, vf.at("record"));
      job.vertical_source = vertical->info();
      job.vertical_scale = parse_scale(vf, job.vertical_source.pga);
      vf.finish();
    }
    f.finish();
    job.record = rec.scaled(job.scale).window(job.start, job.end);
    if (vertical) job.vertical = vertical->scaled(job.vertical_scale).window(job.start, job.end);
    if (vertical && job.model == Model::kPotential)
      throw ValidationError(f.at("vertical"),
                            "the potential model takes no vertical excitation (model sph, linear "
                            "or auto, which runs SPH then)");
  }

  // output
  if (tolerance) {
    // the regime from the linear prediction at the walls (the record is known by now)
    ResolutionChoice choice;
    job.numerics.particles_x =
        resolution_for(*tolerance, job.tank, job.numerics, choose_model(job).linear_peak, choice);
    job.resolution = choice;
  }
  const core::SimParams derived = sim_params(job);
  job.output.probes = {{"left", 0.025 * job.tank.length},
                       {"centre", 0.5 * job.tank.length},
                       {"right", 0.975 * job.tank.length}};
  job.output.force_window = kPaperForceWindow * time_ratio;
  if (top.has("output")) {
    Fields f(top.raw("output"), "output");
    job.output.interval = f.bounded("interval", job.output.interval, 0.0, job.end - job.start, true);
    job.output.force_window = f.bounded("force_window", job.output.force_window, 0.0, 1.0, true);
    if (f.has("probes")) {
      const json& probes = f.raw("probes");
      if (!probes.is_array()) throw ValidationError("output.probes", "must be a list of {name, x}");
      if (probes.size() > ctx.limits.max_probes)
        throw ValidationError("output.probes", "more than the limit max_probes = " +
                                                   std::to_string(ctx.limits.max_probes));
      job.output.probes.clear();
      std::set<std::string> names;
      for (std::size_t k = 0; k < probes.size(); ++k) {
        Fields pf(probes[k], "output.probes[" + std::to_string(k) + "]");
        core::Probe probe;
        probe.name = pf.required_string("name");
        if (probe.name.empty() || probe.name.size() > 64 ||
            probe.name.find_first_of("/\\,\"\n\r\t") != std::string::npos)
          throw ValidationError(pf.at("name"), "must be 1-64 characters without / \\ , \" or control characters");
        if (!names.insert(probe.name).second)
          throw ValidationError(pf.at("name"), "duplicate probe name \"" + probe.name + "\"");
        probe.x = pf.number("x");
        if (!(probe.x >= 0.0 && probe.x <= job.tank.length))
          throw ValidationError(pf.at("x"), "must be within the tank [0, " + fmt(job.tank.length) +
                                                "] m, got " + fmt(probe.x));
        pf.finish();
        job.output.probes.push_back(probe);
      }
    }
    if (f.has("pressure_probes")) {
      const json& probes = f.raw("pressure_probes");
      if (!probes.is_array())
        throw ValidationError("output.pressure_probes", "must be a list of {name, wall, at}");
      if (probes.size() > ctx.limits.max_probes)
        throw ValidationError("output.pressure_probes", "more than the limit max_probes = " +
                                                            std::to_string(ctx.limits.max_probes));
      std::set<std::string> names;
      for (std::size_t k = 0; k < probes.size(); ++k) {
        Fields pf(probes[k], "output.pressure_probes[" + std::to_string(k) + "]");
        core::PressureProbe probe;
        probe.name = pf.required_string("name");
        if (probe.name.empty() || probe.name.size() > 64 ||
            probe.name.find_first_of("/\\,\"\n\r\t") != std::string::npos)
          throw ValidationError(pf.at("name"), "must be 1-64 characters without / \\ , \" or control characters");
        if (!names.insert(probe.name).second)
          throw ValidationError(pf.at("name"), "duplicate pressure probe name \"" + probe.name + "\"");
        const std::string wall = pf.required_string("wall");
        if (wall == "left") probe.wall = core::Wall::kLeft;
        else if (wall == "right") probe.wall = core::Wall::kRight;
        else if (wall == "bottom") probe.wall = core::Wall::kBottom;
        else if (wall == "roof") probe.wall = core::Wall::kRoof;
        else
          throw ValidationError(pf.at("wall"), "must be \"left\", \"right\", \"bottom\" or \"roof\", got \"" +
                                                   wall + "\"");
        probe.at = pf.number("at");
        const bool side = probe.wall == core::Wall::kLeft || probe.wall == core::Wall::kRight;
        const double extent = side ? job.tank.height : job.tank.length;
        if (!(probe.at >= 0.0 && probe.at <= extent))
          throw ValidationError(pf.at("at"), std::string(side ? "height above the bottom" : "distance from the left wall") +
                                                 " must be within the " + wall + " wall [0, " + fmt(extent) +
                                                 "] m, got " + fmt(probe.at));
        pf.finish();
        job.output.pressure_probes.push_back(probe);
      }
    }
    if (f.has("snapshots"))
      job.output.snapshot_times = parse_snapshots(f.raw("snapshots"), job.start, job.end, ctx.limits);
    f.finish();
  }
  const bool runs_sph = job.model == Model::kSph || job.model == Model::kAuto;
  if (runs_sph && job.output.interval < derived.dt)
    throw ValidationError("output.interval", "must be at least the time step (" + fmt(derived.dt) +
                                                 " s), got " + fmt(job.output.interval));
  // the output samples, bounded like time steps: the linear model steps from sample to sample,
  // and an interval of 1e-9 s would otherwise ask it for 1e9 samples of every series
  const double samples = std::floor((job.end - job.start) / job.output.interval) + 1.0;
  if (samples > double(ctx.limits.max_steps))
    throw ValidationError("output.interval", fmt(samples) +
                                                 " output samples exceed the limit max_steps = " +
                                                 std::to_string(ctx.limits.max_steps));
  // ensemble: members that differ by a perturbation of the initial positions (ensemble.hpp)
  if (top.has("ensemble")) {
    if (job.model == Model::kLinear || job.model == Model::kPotential)
      throw ValidationError("ensemble", std::string("the ") + to_string(job.model) +
                                            " model is deterministic: an ensemble needs model "
                                            "\"sph\" or \"auto\"");
    Fields f(top.raw("ensemble"), "ensemble");
    if (!f.has("members")) throw ValidationError("ensemble.members", "is required");
    core::EnsembleSpec e;
    e.members = int(f.integer("members", 0, core::kMinMembers, core::kMaxMembers));
    e.seed = std::uint64_t(f.integer("seed", std::int64_t(e.seed), 0,
                                     std::int64_t(core::kMaxEnsembleSeed)));
    f.finish();
    job.ensemble = e;
  }
  top.finish();

  // limits on the cost of a potential-flow run: its grid nodes (against max_particles) and its
  // time steps (the output interval holds a whole number of them, potential_model.hpp). With
  // "auto" they do not reject the job: the potential step is left out of the choice (the
  // reason goes to model_choice)
  if (job.model == Model::kPotential || job.model == Model::kAuto) {
    const double nodes = double(job.potential.cells_x + 1) * job.potential.cells_y;
    const double asked = job.potential.dt > 0.0 ? job.potential.dt
                                                : core::potential_time_step(job.tank, job.potential);
    const double steps = (samples - 1.0) * std::ceil(job.output.interval / asked - 1e-9);
    std::string field, reason;
    if (nodes > double(ctx.limits.max_particles)) {
      field = "potential.cells_x";
      reason = std::to_string(job.potential.cells_x + 1) + " x " +
               std::to_string(job.potential.cells_y) + " grid nodes exceed the limit max_particles = " +
               std::to_string(ctx.limits.max_particles);
    } else if (steps > double(ctx.limits.max_steps)) {
      field = job.potential.dt > 0.0 ? "potential.dt" : "potential.cfl";
      reason = fmt(steps) + " time steps exceed the limit max_steps = " +
               std::to_string(ctx.limits.max_steps);
    }
    if (!reason.empty()) {
      if (job.model == Model::kPotential) throw ValidationError(field, reason);
      job.potential_skipped = field + ": " + reason;
    }
  }
  // limits on the cost of an SPH run
  if (runs_sph) {
    // the count in 64 bits, before anything derived from it (nx * ny overflows an int for
    // absurd resolutions); the same lattice as derive_params()
    const double dx = job.tank.length / job.numerics.particles_x;
    const double ny = job.numerics.particles_y > 0
                          ? double(job.numerics.particles_y)
                          : std::max(1.0, std::round(job.tank.fill_height / dx));
    // particles of comparable sides: the support h = beta max(dx, dy) (seed section 2.1), the
    // gauges and the list's reserve assume them; every lattice derived from a fill of half a
    // spacing or more has dy/dx between 1/2 and 2
    const double aspect = job.tank.fill_height / ny / dx;
    if (!(aspect >= 0.5 && aspect <= 2.0)) {
      if (job.numerics.particles_y > 0)
        throw ValidationError("numerics.particles_y",
                              fmt(ny) + " rows make particles " + fmt(job.tank.fill_height / ny) +
                                  " m high for a spacing of " + fmt(dx) +
                                  " m along the length: dy/dx must be between 0.5 and 2");
      throw ValidationError("tank.fill_height",
                            "must be at least half a particle spacing (" + fmt(0.5 * dx) +
                                " m with " + std::to_string(job.numerics.particles_x) +
                                " particles across), got " + fmt(job.tank.fill_height));
    }
    const double count = double(job.numerics.particles_x) * ny;
    if (count > double(ctx.limits.max_particles))
      throw ValidationError("numerics.particles_x",
                            std::to_string(job.numerics.particles_x) + " x " + fmt(ny) + " = " +
                                fmt(count) + " particles exceed the limit max_particles = " +
                                std::to_string(ctx.limits.max_particles));
    if (derived.h * 2.0 > job.tank.length || derived.h * 2.0 > job.tank.height)
      throw ValidationError("numerics.particles_x", "too few particles: the smoothing length " +
                                                        fmt(derived.h) + " m exceeds half the tank");
    // with the symplectic integrator's variable step, the count at its largest step: a lower
    // bound (run_sph ends a run whose step collapses)
    const double steps = std::ceil((job.end - job.start + job.numerics.settle_time) / derived.dt);
    if (steps > double(ctx.limits.max_steps))
      throw ValidationError("numerics.dt", fmt(steps) + " time steps exceed the limit max_steps = " +
                                               std::to_string(ctx.limits.max_steps));
    // an ensemble's members together
    if (job.ensemble && steps * job.ensemble->members > double(ctx.limits.max_steps))
      throw ValidationError("ensemble.members",
                            std::to_string(job.ensemble->members) + " members of " + fmt(steps) +
                                " time steps exceed the limit max_steps = " +
                                std::to_string(ctx.limits.max_steps) + " for the whole ensemble");
  }
  return job;
}

json effective_parameters(const JobSpec& job) {
  const core::SimParams p = sim_params(job);
  const core::NumericsSpec& n = job.numerics;
  json probes = json::array();
  for (const core::Probe& probe : job.output.probes) probes.push_back({{"name", probe.name}, {"x", probe.x}});
  json pressure_probes = json::array();
  for (const core::PressureProbe& probe : job.output.pressure_probes)
    pressure_probes.push_back(
        {{"name", probe.name}, {"wall", core::to_string(probe.wall)}, {"at", probe.at}});
  const core::RecordInfo scaled = job.record.info();
  json vertical_echo = nullptr;
  if (job.vertical) {
    const core::RecordInfo v = job.vertical->info();
    vertical_echo = {{"record", job.vertical_name},
                     {"npts", job.vertical_source.npts},
                     {"record_pga_g", job.vertical_source.pga_g},
                     {"scale", job.vertical_scale},
                     {"pga_g", v.pga_g},
                     {"pga_time", v.pga_time}};
  }
  json e = {
      {"model", to_string(job.model)},
      {"tank", {{"length", job.tank.length}, {"breadth", job.tank.breadth},
                {"height", job.tank.height}, {"fill_height", job.tank.fill_height}}},
      {"fluid", {{"density", job.fluid.density}, {"viscosity", job.fluid.viscosity}}},
      {"excitation", {{"record", job.record_name},
                      {"npts", job.record_source.npts},
                      {"record_dt", job.record_source.dt},
                      {"record_duration", job.record_source.duration},
                      {"record_pga_g", job.record_source.pga_g},
                      {"record_pga_time", job.record_source.pga_time},
                      {"scale", job.scale},
                      {"pga_g", scaled.pga_g},
                      {"pga_time", scaled.pga_time},
                      {"start", job.start},
                      {"end", job.end},
                      {"vertical", vertical_echo}}},
      {"output", {{"interval", job.output.interval}, {"force_window", job.output.force_window},
                  {"probes", probes},
                  {"pressure_probes", pressure_probes},
                  {"snapshots", job.output.snapshot_times}}},
  };
  const core::CodeCheck cc = core::code_check(job.tank, job.fluid, job.record);
  e["code_check"] = {{"mass", cc.mass},
                     {"impulsive_mass", cc.impulsive_mass},
                     {"convective_mass", cc.convective_mass},
                     {"impulsive_height", cc.impulsive_height},
                     {"convective_height", cc.convective_height},
                     {"impulsive_height_ibp", cc.impulsive_height_ibp},
                     {"convective_height_ibp", cc.convective_height_ibp},
                     {"convective_period", cc.convective_period},
                     {"convective_stiffness", cc.convective_stiffness},
                     {"first_mode_period", cc.first_mode_period},
                     {"sa_first_mode_g", cc.sa_first_mode},
                     {"sa_convective_g", cc.sa_convective},
                     {"sloshing_height_first_mode", cc.sloshing_height_first_mode},
                     {"sloshing_height_aci", cc.sloshing_height_aci},
                     {"freeboard", cc.freeboard},
                     {"freeboard_ok", cc.freeboard_ok}};
  // the ACI 350.3 load figures per metre of breadth, elastic, beside the simulated peaks
  const core::AciLoads aci = core::aci_loads(job.tank, job.fluid, cc, job.record,
                                             job.vertical ? &*job.vertical : nullptr,
                                             job.output.pressure_probes);
  json aci_gauges = json::object();
  for (const core::AciGaugePressure& g : aci.gauges)
    aci_gauges[g.name] = {{"at", g.at},
                          {"hydrostatic", g.hydrostatic},
                          {"impulsive", g.impulsive},
                          {"convective", g.convective},
                          {"vertical", g.vertical},
                          {"combined", g.combined}};
  e["code_check"]["loads"] = {{"impulsive_shear", aci.impulsive_shear},
                              {"convective_shear", aci.convective_shear},
                              {"base_shear", aci.base_shear},
                              {"moment_ebp", aci.moment_ebp},
                              {"moment_ibp", aci.moment_ibp},
                              {"vertical_accel_g", aci.vertical_accel_g},
                              {"pressure_probes", std::move(aci_gauges)},
                              {"clauses", aci.clauses}};
  if (job.model == Model::kSph || job.model == Model::kAuto) {
    e["preset"] = job.preset;
    e["numerics"] = effective_numerics(p);
    e["particles"] = p.particles;
    e["dx"] = p.dx;
    e["dy"] = p.dy;
    e["h"] = p.h;
    e["mass"] = p.mass;
    e["c0"] = p.c0;
    e["B"] = p.b_tait;
    e["dt"] = p.dt;
    e["time_step"] = core::to_string(n.time_step);
    if (n.time_step == core::TimeStepMode::kAuto) {
      // the criteria for the liquid at rest (flow speed 0.1 c0) under the record's peak
      const double vertical_pga = job.vertical ? job.vertical->info().pga : 0.0;
      const core::TimeStepLimits l = core::time_step_limits(
          n.integrator, p.h, p.c0, p.nu, 0.1 * p.c0,
          std::hypot(core::kGravity + vertical_pga, job.record.info().pga));
      e["dt_limits"] = {{"acoustic", l.acoustic}, {"body_force", l.body_force},
                        {"viscous", l.viscous}, {"safety", n.dt_safety}};
    }
    if (job.resolution)
      e["resolution"] = {{"tolerance", job.resolution->tolerance},
                         {"expected_error", job.resolution->expected_error},
                         {"reason", job.resolution->reason}};
    // with a variable step, the count at the largest step (a lower bound)
    e["steps"] = static_cast<std::int64_t>(std::ceil((job.end - job.start) / p.dt - 1e-9));
    e["gravity"] = core::kGravity;
  }
  e["ensemble"] = job.ensemble ? json{{"members", job.ensemble->members},
                                       {"seed", job.ensemble->seed}}
                               : json(nullptr);
  if (job.model == Model::kPotential || job.model == Model::kAuto) {
    const core::PotentialSpec& ps = job.potential;
    const double asked = ps.dt > 0.0 ? ps.dt : core::potential_time_step(job.tank, ps);
    const double dt = job.output.interval / std::ceil(job.output.interval / asked - 1e-9);
    e["potential"] = {{"cells_x", ps.cells_x},
                      {"cells_y", ps.cells_y},
                      {"cfl", ps.dt > 0.0 ? json(nullptr) : json(ps.cfl)},
                      {"dt", dt},
                      {"damping_ratio", ps.damping_ratio},
                      {"laminar_damping_ratio", core::laminar_damping_ratio(job.tank, job.fluid)},
                      {"dx", job.tank.length / ps.cells_x},
                      {"dsigma", 1.0 / ps.cells_y},
                      {"steps", static_cast<std::int64_t>(std::llround((job.end - job.start) / dt))},
                      {"max_slope", core::PotentialLimits::kMaxSlope},
                      {"min_normal_gravity", core::PotentialLimits::kMinNormalGravity},
                      {"min_depth_fraction", core::PotentialLimits::kMinDepthFraction}};
  }
  if (job.model != Model::kSph) {
    e["linear"] = {{"damping_ratio", job.linear.damping_ratio}, {"modes", job.linear.modes}};
    e["f1"] = core::sloshing_omega(job.tank.length, job.tank.fill_height, 1) / (2.0 * M_PI);
  }
  return e;
}

}  // namespace slosh::api
