#pragma once
// Trajectory files: TUM, KITTI and the Newer College ground-truth csv, read into and written
// from common::StampedPose lists, plus fixed frame offsets (e.g. ground-truth base <-> IMU).
//
// TUM:    one pose a line, "t tx ty tz qx qy qz qw" (t in seconds, quaternion w last), lines
//         starting with '#' and blank lines ignored; fields separated by spaces or tabs.
// KITTI:  one pose a line, the 12 numbers of the 3x4 matrix [R | t] row-major. KITTI carries
//         no stamps: pose i gets stamp i seconds, or the i-th line of a times file (seconds).
// Newer College csv: "sec,nsec,x,y,z,qx,qy,qz,qw" (header "# sec,nsec,...").
//
// Readers reject malformed lines and timestamps that do not strictly increase with a
// TrajectoryFormatError naming the file and the 1-based line. Quaternions are normalized on
// read (as evo's quaternion_matrix does), zero or non-finite ones rejected. Stamps are parsed
// from their decimal text exactly to int64 ns (rounded half away from zero past 9 decimals).
// Writers print stamps exactly (%d.%09d) and doubles with 17 significant digits (lossless).
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "estimator/common/nav_state.hpp"
#include "estimator/common/time.hpp"

namespace emvlio::io {

using Trajectory = common::Trajectory;

class TrajectoryFormatError : public std::runtime_error {
 public:
  // line is 1-based; 0 when the error is not about one line (e.g. pose/time count mismatch).
  TrajectoryFormatError(std::string file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

enum class TrajectoryFormat { kTum, kKitti, kNewerCollegeCsv };

// TUM. `source` names the stream in error messages.
Trajectory read_tum(const std::string& path);
Trajectory parse_tum(std::istream& in, const std::string& source);
void write_tum(const std::string& path, const Trajectory& trajectory);  // atomically
void write_tum(std::ostream& out, const Trajectory& trajectory);

// KITTI. With an empty times_path pose i gets stamp i seconds.
Trajectory read_kitti(const std::string& path, const std::string& times_path = {});
Trajectory parse_kitti(std::istream& in, const std::string& source);
// One stamp in seconds a line (KITTI's times.txt); must strictly increase.
std::vector<common::Timestamp> read_kitti_times(const std::string& path);
std::vector<common::Timestamp> parse_kitti_times(std::istream& in, const std::string& source);
void write_kitti(const std::string& path, const Trajectory& trajectory);
void write_kitti(std::ostream& out, const Trajectory& trajectory);
void write_kitti_times(const std::string& path, const Trajectory& trajectory);

// Newer College ground truth ("sec,nsec,x,y,z,qx,qy,qz,qw").
Trajectory read_newer_college_csv(const std::string& path);
Trajectory parse_newer_college_csv(std::istream& in, const std::string& source);

// Reads by format; times_path only for KITTI.
Trajectory read_trajectory(const std::string& path, TrajectoryFormat format,
                           const std::string& times_path = {});

// Frame offsets. change_body_frame: T_world_new = T_world_body * T_body_new (body: the trajectory's own frame) for every pose.
// change_world_frame: T_newworld_body = T_newworld_world * T_world_body.
Trajectory change_body_frame(const Trajectory& trajectory, const Eigen::Isometry3d& T_body_new);
Trajectory change_world_frame(const Eigen::Isometry3d& T_newworld_world,
                              const Trajectory& trajectory);

// Ground truth given in the frame `gt` (e.g. Newer College's base) -> poses of the IMU frame,
// with the rig's RigParams::T_imu_groundtruth: T_world_imu = T_world_gt * T_imu_gt^-1.
Trajectory groundtruth_to_imu(const Trajectory& groundtruth,
                              const Eigen::Isometry3d& T_imu_groundtruth);

using common::format_seconds;  // exact text of a stamp in seconds (common/time.hpp)
// Parses decimal seconds ("1626.5", "-0.25", "1.036e-01") to ns; false when not a number.
bool parse_seconds(const std::string& text, common::Timestamp& stamp);

}  // namespace emvlio::io
