#include "slosh/server/routes.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

#include "slosh/api/job.hpp"
#include "slosh/io/record_reader.hpp"
#include "slosh/io/result_writer.hpp"
#include "slosh/server/auth.hpp"
#include "slosh/server/ids.hpp"
#include "slosh/server/openapi.hpp"
#include "slosh/server/web_assets.hpp"

namespace slosh::server {

namespace fs = std::filesystem;
using httplib::ContentReader;
using httplib::MultipartFormData;
using httplib::Request;
using httplib::Response;
using nlohmann::json;

namespace {

constexpr const char* kJson = "application/json";
constexpr std::size_t kMaxParts = 8;         // parts of a multipart body, at most
constexpr std::size_t kMaxNameLength = 200;  // characters of a record name

// ---- answers

std::string dump(const json& j) {
  // invalid UTF-8 (from a file name, say) must not turn an answer into an exception
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

void send_json(Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(dump(body) + "\n", kJson);
}

// The error body of every failed request: {"error": {"code", "message", "field"}}.
void send_error(Response& res, int status, const std::string& code, const std::string& message,
                const std::string& field = {}) {
  send_json(res, status,
            {{"error",
              {{"code", code},
               {"message", message},
               {"field", field.empty() ? json(nullptr) : json(field)}}}});
}

json job_links(const std::string& id) {
  const std::string self = "/v1/jobs/" + id;
  return {{"self", self},
          {"result", self + "/result"},
          {"result_csv", self + "/result.csv"},
          {"result_h5", self + "/result.h5"},
          {"snapshots", self + "/snapshots"}};
}

json job_view(const JobState& state, bool with_effective = true) {
  json j = state_to_json(state, with_effective);
  j["links"] = job_links(state.id);
  return j;
}

json record_view(const RecordMeta& meta) {
  json j = record_to_json(meta);
  j["links"] = {{"self", "/v1/records/" + meta.id}};
  return j;
}

// Streams a file; the file stays readable even if the job is deleted meanwhile.
void send_file(Response& res, const fs::path& path, const std::string& content_type) {
  auto file = std::make_shared<std::ifstream>(path, std::ios::binary);
  if (!*file)
    throw ServiceError(ServiceError::Kind::kNotFound, "the file " + path.filename().string() +
                                                          " is not there (deleted meanwhile?)");
  file->seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(file->tellg());
  file->seekg(0);
  res.status = 200;
  res.set_content_provider(size, content_type,
                           [file](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                             std::vector<char> buffer(std::min<std::size_t>(length, 1u << 16));
                             file->seekg(static_cast<std::streamoff>(offset));
                             file->read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
                             const std::streamsize n = file->gcount();
                             if (n <= 0) return false;
                             sink.write(buffer.data(), static_cast<std::size_t>(n));
                             return true;
                           });
}

// ---- request parts

// A query parameter that cannot be used: 400 invalid_parameter naming it.
class BadParameter : public std::runtime_error {
 public:
  BadParameter(std::string name, const std::string& message)
      : std::runtime_error(message), name_(std::move(name)) {}
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

std::optional<std::string> param(const Request& req, const char* name) {
  if (!req.has_param(name)) return std::nullopt;
  return req.get_param_value(name);
}

double number_param(const char* name, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw BadParameter(name, std::string(name) + " must be a number, got \"" + text + "\"");
  return v;
}

long integer_param(const char* name, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || v < lo || v > hi)
    throw BadParameter(name, std::string(name) + " must be an integer in [" + std::to_string(lo) +
                                 ", " + std::to_string(hi) + "], got \"" + text + "\"");
  return v;
}

// An id from the URL; anything but 32 lowercase hex digits is unknown (and never a path).
std::string id_param(const Request& req, const char* what) {
  const std::string id = req.matches[1];
  if (!is_valid_id(id))
    throw ServiceError(
        ServiceError::Kind::kNotFound,
        std::string("no ") + what + " with that id (ids are 32 lowercase hexadecimal digits)");
  return id;
}

// ?format=, ?name=, ?dt=, ?units= of a record upload
RecordUpload record_options(const Request& req) {
  RecordUpload up;
  if (const auto f = param(req, "format")) {
    up.format = io::parse_record_format(*f);
    if (!up.format) throw BadParameter("format", "format must be at2 or csv, got \"" + *f + "\"");
  }
  if (const auto name = param(req, "name")) {
    if (name->size() > kMaxNameLength)
      throw BadParameter("name",
                         "name must be at most " + std::to_string(kMaxNameLength) + " characters");
    up.name = *name;
  }
  if (const auto dt = param(req, "dt")) {
    up.dt = number_param("dt", *dt);
    if (!(*up.dt > 0.0)) throw BadParameter("dt", "dt must be positive, got \"" + *dt + "\"");
  }
  if (const auto units = param(req, "units")) {
    if (*units != "g" && *units != "m/s2" && *units != "m/s^2")
      throw BadParameter("units", "units must be g or m/s2, got \"" + *units + "\"");
    up.units = *units;
  }
  return up;
}

// The record options a job document gives for its uploaded record part (excitation.record may
// then hold only format, dt, units and name: the part is the record itself).
RecordUpload record_for_job(const json& document, const MultipartFormData& part) {
  RecordUpload up;
  up.text = part.content;
  up.name = part.filename.substr(0, kMaxNameLength);
  if (!document.is_object() || !document.contains("excitation")) return up;
  const json& excitation = document["excitation"];
  if (!excitation.is_object() || !excitation.contains("record")) return up;
  const json& record = excitation["record"];
  if (record.is_null()) return up;
  if (!record.is_object()) throw api::ValidationError("excitation.record", "must be an object");
  for (auto it = record.begin(); it != record.end(); ++it) {
    const std::string field = "excitation.record." + it.key();
    const json& v = it.value();
    if (it.key() == "format") {
      if (v.is_string()) up.format = io::parse_record_format(v.get<std::string>());
      if (!up.format)
        throw api::ValidationError(field, "must be \"at2\" or \"csv\", got " + v.dump());
    } else if (it.key() == "dt") {
      if (!v.is_number() || !(v.get<double>() > 0.0))
        throw api::ValidationError(field, "must be a positive number of seconds, got " + v.dump());
      up.dt = v.get<double>();
    } else if (it.key() == "units") {
      if (!v.is_string() || (v != "g" && v != "m/s2" && v != "m/s^2"))
        throw api::ValidationError(field, "must be \"g\" or \"m/s2\", got " + v.dump());
      up.units = v.get<std::string>();
    } else if (it.key() == "name") {
      if (!v.is_string()) throw api::ValidationError(field, "must be a string");
      up.name = v.get<std::string>().substr(0, kMaxNameLength);
    } else {
      throw api::ValidationError(field,
                                 "not allowed with an uploaded record part (the part is the "
                                 "record; give only format, dt, units or name)");
    }
  }
  return up;
}

io::JsonOptions thinning_options(const Request& req) {
  io::JsonOptions options;
  options.snapshots = false;  // served one by one under /snapshots
  if (const auto every = param(req, "every"))
    options.every = int(integer_param("every", *every, 1, 1000000000));
  if (const auto t0 = param(req, "t0")) options.t0 = number_param("t0", *t0);
  if (const auto t1 = param(req, "t1")) options.t1 = number_param("t1", *t1);
  if (options.t0 > options.t1) throw BadParameter("t1", "t1 must not be before t0");
  return options;
}

// A request body as it arrived: text, or the parts of a multipart/form-data body.
struct Body {
  bool multipart = false;
  std::string text;
  std::vector<MultipartFormData> parts;

  const MultipartFormData* part(const std::string& name) const {
    for (const MultipartFormData& p : parts)
      if (p.name == name) return &p;
    return nullptr;
  }
};

// Reads the whole body; on failure answers 413 (over max_body_bytes) or 400 and returns nullopt.
std::optional<Body> read_body(const Request& req, Response& res, const ContentReader& reader,
                              std::size_t max_body_bytes) {
  Body body;
  body.multipart = req.is_multipart_form_data();
  bool ok = false;
  if (body.multipart) {
    ok = reader(
        [&](const MultipartFormData& header) {
          if (body.parts.size() >= kMaxParts) return false;
          body.parts.push_back(header);
          return true;
        },
        [&](const char* data, std::size_t n) {
          body.parts.back().content.append(data, n);
          return true;
        });
  } else {
    ok = reader([&](const char* data, std::size_t n) {
      body.text.append(data, n);
      return true;
    });
  }
  if (ok) return body;
  if (res.status == 413) {
    send_error(res, 413, "too_large",
               "the request body exceeds the limit max_body_bytes = " +
                   std::to_string(max_body_bytes) + " bytes (sloshd --max-body-bytes)");
  } else if (body.multipart) {
    send_error(res, 400, "invalid_multipart",
               "the multipart/form-data body is malformed or truncated (or has more than " +
                   std::to_string(kMaxParts) + " parts)");
  } else {
    send_error(res, 400, "invalid_request", "the request body could not be read");
  }
  return std::nullopt;
}

// The media types a job document may come as: JSON (also +json types), multipart, and the
// types curl and simple clients send for a raw body (none, text/plain, form-urlencoded).
bool job_content_type(const std::string& header) {
  std::string type = header.substr(0, header.find(';'));
  while (!type.empty() && type.back() == ' ') type.pop_back();
  for (char& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return type.empty() || type == "application/json" || type == "text/plain" ||
         type == "application/x-www-form-urlencoded" || type == "multipart/form-data" ||
         (type.size() > 5 && type.compare(type.size() - 5, 5, "+json") == 0);
}

// Runs a handler body, turning the errors of the layers below into JSON answers.
void answer(Service& service, Response& res, const std::function<void()>& handler) {
  try {
    handler();
  } catch (const api::ValidationError& e) {
    send_error(res, 422, "invalid_field", e.what(), e.field());
  } catch (const io::RecordParseError& e) {
    send_error(res, 422, "invalid_record", std::string("the record cannot be read: ") + e.what());
  } catch (const BadParameter& e) {
    send_error(res, 400, "invalid_parameter", e.what(), e.name());
  } catch (const ServiceError& e) {
    switch (e.kind()) {
      case ServiceError::Kind::kNotFound:
        send_error(res, 404, "not_found", e.what());
        break;
      case ServiceError::Kind::kConflict:
        send_error(res, 409, "conflict", e.what());
        break;
      case ServiceError::Kind::kNotReady:
        send_error(res, 409, "not_ready", e.what());
        break;
      case ServiceError::Kind::kQueueFull:
        res.set_header("Retry-After", std::to_string(service.retry_after_seconds()));
        send_error(res, 429, "queue_full", e.what());
        break;
      case ServiceError::Kind::kUnavailable:
        send_error(res, 503, "unavailable", e.what());
        break;
      case ServiceError::Kind::kInsufficientStorage:
        send_error(res, 507, "insufficient_storage", e.what());
        break;
    }
  }
}

// ---- the web page and the compact views it draws from

// The embedded file of server/web/ with that name, nullptr if none.
const WebAsset* find_asset(std::string_view name) {
  for (const WebAsset& asset : web_assets())
    if (asset.name == name) return &asset;
  return nullptr;
}

// Requests that are served without a token: the page and its files (they hold no data; every
// API call the page makes carries the token).
bool is_page_request(const Request& req) {
  if (req.method != "GET" && req.method != "HEAD") return false;
  if (req.path == "/") return true;
  constexpr std::string_view kPrefix = "/web/";
  const std::string_view path = req.path;
  return path.substr(0, kPrefix.size()) == kPrefix && find_asset(path.substr(kPrefix.size()));
}

void send_asset(Response& res, const WebAsset& asset) {
  res.status = 200;
  res.set_header("Cache-Control", "no-cache");
  // the page loads nothing from elsewhere and talks only to this server
  res.set_header("Content-Security-Policy",
                 "default-src 'self'; img-src 'self' blob: data:; object-src 'none'; "
                 "base-uri 'none'; frame-ancestors 'none'");
  res.set_content(asset.body.data(), asset.body.size(), std::string(asset.content_type).c_str());
}

// Rounds values to a power of ten chosen from their scale, so that JSON stays short: digits
// decimal places (negative: tens, hundreds, ...). Dividing by an exact power of ten gives the
// double nearest the short decimal, which the JSON writer prints as such.
class Rounder {
 public:
  // The rounding that keeps the given number of significant digits of scale (> 0; else 1).
  static Rounder for_scale(double scale, int significant) {
    if (!(scale > 0.0) || !std::isfinite(scale)) return Rounder(0);
    return Rounder(significant - 1 - int(std::floor(std::log10(scale))));
  }
  explicit Rounder(int digits) : digits_(std::clamp(digits, -20, 20)) {
    power_ = std::pow(10.0, std::abs(digits_));
  }
  double operator()(double v) const {
    if (!std::isfinite(v)) return v;  // written as null
    return digits_ >= 0 ? std::round(v * power_) / power_ : std::round(v / power_) * power_;
  }
  // the step between rounded values
  double quantum() const { return digits_ >= 0 ? 1.0 / power_ : power_; }

 private:
  int digits_;
  double power_;
};

constexpr long kDefaultFrames = 100;    // frames of GET /frames without max_frames
constexpr long kMaxFrames = 2000;       // the most it serves (the limit on snapshots)
constexpr long kDefaultPoints = 2000;   // samples of GET /samples without max_points
constexpr long kMaxPoints = 200000;

// At most max of the indices 0..count-1, evenly spread, with the first and the last.
std::vector<std::size_t> spread_indices(std::size_t count, std::size_t max) {
  std::vector<std::size_t> out;
  if (count == 0 || max == 0) return out;
  if (count <= max) {
    for (std::size_t i = 0; i < count; ++i) out.push_back(i);
  } else if (max == 1) {
    out.push_back(0);
  } else {
    for (std::size_t k = 0; k < max; ++k)
      out.push_back(static_cast<std::size_t>(
          std::llround(double(k) * double(count - 1) / double(max - 1))));
  }
  return out;
}

// GET /v1/jobs/{id}/frames: the snapshots thinned to at most max_frames, each as flat arrays
// (position and surface [x0, y0, x1, y1, ...] in m, pressure in Pa, speed in m/s), rounded to
// 4 significant digits of the tank's size and 3 of the largest pressure and speed served.
json frames_view(const core::RunResult& result, const json& effective, std::size_t max_frames) {
  const std::vector<std::size_t> picked = spread_indices(result.snapshots.size(), max_frames);
  json tank = nullptr;
  double extent = 0.0;  // m, the largest side of the tank
  if (effective.is_object() && effective.contains("tank") && effective["tank"].is_object()) {
    const json& t = effective["tank"];
    tank = {{"length", t.value("length", 0.0)},
            {"height", t.value("height", 0.0)},
            {"fill_height", t.value("fill_height", 0.0)}};
    extent = std::max(t.value("length", 0.0), t.value("height", 0.0));
  }
  double p_min = 0.0, p_max = 0.0, speed_max = 0.0;
  for (const std::size_t i : picked) {
    const core::Snapshot& s = result.snapshots[i];
    for (const double p : s.pressure)
      if (std::isfinite(p)) {
        p_min = std::min(p_min, p);
        p_max = std::max(p_max, p);
      }
    for (const core::Vec2& v : s.velocity) {
      const double speed = std::hypot(v.x, v.y);
      if (std::isfinite(speed)) speed_max = std::max(speed_max, speed);
    }
    if (extent <= 0.0)
      for (const core::Vec2& r : s.position)
        if (std::isfinite(r.x) && std::isfinite(r.y))
          extent = std::max({extent, std::abs(r.x), std::abs(r.y)});
  }
  const Rounder position = Rounder::for_scale(extent, 4);
  const Rounder pressure = Rounder::for_scale(std::max(-p_min, p_max), 3);
  const Rounder speed = Rounder::for_scale(speed_max, 3);

  json frames = json::array();
  for (const std::size_t i : picked) {
    const core::Snapshot& s = result.snapshots[i];
    std::vector<double> xy, p, u, surface;
    xy.reserve(2 * s.position.size());
    for (const core::Vec2& r : s.position) {
      xy.push_back(position(r.x));
      xy.push_back(position(r.y));
    }
    p.reserve(s.pressure.size());
    for (const double v : s.pressure) p.push_back(pressure(v));
    u.reserve(s.velocity.size());
    for (const core::Vec2& v : s.velocity) u.push_back(speed(std::hypot(v.x, v.y)));
    surface.reserve(2 * s.surface.size());
    for (const core::Vec2& r : s.surface) {
      surface.push_back(position(r.x));
      surface.push_back(position(r.y));
    }
    frames.push_back({{"index", i},
                      {"t", s.t},
                      {"position", xy},
                      {"pressure", p},
                      {"speed", u},
                      {"surface", surface}});
  }
  return {{"snapshot_count", result.snapshots.size()},
          {"count", frames.size()},
          {"particles", picked.empty() ? 0 : result.snapshots[picked.front()].position.size()},
          {"tank", tank},
          {"quantum",
           {{"position", position.quantum()},
            {"pressure", pressure.quantum()},
            {"speed", speed.quantum()}}},
          {"range",
           {{"pressure", {pressure(p_min), pressure(p_max)}}, {"speed", {0.0, speed(speed_max)}}}},
          {"frames", frames}};
}

// GET /v1/records/{id}/samples: the record in g, thinned to at most max_points samples by
// keeping the smallest and the largest of each run of consecutive samples (so the trace keeps
// its peaks, the PGA among them), in time order.
json samples_view(const core::Accelerogram& record, std::size_t max_points) {
  const std::vector<double>& t = record.time();
  const std::vector<double>& a = record.accel();
  const std::size_t n = a.size();
  std::vector<std::size_t> kept;
  if (n <= max_points) {
    for (std::size_t i = 0; i < n; ++i) kept.push_back(i);
  } else {
    const std::size_t buckets = std::max<std::size_t>(1, max_points / 2);
    for (std::size_t b = 0; b < buckets; ++b) {
      const std::size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;
      if (lo >= hi) continue;
      std::size_t i_min = lo, i_max = lo;
      for (std::size_t i = lo; i < hi; ++i) {
        if (a[i] < a[i_min]) i_min = i;
        if (a[i] > a[i_max]) i_max = i;
      }
      kept.push_back(std::min(i_min, i_max));
      if (i_max != i_min) kept.push_back(std::max(i_min, i_max));
    }
  }
  const core::RecordInfo info = record.info();
  const Rounder accel = Rounder::for_scale(info.pga_g, 4);
  const Rounder time = Rounder::for_scale(info.dt, 4);
  std::vector<double> time_out, accel_out;
  time_out.reserve(kept.size());
  accel_out.reserve(kept.size());
  for (const std::size_t i : kept) {
    time_out.push_back(time(t[i]));
    accel_out.push_back(accel(a[i] / core::kGravity));
  }
  return {{"npts", n},
          {"count", kept.size()},
          {"units", "g"},
          {"pga_g", info.pga_g},
          {"pga_time", info.pga_time},
          {"time", time_out},
          {"accel", accel_out}};
}

// ---- the methods of each resource, for the 405 answer to a method a resource does not have

class RouteTable {
 public:
  void add(const std::string& method, const std::string& pattern) {
    routes_.emplace_back(method, std::regex(pattern));
  }

  // The methods of the routes whose pattern matches path (httplib matches whole paths), HEAD
  // with GET as httplib serves it, in a fixed order; empty when no route has that path.
  std::vector<std::string> methods_for(const std::string& path) const {
    std::vector<std::string> out;
    for (const char* method : {"GET", "HEAD", "POST", "PUT", "PATCH", "DELETE"}) {
      const std::string routed = std::string(method) == "HEAD" ? "GET" : method;
      for (const auto& [m, pattern] : routes_)
        if (m == routed && std::regex_match(path, pattern)) {
          out.push_back(method);
          break;
        }
    }
    return out;
  }

 private:
  std::vector<std::pair<std::string, std::regex>> routes_;
};

std::string joined(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

// ---- request log timing: the pre-routing handler and the logger run on the request's thread

thread_local std::chrono::steady_clock::time_point request_start{};

std::string printable(const std::string& text) {
  std::string out = text.substr(0, 200);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return out;
}

}  // namespace

void install_routes(httplib::Server& http, Service& service, std::size_t max_body_bytes,
                    LogSink log, std::string token) {
  http.set_payload_max_length(max_body_bytes);
  http.set_default_headers({{"X-Content-Type-Options", "nosniff"}});

  // every route is registered through these, so that the table knows each resource's methods
  const auto routes = std::make_shared<RouteTable>();
  const auto get = [&](const std::string& pattern, httplib::Server::Handler handler) {
    routes->add("GET", pattern);
    http.Get(pattern, std::move(handler));
  };
  const auto post = [&](const std::string& pattern,
                        httplib::Server::HandlerWithContentReader handler) {
    routes->add("POST", pattern);
    http.Post(pattern, std::move(handler));
  };
  const auto del = [&](const std::string& pattern, httplib::Server::Handler handler) {
    routes->add("DELETE", pattern);
    http.Delete(pattern, std::move(handler));
  };

  // ---- service

  get("/healthz", [&](const Request&, Response& res) {
    const Health h = service.health();
    send_json(res, 200,
              {{"status", "ok"},
               {"queue_depth", h.queue_depth},
               {"running", h.running},
               {"workers", h.workers}});
  });
  get("/v1/version", [](const Request&, Response& res) {
    send_json(res, 200, {{"version", std::string(server_version())}, {"api", "v1"}});
  });
  get("/v1/openapi.yaml", [](const Request&, Response& res) {
    const std::string_view yaml = openapi_yaml();
    res.set_content(yaml.data(), yaml.size(), "application/yaml");
  });

  // ---- the web page (open without a token; see is_page_request)

  get("/", [](const Request&, Response& res) { send_asset(res, *find_asset("index.html")); });
  get(R"(/web/([^/]+))", [](const Request& req, Response& res) {
    const WebAsset* asset = find_asset(std::string(req.matches[1]));
    if (!asset) return send_error(res, 404, "not_found", "no such file of the web page");
    send_asset(res, *asset);
  });

  // ---- records

  post("/v1/records", [&, max_body_bytes](const Request& req, Response& res,
                                          const ContentReader& reader) {
    answer(service, res, [&] {
      const std::optional<Body> body = read_body(req, res, reader, max_body_bytes);
      if (!body) return;
      RecordUpload upload = record_options(req);
      if (body->multipart) {
        const MultipartFormData* file = body->part("file");
        if (!file)
          return send_error(res, 400, "invalid_multipart",
                            "the multipart body needs a \"file\" part (the record file)", "file");
        upload.text = file->content;
        if (upload.name.empty()) upload.name = file->filename.substr(0, kMaxNameLength);
      } else {
        upload.text = body->text;
      }
      const RecordMeta meta = service.add_record(service.prepare_record(upload));
      res.set_header("Location", "/v1/records/" + meta.id);
      send_json(res, 201, record_view(meta));
    });
  });
  get("/v1/records", [&](const Request&, Response& res) {
    json list = json::array();
    for (const RecordMeta& meta : service.records()) list.push_back(record_view(meta));
    send_json(res, 200, {{"records", list}, {"count", list.size()}});
  });
  get(R"(/v1/records/([^/]+))", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const std::string id = id_param(req, "record");
      const std::optional<RecordMeta> meta = service.record(id);
      if (!meta) throw ServiceError(ServiceError::Kind::kNotFound, "no record with id " + id);
      send_json(res, 200, record_view(*meta));
    });
  });
  get(R"(/v1/records/([^/]+)/samples)", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const std::string id = id_param(req, "record");
      std::size_t max_points = kDefaultPoints;
      if (const auto m = param(req, "max_points"))
        max_points = std::size_t(integer_param("max_points", *m, 2, kMaxPoints));
      const std::optional<core::Accelerogram> record = service.parse_context().resolver(id);
      if (!record) throw ServiceError(ServiceError::Kind::kNotFound, "no record with id " + id);
      json doc = samples_view(*record, max_points);
      doc["id"] = id;
      send_json(res, 200, doc);
    });
  });
  del(R"(/v1/records/([^/]+))", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      service.delete_record(id_param(req, "record"));
      res.status = 204;
    });
  });

  // ---- jobs

  post("/v1/jobs", [&, max_body_bytes](const Request& req, Response& res,
                                       const ContentReader& reader) {
    answer(service, res, [&] {
      if (!job_content_type(req.get_header_value("Content-Type")))
        return send_error(res, 415, "unsupported_media_type",
                          "a job is application/json or multipart/form-data, got \"" +
                              req.get_header_value("Content-Type").substr(0, 100) + "\"",
                          "Content-Type");
      const std::optional<Body> body = read_body(req, res, reader, max_body_bytes);
      if (!body) return;
      const MultipartFormData* record_part = nullptr;
      const std::string* text = &body->text;
      if (body->multipart) {
        for (const MultipartFormData& part : body->parts)
          if (part.name != "job" && part.name != "record")
            return send_error(
                res, 400, "invalid_multipart",
                "unexpected part \"" + part.name + "\" (the parts are job and record)", part.name);
        const MultipartFormData* job_part = body->part("job");
        if (!job_part)
          return send_error(res, 400, "invalid_multipart",
                            "the multipart body needs a \"job\" part (the job document, JSON)",
                            "job");
        text = &job_part->content;
        record_part = body->part("record");
      }

      json document;
      try {
        document = json::parse(*text);
      } catch (const json::parse_error& e) {
        return send_error(res, 400, "invalid_json",
                          std::string("the job document is not valid JSON: ") + e.what(),
                          body->multipart ? "job" : "");
      }

      // an uploaded record is stored as a record of its own and referenced by id
      std::optional<ParsedRecord> pending;
      if (record_part) {
        const RecordUpload upload = record_for_job(document, *record_part);
        try {
          pending = service.prepare_record(upload);
        } catch (const io::RecordParseError& e) {
          return send_error(res, 422, "invalid_record",
                            std::string("the record part cannot be read: ") + e.what(), "record");
        }
        if (document.is_object() &&
            (!document.contains("excitation") || document["excitation"].is_object()))
          document["excitation"]["record"] = {{"id", pending->meta.id}};
      }
      const ParsedRecord* pending_ptr = pending ? &*pending : nullptr;
      const api::JobSpec spec = api::parse_job(document, service.parse_context(pending_ptr));
      const JobState state = service.submit(document, api::effective_parameters(spec), pending_ptr);
      res.set_header("Location", "/v1/jobs/" + state.id);
      send_json(res, 202,
                {{"id", state.id},
                 {"status", to_string(state.status)},
                 {"created", state.created},
                 {"links", job_links(state.id)}});
    });
  });
  get("/v1/jobs", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      std::optional<JobStatus> filter;
      if (const auto status = param(req, "status")) {
        filter = parse_job_status(*status);
        if (!filter)
          throw BadParameter("status",
                             "status must be one of queued, running, succeeded, "
                             "failed, diverged, cancelled; got \"" +
                                 *status + "\"");
      }
      json list = json::array();
      for (const JobState& state : service.jobs(filter)) list.push_back(job_view(state, false));
      send_json(res, 200, {{"jobs", list}, {"count", list.size()}});
    });
  });
  get(R"(/v1/jobs/([^/]+))", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const std::string id = id_param(req, "job");
      const std::optional<JobState> state = service.job(id);
      if (!state) throw ServiceError(ServiceError::Kind::kNotFound, "no job with id " + id);
      send_json(res, 200, job_view(*state));
    });
  });
  del(R"(/v1/jobs/([^/]+))", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const auto [outcome, state] = service.delete_job(id_param(req, "job"));
      if (outcome == DeleteOutcome::kDeleted) {
        res.status = 204;
      } else {
        send_json(res, outcome == DeleteOutcome::kCancelled ? 200 : 202, job_view(state));
      }
    });
  });

  // ---- results

  get(R"(/v1/jobs/([^/]+)/result)", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const std::string id = id_param(req, "job");
      const io::JsonOptions options = thinning_options(req);
      const std::shared_ptr<const core::RunResult> result = service.result(id);
      const std::optional<JobState> state = service.job(id);
      json doc = io::result_to_json(*result, state ? state->effective : json(nullptr), options);
      doc["job"] = id;
      doc["snapshot_count"] = result->snapshots.size();
      doc["links"] = job_links(id);
      send_json(res, 200, doc);
    });
  });
  get(R"(/v1/jobs/([^/]+)/result\.csv)", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      send_file(res, service.result_file(id_param(req, "job"), "result.csv"), "text/csv");
    });
  });
  get(R"(/v1/jobs/([^/]+)/result\.h5)", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const std::string id = id_param(req, "job");
      send_file(res, service.result_file(id, "result.h5"), "application/x-hdf5");
      res.set_header("Content-Disposition", "attachment; filename=\"" + id + ".h5\"");
    });
  });
  get(R"(/v1/jobs/([^/]+)/snapshots)", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const std::string id = id_param(req, "job");
      const std::shared_ptr<const core::RunResult> result = service.result(id);
      json list = json::array();
      for (std::size_t i = 0; i < result->snapshots.size(); ++i) {
        const core::Snapshot& s = result->snapshots[i];
        list.push_back({{"index", i},
                        {"t", s.t},
                        {"particles", s.position.size()},
                        {"surface_points", s.surface.size()},
                        {"link", "/v1/jobs/" + id + "/snapshots/" + std::to_string(i)}});
      }
      send_json(res, 200, {{"job", id}, {"count", list.size()}, {"snapshots", list}});
    });
  });
  get(R"(/v1/jobs/([^/]+)/snapshots/([^/]+))", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const std::string id = id_param(req, "job");
      const std::shared_ptr<const core::RunResult> result = service.result(id);
      const std::string text = req.matches[2];
      const bool digits =
          !text.empty() && text.size() <= 9 &&
          std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
      const std::size_t index = digits ? std::stoul(text) : result->snapshots.size();
      if (index >= result->snapshots.size())
        throw ServiceError(ServiceError::Kind::kNotFound,
                           "no such snapshot; job " + id + " has " +
                               std::to_string(result->snapshots.size()) +
                               " (indices from 0, see /snapshots)");
      json doc = io::snapshot_to_json(result->snapshots[index]);
      doc["index"] = index;
      doc["job"] = id;
      send_json(res, 200, doc);
    });
  });

  get(R"(/v1/jobs/([^/]+)/frames)", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const std::string id = id_param(req, "job");
      std::size_t max_frames = kDefaultFrames;
      if (const auto m = param(req, "max_frames"))
        max_frames = std::size_t(integer_param("max_frames", *m, 1, kMaxFrames));
      const std::shared_ptr<const core::RunResult> result = service.result(id);
      const std::optional<JobState> state = service.job(id);
      json doc = frames_view(*result, state ? state->effective : json(nullptr), max_frames);
      doc["job"] = id;
      send_json(res, 200, doc);
    });
  });

  // ---- what httplib answers by itself (unknown route, bad request, body too large) as JSON

  http.set_error_handler(
      httplib::Server::HandlerWithResponse([max_body_bytes](const Request&, Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        switch (res.status) {
          case 404:
            send_error(res, 404, "not_found",
                       "no such resource (the API is described at GET /v1/openapi.yaml)");
            break;
          case 413:
            send_error(res, 413, "too_large",
                       "the request body exceeds the limit max_body_bytes = " +
                           std::to_string(max_body_bytes) + " bytes (sloshd --max-body-bytes)");
            break;
          case 414:
            send_error(res, 414, "too_large", "the request URI is too long");
            break;
          case 400:
            send_error(res, 400, "invalid_request", "the request is malformed");
            break;
          default:
            send_error(res, res.status, "http_" + std::to_string(res.status), "the request failed");
            break;
        }
        return httplib::Server::HandlerResponse::Handled;
      }));
  http.set_exception_handler([log](const Request& req, Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    // the details (a path of the server, a library's message) go to the log, not the client
    if (log) log("error: " + req.method + " " + printable(req.path) + ": " + what);
    send_error(res, 500, "internal_error",
               "the server could not answer this request (the server's log has the details)");
  });

  // ---- one log line per request, whose clock starts here; then the bearer token, checked
  // before any route runs or any body is read; then the method: one the resource does not
  // have is answered 405 with the methods it has in Allow (RFC 9110, 15.5.6), not 404

  http.set_pre_routing_handler([token = std::move(token), routes](const Request& req,
                                                                  Response& res) {
    request_start = std::chrono::steady_clock::now();
    const bool open = token.empty() ||
                      (req.path == "/healthz" && (req.method == "GET" || req.method == "HEAD")) ||
                      is_page_request(req);
    if (!open) {
      if (const std::optional<std::string> refused =
              check_bearer(req.get_header_value("Authorization"), token)) {
        // the body of a refused request is never read, so the connection cannot carry another
        res.set_header("WWW-Authenticate", "Bearer realm=\"sloshd\"");
        res.set_header("Connection", "close");
        send_error(res, 401, "unauthorized", *refused);
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    const std::vector<std::string> allowed = routes->methods_for(req.path);
    if (allowed.empty() || std::find(allowed.begin(), allowed.end(), req.method) != allowed.end())
      return httplib::Server::HandlerResponse::Unhandled;
    res.set_header("Allow", joined(allowed, ", "));
    res.set_header("Connection", "close");  // as above: the body is not read
    send_error(res, 405, "method_not_allowed",
               req.method.substr(0, 20) + " is not a method of " + printable(req.path) +
                   "; it has " + joined(allowed, ", "));
    return httplib::Server::HandlerResponse::Handled;
  });
  http.set_logger([log](const Request& req, const Response& res) {
    if (!log) return;
    char ms[32] = "-";
    if (request_start != std::chrono::steady_clock::time_point{}) {
      const std::chrono::duration<double, std::milli> elapsed =
          std::chrono::steady_clock::now() - request_start;
      std::snprintf(ms, sizeof ms, "%.1f", elapsed.count());
      request_start = {};
    }
    log(req.method + " " + printable(req.path) + " " + std::to_string(res.status) + " " + ms +
        " ms");
  });
}

}  // namespace slosh::server
