#pragma once
// The OpenAPI document of the service (api/openapi.yaml), embedded at build time.

#include <string_view>

namespace slosh::server {

/// The text of api/openapi.yaml as it was when the server was built.
std::string_view openapi_yaml();

/// The service's version ("0.1.0", the CMake project version).
std::string_view server_version();

}  // namespace slosh::server
