// The VIO alone on real data (issue #21): EuRoC V1_01's first 4.75 s in the ASL layout
// (../shared/data/real/euroc_v1_01_micro; skipped with a message where absent), read and run
// as `emvlio run --input mav0` does, with the rig made from its sensor.yaml files. The MAV
// rests on the ground while its rotors spin up (ground truth moves < 1 mm over the images):
// the VIO must start from the resting IMU, keep both cameras ok with long tracks, and not
// drift at rest.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <map>

#include "estimator/common/lie.hpp"
#include "estimator/io/asl_reader.hpp"
#include "estimator/io/trajectory_io.hpp"
#include "lio_scenario.hpp"
#include "runner/run_input.hpp"

namespace emvlio::testing {
namespace {

const std::string kEuroc = std::string(EMVLIO_SHARED_DATA_DIR) + "/euroc_v1_01_micro";

// Per camera, the fewest features tracked for 10 frames or more over the frame sets from the
// 10th on, and the camera's last verdict.
class TrackWatcher : public runner::RunObserver {
 public:
  void on_scans(const std::vector<odometry::ScanReport>&, const odometry::Odometry& odo,
                const runner::RunProgress&) override {
    const vision::FrameSetResult* set = odo.last_frame_set();
    if (!set || set->stamp == last_stamp_) return;
    last_stamp_ = set->stamp;
    ++sets_;
    for (const auto& cam : set->cameras) {
      int long_tracks = 0;
      for (const auto& f : cam.features) {
        long_tracks += f.track_length >= 10;
        auto& longest = longest_[cam.camera_id][f.id];
        longest = std::max(longest, f.track_length);
      }
      if (sets_ >= 10) fewest_[cam.camera_id] = fewest_.count(cam.camera_id) ? std::min(fewest_[cam.camera_id], long_tracks) : long_tracks;
      last_status_[cam.camera_id] = std::string(vision::status_name(cam.health.status));
    }
  }
  // Per camera: the number of tracks whose length (frames) falls in [1,5), [5,10), [10,20),
  // [20,50), [50,inf).
  std::map<std::string, std::array<int, 5>> histogram() const {
    std::map<std::string, std::array<int, 5>> out;
    for (const auto& [cam, tracks] : longest_) {
      auto& h = out[cam];
      h.fill(0);
      for (const auto& [id, n] : tracks) ++h[n < 5 ? 0 : n < 10 ? 1 : n < 20 ? 2 : n < 50 ? 3 : 4];
    }
    return out;
  }
  std::map<std::string, std::map<vision::FeatureId, int>> longest_;
  std::map<std::string, int> fewest_;
  std::map<std::string, std::string> last_status_;
  int sets_ = 0;
  common::Timestamp last_stamp_ = -1;
};

TEST(AslRun, TheVioAloneStartsAtRestKeepsBothCamerasAndDoesNotDrift) {
  if (!std::filesystem::exists(kEuroc + "/mav0/imu0/data.csv"))
    GTEST_SKIP() << "no real data at " << kEuroc << " (../shared absent)";
  runner::InputSpec spec;
  spec.kind = runner::recorded_input_kind(kEuroc);
  ASSERT_EQ(spec.kind, runner::InputKind::kAsl);
  spec.input = kEuroc;
  const std::string config = std::string(EMVLIO_SOURCE_DIR) + "/config";
  const runner::RunConfig cfg = runner::load_input_run_config(spec, config + "/estimator.yaml", "", config, {});
  ASSERT_FALSE(cfg.rig.lidar.present);
  runner::OpenedInput in = runner::open_input(spec, cfg);
  TrackWatcher watcher;
  const runner::RunResult r = runner::run_estimator(*in.source, cfg.estimator, in.source->rig().cameras, &watcher);
  const auto& c = r.counters;
  ASSERT_GE(r.trajectory.size(), 80u);  // 95 frame sets; the VIO's poses are the trajectory
  double worst = 0.0;
  const Eigen::Vector3d start = r.trajectory.front().T_world_imu.translation();
  for (const auto& p : r.trajectory) worst = std::max(worst, (p.T_world_imu.translation() - start).norm());
  std::printf("EuRoC V1_01 micro: %zu VIO poses, static starts %lld, resets %lld, stationary frame sets %lld, "
              "largest distance from the start %.4f m; tracks >= 10 frames: cam0 %d, cam1 %d (fewest after the "
              "10th set)\n",
              r.trajectory.size(), static_cast<long long>(c.vio_static_initializations),
              static_cast<long long>(c.vio_resets), static_cast<long long>(c.vio_stationary_frame_sets), worst,
              watcher.fewest_["cam0"], watcher.fewest_["cam1"]);
  for (const auto& [cam, h] : watcher.histogram())
    std::printf("  %s track lengths: 1-4 %d, 5-9 %d, 10-19 %d, 20-49 %d, 50+ %d frames\n", cam.c_str(), h[0], h[1], h[2],
                h[3], h[4]);
  std::printf("  first VIO pose %.3f s after the first image\n",
              common::to_seconds(r.trajectory.front().stamp - in.span.first));
  EXPECT_EQ(c.vio_static_initializations, 1);
  EXPECT_EQ(c.vio_initializations, 1);
  EXPECT_EQ(c.vio_resets, 0);
  EXPECT_EQ(r.final_health, odometry::Health::kOk);
  EXPECT_EQ(r.final_snapshot->health, odometry::Health::kOk);
  EXPECT_EQ(r.final_snapshot->vio.state, "tracking");
  EXPECT_LT(worst, 0.01);  // ground truth moves < 1 mm over the span
  for (const char* cam : {"cam0", "cam1"}) {
    EXPECT_GE(watcher.fewest_[cam], 50) << cam;
    EXPECT_EQ(watcher.last_status_[cam], "ok") << cam;
  }
  // The evaluation's reference is the dataset's ground truth, in the body (= IMU) frame.
  ASSERT_GT(in.ground_truth.size(), 2000u);
  const eval::EvaluationResult e = eval::evaluate(in.ground_truth, r.trajectory);
  EXPECT_GT(e.ape.n, 60u);
  EXPECT_LT(e.ape.rmse, 0.01);
}

}  // namespace
}  // namespace emvlio::testing
