#include "server/http_guards.hpp"

#include <algorithm>
#include <cctype>

namespace emvlio::server {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// "name:port", "[v6]:port" or "name" -> the name, lower case, brackets removed.
std::string host_name(const std::string& header) {
  if (!header.empty() && header.front() == '[') {
    const auto close = header.find(']');
    return lower(close == std::string::npos ? header : header.substr(1, close - 1));
  }
  const auto colon = header.rfind(':');
  return lower(colon == std::string::npos ? header : header.substr(0, colon));
}

bool is_loopback_name(const std::string& name) { return name == "localhost" || name == "127.0.0.1" || name == "::1"; }

}  // namespace

std::optional<RequestError> host_refusal(const std::string& host_header, const ServerParams& params) {
  if (host_header.empty()) return std::nullopt;
  const std::string name = host_name(host_header);
  const std::string bound = host_name(params.host);
  const bool loopback_bind = is_loopback_name(bound) || is_loopback_host(params.host);
  if (!loopback_bind && params.allowed_hosts.empty()) return std::nullopt;
  if (name == bound || (loopback_bind && is_loopback_name(name))) return std::nullopt;
  for (const auto& h : params.allowed_hosts)
    if (name == lower(h)) return std::nullopt;
  return RequestError(421, "Host", "this server does not answer to that host name (server.allowed_hosts)");
}

std::optional<RequestError> cross_site_refusal(const std::string& method, const std::string& origin,
                                               const std::string& host_header, const std::string& content_type,
                                               std::size_t body_bytes) {
  if (method == "GET" || method == "HEAD") return std::nullopt;
  if (!origin.empty() && lower(origin) != "http://" + lower(host_header))
    return RequestError(403, "Origin", "cross-origin requests are refused");
  const std::string type = lower(content_type.substr(0, content_type.find(';')));
  if (body_bytes > 0 && type != "application/json")
    return RequestError(415, "Content-Type", "must be application/json");
  return std::nullopt;
}

}  // namespace emvlio::server
