// Issue #20 without a socket: the aligned trajectory against evo's definitions (eval::evaluate
// as the oracle), the camera frame codec against hostile bytes, and the compare table's CSV.
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "estimator/eval/evaluation.hpp"
#include "render/jpeg.hpp"
#include "server/camera_frame.hpp"
#include "server/camera_panel.hpp"
#include "server/job_compare.hpp"
#include "server/trajectory_view.hpp"
#include "tests/server/test_support.hpp"

namespace emvlio::server {
namespace {

// A wobbly walk and its ground truth: the walk moved by a rigid transform, plus noise.
std::pair<common::Trajectory, common::Trajectory> walk_and_truth(double noise_m) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, noise_m);
  common::Trajectory est, gt;
  const Eigen::Isometry3d T = testing::FakeRunner::fake_gt_transform();
  for (int k = 0; k < 300; ++k) {
    common::StampedPose p;
    p.stamp = 1'000'000'000LL + k * 100'000'000LL;
    p.T_world_imu.translation() = Eigen::Vector3d(0.1 * k, 3.0 * std::sin(0.05 * k), 0.2 * std::cos(0.1 * k));
    est.push_back(p);
    common::StampedPose g = p;
    g.T_world_imu = T * p.T_world_imu;
    g.T_world_imu.translation() += Eigen::Vector3d(n(rng), n(rng), n(rng));
    gt.push_back(g);
  }
  return {est, gt};
}

TEST(TrajectoryView, LiveAlignmentEqualsTheEvaluationsApePerPose) {
  const auto [est, gt] = walk_and_truth(0.05);
  const auto view = nlohmann::json::parse(trajectory_view_json(4, est, gt, nullptr, 5000));
  const eval::EvaluationResult oracle = eval::evaluate(gt, est);
  EXPECT_EQ(view["aligned"], "se3");
  ASSERT_EQ(view["ape"].size(), oracle.ape_errors.size());
  for (std::size_t i = 0; i < oracle.ape_errors.size(); ++i)
    EXPECT_NEAR(view["ape"][i].get<double>(), oracle.ape_errors[i], 1e-4) << i;
  EXPECT_NEAR(view["ape_rmse"].get<double>(), oracle.ape.rmse, 1e-4);
  EXPECT_NEAR(view["ape_max"].get<double>(), oracle.ape.max, 1e-4);
  // The drawn estimate is the aligned one: it lies on the ground truth (within the noise).
  for (std::size_t i = 0; i < est.size(); i += 37) {
    EXPECT_NEAR(view["estimate"][i][0].get<double>(), oracle.estimate[i].T_world_imu.translation().x(), 1e-4);
    EXPECT_NEAR(view["estimate"][i][1].get<double>(), oracle.estimate[i].T_world_imu.translation().y(), 1e-4);
  }
  EXPECT_EQ(view["ape_over_time"].size(), est.size());
  EXPECT_NEAR(view["ape_over_time"].back()[0].get<double>(), 29.9, 1e-9);
}

TEST(TrajectoryView, ACompletedJobUsesTheEvaluationsOwnTransformAndStatistics) {
  const auto [est, gt] = walk_and_truth(0.0);
  EvaluationSummary summary;  // identity: the estimate stays where it is, far from the truth
  summary.ape_rmse = 0.123;
  summary.ape_max = 0.5;
  const auto view = nlohmann::json::parse(trajectory_view_json(1, est, gt, &summary, 5000));
  EXPECT_EQ(view["aligned"], "se3");
  EXPECT_NEAR(view["estimate"][10][0].get<double>(), est[10].T_world_imu.translation().x(), 1e-4);
  EXPECT_NEAR(view["ape"][10].get<double>(), (est[10].T_world_imu.translation() - gt[10].T_world_imu.translation()).norm(), 1e-4);
  EXPECT_DOUBLE_EQ(view["ape_rmse"].get<double>(), 0.123);
  // evaluation.json as the run writes it parses into that summary.
  const std::string text = eval::to_json(eval::evaluate(gt, est), false);
  const EvaluationSummary parsed = parse_evaluation_summary(text, "evaluation.json");
  EXPECT_TRUE(parsed.alignment.R.isApprox(testing::FakeRunner::fake_gt_transform().linear(), 1e-9));
  EXPECT_NEAR(parsed.ape_rmse, 0.0, 1e-9);
  EXPECT_THROW(parse_evaluation_summary("{\"alignment\": 3}", "evaluation.json"), std::runtime_error);
}

TEST(TrajectoryView, WithoutGroundTruthTheEstimateIsDrawnAsItIs) {
  const auto [est, gt] = walk_and_truth(0.0);
  const auto view = nlohmann::json::parse(trajectory_view_json(1, est, {}, nullptr, 100));
  EXPECT_EQ(view["aligned"], "none");
  EXPECT_LE(view["estimate"].size(), 100u);
  EXPECT_TRUE(view["ape"][0].is_null());
  EXPECT_TRUE(view["ape_rmse"].is_null());
  EXPECT_NEAR(view["estimate"].back()[0].get<double>(), est.back().T_world_imu.translation().x(), 1e-4);
}

TEST(CameraFrameCodec, RoundTripsAndRefusesHostileBytes) {
  const CameraFramePtr f = testing::FakeRunner::camera_image(3);
  const std::string bytes = encode_camera_frame(*f);
  const CameraFrame back = decode_camera_frame(bytes);
  EXPECT_EQ(back.camera_id, "cam0");
  EXPECT_EQ(back.stamp, f->stamp);
  EXPECT_EQ(back.grey, f->grey);
  ASSERT_EQ(back.features.size(), 3u);
  EXPECT_EQ(back.features[2].track_length, 40);
  EXPECT_TRUE(back.features[2].has_depth);
  EXPECT_DOUBLE_EQ(back.features[2].dx, -1.0);
  for (std::size_t cut : {0ul, 3ul, 10ul, bytes.size() - 1})
    EXPECT_THROW(decode_camera_frame(bytes.substr(0, cut)), std::runtime_error) << cut;
  EXPECT_THROW(decode_camera_frame(bytes + "x"), std::runtime_error);
  CameraFrame bad = *f;
  bad.camera_id = "../etc";
  EXPECT_THROW(decode_camera_frame(encode_camera_frame(bad)), std::runtime_error);
  bad = *f;
  bad.width = 100000;  // claims a size the bytes do not hold
  EXPECT_THROW(decode_camera_frame(encode_camera_frame(bad)), std::runtime_error);
}

TEST(CameraPanels, DrawsAtTheAskedWidthAndRedrawsOnlyWhenDueOrNewer) {
  const CameraFramePtr f = testing::FakeRunner::camera_image(0);
  const auto jpeg = draw_camera_panel(*f, 320);
  const render::Image img = render::decode_jpeg(std::vector<std::uint8_t>(jpeg.begin(), jpeg.end()));
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 200);  // the frame's 64 x 40 aspect
  EXPECT_EQ(img.channels, 3);
  CameraPanels panels;
  const CameraPanel first = panels.get("j00000001", *f, 1, 320, 60.0);
  // A newer frame within max_age: the cached drawing (bounded render load) ...
  EXPECT_EQ(panels.get("j00000001", *testing::FakeRunner::camera_image(1), 2, 320, 60.0).jpeg, first.jpeg);
  // ... and once the job is done (max_age 0), the newest one.
  const CameraPanel newest = panels.get("j00000001", *testing::FakeRunner::camera_image(1), 2, 320, 0.0);
  EXPECT_EQ(newest.version, 2u);
  EXPECT_NE(*newest.jpeg, *first.jpeg);
}

TEST(CompareTable, CsvQuotesAndDefusesFormulas) {
  JobInfo info;
  info.id = "j00000007";
  info.spec.name = "=HYPERLINK(\"x\"), all";
  info.spec.input = "ci_quad";
  info.state = JobState::kCompleted;
  info.progress.real_time_factor = 3.25;
  info.progress.vio.resets = 2;
  EXPECT_DOUBLE_EQ(compare_row(info, "").real_time_factor, 3.25);
  EXPECT_DOUBLE_EQ(compare_row(info, "{\"real_time_factor\": 7.5}").real_time_factor, 7.5);  // the estimator's
  EXPECT_DOUBLE_EQ(compare_row(info, "not json").real_time_factor, 3.25);
  const std::string csv = compare_csv({compare_row(info, "")});
  EXPECT_EQ(csv.substr(0, csv.find("\r\n")),
            "job,name,input,rig,cameras,state,ate_rmse_m,rpe_rmse_m,real_time_factor,vio_resets,scans");
  EXPECT_NE(csv.find("j00000007,\"'=HYPERLINK(\"\"x\"\"), all\",ci_quad,(input's own),all,completed,,,3.25,2,0"),
            std::string::npos) << csv;
}

}  // namespace
}  // namespace emvlio::server
