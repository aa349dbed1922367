// The status page's views of jobs (issue #20): the aligned trajectory, the camera panels and
// the comparison of several runs.
#include <algorithm>
#include <filesystem>

#include "estimator/io/atomic_file.hpp"

#include "server/http_impl.hpp"
#include "server/job_compare.hpp"
#include "server/job_manager.hpp"

namespace emvlio::server {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxPlotPoints = 2000;
constexpr std::size_t kMaxComparedJobs = 16;

// ?jobs=a,b,...: valid, distinct, existing ids in the order given.
std::vector<JobInfo> compared_jobs(const httplib::Request& req, const JobManager& jobs) {
  if (!req.has_param("jobs")) throw RequestError(400, "jobs", "give the jobs to compare: ?jobs=<id>,<id>,...");
  const std::string list = req.get_param_value("jobs");
  std::vector<JobInfo> out;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string id = list.substr(begin, end - begin);
    if (!is_valid_job_id(id)) throw RequestError(400, "jobs", "invalid job id '" + id.substr(0, 40) + "'");
    if (std::any_of(out.begin(), out.end(), [&](const JobInfo& j) { return j.id == id; }))
      throw RequestError(400, "jobs", "job " + id + " is listed twice");
    if (out.size() == kMaxComparedJobs) throw RequestError(400, "jobs", "at most 16 jobs at once");
    const auto info = jobs.get(id);
    if (!info) throw RequestError(404, "jobs", "no such job " + id);
    out.push_back(*info);
    begin = end + 1;
  }
  return out;
}

// A job's stats.json, "" when absent or implausibly large (a worker wrote it).
std::string stats_text(const std::string& job_dir) {
  const std::string path = job_dir + "/stats.json";
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || size > (std::uintmax_t{16} << 20)) return "";
  try {
    return io::read_file(path);
  } catch (const std::exception&) {
    return "";
  }
}

}  // namespace

void HttpServer::Impl::add_view_routes(const std::string& job_base) {
  JobManager& jobs = *services.jobs;

  route(job_base + "/trajectory.json", "/api/jobs/{id}/trajectory.json", true,
        [this, &jobs](const httplib::Request& req, httplib::Response& res) {
          const std::string id = req.matches[1];
          const auto info = jobs.get(id);
          if (!info) throw RequestError(404, "id", "no such job");
          const auto snap = jobs.snapshot(id);
          const auto gt = ground_truth.get(jobs.job_dir(id));
          std::optional<EvaluationSummary> final_eval;
          if (info->state == JobState::kCompleted && info->evaluation_json) {
            try {
              final_eval = parse_evaluation_summary(*info->evaluation_json, "evaluation.json");
            } catch (const std::exception&) {
              // aligned over the snapshot's poses instead
            }
          }
          const common::Trajectory est = snap.snapshot ? snap.snapshot->trajectory.to_vector() : common::Trajectory{};
          send_json(res, 200, trajectory_view_json(snap.version, est, gt ? *gt : common::Trajectory{},
                                                   final_eval ? &*final_eval : nullptr, kMaxPlotPoints));
        });

  route(job_base + R"(/cameras/([A-Za-z0-9_.\-]{1,64})\.jpg)", "/api/jobs/{id}/cameras/{camera}.jpg", true,
        [this, &jobs](const httplib::Request& req, httplib::Response& res) {
          const std::string id = req.matches[1];
          const std::string camera = req.matches[2];
          const auto info = jobs.get(id);
          if (!info) throw RequestError(404, "id", "no such job");
          const int width = int_param(req, "width", 640, 16, params.max_image_side_px);
          const auto frame = jobs.camera_frame(id, camera);
          if (!frame.frame) {
            const auto& cams = info->progress.cameras;
            const bool known = std::any_of(cams.begin(), cams.end(), [&](const auto& c) { return c.camera_id == camera; });
            throw RequestError(404, "camera", known ? "no image of camera " + camera + " yet (or any more)"
                                                    : "the job has no camera '" + camera + "'");
          }
          const std::string prefix = "\"" + id + "-" + camera + "-";
          const std::string suffix = "-" + std::to_string(width) + "\"";
          res.set_header("Cache-Control", "no-cache");
          if (req.get_header_value("If-None-Match") == prefix + std::to_string(frame.version) + suffix) {
            res.set_header("ETag", req.get_header_value("If-None-Match"));
            res.status = 304;
            return;
          }
          const double max_age = is_terminal(info->state) ? 0.0 : params.live_snapshot_max_age_s;
          const CameraPanel panel = camera_panels.get(id, *frame.frame, frame.version, width, max_age);
          res.set_header("ETag", prefix + std::to_string(panel.version) + suffix);
          res.set_content(*panel.jpeg, "image/jpeg");
        });

  route("/api/compare", "/api/compare", true, [&jobs](const httplib::Request& req, httplib::Response& res) {
    const std::string format = req.has_param("format") ? req.get_param_value("format") : "json";
    if (format != "json" && format != "csv") throw RequestError(400, "format", "must be json or csv");
    std::vector<CompareRow> rows;
    for (const auto& info : compared_jobs(req, jobs)) rows.push_back(compare_row(info, stats_text(jobs.job_dir(info.id))));
    if (format == "json") return send_json(res, 200, compare_json(rows));
    res.set_header("Content-Disposition", "attachment; filename=\"compare.csv\"");
    res.set_content(compare_csv(rows), "text/csv");
  });
}

}  // namespace emvlio::server
