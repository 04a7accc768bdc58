// The routes behind the web page: the embedded page and its files at GET / and /web/{name}
// (open even with a bearer token, the API behind them not), the compact animation frames of
// GET /v1/jobs/{id}/frames and the record trace of GET /v1/records/{id}/samples. The service
// and its routes run in this process on 127.0.0.1 with an ephemeral port, driven through
// httplib::Client; every test stops the HTTP server and the workers and joins them.
#include <gtest/gtest.h>
#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "slosh/server/routes.hpp"
#include "slosh/server/service.hpp"
#include "support/files.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr double kPi = 3.14159265358979323846;

// The service with its routes on 127.0.0.1:<ephemeral>, in this process: started by the
// constructor, stopped and joined by the destructor.
class WebServer {
 public:
  explicit WebServer(std::string token = {}) {
    root_ = slosh::test_support::make_temp_dir("sloshd-web");
    slosh::server::ServiceOptions options;
    options.data_dir = root_ / "var";
    options.workers = 1;
    service_.emplace(options, nullptr);
    service_->start();
    slosh::server::install_routes(http_, *service_, 1 << 24, nullptr, std::move(token));
    port_ = http_.bind_to_any_port("127.0.0.1");
    if (port_ <= 0) throw std::runtime_error("cannot bind 127.0.0.1");
    thread_ = std::thread([this] { http_.listen_after_bind(); });
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    while (!http_.is_running() && Clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ~WebServer() {
    http_.stop();
    if (thread_.joinable()) thread_.join();
    service_->shutdown();
    service_.reset();
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(30, 0);
    return c;
  }

 private:
  fs::path root_;
  std::optional<slosh::server::Service> service_;
  httplib::Server http_;
  std::thread thread_;
  int port_ = 0;
};

json body_of(const httplib::Result& r) {
  if (!r) throw std::runtime_error("no answer (" + httplib::to_string(r.error()) + ")");
  return json::parse(r->body);
}

// The answer is status with a JSON error of the given code and field (null when empty).
void expect_error(const httplib::Result& r, int status, const std::string& code,
                  const std::string& field = {}) {
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const json e = json::parse(r->body).at("error");
  EXPECT_EQ(e.at("code"), code) << r->body;
  if (field.empty()) {
    EXPECT_TRUE(e.at("field").is_null()) << r->body;
  } else {
    EXPECT_EQ(e.at("field"), field) << r->body;
  }
}

json wait_finished(httplib::Client& c, const std::string& id, double timeout_s = 60.0) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  json job;
  while (Clock::now() < deadline) {
    job = body_of(c.Get("/v1/jobs/" + id));
    const std::string s = job.value("status", "");
    if (s != "queued" && s != "running") return job;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "job " << id << " did not finish: " << job.dump();
  return job;
}

std::string submit(httplib::Client& c, const json& document) {
  const auto r = c.Post("/v1/jobs", document.dump(), "application/json");
  if (!r || r->status != 202)
    throw std::runtime_error("submit failed: " + (r ? r->body : httplib::to_string(r.error())));
  return json::parse(r->body).at("id").get<std::string>();
}

json synthetic(double duration) {
  return {{"synthetic", {{"duration", duration}, {"dt", 0.01}, {"pga_g", 0.2}}}};
}

// 0.3 s of a coarse SPH tank (24 x 6 particles) with a snapshot every 0.01 s: 31 snapshots
json framed_job() {
  return {{"tank", {{"length", 0.4}, {"height", 0.4}, {"fill_height", 0.1}}},
          {"excitation", {{"record", synthetic(1.0)}, {"end", 0.3}}},
          {"numerics", {{"particles_x", 24}}},
          {"output", {{"interval", 0.02}, {"snapshots", {{"every", 0.01}}}}}};
}
constexpr std::size_t kFramedSnapshots = 31;

// v is a multiple of quantum (to the round-off of printing it in decimal)
bool on_grid(double v, double quantum) {
  const double k = v / quantum;
  return std::abs(k - std::round(k)) < 1e-6 * std::max(1.0, std::abs(k));
}

// ---- the page

TEST(WebPage, ServesTheEmbeddedPageAndItsFiles) {
  WebServer server;
  auto c = server.client();
  const fs::path web = fs::path(SLOSH_SOURCE_DIR) / "server/web";

  auto r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(r->body, slosh::test_support::read_file(web / "index.html"));
  EXPECT_NE(r->body.find("<script src=\"/web/app.js\""), std::string::npos);
  // the page may load nothing from elsewhere
  const std::string csp = r->get_header_value("Content-Security-Policy");
  EXPECT_NE(csp.find("default-src 'self'"), std::string::npos) << csp;
  EXPECT_EQ(r->get_header_value("X-Content-Type-Options"), "nosniff");
  EXPECT_EQ(r->body.find("http://"), std::string::npos);
  EXPECT_EQ(r->body.find("https://"), std::string::npos);

  for (const auto& [name, type] : {std::pair{"app.js", "text/javascript; charset=utf-8"},
                                   std::pair{"app.css", "text/css; charset=utf-8"}}) {
    r = c.Get(std::string("/web/") + name);
    ASSERT_TRUE(r) << name;
    EXPECT_EQ(r->status, 200) << name;
    EXPECT_EQ(r->get_header_value("Content-Type"), type) << name;
    EXPECT_EQ(r->body, slosh::test_support::read_file(web / name)) << name;
    EXPECT_EQ(r->body.find("https://"), std::string::npos) << name;
  }

  // the document describes the new routes
  r = c.Get("/v1/openapi.yaml");
  ASSERT_TRUE(r);
  for (const char* path : {"\n  /:\n", "\n  /web/{name}:\n", "\n  /v1/jobs/{id}/frames:\n",
                           "\n  /v1/records/{id}/samples:\n"})
    EXPECT_NE(r->body.find(path), std::string::npos) << path;

  expect_error(c.Get("/web/nothing.js"), 404, "not_found");
  expect_error(c.Get("/web/"), 404, "not_found");
  expect_error(c.Get("/web/../../CMakeLists.txt"), 404, "not_found");
  expect_error(c.Get("/index.html"), 404, "not_found");
  expect_error(c.Post("/", "{}", "application/json"), 405, "method_not_allowed");
}

TEST(WebPage, WithATokenThePageIsOpenAndTheApiIsNot) {
  const std::string token = "page-token";
  WebServer server(token);
  auto c = server.client();
  for (const char* path : {"/", "/web/app.js", "/web/app.css"}) {
    const auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 200) << path;
  }
  // only the page's own files: unknown names, other methods and the API need the token
  for (const char* path : {"/web/nothing.js", "/v1/version", "/v1/records"}) {
    const auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
    EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer realm=\"sloshd\"") << path;
  }
  auto r = c.Post("/", "{}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  r = c.Get("/v1/records", {{"Authorization", "Bearer " + token}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  r = c.Get("/v1/records/00000000000000000000000000000000/samples",
            {{"Authorization", "Bearer wrong"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
}

// ---- GET /v1/jobs/{id}/frames

TEST(WebFrames, ThinsEvenlyRoundsAndMatchesTheSnapshots) {
  WebServer server;
  auto c = server.client();
  const std::string id = submit(c, framed_job());
  const json job = wait_finished(c, id);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  const std::string base = "/v1/jobs/" + id;
  const json list = body_of(c.Get(base + "/snapshots"));
  ASSERT_EQ(list["count"], kFramedSnapshots);

  // all of them when there are fewer than max_frames (100 without it)
  const json all = body_of(c.Get(base + "/frames"));
  EXPECT_EQ(all["job"], id);
  EXPECT_EQ(all["count"], kFramedSnapshots);
  EXPECT_EQ(all["snapshot_count"], kFramedSnapshots);
  ASSERT_EQ(all["frames"].size(), kFramedSnapshots);
  for (std::size_t i = 0; i < kFramedSnapshots; ++i)
    EXPECT_EQ(all["frames"][i]["index"], i);

  // five of 31: the first, the last and three evenly between (7.5 and 22.5 round away from 0)
  auto r = c.Get(base + "/frames?max_frames=5");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const json five = json::parse(r->body);
  EXPECT_EQ(five["count"], 5);
  EXPECT_EQ(five["snapshot_count"], kFramedSnapshots);
  EXPECT_EQ(five["tank"], json({{"length", 0.4}, {"height", 0.4}, {"fill_height", 0.1}}));
  const std::size_t particles = job["effective"]["particles"];
  EXPECT_EQ(five["particles"], particles);
  const std::vector<std::size_t> expected = {0, 8, 15, 23, 30};
  ASSERT_EQ(five["frames"].size(), expected.size());

  // 4 significant digits of the tank's 0.4 m; 3 of the largest pressure and speed
  const double qx = five["quantum"]["position"], qp = five["quantum"]["pressure"],
               qu = five["quantum"]["speed"];
  EXPECT_DOUBLE_EQ(qx, 1e-4);
  const double p_lo = five["range"]["pressure"][0], p_hi = five["range"]["pressure"][1];
  const double u_hi = five["range"]["speed"][1];
  EXPECT_EQ(five["range"]["speed"][0], 0.0);
  EXPECT_GT(p_hi, 0.0);
  EXPECT_GT(u_hi, 0.0);
  EXPECT_GE(std::max(-p_lo, p_hi) / qp, 100.0);
  EXPECT_LT(std::max(-p_lo, p_hi) / qp, 1000.5);
  EXPECT_GE(u_hi / qu, 100.0);
  EXPECT_LT(u_hi / qu, 1000.5);

  double p_seen_max = -1e300, u_seen_max = 0.0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const json& f = five["frames"][k];
    const std::size_t i = expected[k];
    SCOPED_TRACE("frame " + std::to_string(k) + " = snapshot " + std::to_string(i));
    ASSERT_EQ(f["index"], i);
    EXPECT_EQ(f["t"], list["snapshots"][i]["t"]);
    const json full = body_of(c.Get(base + "/snapshots/" + std::to_string(i)));
    ASSERT_EQ(f["position"].size(), 2 * particles);
    ASSERT_EQ(f["pressure"].size(), particles);
    ASSERT_EQ(f["speed"].size(), particles);
    ASSERT_EQ(f["surface"].size(), 2 * full["surface"].size());
    for (std::size_t j = 0; j < particles; ++j) {
      const double x = f["position"][2 * j], y = f["position"][2 * j + 1];
      EXPECT_NEAR(x, full["position"][j][0].get<double>(), 0.5 * qx + 1e-12);
      EXPECT_NEAR(y, full["position"][j][1].get<double>(), 0.5 * qx + 1e-12);
      EXPECT_TRUE(on_grid(x, qx) && on_grid(y, qx)) << x << " " << y;
      const double p = f["pressure"][j];
      EXPECT_NEAR(p, full["pressure"][j].get<double>(), 0.5 * qp * (1 + 1e-9));
      EXPECT_TRUE(on_grid(p, qp)) << p;
      const double u = f["speed"][j];
      const double speed = std::hypot(full["velocity"][j][0].get<double>(),
                                      full["velocity"][j][1].get<double>());
      EXPECT_NEAR(u, speed, 0.5 * qu * (1 + 1e-9));
      EXPECT_TRUE(on_grid(u, qu)) << u;
      EXPECT_GE(p, p_lo);
      EXPECT_LE(p, p_hi);
      EXPECT_LE(u, u_hi);
      p_seen_max = std::max(p_seen_max, p);
      u_seen_max = std::max(u_seen_max, u);
    }
    for (std::size_t j = 0; j < full["surface"].size(); ++j)
      EXPECT_NEAR(f["surface"][2 * j].get<double>(), full["surface"][j][0].get<double>(),
                  0.5 * qx + 1e-12);
  }
  // the range is that of the frames served
  EXPECT_EQ(p_seen_max, p_hi);
  EXPECT_EQ(u_seen_max, u_hi);

  // one frame is the first; the compact form is much smaller than the snapshots it stands for
  const json one = body_of(c.Get(base + "/frames?max_frames=1"));
  ASSERT_EQ(one["frames"].size(), 1u);
  EXPECT_EQ(one["frames"][0]["index"], 0);
  const auto snapshot = c.Get(base + "/snapshots/0");
  const auto frame = c.Get(base + "/frames?max_frames=1");
  ASSERT_TRUE(snapshot && frame);
  EXPECT_LT(frame->body.size() * 2, snapshot->body.size());

  // bad max_frames
  for (const char* bad : {"0", "2001", "-1", "ten", "", "1.5"})
    expect_error(c.Get(base + "/frames?max_frames=" + std::string(bad)), 400, "invalid_parameter",
                 "max_frames");
}

TEST(WebFrames, NotReadyUnknownAndLinearJobs) {
  WebServer server;
  auto c = server.client();
  expect_error(c.Get("/v1/jobs/00000000000000000000000000000000/frames"), 404, "not_found");
  expect_error(c.Get("/v1/jobs/..%2F..%2Fetc/frames"), 404, "not_found");

  // a long job is not ready while it runs, and a cancelled one never is
  json long_job = framed_job();
  long_job["excitation"] = {{"record", synthetic(40.0)}};
  long_job["numerics"] = json::object();
  long_job["output"] = {{"interval", 0.05}};
  const std::string running = submit(c, long_job);
  expect_error(c.Get("/v1/jobs/" + running + "/frames"), 409, "not_ready");
  ASSERT_TRUE(c.Delete("/v1/jobs/" + running));
  expect_error(c.Get("/v1/jobs/" + running + "/frames"), 409, "not_ready");

  // the linear model has no particles: no frames
  json linear = framed_job();
  linear["model"] = "linear";
  linear.erase("numerics");
  linear["output"].erase("snapshots");
  const std::string id = submit(c, linear);
  ASSERT_EQ(wait_finished(c, id)["status"], "succeeded");
  const json frames = body_of(c.Get("/v1/jobs/" + id + "/frames"));
  EXPECT_EQ(frames["count"], 0);
  EXPECT_EQ(frames["snapshot_count"], 0);
  EXPECT_EQ(frames["particles"], 0);
  EXPECT_TRUE(frames["frames"].is_array() && frames["frames"].empty());
}

// ---- GET /v1/records/{id}/samples

TEST(WebSamples, ThinningKeepsThePeaksInTimeOrder) {
  WebServer server;
  auto c = server.client();
  // 4 s of 2 Hz at 0.1 g with one spike of -0.25 g at 1.23 s
  std::string csv = "time,accel\n";
  char line[64];
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.01 * k;
    const double a = k == 123 ? -0.25 : 0.1 * std::sin(2.0 * kPi * 2.0 * t);
    std::snprintf(line, sizeof line, "%.2f,%.6f\n", t, a);
    csv += line;
  }
  const json record = body_of(c.Post("/v1/records?format=csv&name=spike", csv, "text/plain"));
  const std::string id = record["id"];
  const std::string base = "/v1/records/" + id + "/samples";

  // every sample, in g, when they fit (2000 without max_points)
  const json all = body_of(c.Get(base));
  EXPECT_EQ(all["id"], id);
  EXPECT_EQ(all["npts"], 401);
  EXPECT_EQ(all["count"], 401);
  EXPECT_EQ(all["units"], "g");
  EXPECT_EQ(all["pga_g"], record["pga_g"]);
  ASSERT_EQ(all["time"].size(), 401u);
  ASSERT_EQ(all["accel"].size(), 401u);
  for (int k = 0; k <= 400; k += 50) {
    EXPECT_NEAR(all["time"][k].get<double>(), 0.01 * k, 1e-9);
    const double a = k == 123 ? -0.25 : 0.1 * std::sin(2.0 * kPi * 2.0 * 0.01 * k);
    EXPECT_NEAR(all["accel"][k].get<double>(), a, 5e-5 + 1e-6);  // 4 digits of the 0.25 g PGA
  }

  // 20 points of 401: pairs of the extremes of 10 runs, times increasing, the spike kept
  const json few = body_of(c.Get(base + "?max_points=20"));
  EXPECT_EQ(few["npts"], 401);
  const std::size_t n = few["count"];
  EXPECT_LE(n, 20u);
  EXPECT_GE(n, 10u);
  ASSERT_EQ(few["time"].size(), n);
  ASSERT_EQ(few["accel"].size(), n);
  double lowest = 0.0, highest = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      EXPECT_LT(few["time"][k - 1].get<double>(), few["time"][k].get<double>());
    }
    lowest = std::min(lowest, few["accel"][k].get<double>());
    highest = std::max(highest, few["accel"][k].get<double>());
  }
  EXPECT_DOUBLE_EQ(lowest, -0.25);
  EXPECT_NEAR(highest, 0.1, 1e-3);
  const auto spike = std::find(few["accel"].begin(), few["accel"].end(), json(-0.25));
  ASSERT_NE(spike, few["accel"].end());
  EXPECT_NEAR(few["time"][std::distance(few["accel"].begin(), spike)].get<double>(), 1.23, 1e-9);

  for (const char* bad : {"1", "0", "200001", "x"})
    expect_error(c.Get(base + "?max_points=" + std::string(bad)), 400, "invalid_parameter",
                 "max_points");
  expect_error(c.Get("/v1/records/00000000000000000000000000000000/samples"), 404, "not_found");
  expect_error(c.Get("/v1/records/not-an-id/samples"), 404, "not_found");
}

}  // namespace
