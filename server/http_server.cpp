#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include "estimator/io/atomic_file.hpp"
#include "server/http_guards.hpp"
#include "server/http_impl.hpp"
#include "server/http_task_queue.hpp"
#include "server/job_json.hpp"
#include "server/job_manager.hpp"
#include "server/render_worker.hpp"

namespace emvlio::server {

namespace fs = std::filesystem;

namespace {

// Per worker thread: which request is being handled, its route label and start time, so the
// logger (called after the response) can attribute it. Requests refused before routing (413,
// bad request line) keep the label "unmatched".
struct RequestTrace {
  const httplib::Request* request = nullptr;
  std::string route = "unmatched";
  std::chrono::steady_clock::time_point start;
};
thread_local RequestTrace t_trace;

const char* status_message(int status) {
  switch (status) {
    case 400: return "bad request";
    case 401: return "unauthorized";
    case 404: return "not found";
    case 405: return "method not allowed";
    case 408: return "request timeout";
    case 413: return "request body too large";
    case 414: return "request URI too long";
    case 415: return "unsupported media type";
    case 416: return "range not satisfiable";
    case 421: return "misdirected request";
    case 429: return "too many requests";
    case 503: return "service unavailable";
    default: return status >= 500 ? "internal error" : "error";
  }
}

std::string mime_for(const std::string& name) {
  const std::string ext = fs::path(name).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  return "application/octet-stream";
}

// Content-Length above `limit` (digits only; anything else is left to httplib's parser).
bool declared_length_over(const httplib::Request& req, std::int64_t limit) {
  const std::string text = req.get_header_value("Content-Length");
  if (text.empty() || text.size() > 19 || !std::all_of(text.begin(), text.end(), ::isdigit)) return false;
  return std::stoull(text) > static_cast<unsigned long long>(limit);
}

}  // namespace

bool constant_time_equals(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = a.size() > b.size() ? a.size() : b.size();
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(x ^ y);
  }
  return diff == 0;
}

void send_json(httplib::Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_content(body, "application/json");
}

void send_error(httplib::Response& res, const RequestError& e) {
  if (e.status() == 429 || e.status() == 503) res.set_header("Retry-After", "5");
  send_json(res, e.status(), error_to_json(e.status(), e.field(), e.what()));
}

bool HttpServer::Impl::authorized(const httplib::Request& req) const {
  if (params.token.empty()) return true;
  std::string given;
  const std::string header = req.get_header_value("Authorization");
  if (header.rfind("Bearer ", 0) == 0) given = header.substr(7);
  else if (req.has_param("token")) given = req.get_param_value("token");  // <img>, EventSource
  return constant_time_equals(given, params.token);
}

void HttpServer::Impl::route(const std::string& pattern, const std::string& label, bool auth,
                             HttpHandler get, HttpHandler post, HttpHandler del) {
  std::string allow;
  if (get) allow += "GET, HEAD";
  if (post) allow += std::string(allow.empty() ? "" : ", ") + "POST";
  if (del) allow += std::string(allow.empty() ? "" : ", ") + "DELETE";
  const auto wrap = [this, label, auth, allow](HttpHandler h) -> httplib::Server::Handler {
    return [this, label, auth, allow, h](const httplib::Request& req, httplib::Response& res) {
      t_trace.route = label;
      if (!h) {
        res.set_header("Allow", allow);
        return send_error(res, RequestError(405, "", "method " + req.method + " not allowed on " + label));
      }
      if (auto refused = host_refusal(req.get_header_value("Host"), params)) return send_error(res, *refused);
      if (auto refused = cross_site_refusal(req.method, req.get_header_value("Origin"), req.get_header_value("Host"),
                                            req.get_header_value("Content-Type"), req.body.size()))
        return send_error(res, *refused);
      if (auth && !authorized(req)) {
        res.set_header("WWW-Authenticate", "Bearer");
        return send_error(res, RequestError(401, "Authorization", "missing or wrong token"));
      }
      try {
        h(req, res);
      } catch (const RequestError& e) {
        send_error(res, e);
      } catch (const std::exception& e) {
        send_error(res, RequestError(500, "", e.what()));
      }
    };
  };
  server.Get(pattern, wrap(get));
  // POST bodies are read here, up to max_body_bytes, chunked or not: over the limit is a 413
  // at the first byte too many (httplib read a chunked body whole, then answered 400).
  server.Post(pattern, [this, label, handler = wrap(post)](const httplib::Request& req, httplib::Response& res,
                                                          const httplib::ContentReader& reader) {
    std::string body;
    bool over = false;
    const auto limit = static_cast<std::size_t>(params.max_body_bytes);
    const bool read = reader([&](const char* data, std::size_t n) {
      over = body.size() + n > limit;
      if (!over) body.append(data, n);
      return !over;
    });
    if (over || !read) {
      t_trace.route = label;
      res.set_header("Connection", "close");
      return send_error(res, over ? RequestError(413, "", "the body is over max_body_bytes (" + std::to_string(limit) + ")")
                                  : RequestError(400, "", "the body could not be read"));
    }
    const_cast<httplib::Request&>(req).body = std::move(body);  // httplib's own, non-const request
    handler(req, res);
  });
  server.Delete(pattern, wrap(del));
  server.Put(pattern, wrap(nullptr));
  server.Patch(pattern, wrap(nullptr));
  server.Options(pattern, wrap(nullptr));
}

void HttpServer::Impl::configure() {
  const auto secs = [](double s) {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::duration<double>(s));
  };
  server.set_payload_max_length(static_cast<std::size_t>(params.max_body_bytes));
  server.set_read_timeout(secs(params.read_timeout_s));
  server.set_write_timeout(secs(params.write_timeout_s));
  server.set_keep_alive_timeout(static_cast<time_t>(params.keep_alive_timeout_s));
  server.set_keep_alive_max_count(100);
  // Headers and body go out in separate writes: without TCP_NODELAY, Nagle + delayed ACK add
  // ~40 ms to every keep-alive response.
  server.set_tcp_nodelay(true);
  // A thread per connection up to the cap (http_task_queue.hpp): slow clients hold threads of
  // their own, not the pool everyone else waits on.
  const auto initial = static_cast<std::size_t>(params.http_threads);
  const auto cap = static_cast<std::size_t>(params.max_connection_threads);
  server.new_task_queue = [initial, cap] { return new ElasticTaskQueue(initial, cap); };
  // The page loads its script, style and images from this server only and is never framed.
  server.set_default_headers({{"X-Content-Type-Options", "nosniff"},
                              {"Referrer-Policy", "no-referrer"},
                              {"X-Frame-Options", "DENY"},
                              {"Content-Security-Policy",
                               "default-src 'self'; img-src 'self' data: blob:; object-src 'none'; "
                               "base-uri 'none'; frame-ancestors 'none'; form-action 'self'"}});
  server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    t_trace = RequestTrace{&req, "unmatched", std::chrono::steady_clock::now()};
    // A declared body over the limit is refused before a byte of it is read: httplib would
    // read (skip) all of it first, holding the thread until the client stops (finding 2).
    if (declared_length_over(req, params.max_body_bytes)) {
      res.set_header("Connection", "close");
      send_error(res, RequestError(413, "", "the body is over max_body_bytes (" + std::to_string(params.max_body_bytes) + ")"));
      return httplib::Server::HandlerResponse::Handled;
    }
    // One range per request: "bytes=0-,0-,..." made a 2 MB file a 215 MB response (finding 5).
    if (req.ranges.size() > 1) {
      send_error(res, RequestError(416, "Range", "one range per request"));
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server.set_error_handler(httplib::Server::HandlerWithResponse(
      [](const httplib::Request&, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        send_json(res, res.status, error_to_json(res.status, "", status_message(res.status)));
        return httplib::Server::HandlerResponse::Handled;
      }));
  // The last line of defence: whatever escapes a handler becomes a plain 500, never the
  // library's default (which copies the exception's text into an EXCEPTION_WHAT header).
  server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    send_json(res, 500, error_to_json(500, "", "internal error"));
  });
  server.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
    const bool traced = t_trace.request == &req;
    const double seconds = traced ? std::chrono::duration<double>(
                                        std::chrono::steady_clock::now() - t_trace.start).count()
                                  : 0.0;
    const std::string route = traced ? t_trace.route : "unmatched";
    if (services.metrics) services.metrics->count_request(route, res.status, seconds);
    if (services.log) {
      char ms[32];
      std::snprintf(ms, sizeof ms, "%.1f", seconds * 1e3);
      // The path only: query strings may carry the token.
      services.log(req.remote_addr + " " + req.method + " " + req.path + " " +
                   std::to_string(res.status) + " " + ms + "ms");
    }
    t_trace = RequestTrace{};
  });
  add_operation_routes();
  add_static_routes();
  add_job_routes();
}

void HttpServer::Impl::add_operation_routes() {
  route("/livez", "/livez", false, [](const httplib::Request&, httplib::Response& res) {
    res.set_content("ok\n", "text/plain; charset=utf-8");
  });
  route("/readyz", "/readyz", false, [this](const httplib::Request&, httplib::Response& res) {
    std::string why;
    if (stopping || services.jobs->stopping()) why = "stopping";
    else if (!services.renderer->ready())
      why = "renderer not ready" + (services.renderer->startup_error().empty()
                                        ? std::string() : ": " + services.renderer->startup_error());
    if (why.empty()) return res.set_content("ready\n", "text/plain; charset=utf-8");
    send_error(res, RequestError(503, "", why));
  });
  route("/metrics", "/metrics", true, [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(services.metrics->render(services.jobs->counts_by_state()),
                    "text/plain; version=0.0.4; charset=utf-8");
  });
  route("/api/version", "/api/version", true, [this](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, version_json(services.version, __DATE__));
  });
}

void HttpServer::Impl::add_static_routes() {
  const auto serve_file = [this](const std::string& name, httplib::Response& res) {
    std::error_code ec;
    const fs::path root = fs::canonical(services.web_dir, ec);
    const fs::path file = fs::canonical(root / name, ec);
    if (ec || file.parent_path() != root || !fs::is_regular_file(file))
      return send_error(res, RequestError(404, "", "no such file"));
    res.set_content(io::read_file(file.string()), mime_for(name).c_str());
    res.set_header("Cache-Control", "no-cache");
  };
  route("/", "/", false, [serve_file](const httplib::Request&, httplib::Response& res) {
    serve_file("index.html", res);
  });
  // Names only (no '/', no "..": the pattern admits neither), from web/ and nothing else.
  route(R"(/static/([A-Za-z0-9_-]{1,64}\.(html|css|js|svg|png)))", "/static/{file}", false,
        [serve_file](const httplib::Request& req, httplib::Response& res) {
          serve_file(req.matches[1].str(), res);
        });
}

namespace {

int port_of(const sockaddr_storage& addr) {
  if (addr.ss_family == AF_INET) return ntohs(reinterpret_cast<const sockaddr_in&>(addr).sin_port);
  if (addr.ss_family == AF_INET6) return ntohs(reinterpret_cast<const sockaddr_in6&>(addr).sin6_port);
  return -1;
}

// httplib 0.11 listens with a backlog of 5, compiled into Debian's library (issue #15, finding
// 7): a burst of connections beyond it waits for SYN retransmits (1 s, then 3 s). On Linux a
// second listen() on a listening socket sets its backlog anew, so the server's socket, found
// among this process's descriptors by its port, gets `backlog` (capped by net.core.somaxconn).
void raise_listen_backlog(int port, int backlog) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/self/fd", ec)) {
    int fd = -1;
    try {
      fd = std::stoi(e.path().filename().string());
    } catch (const std::exception&) {
      continue;
    }
    int listening = 0;
    socklen_t len = sizeof listening;
    if (getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &listening, &len) != 0 || listening == 0) continue;
    sockaddr_storage addr{};
    socklen_t addr_len = sizeof addr;
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &addr_len) != 0 || port_of(addr) != port) continue;
    ::listen(fd, backlog);
  }
}

}  // namespace

HttpServer::HttpServer(ServerParams params, HttpServices services)
    : impl_(std::make_unique<Impl>()) {
  impl_->params = std::move(params);
  impl_->services = std::move(services);
  impl_->configure();
}

HttpServer::~HttpServer() { stop(); }

int HttpServer::bind() {
  check_bind_rule(impl_->params);
  auto& p = impl_->params;
  if (p.port == 0) {
    impl_->port = impl_->server.bind_to_any_port(p.host);
    if (impl_->port <= 0) throw std::runtime_error("cannot bind " + p.host + " (ephemeral port)");
  } else {
    if (!impl_->server.bind_to_port(p.host, p.port))
      throw std::runtime_error("cannot bind " + p.host + ":" + std::to_string(p.port) +
                               " (in use or not permitted)");
    impl_->port = p.port;
  }
  raise_listen_backlog(impl_->port, p.listen_backlog);
  return impl_->port;
}

void HttpServer::serve() {
  impl_->serving = true;
  if (!impl_->stopping) impl_->server.listen_after_bind();
  impl_->serving = false;
}

void HttpServer::stop() {
  impl_->stopping = true;
  if (impl_->services.jobs) impl_->services.jobs->wake_all();
  // A serve() that has not reached its accept loop yet would miss the stop: wait for it.
  for (int i = 0; i < 2000 && impl_->serving && !impl_->server.is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  impl_->server.stop();
}

}  // namespace emvlio::server
