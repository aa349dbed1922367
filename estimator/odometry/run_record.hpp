#pragma once
// What the odometry remembers of a run for its snapshots, in memory that does not grow with
// run length (a server job may run for hours): counters, streaming stage statistics, a
// decimated trajectory and a capped, incrementally kept sample of the map. The full
// trajectory and per-scan reports go to the host as process() returns them.
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "estimator/common/nav_state.hpp"
#include "estimator/common/point.hpp"
#include "estimator/common/shared_chunks.hpp"
#include "estimator/map/voxel.hpp"
#include "estimator/odometry/scan_report.hpp"
#include "estimator/odometry/stage_stats.hpp"

namespace emvlio::odometry {

// At most `capacity` poses spread evenly over the run, plus the newest: every stride-th pose
// is kept, and when the buffer fills every other kept pose is dropped and the stride doubles.
class TrajectorySample {
 public:
  explicit TrajectorySample(std::size_t capacity);
  void add(const common::StampedPose& pose);
  // The kept poses in time order, ending with the newest one added (a copy that shares all
  // but the open chunk: its cost does not depend on how many poses are kept).
  common::PoseChunks poses() const;
  std::size_t stride() const { return stride_; }
  std::size_t size() const { return kept_.size(); }

 private:
  std::size_t capacity_;
  std::size_t stride_ = 1;
  std::int64_t added_ = 0;
  common::PoseChunks kept_;
  common::StampedPose newest_;
};

// The first point of every occupied voxel, at most `capacity` points: when more arrive the
// voxel doubles and the kept points are thinned again (in arrival order, so deterministic).
class MapSample {
 public:
  MapSample(double voxel_m, std::size_t capacity);
  void add(const common::PointVector& world_points);
  const common::PointChunks& points() const { return points_; }
  double voxel_m() const { return voxel_m_; }

 private:
  bool insert(const common::Point& p);
  void coarsen();

  double voxel_m_;
  std::size_t capacity_;
  common::PointChunks points_;
  std::unordered_set<map::VoxelKey, map::VoxelKeyHash> occupied_;
};

struct RunRecordParams {
  std::size_t max_trajectory_poses = 4096;
  std::size_t max_map_points = 200000;
  double map_voxel_m = 0.2;
};

class RunRecord {
 public:
  explicit RunRecord(const RunRecordParams& params);
  // One processed scan: its stage times into the statistics, its pose into the trajectory.
  void add(const ScanReport& report);
  // One solved frame set of a run without a LiDAR (the VIO alone): its pose into the
  // trajectory; scans_processed is not counted.
  void add_vio_pose(const common::StampedPose& pose);
  // A stage timed outside the scan (the visual frontend, per image).
  void add_stage_time(const std::string& stage, double ms) { stages_.add(stage, ms); }
  void add_map_points(const common::PointVector& world_points) { map_.add(world_points); }

  OdometryCounters& counters() { return counters_; }
  const OdometryCounters& counters() const { return counters_; }
  const StageStats& stage_stats() const { return stages_; }
  const TrajectorySample& trajectory() const { return trajectory_; }
  const TrajectorySample& keyframes() const { return keyframes_; }
  const MapSample& map() const { return map_; }
  std::uint64_t version() const { return version_; }
  common::Timestamp newest_stamp() const { return newest_stamp_; }

 private:
  OdometryCounters counters_;
  StageStats stages_;
  TrajectorySample trajectory_;
  TrajectorySample keyframes_;  // the keyframe poses, decimated like the trajectory
  MapSample map_;
  std::uint64_t version_ = 0;
  common::Timestamp newest_stamp_ = 0;
};

}  // namespace emvlio::odometry
