#pragma once
// The web page of the service (server/web/: HTML, CSS, JavaScript), embedded at build time and
// served by the routes at GET / and GET /web/{name}.

#include <span>
#include <string_view>

namespace slosh::server {

/// One embedded file: its file name ("index.html", "app.js"), its media type and its bytes.
struct WebAsset {
  std::string_view name;
  std::string_view content_type;
  std::string_view body;
};

/// Every file of server/web/ as it was when the server was built.
std::span<const WebAsset> web_assets();

}  // namespace slosh::server
