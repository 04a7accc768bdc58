#include "slosh/api/numerics_table.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "slosh/api/job.hpp"
#include "text.hpp"

namespace slosh::api {

using nlohmann::json;
using nlohmann::ordered_json;
using core::NumericsSpec;

namespace {

FieldRange closed(double min, double max) { return {min, max, false, false}; }
FieldRange left_open(double min, double max) { return {min, max, true, false}; }

// The type of the NumericsSpec member a pointer-to-member names.
template <auto Member>
using MemberType = std::remove_cvref_t<decltype(std::declval<NumericsSpec&>().*Member)>;

template <auto Member>
NumericsField number(const char* name, FieldRange range, const char* unit, const char* doc) {
  static_assert(std::is_same_v<MemberType<Member>, double>);
  NumericsField f;
  f.name = name;
  f.type = FieldType::kNumber;
  f.range = range;
  f.unit = unit;
  f.doc = doc;
  f.get = [](const NumericsSpec& n) { return json(n.*Member); };
  f.set = [](NumericsSpec& n, const json& v) { n.*Member = v.get<double>(); };
  return f;
}

template <auto Member>
NumericsField integer(const char* name, FieldRange range, const char* doc) {
  static_assert(std::is_same_v<MemberType<Member>, int>);
  NumericsField f;
  f.name = name;
  f.type = FieldType::kInteger;
  f.range = range;
  f.doc = doc;
  f.get = [](const NumericsSpec& n) { return json(n.*Member); };
  f.set = [](NumericsSpec& n, const json& v) { n.*Member = static_cast<int>(v.get<std::int64_t>()); };
  return f;
}

template <auto Member>
NumericsField boolean(const char* name, const char* doc) {
  static_assert(std::is_same_v<MemberType<Member>, bool>);
  NumericsField f;
  f.name = name;
  f.type = FieldType::kBoolean;
  f.doc = doc;
  f.get = [](const NumericsSpec& n) { return json(n.*Member); };
  f.set = [](NumericsSpec& n, const json& v) { n.*Member = v.get<bool>(); };
  return f;
}

// An enum class member; its choices are the names core::to_string() gives the listed values.
template <auto Member, auto... Values>
NumericsField choice(const char* name, const char* doc) {
  static_assert((std::is_same_v<MemberType<Member>, decltype(Values)> && ...));
  NumericsField f;
  f.name = name;
  f.type = FieldType::kChoice;
  f.choices = {core::to_string(Values)...};
  f.doc = doc;
  f.get = [](const NumericsSpec& n) { return json(core::to_string(n.*Member)); };
  f.set = [](NumericsSpec& n, const json& v) {
    for (const MemberType<Member> value : {Values...})
      if (v.get<std::string>() == core::to_string(value)) n.*Member = value;
  };
  return f;
}

NumericsField selector(const char* name, FieldType type, json fallback, const char* doc) {
  NumericsField f;
  f.name = name;
  f.type = type;
  f.selector_default = std::move(fallback);
  f.doc = doc;
  return f;
}

std::vector<NumericsField> make_table() {
  using core::Integrator;
  using core::KernelType;
  std::vector<NumericsField> rows;

  // selectors, read first: the preset gives every default, "resolution" asks for particles_x
  NumericsField preset = selector(
      "preset", FieldType::kChoice, "paper",
      "The defaults that every other field overrides: \"paper\" the seed paper's method and "
      "numbers, \"accurate\" the most accurate configuration measured, \"fast\" the cheapest "
      "whose measured error stays within 5 % (docs/accuracy.md).");
  preset.choices = preset_names();
  rows.push_back(preset);
  NumericsField resolution = selector(
      "resolution", FieldType::kChoice, nullptr,
      "\"auto\": particles_x becomes the coarsest measured spacing whose expected error on the "
      "peak elevation meets tolerance, for the job's kernel and beta; not with particles_x.");
  resolution.choices = {"auto"};
  rows.push_back(resolution);
  NumericsField tolerance = selector(
      "tolerance", FieldType::kNumber, 0.05,
      "Relative error on the peak elevation that \"resolution\": \"auto\" must meet; only with it.");
  tolerance.range = left_open(0.0, 1.0);
  rows.push_back(tolerance);

  // the members of core::NumericsSpec
  rows.push_back(choice<&NumericsSpec::kernel, KernelType::kSpiky, KernelType::kWendlandC2>(
      "kernel",
      "Smoothing kernel: \"spiky\" (seed eq. 4) or \"wendland_c2\" (Wendland 1995, not in the "
      "paper)."));
  rows.push_back(choice<&NumericsSpec::integrator, Integrator::kAdamsBashforth4,
                        Integrator::kSymplectic>(
      "integrator",
      "Time integrator: \"ab4\" (Adams-Bashforth 4, Crank-Nicolson positions, seed eqs. 16-18) "
      "or \"symplectic\" (kick-drift-kick Stormer-Verlet, not in the paper)."));
  rows.push_back(integer<&NumericsSpec::particles_x>(
      "particles_x", closed(4, 100000), "Particles across the tank length: dx = length / particles_x."));
  NumericsField particles_y = integer<&NumericsSpec::particles_y>(
      "particles_y", closed(0, 100000),
      "Particles across the fill depth; 0 takes round(fill_height / dx) (15 in the paper's "
      "tank), and the effective parameters echo the count used.");
  particles_y.echo = [](const core::SimParams& p) { return json(p.ny); };
  rows.push_back(particles_y);
  rows.push_back(number<&NumericsSpec::beta>(
      "beta", closed(1.0, 6.0), "",
      "Smoothing length over the particle spacing: h = beta max(dx, dy) (seed section 2.1)."));
  // dt carries the time-step mode too: a number is a fixed step, "auto" the criteria's step
  NumericsField dt = number<&NumericsSpec::dt>(
      "dt", left_open(0.0, 0.01), "s",
      "Fixed time step (seed section 3.3), or \"auto\": the step of the stability criteria "
      "times dt_safety (docs/stability.md).");
  dt.alternative = "auto";
  dt.get = [](const NumericsSpec& n) {
    return n.time_step == core::TimeStepMode::kAuto ? json("auto") : json(n.dt);
  };
  dt.set = [](NumericsSpec& n, const json& v) {
    if (v.is_string()) {
      n.time_step = core::TimeStepMode::kAuto;
    } else {
      n.dt = v.get<double>();
      n.time_step = core::TimeStepMode::kFixed;
    }
  };
  rows.push_back(dt);
  rows.push_back(number<&NumericsSpec::dt_safety>(
      "dt_safety", left_open(0.0, 1.0), "",
      "Factor on the automatic time step (dt \"auto\"); below 1 is more cautious."));
  rows.push_back(number<&NumericsSpec::gamma>("gamma", closed(1.0, 10.0), "",
                                              "Tait exponent (seed eq. 13)."));
  rows.push_back(number<&NumericsSpec::b_coefficient>(
      "b_coefficient", left_open(0.0, 1e6), "",
      "Tait stiffness factor: B = b_coefficient rho0 g fill_height / gamma (seed eq. 13)."));
  rows.push_back(number<&NumericsSpec::restitution>(
      "restitution", closed(0.0, 1.0), "",
      "Coefficient of restitution e of the wall bounce-back (seed eq. 15)."));
  rows.push_back(number<&NumericsSpec::bounce_distance>(
      "bounce_distance", closed(0.0, 1.0), "",
      "Distance from a wall within which bounce-back acts, in units of dx."));
  rows.push_back(boolean<&NumericsSpec::corner_ghosts>(
      "corner_ghosts", "Point-mirrored ghost particles in the corners where two walls meet."));
  rows.push_back(boolean<&NumericsSpec::hydrostatic_ghosts>(
      "hydrostatic_ghosts",
      "Ghost pressure corrected by the body force across the wall (the paper copies the inner "
      "pressure, seed eq. 14)."));
  rows.push_back(number<&NumericsSpec::density_diffusion>(
      "density_diffusion", closed(0.0, 1.0), "",
      "delta of the delta-SPH density diffusion (Molteni & Colagrossi 2009); 0 = off, as in the "
      "paper."));
  rows.push_back(choice<&NumericsSpec::diffusion_form, core::DiffusionForm::kMolteniColagrossi,
                        core::DiffusionForm::kFourtakas>(
      "diffusion_form",
      "Form of the density diffusion: \"molteni_colagrossi\" (every pair, the hydrostatic "
      "stratification diffused too) or \"fourtakas\" (fluid pairs less the hydrostatic density "
      "difference, Fourtakas et al. 2019)."));
  rows.push_back(boolean<&NumericsSpec::local_sound_speed>(
      "local_sound_speed",
      "With dt \"auto\": the acoustic criterion on the largest local sound speed c0 "
      "(rho / rho0)^((gamma - 1) / 2) of the last step instead of c0."));
  rows.push_back(number<&NumericsSpec::artificial_viscosity>(
      "artificial_viscosity", closed(0.0, 10.0), "",
      "alpha of Monaghan's (1992) artificial viscosity; 0 = off, as in the paper."));
  rows.push_back(number<&NumericsSpec::max_density_deviation>(
      "max_density_deviation", left_open(0.0, 10.0), "",
      "|rho / rho0 - 1| beyond which a run stops as diverged."));
  rows.push_back(number<&NumericsSpec::settle_time>(
      "settle_time", closed(0.0, 60.0), "s",
      "Damped settling of the liquid at rest before the record starts (Otter 1966, Underwood "
      "1983); 0 = none, as in the paper. A preset's value is for the paper's tank and, unless "
      "given, scales with the depth's acoustic time, sqrt((h_l / 0.1 m) (200 / b_coefficient))."));
  rows.push_back(number<&NumericsSpec::settle_damping_time>(
      "settle_damping_time", left_open(0.0, 10.0), "s",
      "e-folding time of the velocity damping while settling; scaled as settle_time unless "
      "given."));
  return rows;
}

std::string join_choices(const std::vector<std::string>& choices) {
  std::string s;
  for (std::size_t k = 0; k < choices.size(); ++k)
    s += (k == 0 ? "" : k + 1 == choices.size() ? " or " : ", ") + ("\"" + choices[k] + "\"");
  return s;
}

std::string range_text(const NumericsField& f) {
  const FieldRange& r = f.range;
  auto text = [&](double v) {
    return f.type == FieldType::kInteger ? std::to_string(static_cast<std::int64_t>(v)) : fmt(v);
  };
  return std::string(r.min_exclusive ? "(" : "[") + text(r.min) + ", " + text(r.max) +
         (r.max_exclusive ? ")" : "]");
}

// The bounds of a range as OpenAPI 3.0 writes them (exclusiveMinimum is a flag there).
void add_range(ordered_json& s, const NumericsField& f) {
  auto value = [&](double v) {
    return f.type == FieldType::kInteger ? ordered_json(static_cast<std::int64_t>(v))
                                         : ordered_json(v);
  };
  s["minimum"] = value(f.range.min);
  if (f.range.min_exclusive) s["exclusiveMinimum"] = true;
  s["maximum"] = value(f.range.max);
  if (f.range.max_exclusive) s["exclusiveMaximum"] = true;
}

ordered_json field_schema(const NumericsField& f) {
  ordered_json s = ordered_json::object();
  switch (f.type) {
    case FieldType::kNumber:
      if (f.alternative) {
        ordered_json n = {{"type", "number"}};
        add_range(n, f);
        const ordered_json alternative = {{"type", "string"},
                                          {"enum", ordered_json::array({f.alternative})}};
        s["oneOf"] = ordered_json::array({n, alternative});
      } else {
        s["type"] = "number";
        add_range(s, f);
      }
      break;
    case FieldType::kInteger:
      s["type"] = "integer";
      add_range(s, f);
      break;
    case FieldType::kBoolean: s["type"] = "boolean"; break;
    case FieldType::kChoice:
      s["type"] = "string";
      s["enum"] = f.choices;
      break;
  }
  std::string description = f.doc;
  if (*f.unit) description += std::string(" Unit: ") + f.unit + ".";
  if (f.is_selector()) {
    if (!f.selector_default.is_null()) s["default"] = f.selector_default;
  } else {
    // the default preset's value, and each preset's where they differ
    const std::string default_preset =
        find_numerics_field("preset")->selector_default.get<std::string>();
    s["default"] = f.get(*preset_numerics(default_preset));
    ordered_json by_preset = ordered_json::object();
    bool differ = false;
    for (const std::string& name : preset_names()) {
      by_preset[name] = f.get(*preset_numerics(name));
      differ = differ || by_preset[name] != s["default"];
    }
    if (differ) {
      s["x-preset-defaults"] = by_preset;
      std::string list;
      for (const auto& [name, value] : by_preset.items())
        list += (list.empty() ? "" : ", ") + name + " " +
                (value.is_string() ? value.get<std::string>() : value.dump());
      description += " Default by preset: " + list + ".";
    }
  }
  s["description"] = description;
  return s;
}

// JSON with spaces after ':' and ',' (a YAML flow collection as well), its objects laid out
// one member a line down to the given depth and on one line below it, arrays on one line.
std::string layout(const ordered_json& j, int depth, const std::string& indent) {
  if (j.is_array()) {
    std::string s = "[";
    for (std::size_t k = 0; k < j.size(); ++k) s += (k ? ", " : "") + layout(j[k], 0, indent);
    return s + "]";
  }
  if (j.is_number_float()) {
    // 5e-05 as 5.0e-05: a float to YAML 1.1 readers too, which want a point in the mantissa
    std::string s = j.dump();
    if (s.find('e') != std::string::npos && s.find('.') == std::string::npos)
      s.insert(s.find('e'), ".0");
    return s;
  }
  if (!j.is_object()) return j.dump();
  std::string s = "{";
  bool first = true;
  for (const auto& [key, value] : j.items()) {
    s += first ? "" : ",";
    s += depth > 0 ? "\n" + indent + "  " : first ? "" : " ";
    s += ordered_json(key).dump() + ": " + layout(value, depth - 1, indent + "  ");
    first = false;
  }
  return s + (depth > 0 && !first ? "\n" + indent + "}" : "}");
}

}  // namespace

const std::vector<NumericsField>& numerics_fields() {
  static const std::vector<NumericsField> rows = make_table();
  return rows;
}

const NumericsField* find_numerics_field(const std::string& name) {
  for (const NumericsField& f : numerics_fields())
    if (name == f.name) return &f;
  return nullptr;
}

json validate_numerics_value(const NumericsField& f, const json& v, const std::string& path) {
  switch (f.type) {
    case FieldType::kNumber: {
      if (f.alternative && !v.is_number()) {
        if (v.is_string() && v.get<std::string>() == f.alternative) return v;
        throw ValidationError(path, std::string("must be a number") +
                                        (std::string(f.unit) == "s" ? " of seconds" : "") +
                                        " or \"" + f.alternative + "\", got " + v.dump());
      }
      if (!v.is_number()) throw ValidationError(path, "must be a number, got " + type_name(v));
      const double d = v.get<double>();
      if (!std::isfinite(d)) throw ValidationError(path, "must be finite");
      if (!f.range.contains(d))
        throw ValidationError(path, "must be in " + range_text(f) + ", got " + fmt(d));
      return d;
    }
    case FieldType::kInteger: {
      if (!v.is_number_integer() &&
          !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()))
        throw ValidationError(path, "must be an integer, got " + v.dump());
      const double d = v.get<double>();
      if (!f.range.contains(d))
        throw ValidationError(path, "must be in " + range_text(f) + ", got " + v.dump());
      return static_cast<std::int64_t>(d);
    }
    case FieldType::kBoolean:
      if (!v.is_boolean()) throw ValidationError(path, "must be true or false, got " + v.dump());
      return v;
    case FieldType::kChoice:
      if (!v.is_string()) throw ValidationError(path, "must be a string, got " + type_name(v));
      for (const std::string& c : f.choices)
        if (v.get<std::string>() == c) return v;
      throw ValidationError(path, "must be " + join_choices(f.choices) + ", got " + v.dump());
  }
  throw ValidationError(path, "has an unknown type");  // unreachable: every FieldType is handled
}

json effective_numerics(const core::SimParams& p) {
  json e = json::object();
  for (const NumericsField& f : numerics_fields())
    if (!f.is_selector()) e[f.name] = f.echo ? f.echo(p) : f.get(p.numerics);
  return e;
}

ordered_json numerics_schema() {
  ordered_json properties = ordered_json::object();
  for (const NumericsField& f : numerics_fields()) properties[f.name] = field_schema(f);
  return {{"type", "object"},
          {"description",
           "Numerical choices of the SPH model: a preset, then any field below overriding it "
           "(generated from api/src/numerics_table.cpp). Unknown keys are rejected."},
          {"additionalProperties", false},
          {"properties", properties}};
}

std::string with_numerics_schema(const std::string& yaml) {
  std::vector<std::string> lines;
  std::istringstream in(yaml);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  auto trimmed_starts_with = [](const std::string& line, const char* marker) {
    const std::size_t first = line.find_first_not_of(' ');
    return first != std::string::npos && line.compare(first, std::string(marker).size(), marker) == 0;
  };
  std::size_t begin = lines.size(), end = lines.size();
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (begin == lines.size() && trimmed_starts_with(lines[k], kSchemaBegin)) begin = k;
    else if (begin < lines.size() && trimmed_starts_with(lines[k], kSchemaEnd)) {
      end = k;
      break;
    }
  }
  if (begin == lines.size() || end == lines.size())
    throw std::runtime_error(std::string("the OpenAPI document has no lines \"") + kSchemaBegin +
                             "\" ... \"" + kSchemaEnd + "\"");
  const std::string indent(lines[begin].find_first_not_of(' '), ' ');
  std::string out;
  for (std::size_t k = 0; k <= begin; ++k) out += lines[k] + "\n";
  // the block's members and each field on a line of their own
  out += indent + layout(numerics_schema(), 2, indent) + "\n";
  for (std::size_t k = end; k < lines.size(); ++k) out += lines[k] + "\n";
  if (!yaml.empty() && yaml.back() != '\n') out.pop_back();
  return out;
}

}  // namespace slosh::api
