#include "server/job_exports.hpp"

#include <cstdio>
#include <filesystem>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/trajectory_io.hpp"

namespace emvlio::server {

namespace fs = std::filesystem;

std::string xy_polyline_json(const std::vector<common::StampedPose>& poses, std::size_t max_points) {
  std::string out = "[";
  const std::size_t stride =
      poses.size() > max_points ? (poses.size() + max_points - 1) / max_points : 1;
  char buf[64];
  for (std::size_t i = 0; i < poses.size(); i += stride) {
    const std::size_t k = i + stride >= poses.size() ? poses.size() - 1 : i;
    const auto t = poses[k].T_world_imu.translation();
    std::snprintf(buf, sizeof buf, "%s[%.3f,%.3f]", out.size() > 1 ? "," : "", t.x(), t.y());
    out += buf;
  }
  return out + "]";
}

std::string groundtruth_xy_json(const std::string& dir) {
  const std::string cached = dir + "/groundtruth_xy.json";
  if (fs::is_regular_file(cached)) return io::read_file(cached);
  const std::string gt = dir + "/groundtruth.tum";
  if (!fs::is_regular_file(gt)) return "[]";
  try {
    return xy_polyline_json(io::read_tum(gt), 2000);
  } catch (const std::exception&) {
    return "[]";  // a half-written or foreign file: no overlay rather than a failed plot
  }
}

void write_trajectory_exports(const odometry::OdometrySnapshot& snapshot, const std::string& dir) {
  const common::Trajectory trajectory = snapshot.trajectory.to_vector();
  if (!fs::exists(dir + "/trajectory.tum")) io::write_tum(dir + "/trajectory.tum", trajectory);
  if (!fs::exists(dir + "/trajectory.kitti")) io::write_kitti(dir + "/trajectory.kitti", trajectory);
  const std::string gt = dir + "/groundtruth.tum";
  if (fs::is_regular_file(gt) && !fs::exists(dir + "/groundtruth_xy.json"))
    io::write_file_atomically(dir + "/groundtruth_xy.json", xy_polyline_json(io::read_tum(gt), 2000));
}

}  // namespace emvlio::server
