// Must show: write a sequence as a folder and as a bag, read both back, identical messages.
#include <filesystem>

#include <gtest/gtest.h>

#include "estimator/io/config.hpp"
#include "estimator/io/pointcloud2_codec.hpp"
#include "estimator/io/ros_bag.hpp"
#include "estimator/io/sequence_open.hpp"
#include "sequence_fixtures.hpp"

namespace emvlio::io {
namespace {

using namespace testing;

TEST(SequenceRoundTrip, FolderAndBagReadBackIdentical) {
  const auto rig = small_rig();
  const auto want = make_sequence(rig, 1.0);
  const std::string folder = scratch_dir("rt_folder");
  const std::string bag = scratch_dir("rt") + ".bag";
  {
    auto fw = create_sequence_writer(folder, rig);
    write_all(*fw, want);
    auto bw = create_sequence_writer(bag, rig);
    write_all(*bw, want);
  }
  ASSERT_TRUE(std::filesystem::is_directory(folder));
  ASSERT_TRUE(std::filesystem::is_regular_file(bag));

  auto from_folder = open_sequence(folder, rig);
  const auto got_folder = read_all(*from_folder);
  expect_same_sequence(want, got_folder, "folder");
  auto from_bag = open_sequence(bag, rig);
  const auto got_bag = read_all(*from_bag);
  expect_same_sequence(want, got_bag, "bag");

  for (const auto* s : {from_folder.get(), from_bag.get()}) {
    const auto st = s->stats();
    EXPECT_EQ(st.imu_samples, 200);
    EXPECT_EQ(st.lidar_scans, 10);
    EXPECT_EQ(st.camera_images, 40);
    EXPECT_TRUE(st.dropped.empty());
  }
  // The folder's span comes from its stamps; the bag's from record times (a scan is recorded
  // when its sweep ends).
  const auto fs = from_folder->time_span();
  EXPECT_EQ(fs.first, stamp_of(want.front()));
  EXPECT_EQ(fs.second, stamp_of(want.back()));
  EXPECT_EQ(from_bag->time_span().first, stamp_of(want.front()));
}

TEST(SequenceRoundTrip, FolderRecordsRigAndGroundTruth) {
  const auto rig = small_rig();
  const std::string folder = scratch_dir("rt_gt");
  Trajectory gt;
  for (int i = 0; i < 3; ++i) {
    common::StampedPose p;
    p.stamp = 1'000'000'000LL * i + 1;
    p.T_world_imu = Eigen::Isometry3d::Identity();
    p.T_world_imu.translation() = Eigen::Vector3d(i, 2.0 * i, 0.5);
    gt.push_back(p);
  }
  {
    auto w = create_folder_writer(folder, rig);
    w->write_groundtruth(gt);
    w->close();
  }
  const auto recorded = recorded_rig(folder);
  ASSERT_TRUE(recorded.has_value());
  EXPECT_EQ(params_to_yaml(*recorded), params_to_yaml(rig));
  const std::string gt_path = groundtruth_path(folder);
  ASSERT_FALSE(gt_path.empty());
  const auto back = read_tum(gt_path);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].stamp, gt[2].stamp);
  EXPECT_EQ(back[2].T_world_imu.translation(), gt[2].T_world_imu.translation());
  EXPECT_EQ(groundtruth_path(scratch_dir("none")), "");
}

TEST(SequenceRoundTrip, BagGroundTruthSitsNextToTheBag) {
  const auto rig = small_rig();
  const std::string bag = scratch_dir("gt_bag") + ".bag";
  {
    auto w = create_bag_writer(bag, rig);
    common::StampedPose p;
    p.stamp = 5;
    p.T_world_imu = Eigen::Isometry3d::Identity();
    w->write_groundtruth({p});
    w->close();
  }
  EXPECT_EQ(groundtruth_path(bag), bag.substr(0, bag.size() - 4) + ".groundtruth.tum");
  EXPECT_FALSE(recorded_rig(bag).has_value());
}

// Must show: bags made by our writer in the Newer College layout, on the Newer College rig.
TEST(SequenceRoundTrip, NewerCollegeLayoutBag) {
  const auto rig =
      load_params_file<common::RigParams>(std::string(EMVLIO_SOURCE_DIR) + "/config/rigs/ncd_multi.yaml");
  ASSERT_EQ(rig.cameras.size(), 3u);
  std::mt19937 rng(3);
  std::vector<Measurement> want;
  const common::Timestamp t0 = 1'625'133'095'000'000'000;
  for (int k = 0; k < 40; ++k) {
    common::ImuSample s;
    s.stamp = t0 + k * 5'000'000;
    s.acc = Eigen::Vector3d(0.1 * k, -0.2, -9.8);
    s.gyro = Eigen::Vector3d(0.01, 0.02 * k, 0.03);
    want.emplace_back(s);
  }
  for (int k = 0; k < 2; ++k) {
    auto scan = make_scan(t0 + k * 100'000'000, 128 * 32, rng);
    for (std::size_t i = 0; i < scan.points.size(); ++i)
      scan.points[i].ring = static_cast<std::uint16_t>(i % 128);
    want.emplace_back(std::move(scan));
    for (const auto& cam : rig.cameras) want.emplace_back(make_image(cam, t0 + k * 100'000'000 + 7, rng));
  }
  const std::string bag = scratch_dir("ncd") + ".bag";
  {
    auto w = create_bag_writer(bag, rig);
    write_all(*w, want);
  }
  // The raw messages: Ouster fields by name, offset and datatype, 48-byte points, topics
  // from the rig, JPEG-or-PNG CompressedImage on the Alphasense topics.
  ros::BagReader raw(bag);
  std::vector<std::string> topics;
  for (const auto& t : raw.topics()) topics.push_back(t.topic);
  std::sort(topics.begin(), topics.end());
  EXPECT_EQ(topics, (std::vector<std::string>{"/alphasense_driver_ros/cam0/compressed",
                                              "/alphasense_driver_ros/cam3/compressed",
                                              "/alphasense_driver_ros/cam4/compressed",
                                              "/alphasense_driver_ros/imu",
                                              "/os_cloud_node/points"}));
  raw.select({"/os_cloud_node/points"});
  std::string topic;
  ros::Message msg;
  common::Timestamp rt = 0;
  ASSERT_TRUE(raw.next(topic, msg, rt));
  const auto& pc = std::get<ros::PointCloud2>(msg);
  EXPECT_EQ(pc.point_step, 48u);
  EXPECT_EQ(pc.width, 128u * 32u);
  struct F { const char* name; std::uint32_t offset; std::uint8_t type; };
  const F expected[] = {{"x", 0, ros::kFloat32},         {"y", 4, ros::kFloat32},
                        {"z", 8, ros::kFloat32},         {"intensity", 16, ros::kFloat32},
                        {"t", 20, ros::kUint32},         {"reflectivity", 24, ros::kUint16},
                        {"ring", 26, ros::kUint8},       {"ambient", 28, ros::kUint16},
                        {"range", 32, ros::kUint32}};
  ASSERT_EQ(pc.fields.size(), std::size(expected));
  for (std::size_t i = 0; i < pc.fields.size(); ++i) {
    EXPECT_EQ(pc.fields[i].name, expected[i].name);
    EXPECT_EQ(pc.fields[i].offset, expected[i].offset) << expected[i].name;
    EXPECT_EQ(pc.fields[i].datatype, expected[i].type) << expected[i].name;
  }
  // Read back through the rig: identical messages, in (stamp, stream) order.
  std::stable_sort(want.begin(), want.end(), [&](const Measurement& a, const Measurement& b) {
    return std::make_pair(stamp_of(a), stream_rank(a, rig)) <
           std::make_pair(stamp_of(b), stream_rank(b, rig));
  });
  auto source = open_bag(bag, rig);
  expect_same_sequence(want, read_all(*source), "ncd bag");
}

}  // namespace
}  // namespace emvlio::io
