#pragma once
// Private to http_server.cpp and http_job_routes.cpp: the httplib server and route helpers.
// Eigen first: <resolv.h>, which httplib pulls in, defines `_res`, a name Eigen's headers use.
#include <Eigen/Core>
#include <httplib.h>

#include <atomic>
#include <functional>
#include <string>

#include "server/camera_panel.hpp"
#include "server/http_server.hpp"
#include "server/request_error.hpp"
#include "server/trajectory_view.hpp"

namespace emvlio::server {

using HttpHandler = std::function<void(const httplib::Request&, httplib::Response&)>;

struct HttpServer::Impl {
  ServerParams params;
  HttpServices services;
  httplib::Server server;
  std::atomic<int> open_streams{0};
  std::atomic<bool> stopping{false};
  std::atomic<bool> serving{false};
  int port = 0;
  GroundTruthCache ground_truth;  // trajectory.json's overlay and alignment
  CameraPanels camera_panels;     // cameras/{id}.jpg

  // `label` names the route in logs and metrics (no ids); `auth`: the token is required.
  // Methods without a handler answer 405 with an Allow header.
  void route(const std::string& pattern, const std::string& label, bool auth, HttpHandler get,
             HttpHandler post = nullptr, HttpHandler del = nullptr);
  void add_job_routes();
  void add_view_routes(const std::string& job_base);  // trajectory.json, cameras, compare
  void add_operation_routes();
  void add_static_routes();
  void configure();
  bool authorized(const httplib::Request& req) const;
};

void send_json(httplib::Response& res, int status, const std::string& body);
void send_error(httplib::Response& res, const RequestError& e);
// ?name= as an integer in [lo, hi] (fallback when absent); RequestError(400, name) otherwise.
int int_param(const httplib::Request& req, const std::string& name, int fallback, int lo, int hi);

}  // namespace emvlio::server
