// The ASL reader (issue #21): the real EuRoC V1_01 micro sequence in ../shared/data/real (skipped
// with a message where absent), its rig checked against OpenCV reading the same sensor.yaml
// files (cv::FileStorage, cv::projectPoints), and the failure paths on broken copies.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/persistence.hpp>

#include "estimator/io/asl_reader.hpp"
#include "estimator/io/trajectory_io.hpp"
#include "estimator/vision/camera_model.hpp"

namespace emvlio::io {
namespace {

namespace fs = std::filesystem;

const std::string kEuroc = std::string(EMVLIO_SHARED_DATA_DIR) + "/euroc_v1_01_micro";

#define REQUIRE_EUROC()                                                  \
  if (!fs::exists(kEuroc + "/mav0/imu0/data.csv"))                       \
  GTEST_SKIP() << "no real data at " << kEuroc << " (../shared absent)"

// Rows of a csv that are not comments.
std::vector<std::string> data_lines(const std::string& csv) {
  std::ifstream in(csv);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') out.push_back(line);
  return out;
}

std::int64_t stamp_of_line(const std::string& line) { return std::stoll(line.substr(0, line.find(','))); }

TEST(AslReader, RealEurocYieldsEveryImageAndImuSampleInStampOrder) {
  REQUIRE_EUROC();
  const common::RigParams rig = read_asl_rig(kEuroc);
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_FALSE(rig.lidar.present);
  auto source = open_asl(kEuroc, rig);
  std::map<std::string, std::vector<common::Timestamp>> images;
  std::vector<common::Timestamp> imu;
  common::Timestamp previous = 0;
  while (auto m = source->next()) {
    const common::Timestamp t = stamp_of(*m);
    ASSERT_GE(t, previous);
    previous = t;
    if (const auto* img = std::get_if<common::CameraImage>(&*m)) {
      images[img->camera_id].push_back(t);
      ASSERT_EQ(img->width, 752);
      ASSERT_EQ(img->pixels.size(), 752u * 480u);
    } else if (std::holds_alternative<common::ImuSample>(*m)) {
      imu.push_back(t);
    }
  }
  EXPECT_EQ(images["cam0"].size(), 95u);
  EXPECT_EQ(images["cam1"].size(), 95u);
  // cam1's data.csv lists four images the trimmed copy does not hold: counted, not hidden.
  EXPECT_EQ(source->stats().dropped.at("image_file_missing"), 4);
  // Every IMU line, and so every sample of the images' span.
  const auto imu_lines = data_lines(kEuroc + "/mav0/imu0/data.csv");
  ASSERT_EQ(imu.size(), imu_lines.size());
  std::size_t in_span = 0, read_in_span = 0;
  const auto lo = images["cam0"].front(), hi = images["cam0"].back();
  for (const auto& l : imu_lines) in_span += stamp_of_line(l) >= lo && stamp_of_line(l) <= hi;
  for (const auto t : imu) read_in_span += t >= lo && t <= hi;
  EXPECT_EQ(read_in_span, in_span);
  EXPECT_GT(in_span, 900u);  // 4.7 s at 200 Hz
}

TEST(AslReader, ImuColumnsAreGyroThenAccelerometer) {
  REQUIRE_EUROC();
  auto source = open_asl(kEuroc, read_asl_rig(kEuroc));
  const auto first = source->next();
  ASSERT_TRUE(first && std::holds_alternative<common::ImuSample>(*first));
  const auto& s = std::get<common::ImuSample>(*first);
  // The first line: w = (-0.00209, 0.01745, 0.07749) rad/s, a = (9.0875, 0.13076, -3.69384).
  EXPECT_NEAR(s.gyro.z(), 0.07749261878854824, 1e-12);
  EXPECT_NEAR(s.acc.x(), 9.0874956666666655, 1e-12);
  EXPECT_NEAR(s.acc.norm(), 9.81, 0.1);  // at rest: gravity
}

// The oracle reads the same files with OpenCV's own YAML reader.
cv::Matx44d opencv_T_BS(const cv::FileStorage& fs) {
  std::vector<double> d;
  fs["T_BS"]["data"] >> d;
  EXPECT_EQ(d.size(), 16u);
  cv::Matx44d m;
  for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = d[static_cast<std::size_t>(k)];
  return m;
}

TEST(AslReader, RigProjectsAsOpenCvDoesWithTheSensorYamlValues) {
  REQUIRE_EUROC();
  const common::RigParams rig = read_asl_rig(kEuroc);
  cv::FileStorage imu_fs(kEuroc + "/mav0/imu0/sensor.yaml", cv::FileStorage::READ);
  const cv::Matx44d T_B_imu = opencv_T_BS(imu_fs);
  EXPECT_DOUBLE_EQ(rig.imu.gyro_noise_density, static_cast<double>(imu_fs["gyroscope_noise_density"]));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), z(2.0, 20.0);
  for (std::size_t c = 0; c < rig.cameras.size(); ++c) {
    const auto& cam = rig.cameras[c];
    cv::FileStorage fs(kEuroc + "/mav0/" + cam.id + "/sensor.yaml", cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    std::vector<double> k, d;
    fs["intrinsics"] >> k;
    fs["distortion_coefficients"] >> d;
    const cv::Matx44d T_cam_imu = opencv_T_BS(fs).inv() * T_B_imu;
    const cv::Matx33d K(k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1);
    const vision::CameraModel model(cam);
    double worst = 0.0;
    for (int i = 0; i < 200; ++i) {
      const cv::Vec4d p_cam(u(rng) * 3, u(rng) * 2, z(rng), 1.0);  // in view of the camera
      const cv::Vec4d p_imu = T_cam_imu.inv() * p_cam;
      std::vector<cv::Point3d> obj{{p_imu[0], p_imu[1], p_imu[2]}};
      std::vector<cv::Point2d> ref;
      cv::Matx33d R;
      cv::Vec3d t;
      for (int r = 0; r < 3; ++r) {
        for (int q = 0; q < 3; ++q) R(r, q) = T_cam_imu(r, q);
        t[r] = T_cam_imu(r, 3);
      }
      cv::Vec3d rvec;
      cv::Rodrigues(R, rvec);
      cv::projectPoints(obj, rvec, t, K, d, ref);
      const Eigen::Vector3d in_cam = cam.T_imu_cam.inverse() * Eigen::Vector3d(p_imu[0], p_imu[1], p_imu[2]);
      const auto px = model.project(in_cam);
      ASSERT_TRUE(px.valid);
      worst = std::max(worst, (px.pixel - Eigen::Vector2d(ref[0].x, ref[0].y)).norm());
    }
    EXPECT_LT(worst, 1e-6) << cam.id;
  }
}

TEST(AslReader, GroundTruthWithOnlyItsEightPoseColumns) {
  REQUIRE_EUROC();
  const std::string csv = asl_groundtruth_path(kEuroc);
  ASSERT_FALSE(csv.empty());
  const common::Trajectory gt = read_asl_groundtruth(csv);
  ASSERT_EQ(gt.size(), data_lines(csv).size());
  // First line: p = (0.878612, 2.142470, 0.947262), q (w first) = (0.060514, -0.828459, ...).
  EXPECT_NEAR(gt[0].T_world_imu.translation().y(), 2.142470, 1e-12);
  const Eigen::Quaterniond q(gt[0].T_world_imu.linear());
  EXPECT_NEAR(std::abs(q.w()), 0.060514, 1e-5);
  EXPECT_NEAR(std::abs(q.x()), 0.828459, 1e-5);
}

// A writable copy of a small ASL dataset: the real sensor.yaml files and the first images.
class AslCopy : public ::testing::Test {
 protected:
  void SetUp() override {
    REQUIRE_EUROC();
    dir_ = fs::temp_directory_path() / ("emvlio_asl_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    const fs::path src = fs::path(kEuroc) / "mav0";
    fs::create_directories(dir_ / "mav0" / "imu0");
    fs::copy_file(src / "imu0/sensor.yaml", dir_ / "mav0/imu0/sensor.yaml");
    const auto imu = data_lines((src / "imu0/data.csv").string());
    std::ofstream out(dir_ / "mav0/imu0/data.csv");
    out << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y,w_RS_S_z,a_RS_S_x,a_RS_S_y,a_RS_S_z\n";
    for (std::size_t i = 0; i < 200; ++i) out << imu[i] << "\n";
    const auto cams = data_lines((src / "cam0/data.csv").string());
    fs::create_directories(dir_ / "mav0/cam0/data");
    fs::copy_file(src / "cam0/sensor.yaml", dir_ / "mav0/cam0/sensor.yaml");
    std::ofstream idx(dir_ / "mav0/cam0/data.csv");
    idx << "#timestamp [ns],filename\n";
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string name = cams[i].substr(cams[i].find(',') + 1);
      fs::copy_file(src / "cam0/data" / name, dir_ / "mav0/cam0/data" / name);
      idx << cams[i] << "\n";
    }
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  std::string path() const { return dir_.string(); }
  void append(const std::string& rel, const std::string& text) {
    std::ofstream(dir_ / "mav0" / rel, std::ios::app) << text;
  }
  std::string read_all_error() {
    try {
      auto source = open_asl(path(), read_asl_rig(path()));
      while (source->next()) {
      }
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(AslCopy, ReadsTheCopyFromTheMavFolderOrItsParent) {
  for (const std::string& p : {path(), path() + "/mav0"}) {
    ASSERT_TRUE(asl_mav_dir(p)) << p;
    auto source = open_asl(p, read_asl_rig(p));
    int n = 0;
    while (source->next()) ++n;
    EXPECT_EQ(n, 203) << p;
  }
  EXPECT_FALSE(asl_mav_dir(path() + "/mav0/cam0"));
}

TEST_F(AslCopy, AMalformedImuLineNamesTheFileAndLine) {
  append("imu0/data.csv", "1403715274262142976,0.1,0.2,x,0.4,0.5,0.6\n");
  const std::string e = read_all_error();
  EXPECT_NE(e.find("imu0/data.csv:202: 'x' is not a number"), std::string::npos) << e;
}

TEST_F(AslCopy, AStampGoingBackNamesTheLine) {
  append("cam0/data.csv", "1403715273262142976,1403715273262142976.png\n");
  const std::string e = read_all_error();
  EXPECT_NE(e.find("cam0/data.csv:5: stamp"), std::string::npos) << e;
  EXPECT_NE(e.find("not after"), std::string::npos) << e;
}

TEST_F(AslCopy, AnUndecodableOrMisSizedImageNamesTheFile) {
  const fs::path png = dir_ / "mav0/cam0/data/1403715273262142976.png";
  std::ofstream(png, std::ios::trunc) << "not a png";
  std::string e = read_all_error();
  EXPECT_NE(e.find("1403715273262142976.png"), std::string::npos) << e;
  fs::copy_file(fs::path(kEuroc) / "mav0/cam0/data/1403715273262142976.png", png, fs::copy_options::overwrite_existing);
  common::RigParams rig = read_asl_rig(path());
  rig.cameras[0].width = 640;
  auto source = open_asl(path(), rig);
  try {
    while (source->next()) {
    }
    FAIL() << "a 752x480 image read as 640 wide";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("the rig says camera cam0 is 640x480"), std::string::npos) << err.what();
  }
}

TEST_F(AslCopy, SensorYamlErrorsNameTheFileAndKey) {
  const fs::path yaml = dir_ / "mav0/cam0/sensor.yaml";
  std::string text;
  {
    std::ifstream in(yaml);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    std::ofstream(yaml, std::ios::trunc) << t;
  };
  const auto error = [&]() -> std::string {
    try {
      read_asl_rig(path());
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  };
  replace("radial-tangential", "omni");
  EXPECT_NE(error().find("cam0/sensor.yaml: distortion_model: 'omni'"), std::string::npos) << error();
  replace("intrinsics: [458.654, 457.296, 367.215, 248.375]", "intrinsics: [458.654, 457.296]");
  EXPECT_NE(error().find("cam0/sensor.yaml: intrinsics: expected a list of 4 numbers"), std::string::npos) << error();
  replace("0.0148655429818, -0.999880929698", "0.5, -0.999880929698");
  EXPECT_NE(error().find("cam0/sensor.yaml: T_BS: not a rigid transform"), std::string::npos) << error();
}

TEST(AslGroundTruth, ExtraColumnsAreIgnoredTooFewNameTheLine) {
  const fs::path csv = fs::temp_directory_path() / ("emvlio_asl_gt_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(csv) << "#timestamp, p_RS_R_x [m], ...\n"
                        "1000,1,2,3,1,0,0,0,0.1,0.2,0.3,0,0,0,0,0,0\n"
                        "2000,1,2,3,0,0,0,1\n"
                        "3000,1,2,3,1,0,0\n";
  try {
    read_asl_groundtruth(csv.string());
    FAIL() << "a line of 7 columns was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":4: expected at least 8 columns"), std::string::npos) << e.what();
  }
  std::ofstream(csv, std::ios::trunc) << "1000,1,2,3,1,0,0,0,0.1,0.2,0.3,0,0,0,0,0,0\n2000,1,2,3,0,0,0,1\n";
  const auto gt = read_asl_groundtruth(csv.string());
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_NEAR(Eigen::Quaterniond(gt[1].T_world_imu.linear()).z(), 1.0, 1e-12);  // (w, x, y, z) = (0, 0, 0, 1)
  fs::remove(csv);
}

}  // namespace
}  // namespace emvlio::io
