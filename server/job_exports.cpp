#include "server/job_exports.hpp"

#include <filesystem>

#include "estimator/io/trajectory_io.hpp"

namespace emvlio::server {

namespace fs = std::filesystem;

void write_trajectory_exports(const odometry::OdometrySnapshot& snapshot, const std::string& dir) {
  const common::Trajectory trajectory = snapshot.trajectory.to_vector();
  if (!fs::exists(dir + "/trajectory.tum")) io::write_tum(dir + "/trajectory.tum", trajectory);
  if (!fs::exists(dir + "/trajectory.kitti")) io::write_kitti(dir + "/trajectory.kitti", trajectory);
}

}  // namespace emvlio::server
