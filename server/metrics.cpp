#include "server/metrics.hpp"

#include <cstdio>

namespace emvlio::server {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Label values here come from fixed sets, but escape anyway per the exposition format.
std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

void header(std::string& out, const char* name, const char* type, const char* help) {
  out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n";
}

std::string join_labels(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  return a + "," + b;
}

}  // namespace

void Histogram::observe(double seconds) {
  for (std::size_t i = 0; i < kBounds.size(); ++i)
    if (seconds <= kBounds[i]) ++counts_[i];
  ++count_;
  sum_ += seconds;
}

void Histogram::write(std::string& out, const std::string& name, const std::string& labels) const {
  for (std::size_t i = 0; i < kBounds.size(); ++i)
    out += name + "_bucket{" + join_labels(labels, "le=\"" + number(kBounds[i]) + "\"") + "} " +
           std::to_string(counts_[i]) + "\n";
  out += name + "_bucket{" + join_labels(labels, "le=\"+Inf\"") + "} " + std::to_string(count_) + "\n";
  const std::string braces = labels.empty() ? "" : "{" + labels + "}";
  out += name + "_sum" + braces + " " + number(sum_) + "\n";
  out += name + "_count" + braces + " " + std::to_string(count_) + "\n";
}

void Metrics::count_request(const std::string& route, int status, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++requests_[{route, status}];
  request_seconds_[route].observe(seconds);
}

void Metrics::observe_stage(const std::string& stage, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  stage_seconds_[stage].observe(seconds);
}

void Metrics::observe_render(double seconds, bool cache_hit) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (cache_hit) {
    ++render_cache_hits_;
    return;
  }
  ++render_cache_misses_;
  render_seconds_.observe(seconds);
}

void Metrics::add_scans(std::int64_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  scans_ += n;
}

void Metrics::count_store_error() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++store_errors_;
}

void Metrics::set_sse_streams(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  sse_streams_ = n;
}

std::string Metrics::render(const std::map<std::string, int>& jobs_by_state) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out;
  header(out, "emvlio_jobs", "gauge", "Jobs by state.");
  for (const auto& [state, n] : jobs_by_state)
    out += "emvlio_jobs{state=\"" + escape(state) + "\"} " + std::to_string(n) + "\n";
  header(out, "emvlio_scans_processed_total", "counter", "LiDAR scans processed by all jobs.");
  out += "emvlio_scans_processed_total " + std::to_string(scans_) + "\n";
  header(out, "emvlio_store_errors_total", "counter", "Job records not written to SQLite after retries.");
  out += "emvlio_store_errors_total " + std::to_string(store_errors_) + "\n";
  header(out, "emvlio_stage_seconds", "histogram", "Wall time of estimator stages per scan.");
  for (const auto& [stage, h] : stage_seconds_)
    h.write(out, "emvlio_stage_seconds", "stage=\"" + escape(stage) + "\"");
  header(out, "emvlio_render_seconds", "histogram", "Snapshot render time (cache misses).");
  render_seconds_.write(out, "emvlio_render_seconds", "");
  header(out, "emvlio_render_cache_total", "counter", "Snapshot requests by cache result.");
  out += "emvlio_render_cache_total{result=\"hit\"} " + std::to_string(render_cache_hits_) + "\n";
  out += "emvlio_render_cache_total{result=\"miss\"} " + std::to_string(render_cache_misses_) + "\n";
  header(out, "emvlio_http_requests_total", "counter", "HTTP requests by route and status code.");
  for (const auto& [key, n] : requests_)
    out += "emvlio_http_requests_total{route=\"" + escape(key.first) + "\",code=\"" +
           std::to_string(key.second) + "\"} " + std::to_string(n) + "\n";
  header(out, "emvlio_http_request_seconds", "histogram", "HTTP request handling time by route.");
  for (const auto& [route, h] : request_seconds_)
    h.write(out, "emvlio_http_request_seconds", "route=\"" + escape(route) + "\"");
  header(out, "emvlio_sse_streams", "gauge", "Open server-sent event streams.");
  out += "emvlio_sse_streams " + std::to_string(sse_streams_) + "\n";
  return out;
}

}  // namespace emvlio::server
