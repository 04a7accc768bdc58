// The JSON result document and the CSV time series.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "slosh/io/result_writer.hpp"

namespace slosh::io {
namespace {

using nlohmann::json;

// A double as JSON; NaN and inf have no JSON spelling, so they become null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json vec2_array(const std::vector<core::Vec2>& points) {
  json out = json::array();
  for (const core::Vec2& p : points) out.push_back(json::array({number(p.x), number(p.y)}));
  return out;
}

json number_array(const std::vector<double>& values) {
  json out = json::array();
  for (double v : values) out.push_back(number(v));
  return out;
}

// Indices of the time samples kept by options: inside [t0, t1], then every N-th of those.
std::vector<std::size_t> kept_samples(const std::vector<double>& time, const JsonOptions& options) {
  const std::size_t every = options.every > 1 ? static_cast<std::size_t>(options.every) : 1;
  std::vector<std::size_t> kept;
  std::size_t inside = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (!(time[i] >= options.t0 && time[i] <= options.t1)) continue;
    if (inside % every == 0) kept.push_back(i);
    ++inside;
  }
  return kept;
}

// The kept samples of a series that runs parallel to time; a series cut short gives null.
json thinned(const std::vector<double>& series, const std::vector<std::size_t>& kept) {
  json out = json::array();
  for (std::size_t i : kept) out.push_back(i < series.size() ? number(series[i]) : json(nullptr));
  return out;
}

// Shortest text that reads back to the same double; "nan", "inf", "-inf" otherwise.
void append_number(std::string& out, double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec == std::errc()) {
    out.append(buf, end);
  } else {
    const int n = std::snprintf(buf, sizeof buf, "%.17g", v);
    out.append(buf, static_cast<std::size_t>(n > 0 ? n : 0));
  }
}

// A CSV field, quoted when RFC 4180 asks for it (comma, quote, CR or LF inside).
void append_field(std::string& out, std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) {
    out.append(field);
    return;
  }
  out.push_back('"');
  for (char c : field) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
}

void append_cell(std::string& out, const std::vector<double>& series, std::size_t i) {
  out.push_back(',');
  if (i < series.size()) append_number(out, series[i]);
}

json stats_to_json(const core::EnsembleStats& s) {
  return json{{"mean", number(s.mean)}, {"sd", number(s.sd)}, {"min", number(s.min)},
              {"max", number(s.max)}, {"p84", number(s.p84)}};
}

json peak_to_json(const core::ProbePeak& peak) {
  return json{{"max", number(peak.max)}, {"t_max", number(peak.t_max)},
              {"min", number(peak.min)}, {"t_min", number(peak.t_min)}};
}

// "ensemble": {"members", "seed", "succeeded", "peaks": {"probes": {NAME: {"max": STATS,
// "min": STATS}}, "force": {"max_abs": STATS}}, "member_peaks": [...], "envelope": {"probes":
// {NAME: {"low", "high"}}, "force": {"low", "high"}}}, the envelope thinned like the series;
// the members' own series are in the HDF5 file only
json ensemble_to_json(const core::RunResult& result, const std::vector<std::size_t>& kept) {
  const core::EnsembleResult& e = *result.ensemble;
  json probe_stats = json::object();
  json envelope = json::object();
  for (std::size_t j = 0; j < result.probes.size(); ++j) {
    const std::string& name = result.probes[j].probe.name;
    probe_stats[name] = {{"max", stats_to_json(e.probe_max[j])},
                         {"min", stats_to_json(e.probe_min[j])}};
    envelope[name] = {{"low", thinned(e.elevation_low[j], kept)},
                      {"high", thinned(e.elevation_high[j], kept)}};
  }
  json members = json::array();
  for (const core::EnsembleMember& m : e.member) {
    json probes = json::object();
    for (std::size_t j = 0; j < result.probes.size(); ++j)
      probes[result.probes[j].probe.name] = peak_to_json(m.probes[j]);
    members.push_back({{"member", m.member},
                       {"status", core::to_string(m.status)},
                       {"reason", m.reason.empty() ? json(nullptr) : json(m.reason)},
                       {"end_time", number(m.end_time)},
                       {"probes", std::move(probes)},
                       {"force", {{"max_abs", number(m.force_max_abs)},
                                  {"t", number(m.force_t_max)}}},
                       {"moment", {{"ebp", {{"max_abs", number(m.moment_ebp_max_abs)}}},
                                   {"ibp", {{"max_abs", number(m.moment_ibp_max_abs)}}}}}});
  }
  return json{{"members", e.members},
              {"seed", e.seed},
              {"succeeded", e.succeeded},
              {"peaks", {{"probes", std::move(probe_stats)},
                         {"force", {{"max_abs", stats_to_json(e.force_max_abs)}}},
                         {"moment", {{"ebp", {{"max_abs", stats_to_json(e.moment_ebp_max_abs)}}},
                                     {"ibp", {{"max_abs", stats_to_json(e.moment_ibp_max_abs)}}}}}}},
              {"member_peaks", std::move(members)},
              {"envelope", {{"probes", std::move(envelope)},
                            {"force", {{"low", thinned(e.force_low, kept)},
                                       {"high", thinned(e.force_high, kept)}}}}}};
}

}  // namespace

json snapshot_to_json(const core::Snapshot& snapshot) {
  return json{{"t", number(snapshot.t)},
              {"position", vec2_array(snapshot.position)},
              {"velocity", vec2_array(snapshot.velocity)},
              {"density", number_array(snapshot.density)},
              {"pressure", number_array(snapshot.pressure)},
              {"surface", vec2_array(snapshot.surface)}};
}

json result_to_json(const core::RunResult& result, const json& effective,
                    const JsonOptions& options) {
  const std::vector<std::size_t> kept = kept_samples(result.time, options);

  // series, thinned alike
  json probes = json::object();
  json probe_peaks = json::object();
  for (const core::ProbeSeries& series : result.probes) {
    probes[series.probe.name] = {{"x", number(series.probe.x)},
                                 {"elevation", thinned(series.elevation, kept)}};
    probe_peaks[series.probe.name] = peak_to_json(series.peak);
  }

  // wall pressure gauges and loads (docs/loads.md)
  json pressure_probes = json::object();
  json pressure_peaks = json::object();
  for (const core::PressureSeries& series : result.pressure_probes) {
    pressure_probes[series.probe.name] = {{"wall", core::to_string(series.probe.wall)},
                                          {"at", number(series.probe.at)},
                                          {"pressure", thinned(series.pressure, kept)}};
    pressure_peaks[series.probe.name] = {{"max", number(series.max)}, {"t", number(series.t_max)}};
  }
  const core::LoadSeries& loads = result.loads;

  // snapshots inside the time window
  json snapshots = json::array();
  if (options.snapshots) {
    for (const core::Snapshot& s : result.snapshots) {
      if (s.t >= options.t0 && s.t <= options.t1) snapshots.push_back(snapshot_to_json(s));
    }
  }

  const core::Diagnostics& d = result.diagnostics;
  json ensemble = result.ensemble ? ensemble_to_json(result, kept) : json(nullptr);
  json quality = nullptr;
  if (result.quality) {
    json checks = json::array();
    for (const core::QualityCheck& c : result.quality->checks)
      checks.push_back({{"name", c.name}, {"value", number(c.value)}, {"limit", number(c.limit)},
                        {"ok", c.ok}, {"why", c.why}});
    quality = {{"verdict", result.quality->verdict}, {"checks", std::move(checks)}};
  }
  // the energy balance of an SPH run; null for a model that has none (the linear model)
  auto energy = [&kept](const std::vector<double>& series) {
    return series.empty() ? json(nullptr) : thinned(series, kept);
  };
  return json{
      {"status", core::to_string(result.status)},
      {"model", result.model},
      {"model_choice", result.model_choice.empty() ? json(nullptr) : json(result.model_choice)},
      {"reason", result.reason.empty() ? json(nullptr) : json(result.reason)},
      {"end_time", number(result.end_time)},
      {"effective", effective},
      {"time", thinned(result.time, kept)},
      {"probes", std::move(probes)},
      {"force", thinned(result.force, kept)},
      {"pressure_probes", std::move(pressure_probes)},
      {"moment", {{"ebp", thinned(loads.moment_ebp, kept)}, {"ibp", thinned(loads.moment_ibp, kept)}}},
      {"roof_force", thinned(loads.roof_force, kept)},
      {"pressure_filter", loads.filter.empty() ? json(nullptr) : json(loads.filter)},
      {"peaks",
       {{"probes", std::move(probe_peaks)},
        {"force", {{"max_abs", number(result.force_max_abs)}, {"t", number(result.force_t_max)}}},
        {"pressure_probes", std::move(pressure_peaks)},
        {"moment",
         {{"ebp", {{"max_abs", number(loads.moment_ebp_max_abs)}, {"t", number(loads.moment_ebp_t_max)}}},
          {"ibp", {{"max_abs", number(loads.moment_ibp_max_abs)}, {"t", number(loads.moment_ibp_t_max)}}}}},
        {"roof_force", {{"max", number(loads.roof_force_max)}, {"t", number(loads.roof_force_t_max)}}}}},
      {"quality", std::move(quality)},
      {"ensemble", std::move(ensemble)},
      {"snapshots", std::move(snapshots)},
      {"diagnostics",
       {{"steps", d.steps},
        {"wall_seconds", number(d.wall_seconds)},
        {"max_density_deviation", number(d.max_density_deviation)},
        {"max_speed", number(d.max_speed)},
        {"bounce_events", d.bounce_events},
        {"bounced_particles", d.bounced_particles},
        {"bounced_repeatedly", d.bounced_repeatedly},
        {"bounce_force_max_abs", number(d.bounce_force_max_abs)},
        {"threads", d.threads},
        {"pairs_per_step", d.pairs_per_step},
        {"mass_initial", number(d.mass_initial)},
        {"mass_final", number(d.mass_final)},
        {"kinetic_energy", thinned(d.kinetic_energy, kept)},
        {"potential_energy", energy(d.potential_energy)},
        {"elastic_energy", energy(d.elastic_energy)},
        {"ground_work", energy(d.ground_work)}}}};
}

std::string result_to_csv(const core::RunResult& result) {
  std::string out = "t";
  for (const core::ProbeSeries& series : result.probes) {
    out.push_back(',');
    append_field(out, series.probe.name);
  }
  out += ",force,kinetic_energy,moment_ebp,moment_ibp,roof_force";
  for (const core::PressureSeries& series : result.pressure_probes) {
    out.push_back(',');
    append_field(out, "pressure_" + series.probe.name);
  }
  out.push_back('\n');
  for (std::size_t i = 0; i < result.time.size(); ++i) {
    append_number(out, result.time[i]);
    for (const core::ProbeSeries& series : result.probes) append_cell(out, series.elevation, i);
    append_cell(out, result.force, i);
    append_cell(out, result.diagnostics.kinetic_energy, i);
    append_cell(out, result.loads.moment_ebp, i);
    append_cell(out, result.loads.moment_ibp, i);
    append_cell(out, result.loads.roof_force, i);
    for (const core::PressureSeries& series : result.pressure_probes)
      append_cell(out, series.pressure, i);
    out.push_back('\n');
  }
  return out;
}

namespace {

double number(const json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

std::vector<double> numbers(const json& j) {
  std::vector<double> out;
  out.reserve(j.size());
  for (const json& v : j) out.push_back(number(v));
  return out;
}

std::vector<core::Vec2> points(const json& j) {
  std::vector<core::Vec2> out;
  out.reserve(j.size());
  for (const json& p : j) out.push_back({number(p.at(0)), number(p.at(1))});
  return out;
}

core::RunStatus run_status(const std::string& text) {
  if (text == "succeeded") return core::RunStatus::kSucceeded;
  if (text == "diverged") return core::RunStatus::kDiverged;
  if (text == "cancelled") return core::RunStatus::kCancelled;
  if (text == "out_of_range") return core::RunStatus::kOutOfRange;
  throw std::runtime_error("result document: unknown status \"" + text + "\"");
}

core::EnsembleStats stats_from_json(const json& j) {
  return {number(j.at("mean")), number(j.at("sd")), number(j.at("min")), number(j.at("max")),
          number(j.at("p84"))};
}

core::ProbePeak peak_from_json(const json& j) {
  return {number(j.at("max")), number(j.at("t_max")), number(j.at("min")), number(j.at("t_min"))};
}

// the statistics and the members' peaks (their series are in the HDF5 file only)
core::EnsembleResult ensemble_from_json(const json& j, const std::vector<core::ProbeSeries>& probes) {
  core::EnsembleResult e;
  e.members = j.at("members").get<int>();
  e.seed = j.at("seed").get<std::uint64_t>();
  e.succeeded = j.at("succeeded").get<int>();
  const json& peaks = j.at("peaks");
  for (const core::ProbeSeries& s : probes) {
    const json& p = peaks.at("probes").at(s.probe.name);
    e.probe_max.push_back(stats_from_json(p.at("max")));
    e.probe_min.push_back(stats_from_json(p.at("min")));
  }
  e.force_max_abs = stats_from_json(peaks.at("force").at("max_abs"));
  // absent from results written before the loads existed
  if (peaks.contains("moment")) {
    e.moment_ebp_max_abs = stats_from_json(peaks["moment"].at("ebp").at("max_abs"));
    e.moment_ibp_max_abs = stats_from_json(peaks["moment"].at("ibp").at("max_abs"));
  }
  const json& envelope = j.at("envelope");
  for (const core::ProbeSeries& s : probes) {
    e.elevation_low.push_back(numbers(envelope.at("probes").at(s.probe.name).at("low")));
    e.elevation_high.push_back(numbers(envelope.at("probes").at(s.probe.name).at("high")));
  }
  e.force_low = numbers(envelope.at("force").at("low"));
  e.force_high = numbers(envelope.at("force").at("high"));
  for (const json& m : j.at("member_peaks")) {
    core::EnsembleMember member;
    member.member = m.at("member").get<int>();
    member.status = run_status(m.at("status").get<std::string>());
    member.reason = m.at("reason").is_null() ? std::string() : m.at("reason").get<std::string>();
    member.end_time = number(m.at("end_time"));
    for (const core::ProbeSeries& s : probes)
      member.probes.push_back(peak_from_json(m.at("probes").at(s.probe.name)));
    member.force_max_abs = number(m.at("force").at("max_abs"));
    member.force_t_max = number(m.at("force").at("t"));
    if (m.contains("moment")) {
      member.moment_ebp_max_abs = number(m["moment"].at("ebp").at("max_abs"));
      member.moment_ibp_max_abs = number(m["moment"].at("ibp").at("max_abs"));
    }
    e.member.push_back(std::move(member));
  }
  return e;
}

}  // namespace

core::RunResult result_from_json(const nlohmann::json& doc) {
  core::RunResult r;
  r.model = doc.at("model").get<std::string>();
  if (doc.contains("model_choice") && doc["model_choice"].is_string())
    r.model_choice = doc["model_choice"].get<std::string>();
  r.status = run_status(doc.at("status").get<std::string>());
  r.reason = doc.at("reason").is_null() ? std::string() : doc.at("reason").get<std::string>();
  r.end_time = number(doc.at("end_time"));
  r.time = numbers(doc.at("time"));
  r.force = numbers(doc.at("force"));

  // probes in the order the job gave them (JSON objects do not keep it)
  const json& probes = doc.at("probes");
  const json& peaks = doc.at("peaks");
  std::vector<std::string> names;
  const json* given = nullptr;
  if (doc.contains("effective") && doc["effective"].contains("output") &&
      doc["effective"]["output"].contains("probes"))
    given = &doc["effective"]["output"]["probes"];
  if (given && given->is_array() && given->size() == probes.size()) {
    for (const json& p : *given) names.push_back(p.at("name").get<std::string>());
  } else {
    for (auto it = probes.begin(); it != probes.end(); ++it) names.push_back(it.key());
  }
  for (const std::string& name : names) {
    const json& p = probes.at(name);
    core::ProbeSeries series;
    series.probe = {name, number(p.at("x"))};
    series.elevation = numbers(p.at("elevation"));
    series.peak = peak_from_json(peaks.at("probes").at(name));
    r.probes.push_back(std::move(series));
  }
  r.force_max_abs = number(peaks.at("force").at("max_abs"));
  r.force_t_max = number(peaks.at("force").at("t"));
  // absent from results written before the loads existed
  if (doc.contains("pressure_probes") && doc["pressure_probes"].is_object()) {
    const json& gauges = doc["pressure_probes"];
    std::vector<std::string> gauge_names;
    const json* listed = nullptr;
    if (doc.contains("effective") && doc["effective"].contains("output") &&
        doc["effective"]["output"].contains("pressure_probes"))
      listed = &doc["effective"]["output"]["pressure_probes"];
    if (listed && listed->is_array() && listed->size() == gauges.size()) {
      for (const json& p : *listed) gauge_names.push_back(p.at("name").get<std::string>());
    } else {
      for (auto it = gauges.begin(); it != gauges.end(); ++it) gauge_names.push_back(it.key());
    }
    for (const std::string& name : gauge_names) {
      const json& g = gauges.at(name);
      core::PressureSeries series;
      series.probe.name = name;
      const std::string wall = g.at("wall").get<std::string>();
      for (core::Wall w : {core::Wall::kLeft, core::Wall::kRight, core::Wall::kBottom, core::Wall::kRoof})
        if (wall == core::to_string(w)) series.probe.wall = w;
      series.probe.at = number(g.at("at"));
      series.pressure = numbers(g.at("pressure"));
      const json& peak = peaks.at("pressure_probes").at(name);
      series.max = number(peak.at("max"));
      series.t_max = number(peak.at("t"));
      r.pressure_probes.push_back(std::move(series));
    }
  }
  if (doc.contains("moment") && doc["moment"].is_object()) {
    core::LoadSeries& l = r.loads;
    l.moment_ebp = numbers(doc["moment"].at("ebp"));
    l.moment_ibp = numbers(doc["moment"].at("ibp"));
    l.roof_force = numbers(doc.at("roof_force"));
    if (doc.contains("pressure_filter") && doc["pressure_filter"].is_string())
      l.filter = doc["pressure_filter"].get<std::string>();
    const json& m = peaks.at("moment");
    l.moment_ebp_max_abs = number(m.at("ebp").at("max_abs"));
    l.moment_ebp_t_max = number(m.at("ebp").at("t"));
    l.moment_ibp_max_abs = number(m.at("ibp").at("max_abs"));
    l.moment_ibp_t_max = number(m.at("ibp").at("t"));
    l.roof_force_max = number(peaks.at("roof_force").at("max"));
    l.roof_force_t_max = number(peaks.at("roof_force").at("t"));
  }
  // absent from results written before the verdict existed
  if (doc.contains("quality") && !doc.at("quality").is_null()) {
    core::Quality q;
    q.verdict = doc.at("quality").at("verdict").get<std::string>();
    for (const json& c : doc.at("quality").at("checks"))
      q.checks.push_back({c.at("name").get<std::string>(), number(c.at("value")),
                          number(c.at("limit")), c.at("ok").get<bool>(),
                          c.at("why").get<std::string>()});
    r.quality = std::move(q);
  }
  // absent from results written before ensembles existed
  if (doc.contains("ensemble") && !doc.at("ensemble").is_null())
    r.ensemble = ensemble_from_json(doc.at("ensemble"), r.probes);

  for (const json& s : doc.at("snapshots")) {
    core::Snapshot snap;
    snap.t = number(s.at("t"));
    snap.position = points(s.at("position"));
    snap.velocity = points(s.at("velocity"));
    snap.density = numbers(s.at("density"));
    snap.pressure = numbers(s.at("pressure"));
    snap.surface = points(s.at("surface"));
    r.snapshots.push_back(std::move(snap));
  }

  const json& d = doc.at("diagnostics");
  r.diagnostics.steps = d.at("steps").get<std::int64_t>();
  r.diagnostics.wall_seconds = number(d.at("wall_seconds"));
  r.diagnostics.max_density_deviation = number(d.at("max_density_deviation"));
  r.diagnostics.max_speed = number(d.at("max_speed"));
  r.diagnostics.bounce_events = d.at("bounce_events").get<std::int64_t>();
  r.diagnostics.bounced_particles = d.at("bounced_particles").get<std::int64_t>();
  // absent from results written before it existed
  r.diagnostics.pairs_per_step = d.contains("pairs_per_step") ? number(d.at("pairs_per_step")) : 0.0;
  r.diagnostics.threads = d.value("threads", 1);
  r.diagnostics.mass_initial = number(d.at("mass_initial"));
  r.diagnostics.mass_final = number(d.at("mass_final"));
  r.diagnostics.kinetic_energy = numbers(d.at("kinetic_energy"));
  // absent from results written before the energy balance existed
  r.diagnostics.bounced_repeatedly = d.value("bounced_repeatedly", std::int64_t{0});
  if (d.contains("bounce_force_max_abs")) r.diagnostics.bounce_force_max_abs = number(d.at("bounce_force_max_abs"));
  for (auto [key, series] : {std::pair{"potential_energy", &r.diagnostics.potential_energy},
                             std::pair{"elastic_energy", &r.diagnostics.elastic_energy},
                             std::pair{"ground_work", &r.diagnostics.ground_work}})
    if (d.contains(key)) *series = numbers(d.at(key));
  return r;
}

}  // namespace slosh::io
