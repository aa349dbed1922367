// The frontend on real data: EuRoC V1 frames 0 -> 1 (left and right) and the PJLab LiDAR-camera
// pair. Skips with a message when ../shared/data/real is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/video/tracking.hpp>

#include "estimator/io/point_cloud_io.hpp"
#include "estimator/vision/depth_association.hpp"
#include "estimator/vision/feature_tracker.hpp"
#include "test_cameras.hpp"

namespace emvlio::vision {
namespace {

const std::string kData = EMVLIO_SHARED_DATA_DIR;

common::CameraImage read_grey(const std::string& path, const std::string& id, common::Timestamp t) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("cannot read " + path);
  common::CameraImage img;
  img.camera_id = id;
  img.stamp = t;
  img.width = m.cols;
  img.height = m.rows;
  img.pixels.assign(m.data, m.data + m.total());
  return img;
}

cv::Mat as_mat(const common::CameraImage& img) {
  return cv::Mat(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.pixels.data()));
}

// Frame 0 -> 1 of one EuRoC camera: the survivors, checked again by OpenCV's own KLT from the
// raw images (its own pyramids): back from frame 1 they land within the check's 0.5 px.
void track_euroc(const common::CameraParams& cam, const std::string& side) {
  const common::CameraImage f0 = read_grey(kData + "/stereo_frames/" + side + "_frame0000.jpg", cam.id, 0);
  const common::CameraImage f1 = read_grey(kData + "/stereo_frames/" + side + "_frame0001.jpg", cam.id, 50'000'000);
  FeatureTracker tracker(cam, 0, FeatureTrackerParams{});
  const TrackResult r0 = tracker.track(f0);
  const TrackResult r1 = tracker.track(f1);
  std::printf("EuRoC %s: %d corners in frame 0, %d tracked into frame 1 (KLT lost %d, fb %d, ransac %d)\n",
              side.c_str(), r0.detected, r1.tracked, r1.lost_klt, r1.lost_forward_backward, r1.lost_ransac);
  ::testing::Test::RecordProperty(side + "_detected", r0.detected);
  ::testing::Test::RecordProperty(side + "_tracked", r1.tracked);
  EXPECT_GE(r0.detected, 120) << side;
  EXPECT_GE(r1.tracked, 100) << side;
  std::vector<cv::Point2f> start, back;
  std::vector<Eigen::Vector2d> origin;
  for (int i = 0; i < r1.tracked; ++i) {
    const Feature& f = r1.features[static_cast<std::size_t>(i)];
    ASSERT_EQ(f.track_length, 2);
    const auto it = std::find_if(r0.features.begin(), r0.features.end(), [&](const Feature& g) { return g.id == f.id; });
    ASSERT_NE(it, r0.features.end());
    start.emplace_back(static_cast<float>(f.pixel.x()), static_cast<float>(f.pixel.y()));
    origin.push_back(it->pixel);
  }
  std::vector<unsigned char> ok;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(as_mat(f1), as_mat(f0), start, back, ok, err, cv::Size(21, 21), 3);
  int returned = 0;
  for (std::size_t i = 0; i < start.size(); ++i)
    returned += ok[i] && std::hypot(back[i].x - origin[i].x(), back[i].y - origin[i].y()) <= 0.5;
  EXPECT_GE(returned, 0.95 * static_cast<double>(start.size())) << side;
}

TEST(RealFrames, EurocTracksSurviveTheForwardBackwardCheckLeftAndRight) {
  if (!std::ifstream(kData + "/stereo_frames/left_frame0000.jpg"))
    GTEST_SKIP() << "no real data at " << kData << "/stereo_frames";
  track_euroc(testing::euroc_left(), "left");
  track_euroc(testing::euroc_right(), "right");
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return nlohmann::json::parse(in);
}

// The PJLab camera: K and radtan from the JSON, the size from the PNG (its README: the JSON's
// 1080 rows are wrong, the image has 1200).
common::CameraParams pjlab_camera(int width, int height) {
  const auto j = read_json(kData + "/lidar_camera/center_camera-intrinsic.json");
  const auto& p = j["center_camera-intrinsic"]["param"];
  const auto& K = p["cam_K"]["data"];
  const auto& d = p["cam_dist"]["data"][0];
  common::CameraParams c;
  c.id = "center_camera";
  c.intrinsics << K[0][0].get<double>(), K[1][1].get<double>(), K[0][2].get<double>(), K[1][2].get<double>();
  c.distortion << d[0].get<double>(), d[1].get<double>(), d[2].get<double>(), d[3].get<double>();
  c.width = width;
  c.height = height;
  return c;
}

Eigen::Isometry3d pjlab_T_cam_lidar() {
  const auto j = read_json(kData + "/lidar_camera/top_center_lidar-to-center_camera-extrinsic.json");
  const auto& m = j["top_center_lidar-to-center_camera-extrinsic"]["param"]["sensor_calib"]["data"];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = m[r][c].get<double>();
  return T;
}

// The oracle: the nearest range among the LiDAR points that project within `radius` px of the
// pixel (direct projection, no association), or 0.
double projected_range(const std::vector<Eigen::Vector3d>& p_cam, const CameraModel& cam,
                       const Eigen::Vector2d& pixel, double radius) {
  double best = 0.0;
  for (const Eigen::Vector3d& q : p_cam) {
    const ProjectResult pr = cam.project(q);
    if (pr.valid && (pr.pixel - pixel).norm() <= radius && (best == 0.0 || q.norm() < best)) best = q.norm();
  }
  return best;
}

TEST(RealFrames, LidarDepthAgreesWithDirectProjection) {
  const std::string png = kData + "/lidar_camera/0.png";
  if (!std::ifstream(png)) GTEST_SKIP() << "no real data at " << kData << "/lidar_camera";
  const common::CameraImage image = read_grey(png, "center_camera", 0);
  ASSERT_EQ(image.height, 1200);  // the README's warning, checked
  const common::CameraParams cam_params = pjlab_camera(image.width, image.height);
  const CameraModel cam(cam_params);
  const Eigen::Isometry3d T_cam_lidar = pjlab_T_cam_lidar();
  const io::PointCloudData cloud = io::read_point_cloud(kData + "/lidar_camera/0.pcd");
  std::vector<Eigen::Vector3f> lidar;
  std::vector<Eigen::Vector3d> p_cam;
  for (const auto& p : cloud.points) {
    lidar.emplace_back(p.x, p.y, p.z);
    const Eigen::Vector3d q = T_cam_lidar * Eigen::Vector3d(p.x, p.y, p.z);
    if (q.z() > 0.5) p_cam.push_back(q);
  }
  DepthAssociationParams dp;
  dp.max_window_points = 1000000;
  dp.window_scans = 1;
  LidarPointWindow window(dp);
  window.add(lidar);  // world = the LiDAR frame
  FeatureTrackerParams tp;
  tp.max_features = 400;
  tp.min_distance_px = 30.0;
  FeatureTracker tracker(cam_params, 0, tp);
  std::vector<Feature> features = tracker.track(image).features;
  const std::size_t with_depth = associate_depth(window, cam, T_cam_lidar.inverse(), dp, features);
  std::vector<double> rel;
  for (const Feature& f : features) {
    if (f.depth_m <= 0.0) continue;
    const double oracle = projected_range(p_cam, cam, f.pixel, 3.0);
    if (oracle > 0.0) rel.push_back(std::abs(f.depth_m - oracle) / oracle);
  }
  ASSERT_GE(rel.size(), 20u) << with_depth << " of " << features.size() << " features with depth";
  std::nth_element(rel.begin(), rel.begin() + rel.size() / 2, rel.end());
  const double median = rel[rel.size() / 2];
  std::printf("PJLab pair: %zu features, %zu with depth, %zu with an oracle, median relative error %.2f %%\n",
              features.size(), with_depth, rel.size(), 100.0 * median);
  RecordProperty("median_relative_error", testing::sci(median));
  EXPECT_LT(median, 0.05);
}

}  // namespace
}  // namespace emvlio::vision
