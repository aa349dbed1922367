#include "estimator/io/kalibr_import.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace emvlio::io {

namespace {

struct Context {
  const std::string& source;
  std::string camera;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(source + ": " + camera + "." + key + ": " + what);
  }
};

std::vector<double> numbers(const YAML::Node& cam, const std::string& key, std::size_t n,
                            const Context& ctx) {
  const YAML::Node node = cam[key];
  if (!node || !node.IsSequence() || node.size() != n)
    ctx.fail(key, "expected a list of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const auto& v : node) out.push_back(v.as<double>());
  return out;
}

Eigen::Isometry3d T_cam_imu(const YAML::Node& cam, const Context& ctx) {
  const YAML::Node rows = cam["T_cam_imu"];
  if (!rows || !rows.IsSequence() || rows.size() != 4) ctx.fail("T_cam_imu", "expected 4 rows");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    if (!rows[r].IsSequence() || rows[r].size() != 4) ctx.fail("T_cam_imu", "expected 4 numbers a row");
    for (int c = 0; c < 4; ++c) m(r, c) = rows[r][c].as<double>();
  }
  const auto T = rigid_transform_from(m);
  if (!T) ctx.fail("T_cam_imu", "rotation is not orthonormal");
  return *T;
}

common::CameraParams camera(const YAML::Node& cam, const Context& ctx) {
  common::CameraParams c;
  c.id = ctx.camera;
  const std::string model = cam["camera_model"] ? cam["camera_model"].as<std::string>() : "pinhole";
  if (model != "pinhole") ctx.fail("camera_model", "'" + model + "' is not supported (pinhole only)");
  const std::string dist = cam["distortion_model"] ? cam["distortion_model"].as<std::string>() : "";
  if (dist == "radtan") c.model = common::CameraModel::kPinholeRadtan;
  else if (dist == "equidistant") c.model = common::CameraModel::kPinholeEquidistant;
  else ctx.fail("distortion_model", "'" + dist + "' is not radtan or equidistant");
  const auto k = numbers(cam, "intrinsics", 4, ctx);
  c.intrinsics << k[0], k[1], k[2], k[3];
  const auto d = numbers(cam, "distortion_coeffs", 4, ctx);
  c.distortion << d[0], d[1], d[2], d[3];
  const auto wh = numbers(cam, "resolution", 2, ctx);
  c.width = static_cast<int>(wh[0]);
  c.height = static_cast<int>(wh[1]);
  c.T_imu_cam = T_cam_imu(cam, ctx).inverse();
  if (cam["timeshift_cam_imu"]) c.time_offset_s = cam["timeshift_cam_imu"].as<double>();
  if (cam["rostopic"]) c.topic = cam["rostopic"].as<std::string>();
  return c;
}

}  // namespace

std::optional<Eigen::Isometry3d> rigid_transform_from(const Eigen::Matrix4d& m) {
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!m.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0.0)
    return std::nullopt;
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) return std::nullopt;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

std::vector<common::CameraParams> parse_kalibr_camchain(const std::string& text,
                                                        const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source_name + ": " + e.what());
  }
  std::vector<common::CameraParams> out;
  for (int i = 0;; ++i) {
    Context ctx{source_name, "cam" + std::to_string(i)};
    const YAML::Node cam = root[ctx.camera];
    if (!cam) break;
    try {
      out.push_back(camera(cam, ctx));
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(source_name + ": " + ctx.camera + ": " + e.what());
    }
  }
  if (out.empty()) throw std::runtime_error(source_name + ": no cam0");
  return out;
}

std::vector<common::CameraParams> read_kalibr_camchain(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return parse_kalibr_camchain(text.str(), path);
}

}  // namespace emvlio::io
