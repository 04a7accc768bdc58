#pragma once
// The HTTP layer: every route of the v1 API on a cpp-httplib server. Handlers read the request,
// validate through slosh::api, hand off to the Service and serialise its answer.

#include <httplib.h>

#include <cstddef>
#include <string>

#include "slosh/server/service.hpp"

namespace slosh::server {

/// Registers the routes, the JSON error answers (unknown routes, bad requests, bodies over
/// max_body_bytes, exceptions), the default headers and a request logger that writes one line
/// per request (method, path, status, milliseconds; never a header) to log, and the embedded web
/// page (GET / and GET /web/{name}). With a non-empty token every request but GET (or HEAD)
/// /healthz and the page's own files must carry "Authorization: Bearer <token>"; the others are
/// answered 401 unauthorized with WWW-Authenticate: Bearer before any route runs. A method that
/// a route's path does not have is answered 405 method_not_allowed with the methods it has in
/// Allow, before its body is read; a path no route has is 404.
void install_routes(httplib::Server& http, Service& service, std::size_t max_body_bytes,
                    LogSink log, std::string token = {});

}  // namespace slosh::server
