#pragma once
// Browser-facing checks of a request, before its handler (issue #15, finding 6): plain
// strings in, a refusal out, so they are tested without a socket.
//  - DNS rebinding: a page on evil.example whose name resolves to 127.0.0.1 reaches a
//    loopback server with "Host: evil.example"; only the server's own names are served.
//  - CSRF: without a token (the default) a foreign page can POST text/plain with no
//    preflight; state-changing requests need JSON and, when the browser says where it comes
//    from (Origin), the server's own origin.
#include <optional>
#include <string>

#include "server/request_error.hpp"
#include "server/server_params.hpp"

namespace emvlio::server {

// nullopt: the Host header names this server. For a loopback bind: localhost, 127.0.0.1,
// [::1], the bound host and `allowed_hosts`; for another bind with no allowed_hosts: any
// (the token guards it). A missing Host header (HTTP/1.0 clients, curl -H 'Host:') passes.
std::optional<RequestError> host_refusal(const std::string& host_header, const ServerParams& params);

// nullopt: a GET/HEAD, or a state-changing request with a same-origin Origin (or none) and,
// when it has a body, Content-Type application/json.
std::optional<RequestError> cross_site_refusal(const std::string& method, const std::string& origin,
                                               const std::string& host_header, const std::string& content_type,
                                               std::size_t body_bytes);

}  // namespace emvlio::server
