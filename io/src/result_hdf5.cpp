// The HDF5 result file (HDF5 C API) and its XDMF 3 companion for ParaView.

#include <hdf5.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "slosh/io/result_writer.hpp"

namespace slosh::io {
namespace {

using nlohmann::json;

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid(hid_t id, Closer close) : id_(id), close_(close) {}
  Hid(Hid&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid& operator=(Hid&&) = delete;
  ~Hid() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  // Closes now and reports the result, for the closes whose failure matters (the file).
  herr_t close() { return id_ >= 0 ? close_(std::exchange(id_, H5I_INVALID_HID)) : 0; }

 private:
  hid_t id_;
  Closer close_;
};

// Turns off HDF5's printing of error stacks for this thread while alive; errors become
// exceptions instead.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

herr_t keep_innermost(unsigned n, const H5E_error2_t* error, void* out) {
  if (n == 0 && error->desc != nullptr) *static_cast<std::string*>(out) = error->desc;
  return 0;
}

// Creates the objects of one file; every failure throws, naming the file and the object.
class Writer {
 public:
  explicit Writer(const std::string& path) : path_(path) {}

  [[noreturn]] void fail(const std::string& what) const {
    std::string detail;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &detail);
    H5Eclear2(H5E_DEFAULT);
    throw std::runtime_error(path_ + ": HDF5: cannot " + what +
                             (detail.empty() ? "" : " (" + detail + ")"));
  }
  Hid take(hid_t id, Hid::Closer close, const std::string& what) const {
    if (id < 0) fail(what);
    return Hid(id, close);
  }
  void check(herr_t status, const std::string& what) const {
    if (status < 0) fail(what);
  }

  Hid group(hid_t loc, const std::string& where, const std::string& name) const {
    return take(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "create group " + join(where, name));
  }

  // A dataset of doubles with the given shape; data holds the product of dims values.
  Hid dataset(hid_t loc, const std::string& where, const std::string& name, const double* data,
              const std::vector<hsize_t>& dims) const {
    return dataset_of(loc, where, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data, dims);
  }
  Hid dataset(hid_t loc, const std::string& where, const std::string& name,
              const std::vector<double>& values) const {
    return dataset(loc, where, name, values.data(), {values.size()});
  }
  Hid dataset(hid_t loc, const std::string& where, const std::string& name,
              const std::vector<std::int64_t>& values) const {
    return dataset_of(loc, where, name, H5T_STD_I64LE, H5T_NATIVE_INT64, values.data(),
                      {values.size()});
  }

  void attribute(hid_t loc, const std::string& where, const std::string& name, double v) const {
    write_attribute(loc, where, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, scalar_space());
  }
  void attribute(hid_t loc, const std::string& where, const std::string& name,
                 std::int64_t v) const {
    write_attribute(loc, where, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v, scalar_space());
  }
  void attribute(hid_t loc, const std::string& where, const std::string& name,
                 const std::vector<double>& v) const {
    const hsize_t n = v.size();
    Hid space = take(H5Screate_simple(1, &n, nullptr), H5Sclose, "create a dataspace");
    write_attribute(loc, where, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(),
                    std::move(space));
  }
  void attribute_bool(hid_t loc, const std::string& where, const std::string& name, bool v) const {
    const std::uint8_t b = v ? 1 : 0;
    write_attribute(loc, where, name, H5T_STD_U8LE, H5T_NATIVE_UINT8, &b, scalar_space());
  }
  // A variable-length UTF-8 string attribute.
  void attribute(hid_t loc, const std::string& where, const std::string& name,
                 const std::string& v) const {
    Hid type = take(H5Tcopy(H5T_C_S1), H5Tclose, "create a string type");
    check(H5Tset_size(type.get(), H5T_VARIABLE), "create a string type");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "create a string type");
    const char* text = v.c_str();
    write_attribute(loc, where, name, type.get(), type.get(), &text, scalar_space());
  }
  void attribute(hid_t loc, const std::string& where, const std::string& name,
                 const char* v) const {
    attribute(loc, where, name, std::string(v));
  }
  // An attribute with an empty (H5S_NULL) dataspace: the HDF5 spelling of JSON null.
  void attribute_null(hid_t loc, const std::string& where, const std::string& name) const {
    Hid space = take(H5Screate(H5S_NULL), H5Sclose, "create a dataspace");
    write_attribute(loc, where, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, nullptr, std::move(space));
  }

  void hard_link(hid_t file, const std::string& target, hid_t loc, const std::string& where,
                 const std::string& name) const {
    check(H5Lcreate_hard(file, target.c_str(), loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
          "link " + join(where, name) + " to " + target);
  }

  static std::string join(const std::string& where, const std::string& name) {
    return where == "/" ? "/" + name : where + "/" + name;
  }

 private:
  Hid scalar_space() const { return take(H5Screate(H5S_SCALAR), H5Sclose, "create a dataspace"); }

  Hid dataset_of(hid_t loc, const std::string& where, const std::string& name, hid_t file_type,
                 hid_t mem_type, const void* data, const std::vector<hsize_t>& dims) const {
    const std::string object = "create dataset " + join(where, name);
    Hid space = take(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                     H5Sclose, object);
    Hid set = take(H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                              H5P_DEFAULT),
                   H5Dclose, object);
    hsize_t count = 1;
    for (hsize_t d : dims) count *= d;
    if (count > 0) {
      check(H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
            "write dataset " + join(where, name));
    }
    return set;
  }

  void write_attribute(hid_t loc, const std::string& where, const std::string& name,
                       hid_t file_type, hid_t mem_type, const void* data, Hid space) const {
    const std::string object = "attribute '" + name + "' of " + where;
    Hid attr = take(H5Acreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                    H5Aclose, "create " + object);
    if (data != nullptr) check(H5Awrite(attr.get(), mem_type, data), "write " + object);
  }

  const std::string& path_;
};

std::vector<double> flatten(const std::vector<core::Vec2>& points) {
  std::vector<double> out;
  out.reserve(2 * points.size());
  for (const core::Vec2& p : points) {
    out.push_back(p.x);
    out.push_back(p.y);
  }
  return out;
}

void units(const Writer& w, const Hid& object, const std::string& where, const char* unit) {
  w.attribute(object.get(), where, "units", unit);
}

// One effective parameter as attributes of /parameters: nested objects flattened with '.',
// numbers as double or int64, bools as uint8, strings as strings, arrays of numbers as 1-D
// doubles, other arrays as their JSON text, null as an empty attribute.
void write_parameter(const Writer& w, hid_t group, const std::string& name, const json& v) {
  constexpr const char* kWhere = "/parameters";
  switch (v.type()) {
    case json::value_t::object:
      for (const auto& [key, item] : v.items()) {
        write_parameter(w, group, name.empty() ? key : name + "." + key, item);
      }
      return;
    case json::value_t::number_float:
      w.attribute(group, kWhere, name, v.get<double>());
      return;
    case json::value_t::number_integer:
      w.attribute(group, kWhere, name, v.get<std::int64_t>());
      return;
    case json::value_t::number_unsigned:
      if (v.get<std::uint64_t>() <=
          static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
        w.attribute(group, kWhere, name, v.get<std::int64_t>());
      } else {
        w.attribute(group, kWhere, name, v.get<double>());
      }
      return;
    case json::value_t::boolean:
      w.attribute_bool(group, kWhere, name, v.get<bool>());
      return;
    case json::value_t::string:
      w.attribute(group, kWhere, name, v.get<std::string>());
      return;
    case json::value_t::null:
      w.attribute_null(group, kWhere, name);
      return;
    case json::value_t::array: {
      bool numbers = !v.empty();
      for (const json& item : v) numbers = numbers && item.is_number();
      if (numbers) {
        std::vector<double> values;
        values.reserve(v.size());
        for (const json& item : v) values.push_back(item.get<double>());
        w.attribute(group, kWhere, name, values);
      } else {
        w.attribute(group, kWhere, name, v.dump());
      }
      return;
    }
    default:
      w.attribute(group, kWhere, name, v.dump());
      return;
  }
}

void write_contents(const Writer& w, hid_t file, const core::RunResult& result,
                    const json& effective, const core::Accelerogram& record) {
  // run status and the parameters, also as their JSON text for a lossless copy
  w.attribute(file, "/", "status", core::to_string(result.status));
  w.attribute(file, "/", "model", result.model);
  w.attribute(file, "/", "model_choice", result.model_choice);
  w.attribute(file, "/", "reason", result.reason);
  w.attribute(file, "/", "end_time", result.end_time);
  w.attribute(file, "/", "effective_json", effective.dump());
  {
    Hid parameters = w.group(file, "/", "parameters");
    if (effective.is_object()) {
      write_parameter(w, parameters.get(), "", effective);
    } else if (!effective.is_null()) {
      write_parameter(w, parameters.get(), "value", effective);
    }
  }

  // the ground motion that drove the run
  {
    Hid group = w.group(file, "/", "record");
    w.attribute(group.get(), "/record", "name", record.name());
    units(w, w.dataset(group.get(), "/record", "time", record.time()), "/record/time", "s");
    units(w, w.dataset(group.get(), "/record", "accel", record.accel()), "/record/accel", "m/s^2");
  }

  // time series
  units(w, w.dataset(file, "/", "time", result.time), "/time", "s");
  units(w, w.dataset(file, "/", "force", result.force), "/force", "N/m");
  {
    Hid probes = w.group(file, "/", "probes");
    for (const core::ProbeSeries& series : result.probes) {
      const std::string where = "/probes/" + series.probe.name;
      Hid set = w.dataset(probes.get(), "/probes", series.probe.name, series.elevation);
      w.attribute(set.get(), where, "x", series.probe.x);
      units(w, set, where, "m");
    }
  }

  // wall pressure gauges and loads (docs/loads.md)
  {
    Hid gauges = w.group(file, "/", "pressure_probes");
    for (const core::PressureSeries& series : result.pressure_probes) {
      const std::string where = "/pressure_probes/" + series.probe.name;
      Hid set = w.dataset(gauges.get(), "/pressure_probes", series.probe.name, series.pressure);
      w.attribute(set.get(), where, "wall", std::string(core::to_string(series.probe.wall)));
      w.attribute(set.get(), where, "at", series.probe.at);
      units(w, set, where, "Pa");
    }
    Hid moment = w.group(file, "/", "moment");
    units(w, w.dataset(moment.get(), "/moment", "ebp", result.loads.moment_ebp), "/moment/ebp",
          "N m/m");
    units(w, w.dataset(moment.get(), "/moment", "ibp", result.loads.moment_ibp), "/moment/ibp",
          "N m/m");
    units(w, w.dataset(file, "/", "roof_force", result.loads.roof_force), "/roof_force", "N/m");
    w.attribute(file, "/", "pressure_filter", result.loads.filter);
  }

  // peaks of the whole run
  {
    Hid peaks = w.group(file, "/", "peaks");
    for (const core::PressureSeries& series : result.pressure_probes) {
      const std::string key = "pressure_probes." + series.probe.name;
      w.attribute(peaks.get(), "/peaks", key + ".max", series.max);
      w.attribute(peaks.get(), "/peaks", key + ".t", series.t_max);
    }
    const core::LoadSeries& l = result.loads;
    w.attribute(peaks.get(), "/peaks", "moment.ebp.max_abs", l.moment_ebp_max_abs);
    w.attribute(peaks.get(), "/peaks", "moment.ebp.t", l.moment_ebp_t_max);
    w.attribute(peaks.get(), "/peaks", "moment.ibp.max_abs", l.moment_ibp_max_abs);
    w.attribute(peaks.get(), "/peaks", "moment.ibp.t", l.moment_ibp_t_max);
    w.attribute(peaks.get(), "/peaks", "roof_force.max", l.roof_force_max);
    w.attribute(peaks.get(), "/peaks", "roof_force.t", l.roof_force_t_max);
    for (const core::ProbeSeries& series : result.probes) {
      const std::string& name = series.probe.name;
      w.attribute(peaks.get(), "/peaks", name + ".max", series.peak.max);
      w.attribute(peaks.get(), "/peaks", name + ".t_max", series.peak.t_max);
      w.attribute(peaks.get(), "/peaks", name + ".min", series.peak.min);
      w.attribute(peaks.get(), "/peaks", name + ".t_min", series.peak.t_min);
    }
    w.attribute(peaks.get(), "/peaks", "force.max_abs", result.force_max_abs);
    w.attribute(peaks.get(), "/peaks", "force.t", result.force_t_max);
  }

  // the verdict: /quality with attribute verdict and, per check, NAME.value, NAME.limit,
  // NAME.ok and NAME.why
  if (result.quality) {
    Hid group = w.group(file, "/", "quality");
    const hid_t g = group.get();
    w.attribute(g, "/quality", "verdict", result.quality->verdict);
    for (const core::QualityCheck& c : result.quality->checks) {
      w.attribute(g, "/quality", c.name + ".value", c.value);
      w.attribute(g, "/quality", c.name + ".limit", c.limit);
      w.attribute_bool(g, "/quality", c.name + ".ok", c.ok);
      w.attribute(g, "/quality", c.name + ".why", c.why);
    }
  }

  // an ensemble: the statistics of the peaks, and every member's peaks and series
  if (result.ensemble) {
    const core::EnsembleResult& e = *result.ensemble;
    Hid group = w.group(file, "/", "ensemble");
    const hid_t g = group.get();
    w.attribute(g, "/ensemble", "members", std::int64_t(e.members));
    w.attribute(g, "/ensemble", "seed", std::int64_t(e.seed));
    w.attribute(g, "/ensemble", "succeeded", std::int64_t(e.succeeded));
    auto stats = [&](const std::string& key, const core::EnsembleStats& st) {
      w.attribute(g, "/ensemble", key + ".mean", st.mean);
      w.attribute(g, "/ensemble", key + ".sd", st.sd);
      w.attribute(g, "/ensemble", key + ".min", st.min);
      w.attribute(g, "/ensemble", key + ".max", st.max);
      w.attribute(g, "/ensemble", key + ".p84", st.p84);
    };
    for (std::size_t j = 0; j < result.probes.size(); ++j) {
      stats(result.probes[j].probe.name + ".max", e.probe_max[j]);
      stats(result.probes[j].probe.name + ".min", e.probe_min[j]);
    }
    stats("force.max_abs", e.force_max_abs);
    stats("moment.ebp.max_abs", e.moment_ebp_max_abs);
    stats("moment.ibp.max_abs", e.moment_ibp_max_abs);
    Hid members = w.group(g, "/ensemble", "members");
    for (const core::EnsembleMember& m : e.member) {
      const std::string name = std::to_string(m.member);
      const std::string where = "/ensemble/members/" + name;
      Hid member = w.group(members.get(), "/ensemble/members", name);
      const hid_t mg = member.get();
      w.attribute(mg, where, "status", core::to_string(m.status));
      w.attribute(mg, where, "reason", m.reason);
      w.attribute(mg, where, "end_time", m.end_time);
      w.attribute(mg, where, "force.max_abs", m.force_max_abs);
      w.attribute(mg, where, "force.t", m.force_t_max);
      units(w, w.dataset(mg, where, "force", m.force), where + "/force", "N/m");
      Hid probes = w.group(mg, where, "probes");
      for (std::size_t j = 0; j < result.probes.size(); ++j) {
        const std::string& probe = result.probes[j].probe.name;
        w.attribute(mg, where, probe + ".max", m.probes[j].max);
        w.attribute(mg, where, probe + ".t_max", m.probes[j].t_max);
        w.attribute(mg, where, probe + ".min", m.probes[j].min);
        w.attribute(mg, where, probe + ".t_min", m.probes[j].t_min);
        units(w, w.dataset(probes.get(), where + "/probes", probe, m.elevation[j]),
              where + "/probes/" + probe, "m");
      }
    }
  }

  // diagnostics
  {
    const core::Diagnostics& d = result.diagnostics;
    Hid group = w.group(file, "/", "diagnostics");
    const hid_t g = group.get();
    w.attribute(g, "/diagnostics", "steps", d.steps);
    w.attribute(g, "/diagnostics", "wall_seconds", d.wall_seconds);
    w.attribute(g, "/diagnostics", "max_density_deviation", d.max_density_deviation);
    w.attribute(g, "/diagnostics", "max_speed", d.max_speed);
    w.attribute(g, "/diagnostics", "bounce_events", d.bounce_events);
    w.attribute(g, "/diagnostics", "bounced_particles", d.bounced_particles);
    w.attribute(g, "/diagnostics", "bounced_repeatedly", d.bounced_repeatedly);
    w.attribute(g, "/diagnostics", "bounce_force_max_abs", d.bounce_force_max_abs);
    w.attribute(g, "/diagnostics", "threads", std::int64_t{d.threads});
    w.attribute(g, "/diagnostics", "pairs_per_step", d.pairs_per_step);
    w.attribute(g, "/diagnostics", "mass_initial", d.mass_initial);
    w.attribute(g, "/diagnostics", "mass_final", d.mass_final);
    units(w, w.dataset(g, "/diagnostics", "kinetic_energy", d.kinetic_energy),
          "/diagnostics/kinetic_energy", "J/m");
    for (auto [name, series] : {std::pair{"potential_energy", &d.potential_energy},
                                std::pair{"elastic_energy", &d.elastic_energy},
                                std::pair{"ground_work", &d.ground_work}})
      if (!series->empty())
        units(w, w.dataset(g, "/diagnostics", name, *series),
              std::string("/diagnostics/") + name, "J/m");
  }

  // particle snapshots; connectivity (0..N-1) is the XDMF Polyvertex topology, stored once per
  // particle count and hard-linked into every snapshot of that count
  Hid snapshots = w.group(file, "/", "snapshots");
  std::map<std::size_t, std::string> connectivity_of_count;
  for (std::size_t i = 0; i < result.snapshots.size(); ++i) {
    const core::Snapshot& s = result.snapshots[i];
    const std::string name = std::to_string(i);
    const std::string where = "/snapshots/" + name;
    Hid group = w.group(snapshots.get(), "/snapshots", name);
    const hid_t g = group.get();
    w.attribute(g, where, "t", s.t);
    const std::vector<double> position = flatten(s.position);
    const std::vector<double> velocity = flatten(s.velocity);
    const std::vector<double> surface = flatten(s.surface);
    units(w, w.dataset(g, where, "position", position.data(), {s.position.size(), 2}),
          where + "/position", "m");
    units(w, w.dataset(g, where, "velocity", velocity.data(), {s.velocity.size(), 2}),
          where + "/velocity", "m/s");
    units(w, w.dataset(g, where, "density", s.density), where + "/density", "kg/m^3");
    units(w, w.dataset(g, where, "pressure", s.pressure), where + "/pressure", "Pa");
    units(w, w.dataset(g, where, "surface", surface.data(), {s.surface.size(), 2}),
          where + "/surface", "m");
    const std::size_t n = s.position.size();
    if (auto it = connectivity_of_count.find(n); it != connectivity_of_count.end()) {
      w.hard_link(file, it->second, g, where, "connectivity");
    } else {
      std::vector<std::int64_t> ids(n);
      for (std::size_t k = 0; k < n; ++k) ids[k] = static_cast<std::int64_t>(k);
      w.dataset(g, where, "connectivity", ids);
      connectivity_of_count.emplace(n, where + "/connectivity");
    }
  }
}

std::string shortest(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}


std::string base_name(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string xdmf_path_for(const std::string& path) {
  const std::string ext = ".h5";
  if (path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0) {
    return path.substr(0, path.size() - ext.size()) + ".xmf";
  }
  return path + ".xmf";
}

// XDMF 3 temporal collection of the snapshots, one Polyvertex grid each, for ParaView. velocity
// is a Vector of two components: ParaView 5.11's XDMF 3 readers load it as a 2-component array
// and its XDMF 2 reader pads it to three. Snapshots without particles are left out.
std::string xdmf_text(const std::string& h5_path, const core::RunResult& result) {
  const std::string file = xml_escaped(base_name(h5_path));
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
      "  <Domain>\n"
      "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  const auto item = [&](const std::string& dims, const char* type, const std::string& object) {
    return "          <DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type +
           "\" Precision=\"8\" Format=\"HDF\">" + file + ":" + object + "</DataItem>\n";
  };
  for (std::size_t i = 0; i < result.snapshots.size(); ++i) {
    const core::Snapshot& s = result.snapshots[i];
    const std::size_t n = s.position.size();
    if (n == 0) continue;
    const std::string where = "/snapshots/" + std::to_string(i);
    const std::string count = std::to_string(n);
    out += "      <Grid Name=\"snapshot_" + std::to_string(i) + "\" GridType=\"Uniform\">\n";
    out += "        <Time Value=\"" + shortest(s.t) + "\"/>\n";
    out += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + count +
           "\" NodesPerElement=\"1\">\n" + item(count, "Int", where + "/connectivity") +
           "        </Topology>\n";
    out += "        <Geometry GeometryType=\"XY\">\n" +
           item(count + " 2", "Float", where + "/position") + "        </Geometry>\n";
    if (s.velocity.size() == n) {
      out += "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n" +
             item(count + " 2", "Float", where + "/velocity") + "        </Attribute>\n";
    }
    if (s.density.size() == n) {
      out += "        <Attribute Name=\"density\" AttributeType=\"Scalar\" Center=\"Node\">\n" +
             item(count, "Float", where + "/density") + "        </Attribute>\n";
    }
    if (s.pressure.size() == n) {
      out += "        <Attribute Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Node\">\n" +
             item(count, "Float", where + "/pressure") + "        </Attribute>\n";
    }
    out += "      </Grid>\n";
  }
  out +=
      "    </Grid>\n"
      "  </Domain>\n"
      "</Xdmf>\n";
  return out;
}

// The bytes of an HDF5 file that the core driver builds in memory. The driver asks these
// callbacks for its buffer and hands it back when the file is closed, complete, instead of
// freeing it (H5Pset_file_image_callbacks); H5Fget_file_image is not used because HDF5 1.10
// clears the status flags of a version 2 superblock in its copy without updating the checksum.
class MemoryImage {
 public:
  MemoryImage() = default;
  MemoryImage(const MemoryImage&) = delete;
  MemoryImage& operator=(const MemoryImage&) = delete;
  ~MemoryImage() { std::free(closed_); }

  H5FD_file_image_callbacks_t callbacks() {
    return {&allocate, &copy, &resize, &release, &same_udata, &keep_udata, this};
  }

  // The file's bytes once it is closed: up to its end-of-file address, which the version 2
  // superblock (the 1.8 format, HDF5 File Format Specification, section II.A: the version at
  // byte 8, the size of addresses at byte 9) stores at byte 28 as 8 little-endian bytes; the
  // buffer itself ends at a multiple of the driver's increment.
  std::string_view bytes() const {
    if (closed_ == nullptr) return {};
    std::size_t size = closed_size_;
    const auto* b = reinterpret_cast<const unsigned char*>(closed_);
    if (size >= 36 && b[8] == 2 && b[9] == 8) {
      std::uint64_t eof = 0;
      for (int i = 7; i >= 0; --i) eof = (eof << 8) | b[28 + i];
      if (eof > 0 && eof <= size) size = static_cast<std::size_t>(eof);
    }
    return {closed_, size};
  }

 private:
  static void* allocate(std::size_t size, H5FD_file_image_op_t, void* udata) {
    static_cast<MemoryImage*>(udata)->size_ = size;
    return std::calloc(1, size);
  }
  static void* copy(void* dest, const void* src, std::size_t size, H5FD_file_image_op_t, void*) {
    return std::memcpy(dest, src, size);
  }
  static void* resize(void* ptr, std::size_t size, H5FD_file_image_op_t, void* udata) {
    auto* self = static_cast<MemoryImage*>(udata);
    void* grown = std::realloc(ptr, size);
    if (grown != nullptr && size > self->size_)
      std::memset(static_cast<char*>(grown) + self->size_, 0, size - self->size_);
    if (grown != nullptr) self->size_ = size;
    return grown;
  }
  static herr_t release(void* ptr, H5FD_file_image_op_t op, void* udata) {
    auto* self = static_cast<MemoryImage*>(udata);
    if (op == H5FD_FILE_IMAGE_OP_FILE_CLOSE && self->closed_ == nullptr) {
      self->closed_ = static_cast<char*>(ptr);
      self->closed_size_ = self->size_;
    } else {
      std::free(ptr);
    }
    return 0;
  }
  static void* same_udata(void* udata) { return udata; }
  static herr_t keep_udata(void*) { return 0; }

  std::size_t size_ = 0;    // bytes of the driver's buffer
  char* closed_ = nullptr;  // the buffer of the closed file, owned here
  std::size_t closed_size_ = 0;
};

// The whole HDF5 file, built in memory and handed to write, so that it reaches the disk the way
// every other file does (FileGroup: temporary name, sync, rename) and a failing write reports
// the system's own errno; errors name path, the file users asked for.
void build_hdf5(const std::string& path, const core::RunResult& result, const json& effective,
                const core::Accelerogram& record,
                const std::function<void(std::string_view)>& write) {
  constexpr std::size_t kImageIncrement = std::size_t(1) << 16;  // bytes the buffer grows by
  const Writer w(path);
  MemoryImage image;
  {
    // the 1.8 file format stores attributes over 64 KiB (long parameter arrays)
    Hid fapl = w.take(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create file access properties");
    w.check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18),
            "set the file format version");
    w.check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI), "set the file close degree");
    w.check(H5Pset_fapl_core(fapl.get(), kImageIncrement, false), "set up a file in memory");
    H5FD_file_image_callbacks_t callbacks = image.callbacks();
    w.check(H5Pset_file_image_callbacks(fapl.get(), &callbacks), "set up a file in memory");
    // the library keeps a table of open files by name: one no other writer uses at the same time
    Hid file =
        w.take(H5Fcreate(temporary_path_for(path).c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()),
               H5Fclose, "create the file in memory");
    write_contents(w, file.get(), result, effective, record);
    w.check(file.close(), "close the file in memory");
  }
  if (image.bytes().empty()) throw std::runtime_error(path + ": HDF5: the file in memory is empty");
  write(image.bytes());
}

// Adds the HDF5 file at path and its XDMF companion (or the removal of a stale one) to group.
void add_hdf5(FileGroup& group, const std::string& path, const core::RunResult& result,
              const json& effective, const core::Accelerogram& record) {
  const QuietHdf5Errors quiet;
  build_hdf5(path, result, effective, record,
             [&](std::string_view bytes) { group.add(path, bytes); });
  // ParaView's XDMF 2 reader crashes on a file without grids, so a run with no particles to
  // show (the linear model) gets no XDMF file, and a stale one of the same name goes
  const std::string xdmf_path = xdmf_path_for(path);
  const bool any_particles =
      std::any_of(result.snapshots.begin(), result.snapshots.end(),
                  [](const core::Snapshot& s) { return !s.position.empty(); });
  if (any_particles) {
    group.add(xdmf_path, xdmf_text(path, result));
  } else {
    group.remove_on_commit(xdmf_path);
  }
}

}  // namespace

void write_hdf5(const std::string& path, const core::RunResult& result, const json& effective,
                const core::Accelerogram& record, const WriteBytes& write) {
  FileGroup group(write);
  add_hdf5(group, path, result, effective, record);
  group.commit();
}

// One file at a time is built in memory and written, so that at most one of them is held beside
// the result itself.
void write_results(const ResultPaths& paths, const core::RunResult& result, const json& effective,
                   const core::Accelerogram& record, const WriteBytes& write) {
  FileGroup group(write);
  if (!paths.h5.empty()) add_hdf5(group, paths.h5, result, effective, record);
  if (!paths.csv.empty()) group.add(paths.csv, result_to_csv(result));
  if (!paths.json.empty()) group.add(paths.json, result_to_json(result, effective).dump() + "\n");
  group.commit();
}

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

}  // namespace slosh::io
