// Slow and idle clients against the real sloshd on loopback: connections that send half a
// request line and then nothing, or a byte now and then, or a body too slowly. They must not
// keep other clients from being served: one address gets --max-connections-per-client of them
// and the rest are answered 429 at once; those it gets are cut when --header-timeout (or
// --body-timeout) has passed, however they trickle; meanwhile GET /healthz from another client
// is answered at once. Each "other client" or slow client has a loopback address of its own
// (127.0.1.x, support/clients.hpp), as distinct machines would.
//
// The bounds come from the configured limits: a status request that had to wait for a slow
// connection's thread would be served only once that connection is cut, header_timeout after it
// opened; every one is measured while all slow connections are still open, so each must be
// answered in less than that.
#include <gtest/gtest.h>

#include <chrono>
#include <deque>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "support/clients.hpp"
#include "support/sloshd_process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using slosh::test_support::client_address;
using slosh::test_support::Clock;
using slosh::test_support::closed_by_server;
using slosh::test_support::connect_from;
using slosh::test_support::make_temp_dir;
using slosh::test_support::read_file;
using slosh::test_support::SloshdProcess;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A connection that sends a part of a request and then as little as it likes.
struct SlowSocket {
  int fd = -1;
  Clock::time_point opened;
  std::string seen;          // what the server answered
  double closed_after = -1;  // s after opening that the server closed it; -1 while open

  bool open() const { return closed_after < 0; }
};

class SlowClients : public ::testing::Test {
 protected:
  void start(const std::vector<std::string>& args) {
    root_ = make_temp_dir("sloshd-slow");
    server_.emplace(SLOSHD_PATH, root_ / "var", args, root_ / "sloshd.log");
  }
  void TearDown() override {
    for (SlowSocket& s : slow_)
      if (s.fd >= 0) ::close(s.fd);
    if (server_) {
      EXPECT_EQ(server_->stop(), 0) << read_file(server_->log());
    }
    server_.reset();
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  // Opens a connection from address that sends prefix and nothing more (for now).
  SlowSocket& open_slow(const std::string& address, const std::string& prefix) {
    SlowSocket s;
    s.fd = connect_from(address, server_->port());
    EXPECT_GE(s.fd, 0) << "cannot connect from " << address;
    s.opened = Clock::now();
    if (s.fd >= 0 && !prefix.empty()) ::send(s.fd, prefix.data(), prefix.size(), MSG_NOSIGNAL);
    slow_.push_back(s);
    return slow_.back();
  }

  // Notes which slow connections the server has closed since the last look; sends one byte on
  // every one still open when trickle is set (the "one byte every few seconds" client).
  void look(bool trickle = false) {
    for (SlowSocket& s : slow_) {
      if (!s.open() || s.fd < 0) continue;
      if (closed_by_server(s.fd, &s.seen)) {
        s.closed_after = since(s.opened);
      } else if (trickle) {
        ::send(s.fd, "X", 1, MSG_NOSIGNAL);
      }
    }
  }
  int count_open() const {
    int n = 0;
    for (const SlowSocket& s : slow_) n += s.open() ? 1 : 0;
    return n;
  }
  // Looks every 50 ms until at most want are open or timeout_s has passed; with trickle, sends
  // a byte on each open connection every 0.5 s.
  void wait_until_open_at_most(int want, double timeout_s, bool trickle = true) {
    const Clock::time_point start = Clock::now();
    for (int round = 0; since(start) < timeout_s; ++round) {
      look(trickle && round % 10 == 9);
      if (count_open() <= want) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  // The time GET /healthz takes from 127.0.0.1 (a new connection each time), in s; fails the
  // test if it is not answered 200.
  double healthz_seconds() {
    httplib::Client c = server_->client(30);
    const Clock::time_point start = Clock::now();
    const auto r = c.Get("/healthz");
    const double seconds = since(start);
    EXPECT_TRUE(r && r->status == 200) << (r ? r->body : httplib::to_string(r.error()));
    return seconds;
  }

  fs::path root_;
  std::optional<SloshdProcess> server_;
  std::deque<SlowSocket> slow_;  // a deque: open_slow() hands out references
};

TEST_F(SlowClients, OneAddressGetsItsShareOthersAreServedAndTheSlowOnesAreCutOnTime) {
  constexpr double kHeaderTimeout = 3.0;  // s, --header-timeout
  constexpr int kPerClient = 16;          // --max-connections-per-client
  start(
      {"--header-timeout", "3", "--max-connections-per-client", "16", "--max-connections", "128"});

  // 64 connections from one address: half a request line each
  for (int i = 0; i < 64; ++i) open_slow(client_address(0), "GET /healthz HTT");
  // the 48 over its share are answered 429 and closed at once (well inside the header timeout)
  wait_until_open_at_most(kPerClient, kHeaderTimeout / 2);
  EXPECT_EQ(count_open(), kPerClient);
  int refused = 0;
  for (const SlowSocket& s : slow_) {
    if (s.open()) continue;
    ++refused;
    EXPECT_EQ(s.seen.rfind("HTTP/1.1 429 ", 0), 0u) << s.seen;
    EXPECT_NE(s.seen.find("too_many_connections"), std::string::npos) << s.seen;
  }
  EXPECT_EQ(refused, 64 - kPerClient);

  // 8 more addresses with 8 slow connections each, under their share: all of them are kept
  for (int a = 1; a <= 8; ++a)
    for (int i = 0; i < 8; ++i) open_slow(client_address(a), "POST /v1/jobs HTTP/1.1\r\nHo");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  look();
  EXPECT_EQ(count_open(), kPerClient + 64);

  // another client is served at once meanwhile: faster than a slow connection is cut
  const Clock::time_point first_opened = slow_.front().opened;
  for (int k = 0; k < 20; ++k) EXPECT_LT(healthz_seconds(), kHeaderTimeout / 2);
  look();
  ASSERT_LT(since(first_opened), kHeaderTimeout) << "the machine is too slow for this test";
  EXPECT_EQ(count_open(), kPerClient + 64) << "the slow connections were all open meanwhile";

  // every one kept is cut by the header timeout, trickling a byte every 0.5 s or not; no
  // later than the timeout and the server's 0.2 s check interval, with 1 s for a busy machine
  wait_until_open_at_most(0, kHeaderTimeout + 3.0);
  for (const SlowSocket& s : slow_) {
    if (s.seen.rfind("HTTP/1.1 429 ", 0) == 0) continue;
    EXPECT_GE(s.closed_after, kHeaderTimeout - 0.05);
    EXPECT_LE(s.closed_after, kHeaderTimeout + 1.2);
    EXPECT_EQ(s.seen.rfind("HTTP/1.1 408 ", 0), 0u) << s.seen;
    EXPECT_NE(s.seen.find("header_timeout = 3 s"), std::string::npos) << s.seen;
  }
  EXPECT_LT(healthz_seconds(), kHeaderTimeout / 2);
  const std::string log = read_file(server_->log());
  EXPECT_NE(log.find("(--max-connections-per-client)"), std::string::npos) << log;
  EXPECT_NE(log.find("(--header-timeout)"), std::string::npos) << log;
}

TEST_F(SlowClients, ABodyThatComesTooSlowlyIsAnswered408AndStoresNothing) {
  constexpr double kBodyTimeout = 2.0;  // s, --body-timeout
  start({"--body-timeout", "2"});
  SlowSocket& s = open_slow(client_address(0),
                            "POST /v1/records?format=csv HTTP/1.1\r\nHost: x\r\n"
                            "Content-Type: text/plain\r\nContent-Length: 1000\r\n\r\ntime,accel\n");
  // a byte every 0.5 s: never silent for long, but the body is far from done in time
  wait_until_open_at_most(0, kBodyTimeout + 3.0);
  EXPECT_FALSE(s.open());
  EXPECT_GE(s.closed_after, kBodyTimeout - 0.05);
  EXPECT_LE(s.closed_after, kBodyTimeout + 1.2);
  EXPECT_EQ(s.seen.rfind("HTTP/1.1 408 ", 0), 0u) << s.seen;
  EXPECT_NE(s.seen.find("body_timeout = 2 s"), std::string::npos) << s.seen;
  httplib::Client c = server_->client();
  const auto r = c.Get("/v1/records");
  ASSERT_TRUE(r);
  EXPECT_EQ(json::parse(r->body).at("count"), 0);
}

TEST_F(SlowClients, OverMaxConnectionsEveryoneIsAnswered503UntilTheSlowOnesAreCut) {
  constexpr double kHeaderTimeout = 2.0;  // s
  start({"--header-timeout", "2", "--max-connections", "8", "--max-connections-per-client", "8"});
  for (int a = 0; a < 8; ++a) open_slow(client_address(a), "GET /");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  look();
  ASSERT_EQ(count_open(), 8);
  httplib::Client c = server_->client();
  auto r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_EQ(r->get_header_value("Retry-After"), "1");
  EXPECT_EQ(json::parse(r->body)["error"]["code"], "too_many_connections");
  wait_until_open_at_most(0, kHeaderTimeout + 3.0);
  EXPECT_EQ(count_open(), 0);
  r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(SlowClients, IdleConnectionsAreClosedSilentlyAndHugeHeadersAre431) {
  start({});
  // nothing sent: closed after the keep-alive timeout (2 s), without an answer
  SlowSocket& idle = open_slow(client_address(0), "");
  // 80 KiB of headers, sent at once
  std::string huge = "GET /healthz HTTP/1.1\r\n";
  while (huge.size() < 80 * 1024) huge += "X-Padding: " + std::string(1000, 'p') + "\r\n";
  SlowSocket& big = open_slow(client_address(1), huge);
  wait_until_open_at_most(0, 5.0, /*trickle=*/false);
  EXPECT_FALSE(idle.open());
  EXPECT_TRUE(idle.seen.empty()) << idle.seen;
  EXPECT_GE(idle.closed_after, 1.9);
  EXPECT_EQ(big.seen.rfind("HTTP/1.1 431 ", 0), 0u) << big.seen.substr(0, 200);
  EXPECT_LT(big.closed_after, 1.0);
}

}  // namespace
