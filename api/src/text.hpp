#pragma once
// How the validation errors of the job document print values (api/ internal).

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace slosh::api {

/// A number as error messages show it: six significant digits ("0.01", "1e+06").
inline std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// The JSON type of a value as error messages name it ("number", "string", "null").
inline std::string type_name(const nlohmann::json& j) {
  return j.is_null() ? "null" : std::string(j.type_name());
}

}  // namespace slosh::api
