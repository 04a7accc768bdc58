#pragma once
// Clients of a sloshd on loopback that stand for distinct machines: Linux routes the whole of
// 127.0.0.0/8 to the loopback interface, so a socket bound to 127.0.1.7 reaches a server on
// 127.0.0.1 from an address of its own, and the server's per-client limits see another client.
// Also raw sockets for the tests of slow clients, which send what they like when they like.

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <string>

namespace slosh::test_support {

/// The loopback address of client i (from 0): 127.0.1.1, ..., 127.0.1.250, 127.0.2.1, ...; never
/// 127.0.0.1, the address of plain clients.
inline std::string client_address(int i) {
  return "127.0." + std::to_string(1 + i / 250) + "." + std::to_string(1 + i % 250);
}

/// Socket options for an httplib::Client that make it connect from address.
inline httplib::SocketOptions bind_to(const std::string& address) {
  return [address](socket_t sock) {
    httplib::default_socket_options(sock);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = 0;
    ::inet_pton(AF_INET, address.c_str(), &a.sin_addr);
    ::bind(sock, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  };
}

/// A TCP socket connected to 127.0.0.1:port from address; -1 when it cannot connect.
inline int connect_from(const std::string& address, int port) {
  const int sock = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (sock < 0) return -1;
  sockaddr_in from{};
  from.sin_family = AF_INET;
  ::inet_pton(AF_INET, address.c_str(), &from.sin_addr);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(std::uint16_t(port));
  ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  if (::bind(sock, reinterpret_cast<const sockaddr*>(&from), sizeof from) != 0 ||
      ::connect(sock, reinterpret_cast<const sockaddr*>(&to), sizeof to) != 0) {
    ::close(sock);
    return -1;
  }
  return sock;
}

/// Whether the server has closed sock (or reset it): what it sent before is appended to seen.
/// Does not wait.
inline bool closed_by_server(int sock, std::string* seen = nullptr) {
  while (true) {
    char buf[4096];
    const ssize_t n = ::recv(sock, buf, sizeof buf, MSG_DONTWAIT);
    if (n > 0) {
      if (seen) seen->append(buf, std::size_t(n));
      continue;
    }
    if (n == 0) return true;
    return errno != EAGAIN && errno != EWOULDBLOCK;
  }
}

}  // namespace slosh::test_support
