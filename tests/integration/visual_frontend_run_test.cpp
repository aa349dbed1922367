// The visual frontend inside a run (ci_quad, all three cameras): stats.json's figures are
// there and plausible, the LIO's trajectory is the same as without cameras when the VIO is
// off (the frontend alone feeds nothing back; tests/integration/vio_run_test.cpp has the VIO), and the LiDAR
// depth of the features agrees with ray-casting the simulator's world from the true camera.
#include <gtest/gtest.h>

#include <algorithm>

#include "lio_scenario.hpp"

namespace emvlio::testing {
namespace {

// Compares the features' depth with the true range along their bearing from the true pose.
class DepthOracle : public runner::RunObserver {
 public:
  explicit DepthOracle(const sim::Simulation& sim) : sim_(sim) {}
  void on_scans(const std::vector<odometry::ScanReport>&, const odometry::Odometry& odo,
                const runner::RunProgress&) override {
    const vision::FrameSetResult* set = odo.last_frame_set();
    if (!set || set->stamp == last_stamp_) return;
    last_stamp_ = set->stamp;
    const Eigen::Isometry3d T_world_imu = sim_.state_at(set->stamp).T_world_imu;
    for (const vision::CameraObservations& cam : set->cameras)
      for (const vision::Feature& f : cam.features) {
        if (f.depth_m <= 0.0) continue;
        const Eigen::Isometry3d T_world_cam = T_world_imu * sim_.rig().cameras[cam.camera_index].T_imu_cam;
        const sim::RayHit hit = sim_.caster().cast(T_world_cam.translation(), T_world_cam.linear() * f.bearing, 0.05, 200.0);
        if (hit.hit) relative_errors.push_back(std::abs(f.depth_m - hit.range) / hit.range);
      }
  }
  std::vector<double> relative_errors;

 private:
  const sim::Simulation& sim_;
  common::Timestamp last_stamp_ = -1;
};

TEST(VisualFrontendRun, StatsTrajectoryAndDepthAgainstTheWorld) {
  const runner::RunConfig cfg = shipped_config({"vio.enabled=false"});
  auto sim = std::make_shared<const sim::Simulation>(sim::load_scenario("ci_quad"), cfg.rig);
  auto source = sim::make_sim_source(sim);  // all cameras
  DepthOracle oracle(*sim);
  const runner::RunResult with = runner::run_estimator(*source, cfg.estimator, source->rig().cameras, &oracle);
  const LioScenarioRun without = run_lio_scenario("ci_quad");

  ASSERT_EQ(with.trajectory.size(), without.run.trajectory.size());
  for (std::size_t i = 0; i < with.trajectory.size(); ++i)
    ASSERT_TRUE(with.trajectory[i].T_world_imu.isApprox(without.run.trajectory[i].T_world_imu, 0.0)) << i;

  ASSERT_EQ(with.stages.count("frontend"), 1u);
  EXPECT_EQ(with.stages.at("frontend").count, 3 * 201);
  ASSERT_EQ(with.cameras.size(), 3u);
  for (const auto& c : with.cameras) {
    EXPECT_EQ(c.images, 201) << c.camera_id;
    EXPECT_EQ(c.ok_frames, 201) << c.camera_id;  // no faults in ci_quad
    EXPECT_GT(c.mean_tracked_features(), 120.0) << c.camera_id;
    EXPECT_GT(c.depth_fraction(), 0.3) << c.camera_id;
  }
  ASSERT_TRUE(with.final_snapshot);
  for (const auto& h : with.final_snapshot->cameras) {
    EXPECT_EQ(h.health, odometry::Health::kOk) << h.camera_id;
    EXPECT_EQ(h.status, "ok") << h.camera_id;
    EXPECT_EQ(h.reason, "") << h.camera_id;
  }

  ASSERT_GT(oracle.relative_errors.size(), 1000u);
  std::vector<double>& e = oracle.relative_errors;
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  const double median = e[e.size() / 2];
  std::nth_element(e.begin(), e.begin() + e.size() * 9 / 10, e.end());
  const double p90 = e[e.size() * 9 / 10];
  std::printf("depth vs ray-cast truth: %zu features, median %.2f %%, p90 %.2f %%\n", e.size(), 100 * median, 100 * p90);
  RecordProperty("depth_median_relative_error", std::to_string(median));
  EXPECT_LT(median, 0.03);
  EXPECT_LT(p90, 0.15);
}

}  // namespace
}  // namespace emvlio::testing
