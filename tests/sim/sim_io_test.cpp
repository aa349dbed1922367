// The simulator's output written by the io writers (folder and ROS1 bag) reads back through
// the io readers unchanged: every IMU sample, LiDAR point and image, and the ground truth.
#include <gtest/gtest.h>

#include <filesystem>

#include "estimator/io/sequence_open.hpp"
#include "estimator/io/sequence_writer.hpp"
#include "estimator/io/trajectory_io.hpp"
#include "sim/simulation.hpp"
#include "sim_test_util.hpp"

namespace emvlio::sim {
namespace {

struct Streams {
  std::vector<common::ImuSample> imu;
  std::vector<common::LidarScan> scans;
  std::vector<common::CameraImage> images;
};

Streams read_all(io::SequenceSource& src, io::SequenceWriter* tee = nullptr) {
  Streams s;
  while (auto m = src.next()) {
    if (tee) tee->write(*m);
    if (auto* a = std::get_if<common::ImuSample>(&*m)) s.imu.push_back(*a);
    if (auto* b = std::get_if<common::LidarScan>(&*m)) s.scans.push_back(*b);
    if (auto* c = std::get_if<common::CameraImage>(&*m)) s.images.push_back(*c);
  }
  return s;
}

void expect_same(const Streams& want, const Streams& got, const std::string& what) {
  ASSERT_EQ(want.imu.size(), got.imu.size()) << what;
  for (std::size_t i = 0; i < want.imu.size(); ++i) {
    EXPECT_EQ(want.imu[i].stamp, got.imu[i].stamp);
    EXPECT_EQ(want.imu[i].acc, got.imu[i].acc) << what << " imu " << i;
    EXPECT_EQ(want.imu[i].gyro, got.imu[i].gyro) << what << " imu " << i;
  }
  ASSERT_EQ(want.scans.size(), got.scans.size()) << what;
  for (std::size_t i = 0; i < want.scans.size(); ++i) {
    const auto &a = want.scans[i], &b = got.scans[i];
    EXPECT_EQ(a.stamp, b.stamp);
    ASSERT_EQ(a.points.size(), b.points.size()) << what << " scan " << i;
    for (std::size_t j = 0; j < a.points.size(); ++j) {
      const auto &p = a.points[j], &q = b.points[j];
      ASSERT_TRUE(p.x == q.x && p.y == q.y && p.z == q.z && p.intensity == q.intensity &&
                  p.time_offset_ns == q.time_offset_ns && p.ring == q.ring)
          << what << " scan " << i << " point " << j;
    }
  }
  ASSERT_EQ(want.images.size(), got.images.size()) << what;
  for (std::size_t i = 0; i < want.images.size(); ++i) {
    EXPECT_EQ(want.images[i].camera_id, got.images[i].camera_id);
    EXPECT_EQ(want.images[i].stamp, got.images[i].stamp);
    EXPECT_TRUE(want.images[i].pixels == got.images[i].pixels) << what << " image " << i;
  }
}

TEST(SimOutput, FolderAndBagReadBackIdentical) {
  ScenarioParams s = load_scenario("ci_quad");
  s.duration_s = 1.0;
  const auto sim = std::make_shared<const Simulation>(s, testing::default_rig());
  SimOptions o;
  o.cameras = "front";
  const std::string dir = std::string(EMVLIO_TEST_OUTPUT_DIR) + "/sim_io";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string folder = dir + "/folder", bag = dir + "/ci_quad.bag";
  auto src = make_sim_source(sim, o);
  Streams want;
  {
    auto fw = io::create_folder_writer(folder, src->rig());
    auto bw = io::create_bag_writer(bag, src->rig());
    while (auto m = src->next()) {
      fw->write(*m);
      bw->write(*m);
      if (auto* a = std::get_if<common::ImuSample>(&*m)) want.imu.push_back(*a);
      if (auto* b = std::get_if<common::LidarScan>(&*m)) want.scans.push_back(*b);
      if (auto* c = std::get_if<common::CameraImage>(&*m)) want.images.push_back(*c);
    }
    const auto gt = sim->ground_truth(200.0);
    fw->write_groundtruth(gt);
    bw->write_groundtruth(gt);
    fw->close();
    bw->close();
  }
  EXPECT_EQ(want.images.size(), 21u);
  for (const std::string& path : {folder, bag}) {
    auto back = io::open_sequence(path, src->rig());
    expect_same(want, read_all(*back), path);
    const auto gt = io::read_tum(io::groundtruth_path(path));
    const auto truth = sim->ground_truth(200.0);
    ASSERT_EQ(gt.size(), truth.size());
    for (std::size_t i = 0; i < gt.size(); i += 37) {
      EXPECT_EQ(gt[i].stamp, truth[i].stamp);
      EXPECT_LT((gt[i].T_world_imu.translation() - truth[i].T_world_imu.translation()).norm(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace emvlio::sim
