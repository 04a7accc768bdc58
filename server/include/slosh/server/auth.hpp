#pragma once
// Bearer-token authentication for sloshd: the token's source (SLOSH_TOKEN or --token-file), the
// constant-time comparison, and the check of an Authorization header (RFC 6750, section 2.1).

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace slosh::server {

/// A token file that cannot be used; what() names the file and says why.
class TokenFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// True when a and b are the same bytes. The time taken depends only on the longer length: every
/// byte position up to it is compared and the differences are accumulated, with no early exit,
/// so a client cannot learn a token's prefix by timing its guesses.
bool constant_time_equal(std::string_view a, std::string_view b);

/// The token in the first line of the file at path, with trailing whitespace (the newline, a
/// carriage return, spaces) removed. Throws TokenFileError when the file cannot be read or that
/// line is empty.
std::string read_token_file(const std::string& path);

/// Why a request is refused, or nullopt when it may pass: authorization is the value of its
/// Authorization header (empty when absent), which must be "Bearer <token>" (the scheme is
/// case-insensitive, the token is compared with constant_time_equal). token must not be empty.
std::optional<std::string> check_bearer(const std::string& authorization, std::string_view token);

}  // namespace slosh::server
