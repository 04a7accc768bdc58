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
#include <string>
#include <vector>

#include "slosh/api/job.hpp"
#include "slosh/io/record_reader.hpp"
#include "slosh/io/result_writer.hpp"
#include "slosh/server/auth.hpp"
#include "slosh/server/ids.hpp"
#include "slosh/server/openapi.hpp"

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
    }
  }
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

  // ---- service

  http.Get("/healthz", [&](const Request&, Response& res) {
    const Health h = service.health();
    send_json(res, 200,
              {{"status", "ok"},
               {"queue_depth", h.queue_depth},
               {"running", h.running},
               {"workers", h.workers}});
  });
  http.Get("/v1/version", [](const Request&, Response& res) {
    send_json(res, 200, {{"version", std::string(server_version())}, {"api", "v1"}});
  });
  http.Get("/v1/openapi.yaml", [](const Request&, Response& res) {
    const std::string_view yaml = openapi_yaml();
    res.set_content(yaml.data(), yaml.size(), "application/yaml");
  });

  // ---- records

  http.Post("/v1/records", [&, max_body_bytes](const Request& req, Response& res,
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
  http.Get("/v1/records", [&](const Request&, Response& res) {
    json list = json::array();
    for (const RecordMeta& meta : service.records()) list.push_back(record_view(meta));
    send_json(res, 200, {{"records", list}, {"count", list.size()}});
  });
  http.Get(R"(/v1/records/([^/]+))", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const std::string id = id_param(req, "record");
      const std::optional<RecordMeta> meta = service.record(id);
      if (!meta) throw ServiceError(ServiceError::Kind::kNotFound, "no record with id " + id);
      send_json(res, 200, record_view(*meta));
    });
  });
  http.Delete(R"(/v1/records/([^/]+))", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      service.delete_record(id_param(req, "record"));
      res.status = 204;
    });
  });

  // ---- jobs

  http.Post("/v1/jobs", [&, max_body_bytes](const Request& req, Response& res,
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
  http.Get("/v1/jobs", [&](const Request& req, Response& res) {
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
  http.Get(R"(/v1/jobs/([^/]+))", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const std::string id = id_param(req, "job");
      const std::optional<JobState> state = service.job(id);
      if (!state) throw ServiceError(ServiceError::Kind::kNotFound, "no job with id " + id);
      send_json(res, 200, job_view(*state));
    });
  });
  http.Delete(R"(/v1/jobs/([^/]+))", [&](const Request& req, Response& res) {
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

  http.Get(R"(/v1/jobs/([^/]+)/result)", [&](const Request& req, Response& res) {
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
  http.Get(R"(/v1/jobs/([^/]+)/result\.csv)", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      send_file(res, service.result_file(id_param(req, "job"), "result.csv"), "text/csv");
    });
  });
  http.Get(R"(/v1/jobs/([^/]+)/result\.h5)", [&](const Request& req, Response& res) {
    answer(service, res, [&] {
      const std::string id = id_param(req, "job");
      send_file(res, service.result_file(id, "result.h5"), "application/x-hdf5");
      res.set_header("Content-Disposition", "attachment; filename=\"" + id + ".h5\"");
    });
  });
  http.Get(R"(/v1/jobs/([^/]+)/snapshots)", [&](const Request& req, Response& res) {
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
  http.Get(R"(/v1/jobs/([^/]+)/snapshots/([^/]+))", [&](const Request& req, Response& res) {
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
    if (log) log("error: " + req.method + " " + printable(req.path) + ": " + what);
    send_error(res, 500, "internal_error", what);
  });

  // ---- one log line per request, whose clock starts here; then the bearer token, checked
  // before any route runs or any body is read

  http.set_pre_routing_handler([token = std::move(token)](const Request& req, Response& res) {
    request_start = std::chrono::steady_clock::now();
    if (token.empty()) return httplib::Server::HandlerResponse::Unhandled;
    if (req.path == "/healthz" && (req.method == "GET" || req.method == "HEAD"))
      return httplib::Server::HandlerResponse::Unhandled;
    const std::optional<std::string> refused =
        check_bearer(req.get_header_value("Authorization"), token);
    if (!refused) return httplib::Server::HandlerResponse::Unhandled;
    // the body of a refused request is never read, so the connection cannot carry another one
    res.set_header("WWW-Authenticate", "Bearer realm=\"sloshd\"");
    res.set_header("Connection", "close");
    send_error(res, 401, "unauthorized", *refused);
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
