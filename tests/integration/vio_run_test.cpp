// The multi-camera VIO coupled with the LIO on the short ci scenarios, all three cameras: the
// VIO starts from the LIO and never resets, it gives the initial guess of almost every scan,
// and the trajectory is not worse than LIO only (issue #14's "never worse than LIO only", with
// a 10 % margin), and the VIO's own poses are accurate. ci_faults blinds and drops cameras.
#include <gtest/gtest.h>

#include <cstdio>

#include "estimator/common/lie.hpp"

#include "lio_scenario.hpp"

namespace emvlio::testing {
namespace {

struct VioRun {
  runner::RunResult run;
  eval::EvaluationResult evaluation;
  eval::EvaluationResult vio_evaluation;  // of the VIO's own poses (vio_trajectory.tum)
};

VioRun run_with_cameras(const std::string& name, backend::VioInitSource init_from = backend::VioInitSource::kAuto,
                        std::vector<sim::FaultParams> extra_faults = {},
                        const Eigen::Isometry3d& extrinsic_error = Eigen::Isometry3d::Identity(),
                        bool lio_check = true, bool joint_sfm = false) {
  runner::RunConfig cfg = shipped_config();
  cfg.estimator.vio.init_from = init_from;
  cfg.estimator.vio.sfm.joint_cameras = joint_sfm;
  cfg.estimator.vio.lio_check.enabled = lio_check;
  sim::ScenarioParams scenario = sim::load_scenario(name);
  for (const auto& f : extra_faults) scenario.faults.push_back(f);
  auto sim = std::make_shared<const sim::Simulation>(scenario, cfg.rig);
  auto source = sim::make_sim_source(sim);  // all cameras
  std::vector<common::CameraParams> cameras = source->rig().cameras;  // as the estimator believes them
  for (auto& c : cameras) c.T_imu_cam = c.T_imu_cam * extrinsic_error;
  VioRun out;
  out.run = runner::run_estimator(*source, cfg.estimator, cameras);
  out.evaluation = eval::evaluate(sim->ground_truth(200.0), out.run.trajectory);
  out.vio_evaluation = eval::evaluate(sim->ground_truth(200.0), out.run.vio_trajectory);
  return out;
}

class VioCi : public ::testing::TestWithParam<const char*> {};

TEST_P(VioCi, StartsFromTheLioGuidesItAndIsNotWorse) {
  const VioRun with = run_with_cameras(GetParam());
  const LioScenarioRun without = run_lio_scenario(GetParam());
  const auto& c = with.run.counters;
  ASSERT_EQ(with.run.stages.count("vio"), 1u);
  const auto& vio = with.run.stages.at("vio");
  std::printf("%s: ATE %.4f m with 3 cameras, %.4f m LIO only; VIO %lld frame sets, median %.1f ms, p95 %.1f ms; "
              "guess %lld of %lld scans; initializations %lld, resets %lld\n",
              GetParam(), with.evaluation.ape.rmse, without.evaluation.ape.rmse, static_cast<long long>(vio.count),
              vio.median_ms, vio.p95_ms, static_cast<long long>(c.scans_vio_guess),
              static_cast<long long>(c.scans_processed), static_cast<long long>(c.vio_initializations),
              static_cast<long long>(c.vio_resets));
  EXPECT_EQ(c.vio_initializations, 1);
  EXPECT_EQ(c.vio_resets, 0);
  std::int64_t by_reason = 0;
  for (const auto& [reason, n] : with.run.vio_resets_by_reason) by_reason += n;
  EXPECT_EQ(by_reason, c.vio_resets);
  EXPECT_GE(vio.count, 2 * c.scans_processed - 10);  // cameras at 20 Hz, LiDAR at 10 Hz: every set solved
  EXPECT_GE(c.scans_vio_guess, c.scans_processed - 3);
  EXPECT_EQ(c.reinitializations, 0);
  EXPECT_NE(with.run.final_health, odometry::Health::kFailed);
  EXPECT_LE(with.evaluation.ape.rmse, 1.10 * without.evaluation.ape.rmse + 0.002);
  // The VIO's own poses: one per solved frame set, accurate on their own (ci_quad 4 mm,
  // ci_corridor 6.5 mm when written).
  std::printf("  VIO poses: %zu, ATE %.4f m\n", with.run.vio_trajectory.size(), with.vio_evaluation.ape.rmse);
  EXPECT_EQ(static_cast<std::int64_t>(with.run.vio_trajectory.size()), vio.count);
  EXPECT_LE(with.vio_evaluation.ape.rmse, 0.02);
  // What the status page shows.
  ASSERT_TRUE(with.run.final_snapshot);
  const odometry::VioStatus& status = with.run.final_snapshot->vio;
  EXPECT_EQ(status.state, "tracking");
  EXPECT_EQ(status.initializations, c.vio_initializations);
  EXPECT_EQ(status.resets, c.vio_resets);
  EXPECT_GT(status.features, 100);
  ASSERT_TRUE(without.run.final_snapshot);
  EXPECT_EQ(without.run.final_snapshot->vio.state, "off");
}

// LIO and VIO together: the same input gives the same bytes (the frontend's workers, the
// VIO and the LIO interleave only in input order).
TEST(VioCiDeterminism, SameInputGivesIdenticalTrajectories) {
  auto run = [] {
    const runner::RunConfig cfg = shipped_config();
    auto sim = std::make_shared<const sim::Simulation>(sim::load_scenario("ci_quad", {{"duration_s", "5"}}), cfg.rig);
    auto source = sim::make_sim_source(sim);
    return runner::run_estimator(*source, cfg.estimator, source->rig().cameras);
  };
  const runner::RunResult a = run(), b = run();
  ASSERT_GT(a.vio_trajectory.size(), 20u);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  ASSERT_EQ(a.vio_trajectory.size(), b.vio_trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i)
    ASSERT_TRUE(a.trajectory[i].T_world_imu.matrix() == b.trajectory[i].T_world_imu.matrix()) << i;
  for (std::size_t i = 0; i < a.vio_trajectory.size(); ++i)
    ASSERT_TRUE(a.vio_trajectory[i].T_world_imu.matrix() == b.vio_trajectory[i].T_world_imu.matrix()) << i;
}

// Deliver 3's other path: the VIO started by its own visual SfM and the visual-inertial
// alignment, not from the LIO. Forced while the LIO tracks (init_from: sfm), and by itself
// (auto) while the LIO has nothing to track: no LiDAR scans for the first 3 s.
void expect_sfm_started(const VioRun& r, double max_vio_ate_m) {
  const auto& c = r.run.counters;
  std::printf("  SfM start: initializations %lld (SfM %lld), resets %lld, guess %lld of %lld scans, "
              "first VIO pose %.2f s, ATE %.4f m, VIO's own %.4f m\n",
              static_cast<long long>(c.vio_initializations), static_cast<long long>(c.vio_sfm_initializations),
              static_cast<long long>(c.vio_resets), static_cast<long long>(c.scans_vio_guess),
              static_cast<long long>(c.scans_processed),
              r.run.vio_trajectory.empty() ? -1.0 : common::to_seconds(r.run.vio_trajectory.front().stamp),
              r.evaluation.ape.rmse, r.vio_evaluation.ape.rmse);
  EXPECT_EQ(c.vio_sfm_initializations, 1);
  EXPECT_EQ(c.vio_initializations, 1);
  EXPECT_EQ(c.vio_resets, 0);
  EXPECT_EQ(c.reinitializations, 0);
  EXPECT_LE(r.vio_evaluation.ape.rmse, max_vio_ate_m);
}

TEST(VioSfmInit, ForcedWhileTheLioTracksItGuidesTheLioAsWell) {
  const VioRun sfm = run_with_cameras("ci_quad", backend::VioInitSource::kSfm);
  const LioScenarioRun without = run_lio_scenario("ci_quad");
  expect_sfm_started(sfm, 0.01);
  EXPECT_GE(sfm.run.counters.scans_vio_guess, sfm.run.counters.scans_processed - 20);  // all after the first 2 s
  EXPECT_LE(sfm.evaluation.ape.rmse, 1.10 * without.evaluation.ape.rmse + 0.002);
  EXPECT_FALSE(sfm.run.counters.lio_started_from_vio);  // the LIO was first
}

// The option: the SfM's whole window solved at once with every camera (vio.sfm.joint_cameras).
TEST(VioSfmInit, TheJointStartSolvesTheSfmWindowWithEveryCamera) {
  const VioRun joint =
      run_with_cameras("ci_quad", backend::VioInitSource::kSfm, {}, Eigen::Isometry3d::Identity(), true, true);
  expect_sfm_started(joint, 0.01);
  // Its first pose is the window's newest frame set, solved: the VIO tracks from the start.
  EXPECT_EQ(joint.run.final_snapshot->vio.state, "tracking");
  EXPECT_GE(joint.run.counters.scans_vio_guess, joint.run.counters.scans_processed - 20);
}

TEST(VioSfmInit, WithoutLidarScansAtTheStartTheVioStartsByItself) {
  sim::FaultParams no_scans;
  no_scans.sensor = "lidar";
  no_scans.kind = sim::FaultKind::kDroppedScans;
  no_scans.end_s = 3.0;
  const VioRun r = run_with_cameras("ci_quad", backend::VioInitSource::kAuto, {no_scans});
  expect_sfm_started(r, 0.02);
  ASSERT_FALSE(r.run.vio_trajectory.empty());
  EXPECT_LT(common::to_seconds(r.run.vio_trajectory.front().stamp), 3.0);  // before the LIO had a scan
  const VioRun lio_only = run_with_cameras("ci_quad", backend::VioInitSource::kLio, {no_scans});
  std::printf("  init_from lio: ATE %.4f m, VIO's own %.4f m\n", lio_only.evaluation.ape.rmse,
              lio_only.vio_evaluation.ape.rmse);
  EXPECT_EQ(lio_only.run.counters.vio_sfm_initializations, 0);
  ASSERT_FALSE(lio_only.run.vio_trajectory.empty());
  EXPECT_GE(common::to_seconds(lio_only.run.vio_trajectory.front().stamp), 3.0);
  // The LIO's first scan comes in motion; the VIO that tracks since 1.4 s gives it attitude,
  // velocity and biases (0.0044 m when written, against 0.0205 m from the moving IMU window).
  EXPECT_TRUE(r.run.counters.lio_started_from_vio);
  EXPECT_FALSE(lio_only.run.counters.lio_started_from_vio);
  EXPECT_LE(r.evaluation.ape.rmse, 0.01);
  EXPECT_LT(r.evaluation.ape.rmse, lio_only.evaluation.ape.rmse);
}

// A VIO that is wrong within its own bounds (every camera's extrinsic believed 30 cm and 5°
// off: its own ATE 0.059 m against 0.0034 m, yet never a reset of its own) is caught where the
// LIO is well constrained: reset with "disagreement" (8 times when written). 1.5° and 8 cm
// (VIO ATE 0.012 m) stay within the check's 0.1 m per second and are not caught.
TEST(VioLioCheckRun, AWrongExtrinsicMakesTheVioDisagreeWithTheLioAndItIsReset) {
  const Eigen::Isometry3d error =
      common::make_isometry(common::so3_exp(Eigen::Vector3d(0.0, 5.0 * M_PI / 180, 0.0)), Eigen::Vector3d(0.3, 0.0, 0.0));
  const VioRun checked = run_with_cameras("ci_quad", backend::VioInitSource::kAuto, {}, error, true);
  const VioRun unchecked = run_with_cameras("ci_quad", backend::VioInitSource::kAuto, {}, error, false);
  const auto count = [](const VioRun& r, const std::string& reason) {
    const auto it = r.run.vio_resets_by_reason.find(reason);
    return it == r.run.vio_resets_by_reason.end() ? std::int64_t{0} : it->second;
  };
  std::printf("  wrong extrinsic: checked %lld resets (%lld disagreement), VIO ATE %.4f m, LIO %.4f m; "
              "unchecked %lld resets, VIO ATE %.4f m, LIO %.4f m\n",
              static_cast<long long>(checked.run.counters.vio_resets), static_cast<long long>(count(checked, "disagreement")),
              checked.vio_evaluation.ape.rmse, checked.evaluation.ape.rmse,
              static_cast<long long>(unchecked.run.counters.vio_resets), unchecked.vio_evaluation.ape.rmse,
              unchecked.evaluation.ape.rmse);
  EXPECT_GT(unchecked.vio_evaluation.ape.rmse, 0.03);  // wrong, and without the check:
  EXPECT_EQ(unchecked.run.counters.vio_resets, 0);     // never reset, reported tracking
  EXPECT_EQ(unchecked.run.final_snapshot->vio.state, "tracking");
  EXPECT_GE(count(checked, "disagreement"), 3);
  EXPECT_NE(checked.run.final_snapshot->vio.last_failure.find("disagreement"), std::string::npos);
  EXPECT_LE(checked.evaluation.ape.rmse, 0.01);
}

// Deliver 4's "the LIO falls back to IMU propagation meanwhile": every camera black for 2 s
// of ci_quad. The VIO resets ("features"), the scans in the blackout start from the IMU
// prediction, the LIO holds, and after the blackout the VIO starts again from the LIO and
// guides it once more.
TEST(VioBlackout, TheLioFallsBackToTheImuWhileTheVioResetsAndIsGuidedAgainAfter) {
  struct Rows : runner::ScanSink {
    std::vector<runner::ScanRow> rows;
    void add(const runner::ScanRow& r) override { rows.push_back(r); }
  } sink;
  const runner::RunConfig cfg = shipped_config();
  sim::ScenarioParams scenario = sim::load_scenario("ci_quad");
  for (const char* camera : {"front", "left", "right"}) {
    sim::FaultParams f;
    f.sensor = camera;
    f.kind = sim::FaultKind::kBlack;
    f.start_s = 4.0;
    f.end_s = 6.0;
    scenario.faults.push_back(f);
  }
  auto sim = std::make_shared<const sim::Simulation>(scenario, cfg.rig);
  auto source = sim::make_sim_source(sim);
  const runner::RunResult run = runner::run_estimator(*source, cfg.estimator, source->rig().cameras, nullptr, {}, &sink);
  const double ate = eval::evaluate(sim->ground_truth(200.0), run.trajectory).ape.rmse;
  const LioScenarioRun without = run_lio_scenario("ci_quad");
  int guided_in = 0, scans_in = 0, guided_after = 0, scans_after = 0;
  for (const auto& r : sink.rows) {
    const double t = common::to_seconds(r.stamp) - common::to_seconds(sink.rows.front().stamp);
    if (t > 5.0 && t < 6.0) scans_in += 1, guided_in += r.guess_from_provider;
    if (t > 8.0) scans_after += 1, guided_after += r.guess_from_provider;
  }
  std::printf("  blackout: VIO resets %lld (features %lld), initializations %lld; guided %d of %d scans in it, "
              "%d of %d after 8 s; ATE %.4f m (LIO only %.4f)\n",
              static_cast<long long>(run.counters.vio_resets),
              static_cast<long long>(run.vio_resets_by_reason.count("features") ? run.vio_resets_by_reason.at("features") : 0),
              static_cast<long long>(run.counters.vio_initializations), guided_in, scans_in, guided_after, scans_after, ate,
              without.evaluation.ape.rmse);
  EXPECT_GE(run.counters.vio_resets, 1);
  EXPECT_GE(run.counters.vio_initializations, 2);
  EXPECT_GT(scans_in, 5);
  EXPECT_EQ(guided_in, 0);  // the IMU prediction while the VIO cannot see
  EXPECT_GE(guided_after, scans_after - 1);
  EXPECT_EQ(run.counters.reinitializations, 0);
  EXPECT_LE(ate, 1.10 * without.evaluation.ape.rmse + 0.002);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, VioCi, ::testing::Values("ci_quad", "ci_corridor", "ci_fast_turns", "ci_faults"));

}  // namespace
}  // namespace emvlio::testing
