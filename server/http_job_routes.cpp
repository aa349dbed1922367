// /api/jobs...: submission, listing, cancel/remove, SSE, snapshot PNGs, exports.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <memory>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"
#include "estimator/common/rig.hpp"
#include "server/http_impl.hpp"
#include "server/job_exports.hpp"
#include "server/job_json.hpp"
#include "server/job_manager.hpp"
#include "server/job_resolver.hpp"
#include "server/render_worker.hpp"

namespace emvlio::server {

namespace fs = std::filesystem;

namespace {

constexpr const char* kJobId = "(j[0-9]{8})";

std::uint64_t last_event_id(const httplib::Request& req) {
  std::string text = req.get_header_value("Last-Event-ID");
  if (text.empty() && req.has_param("last_event_id")) text = req.get_param_value("last_event_id");
  if (text.empty() || text.size() > 19 || !std::all_of(text.begin(), text.end(), ::isdigit)) return 0;
  return std::stoull(text);
}

std::string sse_frame(const JobEvent& e) {
  return "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + e.data + "\n\n";
}

std::string rig_cameras_json(const JobResolver& resolver) {
  std::string out = "{";
  for (const auto& rig : resolver.rigs()) {
    std::string ids;
    JobSpec named;
    named.rig = rig;
    try {
      for (const auto& c : io::load_params_file<common::RigParams>(resolver.rig_path(named)).cameras)
        ids += (ids.empty() ? "\"" : ",\"") + c.id + "\"";
    } catch (const std::exception&) {
      continue;  // a broken rig file is not offered
    }
    out += (out.size() > 1 ? ",\"" : "\"") + rig + "\":[" + ids + "]";
  }
  return out + "}";
}

std::string names_json(const std::vector<std::string>& names) {
  std::string out = "[";
  for (const auto& n : names) out += (out.size() > 1 ? ",\"" : "\"") + n + "\"";
  return out + "]";
}

}  // namespace

int int_param(const httplib::Request& req, const std::string& name, int fallback, int lo, int hi) {
  if (!req.has_param(name)) return fallback;
  const std::string text = req.get_param_value(name);
  if (text.empty() || text.size() > 6 || !std::all_of(text.begin(), text.end(), ::isdigit))
    throw RequestError(400, name, "must be an integer in [" + std::to_string(lo) + ", " +
                                      std::to_string(hi) + "]");
  const int v = std::stoi(text);
  if (v < lo || v > hi)
    throw RequestError(400, name, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

void HttpServer::Impl::add_job_routes() {
  JobManager& jobs = *services.jobs;
  const std::string base = "/api/jobs/" + std::string(kJobId);

  route("/api/scenarios", "/api/scenarios", true, [this](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, "{\"scenarios\":" + names_json(services.runner->scenarios()) +
                            ",\"rigs\":" + rig_cameras_json(*services.resolver) + "}");
  });

  route("/api/jobs", "/api/jobs", true,
        [&jobs](const httplib::Request& req, httplib::Response& res) {
           // ?limit= (1-1000, default 100) and ?before=<id>: newest first, a page at a time.
           int limit = 100;
           if (req.has_param("limit")) {
             const std::string v = req.get_param_value("limit");
             const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), limit);
             if (ec != std::errc() || end != v.data() + v.size() || limit < 1 || limit > 1000)
               throw RequestError(400, "limit", "must be 1-1000");
           }
           const std::string before = req.has_param("before") ? req.get_param_value("before") : "";
           if (!before.empty() && !is_valid_job_id(before)) throw RequestError(400, "before", "not a job id");
           bool more = false;
           const auto page = jobs.list_page(static_cast<std::size_t>(limit), before, more);
           send_json(res, 200, jobs_page_to_json(page, more));
         },
         [this, &jobs](const httplib::Request& req, httplib::Response& res) {
           JobSpec spec = services.resolver->resolve(parse_job_request(req.body));
           services.runner->validate(spec);
           const JobInfo info = jobs.submit(std::move(spec));
           res.set_header("Location", "/api/jobs/" + info.id);
           send_json(res, 202, job_to_json(info));
         });

  route(base, "/api/jobs/{id}", true,
        [&jobs](const httplib::Request& req, httplib::Response& res) {
           const auto info = jobs.get(req.matches[1]);
           if (!info) throw RequestError(404, "id", "no such job");
           send_json(res, 200, job_to_json(*info));
         },
         nullptr,
         [&jobs](const httplib::Request& req, httplib::Response& res) {
           const std::string id = req.matches[1];
           switch (jobs.cancel_or_remove(id)) {
             case JobManager::DeleteOutcome::kNotFound: throw RequestError(404, "id", "no such job");
             case JobManager::DeleteOutcome::kCanceled: return send_json(res, 200, job_to_json(*jobs.get(id)));
             case JobManager::DeleteOutcome::kCancelRequested:
               return send_json(res, 202, job_to_json(*jobs.get(id)));
             case JobManager::DeleteOutcome::kRemoved: res.status = 204; return;
           }
         });

  route(base + "/resubmit", "/api/jobs/{id}/resubmit", true,
        nullptr, [this, &jobs](const httplib::Request& req, httplib::Response& res) {
           const auto info = jobs.resubmit(req.matches[1], [this](const JobSpec& spec) {
             return services.resolver->resolve(spec);  // the roots are checked again
           });
           if (!info) throw RequestError(404, "id", "no such job");
           res.set_header("Location", "/api/jobs/" + info->id);
           send_json(res, 202, job_to_json(*info));
         });

  route(base + "/events", "/api/jobs/{id}/events", true,
        [this, &jobs](const httplib::Request& req, httplib::Response& res) {
           const std::string id = req.matches[1];
           if (!jobs.get(id)) throw RequestError(404, "id", "no such job");
           if (open_streams.fetch_add(1) >= params.max_sse_streams) {
             open_streams.fetch_sub(1);
             res.set_header("Retry-After", "5");
             throw RequestError(503, "", "too many open event streams");
           }
           services.metrics->set_sse_streams(open_streams.load());
           struct Stream {
             std::uint64_t last = 0;
             double idle_s = 0.0;
             bool greeted = false;
           };
           auto stream = std::make_shared<Stream>();
           stream->last = last_event_id(req);
           res.set_header("Cache-Control", "no-cache");
           res.set_chunked_content_provider(
               "text/event-stream",
               [this, &jobs, id, stream](std::size_t, httplib::DataSink& sink) {
                 if (!stream->greeted) {
                   stream->greeted = true;
                   const std::string hello = "retry: 2000\n\n";
                   return sink.write(hello.data(), hello.size());
                 }
                 // Short waits so stop() ends the stream promptly; heartbeats when idle.
                 constexpr double kSliceS = 0.25;
                 const EventBatch batch = jobs.wait_events(
                     id, stream->last, std::chrono::milliseconds(static_cast<int>(kSliceS * 1000)));
                 std::string out;
                 for (const auto& e : batch.events) {
                   out += sse_frame(e);
                   stream->last = e.id;
                 }
                 stream->idle_s = out.empty() ? stream->idle_s + kSliceS : 0.0;
                 if (stream->idle_s >= params.sse_heartbeat_s) {
                   out += ": heartbeat\n\n";
                   stream->idle_s = 0.0;
                 }
                 if (!out.empty() && !sink.write(out.data(), out.size())) return false;
                 if (!batch.found || batch.finished || stopping || jobs.stopping()) sink.done();
                 return true;
               },
               [this](bool) {
                 open_streams.fetch_sub(1);
                 services.metrics->set_sse_streams(open_streams.load());
               });
         });

  route(base + "/snapshot.png", "/api/jobs/{id}/snapshot.png", true,
        [this, &jobs](const httplib::Request& req, httplib::Response& res) {
           const std::string id = req.matches[1];
           if (!jobs.get(id)) throw RequestError(404, "id", "no such job");
           RenderRequest r;
           const std::string view = req.has_param("view") ? req.get_param_value("view") : "top";
           if (!parse_snapshot_view(view, r.view)) throw RequestError(400, "view", "must be top, orbit or follow");
           r.width = int_param(req, "width", params.default_image_width, 16, params.max_image_side_px);
           r.height = int_param(req, "height", params.default_image_height, 16, params.max_image_side_px);
           const auto snap = jobs.snapshot(id);
           if (!snap.snapshot) throw RequestError(404, "", "the job has no snapshot yet");
           // A running job's image is at most live_snapshot_max_age_s old (bounded render load).
           const auto info = jobs.get(id);
           const double max_age = info && !is_terminal(info->state) ? params.live_snapshot_max_age_s : 0.0;
           const std::string tag = "-" + view + "-" + std::to_string(r.width) + "x" + std::to_string(r.height) + "\"";
           res.set_header("Cache-Control", "no-cache");
           // Conditional request for the newest version: answered without rendering.
           if (req.get_header_value("If-None-Match") == "\"" + id + "-" + std::to_string(snap.version) + tag) {
             res.set_header("ETag", req.get_header_value("If-None-Match"));
             res.status = 304;
             return;
           }
           const RenderedPng png = services.renderer->render(id, snap.version, snap.snapshot, r, max_age);
           res.set_header("ETag", "\"" + id + "-" + std::to_string(png.version) + tag);
           res.set_header("X-Snapshot-Version", std::to_string(png.version));
           res.set_content(*png.png, "image/png");
         });

  add_view_routes(base);

  route(base + R"(/([a-z_]+\.[a-z]+))", "/api/jobs/{id}/{artifact}", true,
        [&jobs](const httplib::Request& req, httplib::Response& res) {
           const std::string id = req.matches[1];
           const std::string name = req.matches[2];
           const ArtifactType* type = find_artifact_type(name);
           if (!type) throw RequestError(404, "artifact", "no such artifact '" + name + "'");
           if (!jobs.get(id)) throw RequestError(404, "id", "no such job");
           const std::string path = jobs.job_dir(id) + "/" + name;
           if (!fs::is_regular_file(path)) throw RequestError(404, "artifact", name + " is not available");
           res.set_content(io::read_file(path), type->content_type);
           res.set_header("Content-Disposition", "attachment; filename=\"" + id + "-" + name + "\"");
         });

  // Anything else under /api/jobs/: a malformed id, or an unknown sub-resource of a good one.
  const HttpHandler invalid = [](const httplib::Request& req, httplib::Response&) {
    const std::string id = req.matches[1];
    if (is_valid_job_id(id)) throw RequestError(404, "", "no such resource");
    throw RequestError(400, "id", "invalid job id '" + id.substr(0, 40) + "'");
  };
  route(R"(/api/jobs/([^/]*)(/.*)?)", "/api/jobs/{invalid}", true, invalid, invalid, invalid);
}

}  // namespace emvlio::server
