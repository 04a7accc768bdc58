#include "slosh/server/http_server.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <iterator>
#include <list>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

namespace slosh::server {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxHeaderBytes = 64 * 1024;  // request line and headers, at most
constexpr std::size_t kReadBuffer = 4096;           // bytes asked of recv() at a time
// a connection thread waits in slices this long, to notice soon that the server stops
constexpr auto kStopCheck = std::chrono::milliseconds(200);
constexpr std::size_t kSpareThreads = 32;  // threads beyond max_connections, for refusals
constexpr std::size_t kKeptThreads = 8;    // idle threads kept; others end after kIdleExit
constexpr auto kIdleExit = std::chrono::seconds(30);

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

// The numeric address of the peer of sock ("127.0.0.1", "::1"); an IPv4 address mapped into
// IPv6 is given as IPv4, so that both spellings of one client count as one.
std::string peer_address(socket_t sock) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (::getpeername(sock, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return "unknown";
  if (addr.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&addr);
    if (IN6_IS_ADDR_V4MAPPED(&v6->sin6_addr)) {
      char text[INET_ADDRSTRLEN] = "";
      ::inet_ntop(AF_INET, &v6->sin6_addr.s6_addr[12], text, sizeof text);
      return text;
    }
  }
  char host[NI_MAXHOST] = "";
  if (::getnameinfo(reinterpret_cast<sockaddr*>(&addr), len, host, sizeof host, nullptr, 0,
                    NI_NUMERICHOST) != 0)
    return "unknown";
  return host;
}

void ip_and_port(socket_t sock, bool peer, std::string& ip, int& port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  const int rc = peer ? ::getpeername(sock, reinterpret_cast<sockaddr*>(&addr), &len)
                      : ::getsockname(sock, reinterpret_cast<sockaddr*>(&addr), &len);
  if (rc != 0) return;
  char host[NI_MAXHOST] = "";
  char serv[NI_MAXSERV] = "";
  if (::getnameinfo(reinterpret_cast<sockaddr*>(&addr), len, host, sizeof host, serv, sizeof serv,
                    NI_NUMERICHOST | NI_NUMERICSERV) != 0)
    return;
  ip = host;
  port = std::atoi(serv);
}

// A short answer written without waiting (the connection is closed right after): the JSON
// error body of every answer of the service. What the client had sent is read away first, so
// that closing the socket does not reset the connection before the client reads the answer.
void send_and_close(socket_t sock, int status, const char* reason, const std::string& code,
                    const std::string& message, const std::string& extra_headers = {}) {
  const std::string body =
      nlohmann::json{{"error", {{"code", code}, {"message", message}, {"field", nullptr}}}}.dump() +
      "\n";
  const std::string answer = "HTTP/1.1 " + std::to_string(status) + " " + reason +
                             "\r\nContent-Type: application/json\r\n"
                             "X-Content-Type-Options: nosniff\r\nConnection: close\r\n" +
                             extra_headers + "Content-Length: " + std::to_string(body.size()) +
                             "\r\n\r\n" + body;
  std::array<char, kReadBuffer> sink{};
  for (int i = 0; i < 16 && ::recv(sock, sink.data(), sink.size(), MSG_DONTWAIT) > 0; ++i) {
  }
  (void)::send(sock, answer.data(), answer.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
}

// The thread pool of the connections: a thread for each connection at once, up to max_threads
// (beyond that, connections wait for one). httplib's own pool has a fixed number of threads, so
// that a few slow clients hold all of them; these grow with the connections that are open and
// shrink back to kKeptThreads when they have been idle for kIdleExit.
class ConnectionThreads : public httplib::TaskQueue {
 public:
  explicit ConnectionThreads(std::size_t max_threads) : max_threads_(max_threads) {}
  ~ConnectionThreads() override { shutdown(); }

  void enqueue(std::function<void()> fn) override {
    std::lock_guard lock(mutex_);
    reap();
    tasks_.push_back(std::move(fn));
    if (idle_ < tasks_.size() && threads_.size() < max_threads_) {
      threads_.emplace_back();
      const auto self = std::prev(threads_.end());
      // the new thread takes the mutex first thing, so it sees itself in the list
      *self = std::thread([this, self] { work(self); });
    }
    wake_.notify_one();
  }

  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_)
      if (t.joinable()) t.join();
    threads_.clear();
    finished_.clear();
  }

 private:
  using Self = std::list<std::thread>::iterator;

  void work(Self self) {
    std::unique_lock lock(mutex_);
    while (true) {
      if (tasks_.empty() && !stopping_) {
        ++idle_;
        const bool woken =
            wake_.wait_for(lock, kIdleExit, [this] { return !tasks_.empty() || stopping_; });
        --idle_;
        if (!woken && threads_.size() - finished_.size() > kKeptThreads) {
          finished_.push_back(self);  // joined by the next enqueue() or by shutdown()
          return;
        }
        continue;
      }
      if (tasks_.empty()) return;  // stopping, nothing left
      std::function<void()> task = std::move(tasks_.front());
      tasks_.pop_front();
      lock.unlock();
      task();
      lock.lock();
    }
  }

  // joins the threads that ended for idleness (they no longer need the mutex)
  void reap() {
    for (const Self& t : finished_) {
      t->join();
      threads_.erase(t);
    }
    finished_.clear();
  }

  const std::size_t max_threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  std::list<std::thread> threads_;
  std::vector<Self> finished_;
  std::size_t idle_ = 0;
  bool stopping_ = false;
};

// The stream httplib reads a connection's requests from and writes its answers to, with the
// deadlines of ConnectionLimits: the request line and headers must be complete by the header
// deadline, the body by body_timeout after them, and no wait for a byte lasts longer than the
// read timeout. A missed deadline fails the read, and the answer httplib then tries to write
// (400) is refused, so that the server answers 408 itself. The same buffer serves every request
// of a kept-alive connection, so that bytes a client sent ahead are not lost between them.
class DeadlineStream : public httplib::Stream {
 public:
  enum class Missed { kNone, kHeaders, kBody, kHeadersTooLarge };

  DeadlineStream(socket_t sock, const ConnectionLimits& limits, Clock::duration read_timeout,
                 int write_timeout_ms, const std::atomic<socket_t>& listener)
      : sock_(sock),
        limits_(limits),
        read_timeout_(read_timeout),
        write_timeout_ms_(write_timeout_ms),
        listener_(listener) {}

  // Starts a request: its headers are due by start + header_timeout.
  void begin_request(Clock::time_point start) {
    deadline_ = start + seconds(limits_.header_timeout);
    in_headers_ = true;
    header_bytes_ = 0;
    line_length_ = 0;
    lines_ = 0;
    previous_ = 0;
    received_ = false;
    missed_ = Missed::kNone;
  }

  // Waits up to idle for the first byte of a request (a kept-alive connection waits for the
  // next one); false when none came, the peer closed, or the server stops.
  bool wait_for_request(Clock::duration idle) {
    if (pos_ < len_) return true;
    return fill(std::min(deadline_, Clock::now() + idle), /*idle=*/true);
  }

  Missed missed() const { return missed_; }
  bool received() const { return received_; }  // a byte of the current request arrived

  bool is_readable() const override {
    if (pos_ < len_) return true;
    pollfd p{sock_, POLLIN, 0};
    return ::poll(&p, 1, 0) > 0;
  }

  bool is_writable() const override {
    if (missed_ != Missed::kNone) return false;
    pollfd p{sock_, POLLOUT, 0};
    if (::poll(&p, 1, write_timeout_ms_) <= 0 || (p.revents & (POLLERR | POLLHUP))) return false;
    // the peer may have closed: readable with nothing to read
    pollfd r{sock_, POLLIN, 0};
    if (::poll(&r, 1, 0) <= 0) return true;
    char byte;
    return ::recv(sock_, &byte, 1, MSG_PEEK | MSG_DONTWAIT) > 0;
  }

  ssize_t read(char* ptr, std::size_t size) override {
    if (missed_ != Missed::kNone) return -1;
    if (pos_ == len_) {
      if (!fill(deadline_, /*idle=*/false)) return eof_ ? 0 : -1;
    }
    const std::size_t n = std::min(size, len_ - pos_);
    const char* bytes = buffer_.data() + pos_;
    if (in_headers_) scan_headers(bytes, n);
    if (missed_ != Missed::kNone) return -1;
    std::memcpy(ptr, bytes, n);
    pos_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, std::size_t size) override {
    if (!is_writable()) return -1;
    while (true) {
      const ssize_t n = ::send(sock_, ptr, size, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      return n;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip_and_port(sock_, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip_and_port(sock_, false, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  // Follows the bytes httplib takes while it reads the request line and the headers (one at a
  // time, through its line reader): they end with an empty line ("\r\n" after a line); the
  // body's deadline starts there.
  void scan_headers(const char* bytes, std::size_t n) {
    for (std::size_t i = 0; i < n && in_headers_; ++i) {
      const char c = bytes[i];
      if (++header_bytes_ > kMaxHeaderBytes) {
        missed_ = Missed::kHeadersTooLarge;
        return;
      }
      if (c == '\n') {
        if (lines_ > 0 && line_length_ == 1 && previous_ == '\r') {
          in_headers_ = false;
          deadline_ = Clock::now() + seconds(limits_.body_timeout);
        }
        ++lines_;
        line_length_ = 0;
      } else {
        ++line_length_;
      }
      previous_ = c;
    }
  }

  // Reads what the socket has into the buffer, waiting until deadline at most, and no longer
  // than the read timeout since the wait began. Without idle, a wait that ends without a byte
  // marks the deadline of the current part as missed.
  bool fill(Clock::time_point deadline, bool idle) {
    const Clock::time_point quiet_until = Clock::now() + read_timeout_;
    while (true) {
      const Clock::time_point now = Clock::now();
      if (now >= deadline || now >= quiet_until) {
        if (!idle) missed_ = in_headers_ ? Missed::kHeaders : Missed::kBody;
        return false;
      }
      if (listener_ == INVALID_SOCKET) return false;  // the server stops
      const auto wait = std::min({deadline - now, quiet_until - now, Clock::duration(kStopCheck)});
      pollfd p{sock_, POLLIN, 0};
      const int ready =
          ::poll(&p, 1, int(std::ceil(std::chrono::duration<double, std::milli>(wait).count())));
      if (ready < 0 && errno != EINTR) return false;
      if (ready <= 0) continue;
      const ssize_t n = ::recv(sock_, buffer_.data(), buffer_.size(), 0);
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n <= 0) {
        eof_ = n == 0;
        return false;
      }
      pos_ = 0;
      len_ = std::size_t(n);
      received_ = true;
      return true;
    }
  }

  const socket_t sock_;
  const ConnectionLimits& limits_;
  const Clock::duration read_timeout_;
  const int write_timeout_ms_;
  const std::atomic<socket_t>& listener_;

  std::array<char, kReadBuffer> buffer_{};
  std::size_t pos_ = 0, len_ = 0;
  bool eof_ = false;

  Clock::time_point deadline_{};
  bool in_headers_ = true;
  std::size_t header_bytes_ = 0, line_length_ = 0, lines_ = 0;
  char previous_ = 0;
  bool received_ = false;
  Missed missed_ = Missed::kNone;
};

}  // namespace

HttpServer::HttpServer(ConnectionLimits limits, HttpLog log)
    : limits_(limits), log_(std::move(log)) {
  const std::size_t max_threads = std::size_t(std::max(1, limits_.max_connections)) + kSpareThreads;
  new_task_queue = [max_threads] { return new ConnectionThreads(max_threads); };
}

HttpServer::~HttpServer() = default;

int HttpServer::open_connections() const {
  std::lock_guard lock(mutex_);
  return open_;
}

HttpServer::Admission HttpServer::admit(const std::string& address) {
  std::lock_guard lock(mutex_);
  if (open_ >= limits_.max_connections) return Admission::kServerFull;
  int& mine = per_address_[address];
  if (mine >= limits_.max_connections_per_client) return Admission::kClientFull;
  ++mine;
  ++open_;
  return Admission::kAdmitted;
}

void HttpServer::release(const std::string& address) {
  std::lock_guard lock(mutex_);
  --open_;
  const auto it = per_address_.find(address);
  if (it != per_address_.end() && --it->second <= 0) per_address_.erase(it);
}

void HttpServer::log_limited(const std::string& kind, const std::string& line) {
  if (!log_) return;
  std::string out;
  {
    std::lock_guard lock(mutex_);
    Limited& l = limited_[kind];
    const Clock::time_point now = Clock::now();
    if (now - l.last < std::chrono::seconds(1)) {
      ++l.left_out;
      return;
    }
    out = line;
    if (l.left_out > 0) out += " (and " + std::to_string(l.left_out) + " more in the last second)";
    l.last = now;
    l.left_out = 0;
  }
  log_(out);
}

bool HttpServer::process_and_close_socket(socket_t sock) {
  const std::string address = peer_address(sock);
  switch (admit(address)) {
    case Admission::kAdmitted:
      break;
    case Admission::kClientFull:
      log_limited("client-full", "connection from " + address + " refused: " +
                                     std::to_string(limits_.max_connections_per_client) +
                                     " open from that address (--max-connections-per-client)");
      send_and_close(sock, 429, "Too Many Requests", "too_many_connections",
                     "this address has " + std::to_string(limits_.max_connections_per_client) +
                         " connections open, the most one client may have "
                         "(max_connections_per_client); close one or retry later",
                     "Retry-After: 1\r\n");
      return false;
    case Admission::kServerFull:
      log_limited("server-full", "connection from " + address +
                                     " refused: " + std::to_string(limits_.max_connections) +
                                     " open (--max-connections)");
      send_and_close(sock, 503, "Service Unavailable", "too_many_connections",
                     "the server has " + std::to_string(limits_.max_connections) +
                         " connections open, its most (max_connections); retry later",
                     "Retry-After: 1\r\n");
      return false;
  }

  DeadlineStream stream(
      sock, limits_,
      std::chrono::seconds(read_timeout_sec_) + std::chrono::microseconds(read_timeout_usec_),
      int(write_timeout_sec_ * 1000 + write_timeout_usec_ / 1000), svr_sock_);
  bool ok = false;
  for (std::size_t left = keep_alive_max_count_; left > 0 && svr_sock_ != INVALID_SOCKET; --left) {
    stream.begin_request(Clock::now());
    // the wait for a request's first byte is bounded by the keep-alive timeout
    if (!stream.wait_for_request(std::chrono::seconds(keep_alive_timeout_sec_))) break;
    bool connection_closed = false;
    ok = process_request(stream, left == 1, connection_closed, nullptr);
    if (stream.missed() != DeadlineStream::Missed::kNone) {
      ok = false;
      break;
    }
    if (!ok || connection_closed) break;
  }

  const DeadlineStream::Missed missed = stream.missed();
  if (missed == DeadlineStream::Missed::kHeaders && stream.received()) {
    log_limited("header-timeout",
                "connection from " + address + " closed: request headers not complete within " +
                    seconds_text(limits_.header_timeout) + " s (--header-timeout)");
    send_and_close(sock, 408, "Request Timeout", "request_timeout",
                   "the request line and headers did not arrive within header_timeout = " +
                       seconds_text(limits_.header_timeout) + " s");
  } else if (missed == DeadlineStream::Missed::kBody) {
    log_limited("body-timeout", "connection from " + address +
                                    " closed: request body not complete within " +
                                    seconds_text(limits_.body_timeout) + " s (--body-timeout)");
    send_and_close(sock, 408, "Request Timeout", "request_timeout",
                   "the request body did not arrive within body_timeout = " +
                       seconds_text(limits_.body_timeout) + " s");
  } else if (missed == DeadlineStream::Missed::kHeadersTooLarge) {
    send_and_close(
        sock, 431, "Request Header Fields Too Large", "too_large",
        "the request line and headers exceed " + std::to_string(kMaxHeaderBytes) + " bytes");
  } else {
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
  }
  release(address);
  return ok;
}

}  // namespace slosh::server
