#include "server/server_app.hpp"

#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include "server/http_server.hpp"
#include "server/job_json.hpp"
#include "server/job_manager.hpp"
#include "server/job_resolver.hpp"
#include "server/job_store.hpp"
#include "server/metrics.hpp"

namespace emvlio::server {

struct ServerApp::Impl {
  ServerParams params;
  ServerComponents components;
  Metrics metrics;
  std::unique_ptr<JobStore> store;
  std::unique_ptr<JobResolver> resolver;
  std::unique_ptr<JobManager> jobs;
  std::unique_ptr<RenderWorker> renderer;
  std::unique_ptr<HttpServer> http;
  std::thread http_thread;
  int port = 0;
  std::mutex stop_mutex;
  std::condition_variable stop_cv;
  bool stopped = false;
};

ServerApp::ServerApp(ServerParams params, ServerComponents components)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  check_bind_rule(params);
  if (params.config_dir.empty()) params.config_dir = components.default_config_dir;
  if (params.web_dir.empty()) params.web_dir = components.default_web_dir;
  s.params = params;
  s.components = std::move(components);
  std::filesystem::create_directories(params.data_dir);
  s.store = std::make_unique<JobStore>(params.data_dir + "/jobs.sqlite");
  s.resolver = std::make_unique<JobResolver>(params.dataset_roots, params.config_dir);
  JobManagerOptions options;
  options.data_dir = params.data_dir;
  options.max_concurrent_jobs = params.max_concurrent_jobs;
  options.max_queued_jobs = params.max_queued_jobs;
  options.max_events_per_job = params.max_events_per_job;
  options.snapshot_period_s = params.snapshot_period_s;
  options.playback_rate = params.playback_rate;
  options.dataset_roots = params.dataset_roots;
  options.write_exports = s.components.write_exports;
  s.jobs = std::make_unique<JobManager>(options, *s.store, *s.components.runner, s.metrics);
  s.renderer = std::make_unique<RenderWorker>(s.components.render_factory,
                                              params.render_cache_entries, s.metrics);
  HttpServices services;
  services.jobs = s.jobs.get();
  services.resolver = s.resolver.get();
  services.runner = s.components.runner.get();
  services.renderer = s.renderer.get();
  services.metrics = &s.metrics;
  services.web_dir = params.web_dir;
  services.log = s.components.log;
  s.http = std::make_unique<HttpServer>(params, services);
  s.port = s.http->bind();
  s.jobs->start();
}

ServerApp::~ServerApp() { stop(); }

int ServerApp::port() const { return impl_->port; }

std::string ServerApp::base_url() const {
  return "http://" + impl_->params.host + ":" + std::to_string(impl_->port);
}

void ServerApp::serve() { impl_->http->serve(); }

void ServerApp::start_background() {
  impl_->http_thread = std::thread([this] { impl_->http->serve(); });
}

void ServerApp::stop() {
  Impl& s = *impl_;
  std::lock_guard<std::mutex> lock(s.stop_mutex);
  if (s.stopped) return;
  s.jobs->shutdown();  // first: running jobs end interrupted, event streams see the end
  s.http->stop();
  if (s.http_thread.joinable()) s.http_thread.join();
  s.renderer->stop();
  s.stopped = true;
  s.stop_cv.notify_all();
}

void ServerApp::wait_stopped() {
  std::unique_lock<std::mutex> lock(impl_->stop_mutex);
  impl_->stop_cv.wait(lock, [&] { return impl_->stopped; });
}

JobInfo ServerApp::submit_json(const std::string& body) {
  JobSpec spec = impl_->resolver->resolve(parse_job_request(body));
  impl_->components.runner->validate(spec);
  return impl_->jobs->submit(std::move(spec));
}

std::optional<JobInfo> ServerApp::job(const std::string& id) const { return impl_->jobs->get(id); }

}  // namespace emvlio::server
