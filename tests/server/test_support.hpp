#pragma once
// Test-only pieces for the server tests: a small fake JobRunner (tests only: the shipped
// server runs the estimator), a fake PNG "renderer" and a server on 127.0.0.1:ephemeral.
#include <Eigen/Core>  // before httplib: <resolv.h> defines _res, which Eigen's headers use
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <filesystem>
#include <memory>
#include <regex>
#include <sys/wait.h>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "estimator/io/trajectory_io.hpp"
#include "server/job_exports.hpp"
#include "server/job_runner.hpp"
#include "server/server_app.hpp"

namespace emvlio::server::testing {

// Publishes `scans` snapshots of a circle trajectory and, per scan, an image of camera cam0
// (a 64 x 40 ramp with three features); "ci_explode" throws mid-run; `hold` keeps it running
// (polling the cancel token) until released. With `ground_truth`, groundtruth.tum holds the
// circle moved by T_gt_est (what an SE(3) alignment must undo) before the first scan.
class FakeRunner : public JobRunner {
 public:
  int scans = 12;
  std::atomic<bool> hold{false};
  std::atomic<int> runs{0};
  bool ground_truth = false;
  Eigen::Isometry3d T_gt_est = fake_gt_transform();

  static Eigen::Isometry3d fake_gt_transform() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(10.0, -4.0, 1.0);
    return T;
  }
  static common::StampedPose circle_pose(int k) {
    common::StampedPose pose;
    pose.stamp = (k + 1) * 100'000'000LL;
    const double a = 0.3 * k;
    pose.T_world_imu.translation() = Eigen::Vector3d(5 * std::cos(a), 5 * std::sin(a), 0.1 * k);
    return pose;
  }
  static CameraFramePtr camera_image(int k) {
    auto f = std::make_shared<CameraFrame>();
    f->camera_id = "cam0";
    f->stamp = (k + 1) * 100'000'000LL;
    f->width = 64;
    f->height = 40;
    for (int v = 0; v < f->height; ++v)
      for (int u = 0; u < f->width; ++u) f->grey.push_back(static_cast<std::uint8_t>(2 * u + v + k));
    f->features = {{10, 10, 1, 0, 1, false}, {30, 20, 0, 1, 15, true}, {50, 30, -1, 0, 40, true}};
    return f;
  }

  JobResult run(const JobSpec& spec, const JobContext& ctx) override {
    ++runs;
    if (ground_truth) {
      common::Trajectory gt;
      for (int k = 0; k < scans; ++k) {
        gt.push_back(circle_pose(k));
        gt.back().T_world_imu = T_gt_est * gt.back().T_world_imu;
      }
      io::write_tum(ctx.job_dir + "/groundtruth.tum", gt);
    }
    auto snap = std::make_shared<odometry::OdometrySnapshot>();
    for (int k = 0; k < scans; ++k) {
      ctx.throw_if_canceled();
      while (hold && !ctx.canceled()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      ctx.throw_if_canceled();
      if (spec.input == "ci_explode" && k == scans / 2) throw std::runtime_error("estimator exploded");
      auto next = std::make_shared<odometry::OdometrySnapshot>(*snap);
      const common::StampedPose pose = circle_pose(k);
      next->trajectory.push_back(pose);
      next->map_points.push_back(common::Point(static_cast<float>(k), 1.f, 0.5f));
      next->scans_processed = k + 1;
      next->stamp = pose.stamp;
      next->health = k < 2 ? odometry::Health::kInitializing : odometry::Health::kOk;
      next->stage_timings["scan_to_map"] = {k + 1, 3.0, 2.5, 5.0};
      next->cameras = {{"cam0", odometry::Health::kOk, 80, "ok", ""}};
      next->vio = {k < 2 ? "starting" : "tracking", 1, 0, 0, k < 2 ? 0 : 240, ""};
      snap = next;
      if (ctx.publish_camera) ctx.publish_camera(camera_image(k));
      ctx.publish(snap, (k + 1.0) / scans, 0.1 * (k + 1));
      ctx.observe_stage("scan_to_map", 0.003);
    }
    return {snap};
  }
  void validate(const JobSpec& spec) const override {
    if (spec.input_kind == InputKind::kScenario && spec.input != "ci_fake" &&
        spec.input != "ci_explode")
      throw RequestError(400, "input.scenario", "unknown scenario '" + spec.input + "'");
  }
  std::vector<std::string> scenarios() const override { return {"ci_fake", "ci_explode"}; }
};

// Not a real image: PNG signature + IHDR with the asked size (enough for the HTTP tests; the
// real renderer is exercised by the estimator job test).
inline std::string fake_png(int w, int h) {
  std::string s = "\x89PNG\r\n\x1a\n";
  s += std::string("\0\0\0\x0dIHDR", 8);
  for (int v : {w, h})
    for (int shift : {24, 16, 8, 0}) s += static_cast<char>((v >> shift) & 0xff);
  s += std::string("\x08\x06\0\0\0", 5);
  return s;
}

inline RenderFactory fake_render_factory() {
  return [] {
    return RenderFunction([](const odometry::OdometrySnapshot&, const RenderRequest& r) {
      return fake_png(r.width, r.height);
    });
  };
}

// A shell command with its output in `log`; its exit code (-1 when it did not exit).
inline int run_command(const std::string& command, const std::string& log) {
  const int rc = std::system((command + " > " + log + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The scan files named in a sequence folder's lidar/index.csv, in order.
inline std::vector<std::string> scan_files(const std::string& folder) {
  std::ifstream in(folder + "/lidar/index.csv");
  std::vector<std::string> files;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') files.push_back(folder + "/lidar/" + line.substr(line.find(',') + 1));
  return files;
}

inline std::string first_scan_file(const std::string& folder) {
  const auto files = scan_files(folder);
  return files.empty() ? "" : files.front();
}

inline std::string test_dir(const std::string& name) {
  const std::string dir = std::string(EMVLIO_TEST_OUTPUT_DIR) + "/server/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline ServerParams test_params(const std::string& dir) {
  ServerParams p;
  p.host = "127.0.0.1";
  p.port = 0;
  p.data_dir = dir + "/data";
  p.dataset_roots = {dir + "/roots/datasets"};
  p.sse_heartbeat_s = 0.2;
  p.snapshot_period_s = 0.0;
  std::filesystem::create_directories(dir + "/roots/datasets/seq1");
  return p;
}

inline std::unique_ptr<ServerApp> start_server(const ServerParams& params,
                                               std::unique_ptr<JobRunner> runner,
                                               RenderFactory render = fake_render_factory()) {
  ServerComponents c;
  c.runner = std::move(runner);
  c.render_factory = std::move(render);
  c.write_exports = write_trajectory_exports;
  c.default_config_dir = std::string(EMVLIO_SOURCE_DIR) + "/config";
  c.default_web_dir = std::string(EMVLIO_SOURCE_DIR) + "/web";
  auto app = std::make_unique<ServerApp>(params, std::move(c));
  app->start_background();
  return app;
}

// Polls GET path until `pred(body)` holds or ~timeout passes.
template <class Pred>
bool wait_for(httplib::Client& cli, const std::string& path, Pred pred, double timeout_s = 20.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (auto r = cli.Get(path.c_str()); r && pred(r->body)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// The job's own top-level "state" (its progress holds the VIO's "state" too).
inline std::string state_of(const std::string& job_json) {
  const nlohmann::json j = nlohmann::json::parse(job_json, nullptr, false);
  if (!j.is_object() || !j.contains("state") || !j["state"].is_string()) return "";
  return j["state"].get<std::string>();
}

inline std::string id_of(const std::string& job_json) {
  std::smatch m;
  static const std::regex re("\"id\":\"(j[0-9]{8})\"");
  return std::regex_search(job_json, m, re) ? m[1].str() : "";
}

}  // namespace emvlio::server::testing
