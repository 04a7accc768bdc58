#pragma once
// The HTTP layer: every route of the v1 API on a cpp-httplib server. Handlers read the request,
// validate through slosh::api, hand off to the Service and serialise its answer.

#include <httplib.h>

#include <cstddef>

#include "slosh/server/service.hpp"

namespace slosh::server {

/// Registers the routes, the JSON error answers (unknown routes, bad requests, bodies over
/// max_body_bytes, exceptions), the default headers and a request logger that writes one line
/// per request (method, path, status, milliseconds) to log.
void install_routes(httplib::Server& http, Service& service, std::size_t max_body_bytes,
                    LogSink log);

}  // namespace slosh::server
