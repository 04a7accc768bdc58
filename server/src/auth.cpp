#include "slosh/server/auth.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

namespace slosh::server {

bool constant_time_equal(std::string_view a, std::string_view b) {
  const std::size_t n = std::max(a.size(), b.size());
  // a length difference alone makes them different, but the loop still runs over n bytes
  std::size_t diff = a.size() ^ b.size();
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<std::size_t>(x ^ y);
  }
  return diff == 0;
}

std::string read_token_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw TokenFileError("the token file " + path + " is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TokenFileError("cannot read the token file " + path);
  std::string line;
  std::getline(in, line);
  if (in.bad()) throw TokenFileError("cannot read the token file " + path);
  while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
  if (line.empty()) throw TokenFileError("the token file " + path + " is empty (its first line)");
  return line;
}

std::optional<std::string> check_bearer(const std::string& authorization, std::string_view token) {
  constexpr std::string_view kScheme = "bearer ";
  if (authorization.empty())
    return "this server requires an Authorization: Bearer <token> header (sloshd was started "
           "with SLOSH_TOKEN or --token-file)";
  const bool bearer =
      authorization.size() >= kScheme.size() &&
      std::equal(kScheme.begin(), kScheme.end(), authorization.begin(),
                 [](char s, char c) { return s == std::tolower(static_cast<unsigned char>(c)); });
  if (!bearer) return "the Authorization header must use the Bearer scheme: Bearer <token>";
  std::string_view presented(authorization);
  presented.remove_prefix(kScheme.size());
  while (!presented.empty() && presented.front() == ' ') presented.remove_prefix(1);
  if (!constant_time_equal(presented, token)) return "the bearer token is not valid";
  return std::nullopt;
}

}  // namespace slosh::server
