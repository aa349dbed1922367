#include "estimator/io/asl_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/camera_image_file.hpp"
#include "estimator/io/csv_stream.hpp"
#include "estimator/io/kalibr_import.hpp"

namespace emvlio::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kImuDir = "imu0";
constexpr const char* kGroundtruthDirs[] = {"state_groundtruth_estimate0", "mocap0"};

// One sensor.yaml: OpenCV's "%YAML:1.0" directive is not YAML 1.2, so directive lines go.
struct SensorYaml {
  std::string file;
  YAML::Node root;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(file + ": " + key + ": " + what);
  }
  double number(const std::string& key) const {
    const YAML::Node n = root[key];
    if (!n || !n.IsScalar()) fail(key, "missing (expected a number)");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "'" + n.Scalar() + "' is not a number");
    }
  }
  std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t count) const {
    if (!n || !n.IsSequence() || n.size() != count)
      fail(key, "expected a list of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    try {
      for (const auto& v : n) out.push_back(v.as<double>());
    } catch (const YAML::Exception&) {
      fail(key, "expected a list of " + std::to_string(count) + " numbers");
    }
    return out;
  }
  std::vector<double> numbers(const std::string& key, std::size_t count) const {
    return numbers(root[key], key, count);
  }
  std::string text(const std::string& key) const {
    const YAML::Node n = root[key];
    if (!n || !n.IsScalar()) fail(key, "missing");
    return n.Scalar();
  }
  // T_BS {rows: 4, cols: 4, data: [16 numbers, row-major]}: the sensor frame in the body frame.
  Eigen::Isometry3d T_BS() const {
    const YAML::Node n = root["T_BS"];
    if (!n || !n.IsMap()) fail("T_BS", "missing (expected rows, cols and data)");
    const auto d = numbers(n["data"], "T_BS.data", 16);
    Eigen::Matrix4d m;
    for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = d[static_cast<std::size_t>(k)];
    const auto T = rigid_transform_from(m);
    if (!T) fail("T_BS", "not a rigid transform (rotation not orthonormal or last row not 0 0 0 1)");
    return *T;
  }
};

SensorYaml load_sensor_yaml(const fs::path& file) {
  require_regular_file(file.string());
  std::istringstream in(read_file(file.string()));
  std::string text, line;
  while (std::getline(in, line)) text += (!line.empty() && line[0] == '%') ? "\n" : line + "\n";
  SensorYaml s{file.string(), {}};
  try {
    s.root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  if (!s.root.IsMap()) throw std::runtime_error(file.string() + ": expected a YAML map");
  return s;
}

common::CameraModel camera_model(const SensorYaml& y) {
  const std::string model = y.root["camera_model"] ? y.text("camera_model") : "pinhole";
  if (model != "pinhole") y.fail("camera_model", "'" + model + "' is not supported (pinhole only)");
  const std::string dist = y.text("distortion_model");
  if (dist == "radial-tangential" || dist == "radtan") return common::CameraModel::kPinholeRadtan;
  if (dist == "equidistant") return common::CameraModel::kPinholeEquidistant;
  y.fail("distortion_model", "'" + dist + "' is not radial-tangential or equidistant");
}

common::CameraParams camera_of(const SensorYaml& y, const std::string& id, const Eigen::Isometry3d& T_B_imu) {
  common::CameraParams c;
  c.id = id;
  c.role.clear();
  c.model = camera_model(y);
  const auto k = y.numbers("intrinsics", 4);
  c.intrinsics << k[0], k[1], k[2], k[3];
  const auto d = y.numbers("distortion_coefficients", 4);
  c.distortion << d[0], d[1], d[2], d[3];
  const auto wh = y.numbers("resolution", 2);
  if (wh[0] < 1 || wh[1] < 1 || wh[0] > 16384 || wh[1] > 16384) y.fail("resolution", "must be 1-16384 pixels");
  c.width = static_cast<int>(wh[0]);
  c.height = static_cast<int>(wh[1]);
  if (y.root["rate_hz"]) c.rate_hz = y.number("rate_hz");
  c.T_imu_cam = T_B_imu.inverse() * y.T_BS();
  c.topic = "/" + id + "/image_raw";  // the topic the ASL's bags use
  return c;
}

common::ImuParams imu_of(const SensorYaml& y) {
  common::ImuParams imu;
  imu.rate_hz = y.number("rate_hz");
  imu.gyro_noise_density = y.number("gyroscope_noise_density");
  imu.gyro_random_walk = y.number("gyroscope_random_walk");
  imu.acc_noise_density = y.number("accelerometer_noise_density");
  imu.acc_random_walk = y.number("accelerometer_random_walk");
  imu.topic = "/imu0";
  return imu;
}

// cam0, cam1, ... with a data.csv, in number order.
std::vector<std::pair<int, std::string>> camera_dirs(const fs::path& mav) {
  std::vector<std::pair<int, std::string>> out;
  for (const auto& e : fs::directory_iterator(mav)) {
    const std::string name = e.path().filename().string();
    if (name.size() < 4 || name.compare(0, 3, "cam") != 0 || !e.is_directory()) continue;
    if (!std::all_of(name.begin() + 3, name.end(), [](char c) { return c >= '0' && c <= '9'; }) || name.size() > 7)
      continue;
    if (fs::exists(e.path() / "data.csv")) out.emplace_back(std::stoi(name.substr(3)), name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

fs::path mav_or_throw(const std::string& path) {
  const auto mav = asl_mav_dir(path);
  if (!mav) throw std::runtime_error(path + ": not an ASL dataset (no imu0/data.csv in it or in its mav0/)");
  return *mav;
}

class AslSource : public SequenceSource {
 public:
  AslSource(const fs::path& mav, const common::RigParams& rig) : rig_(rig) {
    streams_.reserve(1 + rig_.cameras.size());
    streams_.emplace_back(mav / kImuDir / "data.csv", 0);
    for (std::size_t i = 0; i < rig_.cameras.size(); ++i) {
      if (!common::is_plain_name(rig_.cameras[i].id))
        throw std::runtime_error(mav.string() + ": camera id '" + rig_.cameras[i].id + "' cannot name a folder");
      streams_.emplace_back(mav / rig_.cameras[i].id / "data.csv", 2 + static_cast<int>(i));
    }
  }

  std::optional<Measurement> next() override {
    for (CsvStream* s = earliest_head(streams_); s; s = earliest_head(streams_)) {
      std::optional<Measurement> m;
      if (s->rank() == 0) m = imu_sample(*s);
      else if (auto img = image(*s)) m = std::move(*img);
      s->advance();
      if (m) return m;
    }
    return std::nullopt;
  }
  const common::RigParams& rig() const override { return rig_; }
  SourceStats stats() const override { return stats_; }
  std::pair<common::Timestamp, common::Timestamp> time_span() const override {
    return csv_time_span(streams_);
  }

 private:
  common::ImuSample imu_sample(const CsvStream& s) {
    const std::vector<double> v = s.numbers(6);  // gyro first, then the accelerometer
    common::ImuSample imu;
    imu.stamp = s.stamp();
    imu.gyro = Eigen::Vector3d(v[0], v[1], v[2]);
    imu.acc = Eigen::Vector3d(v[3], v[4], v[5]);
    ++stats_.imu_samples;
    return imu;
  }

  // A listed image whose file does not exist is skipped and counted (trimmed copies of a
  // dataset keep the full data.csv); one that exists but cannot be read or decoded is an error.
  std::optional<common::CameraImage> image(const CsvStream& s) {
    const auto cols = s.columns();
    if (cols.size() != 1) s.fail("expected 2 columns (stamp_ns and a file name), found " + std::to_string(cols.size() + 1));
    const std::string name(cols[0]);
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
      s.fail("file name '" + name + "' must be a plain name in the camera's data/ folder");
    const auto& cam = rig_.cameras[static_cast<std::size_t>(s.rank() - 2)];
    const fs::path file = s.path().parent_path() / "data" / name;
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(file, ec))) {
      ++stats_.dropped["image_file_missing"];
      return std::nullopt;
    }
    common::CameraImage img = read_camera_image_file(file.string(), cam, s.stamp());
    ++stats_.camera_images;
    return img;
  }

  common::RigParams rig_;
  std::vector<CsvStream> streams_;
  SourceStats stats_;
};

}  // namespace

std::optional<std::string> asl_mav_dir(const std::string& path) {
  std::error_code ec;
  for (const fs::path& dir : {fs::path(path), fs::path(path) / "mav0"})
    if (fs::is_regular_file(dir / kImuDir / "data.csv", ec)) return dir.string();
  return std::nullopt;
}

common::RigParams read_asl_rig(const std::string& path) {
  const fs::path mav = mav_or_throw(path);
  const SensorYaml imu_yaml = load_sensor_yaml(mav / kImuDir / "sensor.yaml");
  const Eigen::Isometry3d T_B_imu = imu_yaml.T_BS();
  common::RigParams rig;
  rig.name = "asl_" + fs::path(mav).parent_path().filename().string();
  if (!common::is_plain_name(rig.name)) rig.name = "asl";
  rig.imu = imu_of(imu_yaml);
  rig.lidar.present = false;
  for (const auto& [number, dir] : camera_dirs(mav))
    rig.cameras.push_back(camera_of(load_sensor_yaml(mav / dir / "sensor.yaml"), dir, T_B_imu));
  if (rig.cameras.empty()) throw std::runtime_error(mav.string() + ": no camera folder (cam0/data.csv)");
  for (const char* gt : kGroundtruthDirs)
    if (fs::exists(mav / gt / "data.csv")) {
      if (fs::exists(mav / gt / "sensor.yaml"))
        rig.T_imu_groundtruth = T_B_imu.inverse() * load_sensor_yaml(mav / gt / "sensor.yaml").T_BS();
      break;
    }
  return rig;
}

std::unique_ptr<SequenceSource> open_asl(const std::string& path, const common::RigParams& rig) {
  return std::make_unique<AslSource>(mav_or_throw(path), rig);
}

std::string asl_groundtruth_path(const std::string& path) {
  const auto mav = asl_mav_dir(path);
  if (!mav) return {};
  for (const char* gt : kGroundtruthDirs)
    if (fs::exists(fs::path(*mav) / gt / "data.csv")) return (fs::path(*mav) / gt / "data.csv").string();
  return {};
}

common::Trajectory read_asl_groundtruth(const std::string& csv) {
  CsvStream s(csv, 0);
  common::Trajectory out;
  for (; s.has_head(); s.advance()) {
    const std::vector<double> v = s.numbers(7, true);
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);  // w first
    if (!(q.norm() > 1e-6) || !std::isfinite(q.norm())) s.fail("quaternion is zero or not finite");
    common::StampedPose p;
    p.stamp = s.stamp();
    p.T_world_imu.linear() = q.normalized().toRotationMatrix();
    p.T_world_imu.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    out.push_back(p);
  }
  return out;
}

}  // namespace emvlio::io
