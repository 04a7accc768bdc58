#pragma once
// Identifiers and timestamps of the service's records and jobs.

#include <chrono>
#include <string>
#include <string_view>

namespace slosh::server {

/// A new random 128-bit identifier as 32 lowercase hexadecimal digits, drawn from
/// std::random_device. Safe to call from several threads.
std::string new_id();

/// True when text is an identifier as new_id() makes them (^[0-9a-f]{32}$). Every id taken from
/// a request is checked with this before it names a file or directory.
bool is_valid_id(std::string_view text);

/// The time as ISO 8601 UTC with microseconds ("2025-01-31T12:00:00.123456Z"); the strings sort
/// in time order.
std::string utc_timestamp(std::chrono::system_clock::time_point time);

/// utc_timestamp() of the current time.
std::string utc_now();

}  // namespace slosh::server
