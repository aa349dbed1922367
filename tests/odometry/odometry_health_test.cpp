// Failure handling of the orchestrator on the simulator's ci_quad: scans without returns are
// degraded (IMU-only pose), a run of them re-initializes the smoother, a longer one makes the
// estimator give up (health failed, nothing processed after); the initial-guess seam is used;
// images are accepted and ignored by the LIO.
#include <gtest/gtest.h>

#include <variant>

#include "estimator/odometry/odometry.hpp"
#include "runner/run_config.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace emvlio::odometry {
namespace {

runner::RunConfig shipped() {
  const std::string dir = std::string(EMVLIO_SOURCE_DIR) + "/config";
  return runner::load_run_config(dir + "/estimator.yaml", dir + "/rigs/sim_default.yaml", {});
}

struct BlindRun {
  std::vector<ScanReport> reports;
  std::vector<std::uint64_t> versions;
  OdometryCounters counters;
  Health final_health = Health::kInitializing;
  std::string failure;
};

// The VIO seam: a provider's pose is where scan matching starts. This one offers the last
// estimate moved 0.3 m sideways (several times a scan's motion): matching must undo that.
class OffsetLastPose : public InitialGuessProvider {
 public:
  std::optional<Eigen::Isometry3d> initial_guess(common::Timestamp) override {
    ++calls;
    if (!last) return std::nullopt;
    Eigen::Isometry3d g = *last;
    g.translation() += Eigen::Vector3d(0.0, 0.3, 0.0);
    return g;
  }
  std::optional<Eigen::Isometry3d> last;
  int calls = 0;
};

// ci_quad for `duration_s`, the LiDAR blind (one return per scan) from `blind_from_s` on.
BlindRun run_blind(double duration_s, double blind_from_s, OffsetLastPose* provider = nullptr) {
  const runner::RunConfig cfg = shipped();
  auto sim = std::make_shared<const sim::Simulation>(
      sim::load_scenario("ci_quad", {{"duration_s", std::to_string(duration_s)}}), cfg.rig);
  sim::SimOptions options;
  options.cameras = "none";
  auto source = sim::make_sim_source(sim, options);
  Odometry odo(cfg.estimator, source->rig());
  odo.set_initial_guess_provider(provider);
  BlindRun out;
  auto take = [&](const std::vector<ScanReport>& done) {
    for (const auto& r : done) {
      out.reports.push_back(r);
      if (provider) provider->last = r.T_world_imu;
    }
    if (done.empty()) return;
    EXPECT_EQ(done.back().health, odo.health());
    const auto snap = odo.snapshot();
    EXPECT_EQ(snap->health, odo.health());
    out.versions.push_back(snap->version);
  };
  while (auto m = source->next()) {
    if (auto* scan = std::get_if<common::LidarScan>(&*m)) {
      common::LidarScan s = *scan;
      if (common::to_seconds(s.stamp) >= blind_from_s) s.points.resize(1);
      take(odo.process(s));
    } else {
      take(std::visit([&odo](const auto& x) { return odo.process(x); }, *m));
    }
  }
  take(odo.finish());
  out.counters = odo.counters();
  out.final_health = odo.health();
  out.failure = odo.failure();
  return out;
}

bool saw(const BlindRun& r, Health h) {
  return std::any_of(r.reports.begin(), r.reports.end(), [h](const ScanReport& s) { return s.health == h; });
}

TEST(OdometryHealth, EmptyScansDegradeThenReinitializeWithoutCrashing) {
  const BlindRun r = run_blind(3.5, 2.0);  // 15 blind scans: 3 re-initializations, no failure
  EXPECT_GE(r.counters.scans_degraded, 1);
  EXPECT_EQ(r.counters.reinitializations, 3);
  EXPECT_TRUE(saw(r, Health::kOk));
  EXPECT_TRUE(saw(r, Health::kDegraded));
  EXPECT_TRUE(saw(r, Health::kReinitializing));
  EXPECT_FALSE(saw(r, Health::kFailed));
  for (std::size_t i = 1; i < r.versions.size(); ++i) EXPECT_GT(r.versions[i], r.versions[i - 1]);
  bool reported = false;
  for (const auto& s : r.reports) {
    ASSERT_TRUE(s.T_world_imu.matrix().allFinite());
    reported |= s.event.rfind("reinitialized", 0) == 0;
  }
  EXPECT_TRUE(reported);
}

TEST(OdometryHealth, GivesUpAfterReinitializingDoesNotHelp) {
  // 25 blind scans: re-initializations at the 5th, 10th, 15th bad scan, the 20th gives up.
  const BlindRun r = run_blind(4.5, 2.0);
  EXPECT_EQ(r.final_health, Health::kFailed);
  EXPECT_EQ(r.counters.reinitializations, 3);
  EXPECT_NE(r.failure.find("3 re-initializations without a trusted scan"), std::string::npos) << r.failure;
  ASSERT_FALSE(r.reports.empty());
  EXPECT_EQ(r.reports.back().health, Health::kFailed);
  EXPECT_EQ(r.reports.back().event.rfind("failed:", 0), 0u);
  EXPECT_GE(r.counters.scans_after_failure, 4);  // the scans after it are not estimated
  EXPECT_EQ(r.counters.scans_processed, static_cast<std::int64_t>(r.reports.size()));
}

TEST(OdometryGuess, ProviderPoseStartsTheMatch) {
  OffsetLastPose provider;
  const BlindRun guided = run_blind(3.0, 1e9, &provider);
  const BlindRun plain = run_blind(3.0, 1e9);
  EXPECT_EQ(provider.calls, static_cast<int>(guided.reports.size()));
  ASSERT_EQ(plain.reports.size(), guided.reports.size());
  ASSERT_GT(guided.reports.size(), 15u);
  EXPECT_FALSE(guided.reports.front().guess_from_provider);  // no estimate yet: the IMU's
  for (std::size_t i = 1; i < guided.reports.size(); ++i) {
    const ScanReport& g = guided.reports[i];
    EXPECT_TRUE(g.guess_from_provider);
    EXPECT_FALSE(plain.reports[i].guess_from_provider);
    EXPECT_EQ(g.health, Health::kOk) << i;
    // Starting 0.3 m off takes more Gauss-Newton steps than starting at the IMU prediction.
    EXPECT_GT(g.iterations, plain.reports[i].iterations) << i;
    // ... and ends where the IMU-started match ended.
    EXPECT_LT((g.T_world_imu.translation() - plain.reports[i].T_world_imu.translation()).norm(), 0.02) << i;
  }
}

TEST(OdometryHealth, WaitsForImuBeyondTheScanEnd) {
  const runner::RunConfig cfg = shipped();
  Odometry odo(cfg.estimator, cfg.rig);
  common::LidarScan scan;
  scan.stamp = 0;
  scan.points.resize(10);
  scan.points.back().time_offset_ns = 100'000'000;
  EXPECT_TRUE(odo.process(scan).empty());
  common::CameraImage img;
  EXPECT_TRUE(odo.process(img).empty());
  EXPECT_EQ(odo.counters().camera_images, 1);
  EXPECT_EQ(odo.health(), Health::kInitializing);
  EXPECT_TRUE(odo.finish().empty());  // no IMU at all: nothing to initialize from, nothing crashes
  EXPECT_EQ(odo.counters().scans_skipped_initializing, 1);
}

}  // namespace
}  // namespace emvlio::odometry
