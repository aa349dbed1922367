// Pieces of the server without HTTP: request parsing, ids, path containment, the snapshot
// file, the store and restart rule, metrics text, the token compare, the config file.
#include <filesystem>

#include <gtest/gtest.h>

#include "estimator/io/config.hpp"
#include "server/http_server.hpp"
#include "server/http_guards.hpp"
#include "server/job_json.hpp"
#include "server/job_manager.hpp"
#include "server/job_resolver.hpp"
#include "server/job_store.hpp"
#include "server/metrics.hpp"
#include "server/server_params.hpp"
#include "server/snapshot_file.hpp"
#include "tests/server/test_support.hpp"

namespace emvlio::server {
namespace {

TEST(ServerUnit, ParsesAGoodRequest) {
  const JobSpec s = parse_job_request(
      R"({"input": {"folder": "a/b"}, "rig": "ncd_multi", "name": "n",
          "config": {"lio.nns_skip.alpha": 3, "rig.cameras.0.topic": "/x", "v": [1, 2]},
          "cameras": ["cam0", "cam1"]})");
  EXPECT_EQ(s.input_kind, InputKind::kFolder);
  EXPECT_EQ(s.input, "a/b");
  EXPECT_EQ(s.rig, "ncd_multi");
  EXPECT_EQ(s.cameras, "cam0,cam1");
  ASSERT_EQ(s.overrides.size(), 3u);
  EXPECT_EQ(s.overrides[0], "lio.nns_skip.alpha=3");
  EXPECT_EQ(s.overrides[1], "rig.cameras.0.topic=\"/x\"");
  EXPECT_EQ(s.overrides[2], "v=[1,2]");
}

TEST(ServerUnit, RequestErrorsNameTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"nope", ""}, {"{}", "input"}, {R"({"input": {"scenario": "a"}, "x": 1})", "x"},
      {R"({"input": {"scenario": "a"}, "name": 3})", "name"},
      {R"({"input": {"scenario": "a"}, "cameras": [1]})", "cameras[0]"},
      {R"({"input": {"scenario": "a"}, "config": {"a b": 1}})", "config.a b"}};
  for (const auto& [body, field] : cases) {
    try {
      parse_job_request(body);
      ADD_FAILURE() << body;
    } catch (const RequestError& e) {
      EXPECT_EQ(e.status(), 400);
      EXPECT_EQ(e.field(), field) << body;
    }
  }
}

TEST(ServerUnit, JobIds) {
  EXPECT_EQ(make_job_id(42), "j00000042");
  EXPECT_TRUE(is_valid_job_id("j00000042"));
  for (const char* bad : {"", "j", "j0000004", "j000000420", "x00000042", "j0000004a", "../../etc"})
    EXPECT_FALSE(is_valid_job_id(bad)) << bad;
}

TEST(ServerUnit, PathContainmentIsByComponent) {
  EXPECT_TRUE(path_is_inside("/data/a/b", "/data/a"));
  EXPECT_TRUE(path_is_inside("/data/a", "/data/a"));
  EXPECT_FALSE(path_is_inside("/data/ab", "/data/a"));
  EXPECT_FALSE(path_is_inside("/data", "/data/a"));
  EXPECT_FALSE(path_is_inside("/etc/passwd", "/data"));
}

TEST(ServerUnit, SnapshotFileRoundTripsExactly) {
  odometry::OdometrySnapshot s;
  s.version = 7;
  s.stamp = 123456789;
  s.scans_processed = 3;
  s.health = odometry::Health::kDegraded;
  common::StampedPose p;
  p.stamp = 5;
  p.T_world_imu.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  p.T_world_imu.translation() = Eigen::Vector3d(1.1, -2.2, 3.3);
  s.trajectory = common::PoseChunks(common::Trajectory{p, p});
  s.keyframes = common::PoseChunks(common::Trajectory{p});
  s.map_points = common::PointChunks(common::PointVector{{1.f, 2.f, 3.f}, {-4.f, 5.5f, 0.25f}});
  s.loops = {{Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(-7.5, 8.25, 1e-9)}};
  const std::string bytes = encode_snapshot(s);
  const auto d = decode_snapshot(bytes, "x");
  EXPECT_EQ(encode_snapshot(d), bytes);
  EXPECT_EQ(d.trajectory.to_vector()[1].T_world_imu.matrix(), p.T_world_imu.matrix());
  EXPECT_EQ(d.health, odometry::Health::kDegraded);
  ASSERT_EQ(d.loops.size(), 1u);
  EXPECT_EQ(d.loops[0].to, s.loops[0].to);
  EXPECT_THROW(decode_snapshot(bytes.substr(0, bytes.size() - 1), "x"), std::runtime_error);
  EXPECT_THROW(decode_snapshot("garbage", "x"), std::runtime_error);
}

// Files written before loop edges existed (version 1: no loop block) still read, loop-free.
TEST(ServerUnit, SnapshotFileReadsVersionOneWithoutLoops) {
  odometry::OdometrySnapshot s;
  s.stamp = 42;
  s.map_points = common::PointChunks(common::PointVector{{1.f, 2.f, 3.f}});
  std::string v1 = encode_snapshot(s);
  ASSERT_EQ(v1.substr(0, 8), "EMVSNAP2");
  v1[7] = '1';
  v1.resize(v1.size() - sizeof(std::uint64_t));  // the empty loop block
  const auto d = decode_snapshot(v1, "old");
  EXPECT_EQ(d.stamp, 42);
  EXPECT_TRUE(d.loops.empty());
  EXPECT_EQ(d.map_points.size(), 1u);
  v1[7] = '3';
  EXPECT_THROW(decode_snapshot(v1, "future"), std::runtime_error);
}

TEST(ServerUnit, StoreRoundTripAndRestartInterruptsUnfinishedJobs) {
  const std::string dir = testing::test_dir("store");
  JobInfo running;
  {
    JobStore store(dir + "/jobs.sqlite");
    running.id = make_job_id(store.next_sequence());
    running.spec.input = "ci_fake";
    running.spec.overrides = {"a.b=1"};
    running.spec.cameras = "cam0,cam1";
    running.state = JobState::kRunning;
    running.progress.fraction = 0.5;
    running.progress.stage_timings["x"] = {2, 1.0, 1.0, 1.5};
    running.progress.vio = {"tracking", 3, 1, 2, 310, "features 4 < 10"};
    store.put(running);
    JobInfo done = running;
    done.id = make_job_id(store.next_sequence());
    done.state = JobState::kCompleted;
    done.artifacts = {"trajectory.tum"};
    done.evaluation_json = "{\"ape\": 1}";
    store.put(done);
  }
  JobStore store(dir + "/jobs.sqlite");
  const auto all = store.load_all();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].spec.cameras, "cam0,cam1");
  EXPECT_EQ(all[0].spec.overrides, running.spec.overrides);
  EXPECT_EQ(all[0].progress.stage_timings.at("x").p95_ms, 1.5);
  EXPECT_EQ(all[0].progress.vio.state, "tracking");
  EXPECT_EQ(all[0].progress.vio.sfm_initializations, 1);
  EXPECT_EQ(all[0].progress.vio.resets, 2);
  EXPECT_EQ(all[0].progress.vio.features, 310);
  EXPECT_EQ(all[0].progress.vio.last_failure, "features 4 < 10");
  EXPECT_EQ(*all[1].evaluation_json, "{\"ape\": 1}");
  EXPECT_EQ(store.next_sequence(), 3);  // ids are never reused

  testing::FakeRunner runner;
  Metrics metrics;
  JobManagerOptions options;
  options.data_dir = dir;
  JobManager jobs(options, store, runner, metrics);
  EXPECT_EQ(jobs.get(running.id)->state, JobState::kInterrupted);
  EXPECT_EQ(jobs.get(all[1].id)->state, JobState::kCompleted);
  EXPECT_EQ(store.load_all()[0].state, JobState::kInterrupted);  // persisted too
}

TEST(ServerUnit, MetricsTextFormat) {
  Metrics m;
  m.count_request("/api/jobs", 200, 0.002);
  m.observe_stage("deskew", 0.0007);
  m.observe_stage("deskew", 0.2);
  const std::string text = m.render({{"running", 1}});
  EXPECT_NE(text.find("# TYPE emvlio_stage_seconds histogram"), std::string::npos);
  EXPECT_NE(text.find("emvlio_stage_seconds_bucket{stage=\"deskew\",le=\"0.001\"} 1"), std::string::npos);
  EXPECT_NE(text.find("emvlio_stage_seconds_bucket{stage=\"deskew\",le=\"+Inf\"} 2"), std::string::npos);
  EXPECT_NE(text.find("emvlio_stage_seconds_count{stage=\"deskew\"} 2"), std::string::npos);
  EXPECT_NE(text.find("emvlio_http_requests_total{route=\"/api/jobs\",code=\"200\"} 1"), std::string::npos);
  EXPECT_NE(text.find("emvlio_jobs{state=\"running\"} 1"), std::string::npos);
}

TEST(ServerUnit, ConstantTimeEquals) {
  EXPECT_TRUE(constant_time_equals("abc", "abc"));
  EXPECT_FALSE(constant_time_equals("abc", "abd"));
  EXPECT_FALSE(constant_time_equals("abc", "abcd"));
  EXPECT_FALSE(constant_time_equals("", "a"));
  EXPECT_TRUE(constant_time_equals("", ""));
}

TEST(ServerUnit, ShippedConfigLoadsWithOverrides) {
  const std::string path = std::string(EMVLIO_SOURCE_DIR) + "/config/server.yaml";
  const auto p = io::load_params_file<ServerParams>(path, {io::parse_override("port=9001")});
  EXPECT_EQ(p.host, "127.0.0.1");
  EXPECT_EQ(p.port, 9001);
  EXPECT_NO_THROW(check_bind_rule(p));
  EXPECT_THROW(io::load_params_file<ServerParams>(path, {io::parse_override("port=-1")}), io::ConfigError);
  EXPECT_THROW(io::load_params_file<ServerParams>(path, {io::parse_override("bogus=1")}), io::ConfigError);
}

TEST(HttpGuards, HostNamesAndOrigins) {
  ServerParams loopback;  // 127.0.0.1
  for (const char* ok : {"", "127.0.0.1:8080", "localhost", "LOCALHOST:1", "[::1]:8080"})
    EXPECT_FALSE(host_refusal(ok, loopback).has_value()) << ok;
  for (const char* bad : {"evil.example", "127.0.0.1.evil.example:8080", "[::2]:80", "10.0.0.5:8080"})
    EXPECT_TRUE(host_refusal(bad, loopback).has_value()) << bad;
  loopback.allowed_hosts = {"Lab-PC"};
  EXPECT_FALSE(host_refusal("lab-pc:8080", loopback).has_value());
  ServerParams public_bind;
  public_bind.host = "0.0.0.0";
  public_bind.token = "t";
  EXPECT_FALSE(host_refusal("anything.example", public_bind).has_value());  // the token guards it
  public_bind.allowed_hosts = {"emvlio.lab"};
  EXPECT_TRUE(host_refusal("anything.example", public_bind).has_value());
  EXPECT_FALSE(host_refusal("emvlio.lab:443", public_bind).has_value());

  EXPECT_FALSE(cross_site_refusal("GET", "http://evil.example", "127.0.0.1:1", "", 0).has_value());
  EXPECT_FALSE(cross_site_refusal("POST", "", "127.0.0.1:1", "application/json", 10).has_value());
  EXPECT_FALSE(cross_site_refusal("POST", "http://127.0.0.1:1", "127.0.0.1:1", "Application/JSON; charset=utf-8", 10));
  EXPECT_EQ(cross_site_refusal("POST", "http://127.0.0.1:2", "127.0.0.1:1", "application/json", 10)->status(), 403);
  EXPECT_EQ(cross_site_refusal("POST", "", "127.0.0.1:1", "text/plain", 10)->status(), 415);
  EXPECT_FALSE(cross_site_refusal("DELETE", "", "127.0.0.1:1", "", 0).has_value());  // no body, no type needed
}

}  // namespace
}  // namespace emvlio::server
