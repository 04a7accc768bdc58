#include "slosh/server/ids.hpp"

#include <cstdint>
#include <cstdio>
#include <ctime>
#include <random>

namespace slosh::server {

std::string new_id() {
  // one generator per thread: std::random_device is not required to be thread-safe
  thread_local std::random_device device;
  static_assert(sizeof(std::random_device::result_type) >= 4);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id;
  id.reserve(32);
  for (int word = 0; word < 4; ++word) {
    std::uint32_t bits = static_cast<std::uint32_t>(device());
    for (int digit = 0; digit < 8; ++digit, bits >>= 4) id.push_back(kHex[bits & 0xfu]);
  }
  return id;
}

bool is_valid_id(std::string_view text) {
  if (text.size() != 32) return false;
  for (char c : text)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

std::string utc_timestamp(std::chrono::system_clock::time_point time) {
  using namespace std::chrono;
  const auto us = duration_cast<microseconds>(time.time_since_epoch()).count();
  std::int64_t seconds = us / 1000000;
  std::int64_t micro = us % 1000000;
  if (micro < 0) {
    micro += 1000000;
    seconds -= 1;
  }
  const std::time_t t = static_cast<std::time_t>(seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%06dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, int(micro));
  return buf;
}

std::string utc_now() { return utc_timestamp(std::chrono::system_clock::now()); }

}  // namespace slosh::server
