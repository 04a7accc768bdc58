#pragma once
// The HTTP server of sloshd: cpp-httplib's Server with bounded connections, so that slow or idle
// clients cannot take the threads that serve everyone else. httplib gives each connection a
// thread from a fixed pool for as long as the client keeps sending a byte now and then; here
// each connection gets a thread of its own at once (up to max_connections), a client address may
// hold only max_connections_per_client of them, and a request must deliver its headers within
// header_timeout and its body within body_timeout, or it is answered 408 and closed.

#include <httplib.h>

#include <chrono>
#include <cstddef>
#include <functional>
#include <map>
#include <mutex>
#include <string>

namespace slosh::server {

/// What a client's connections may take, set at start-up (the sloshd flags of the same names).
struct ConnectionLimits {
  // s from the start of a request (its connection opened, or the previous answer sent on it)
  // until its request line and headers are complete; also: no more than httplib's read timeout
  // (5 s) between two bytes
  double header_timeout = 10.0;
  double body_timeout = 60.0;           // s from the end of the headers until the body is complete
  int max_connections = 512;            // connections open at once, from all clients
  int max_connections_per_client = 32;  // connections open at once from one client address
};

/// One line of the server's log (no trailing newline).
using HttpLog = std::function<void(const std::string& line)>;

/// An httplib::Server whose connections obey ConnectionLimits. A connection over a limit is
/// answered at once (429 too_many_connections with Retry-After for one address over its share,
/// 503 for the server over max_connections) and closed, without taking a thread for longer
/// than that. A request whose headers or body are late is answered 408 request_timeout (when
/// some of it arrived) and closed; request headers over 64 KiB are answered 431. Register
/// routes and handlers as on any httplib::Server.
class HttpServer : public httplib::Server {
 public:
  HttpServer(ConnectionLimits limits, HttpLog log);
  ~HttpServer() override;

  const ConnectionLimits& limits() const { return limits_; }

  /// Connections open now, from all clients.
  int open_connections() const;

 private:
  enum class Admission { kAdmitted, kClientFull, kServerFull };

  bool process_and_close_socket(socket_t sock) override;
  Admission admit(const std::string& address);
  void release(const std::string& address);
  void log_limited(const std::string& kind, const std::string& line);

  ConnectionLimits limits_;
  HttpLog log_;

  mutable std::mutex mutex_;
  std::map<std::string, int> per_address_;  // open connections by client address
  int open_ = 0;
  // log lines of one kind at most once a second, with the count of those left out
  struct Limited {
    std::chrono::steady_clock::time_point last{};
    int left_out = 0;
  };
  std::map<std::string, Limited> limited_;
};

}  // namespace slosh::server
