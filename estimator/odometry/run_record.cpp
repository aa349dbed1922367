#include "estimator/odometry/run_record.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace emvlio::odometry {

TrajectorySample::TrajectorySample(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 2)) {}

void TrajectorySample::add(const common::StampedPose& pose) {
  newest_ = pose;
  // Pose number i is kept while i is a multiple of the stride; thinning keeps the even
  // positions (multiples of twice the stride), so the rule stays true and the spacing uniform.
  if (added_++ % static_cast<std::int64_t>(stride_) != 0) return;
  kept_.push_back(pose);
  if (kept_.size() < capacity_) return;
  const common::PoseChunks::Chunk all = kept_.to_vector();
  kept_.clear();
  for (std::size_t r = 0; r < all.size(); r += 2) kept_.push_back(all[r]);
  stride_ *= 2;
}

common::PoseChunks TrajectorySample::poses() const {
  common::PoseChunks out = kept_;
  if (added_ > 0 && (out.empty() || out.back().stamp != newest_.stamp)) out.push_back(newest_);
  return out;
}

MapSample::MapSample(double voxel_m, std::size_t capacity)
    : voxel_m_(voxel_m > 0.0 ? voxel_m : 0.2), capacity_(std::max<std::size_t>(capacity, 1)) {}

bool MapSample::insert(const common::Point& p) {
  if (!p.allFinite()) return false;
  if (!occupied_.insert(map::voxel_key(p, static_cast<float>(voxel_m_))).second) return false;
  points_.push_back(p);
  return true;
}

void MapSample::coarsen() {
  voxel_m_ *= 2.0;
  const common::PointVector old = points_.to_vector();
  points_.clear();
  occupied_.clear();
  for (const auto& p : old) insert(p);
}

void MapSample::add(const common::PointVector& world_points) {
  for (const auto& p : world_points) insert(p);
  while (points_.size() > capacity_) coarsen();
}

RunRecord::RunRecord(const RunRecordParams& params)
    : trajectory_(params.max_trajectory_poses),
      keyframes_(params.max_trajectory_poses),
      map_(params.map_voxel_m, params.max_map_points) {}

namespace {
// The stages of stats.json and the snapshot, and the ScanReport field each one samples.
constexpr std::pair<const char*, double ScanReport::*> kStageFields[] = {
    {"prehandle", &ScanReport::prehandle_ms},
    {"noise_removal", &ScanReport::noise_removal_ms},
    {"features", &ScanReport::features_ms},
    {"nns", &ScanReport::nns_ms},
    {"optimization", &ScanReport::optimization_ms},
    {"smoother", &ScanReport::smoother_ms},
    {"keyframe_extraction", &ScanReport::keyframe_extraction_ms},
    {"map_update", &ScanReport::map_update_ms},
    {"total", &ScanReport::total_ms},
    {"optimization_cpu", &ScanReport::optimization_cpu_ms},
    {"total_cpu", &ScanReport::total_cpu_ms},
    {"prehandle_cpu", &ScanReport::prehandle_cpu_ms},
    {"mapping_cpu", &ScanReport::mapping_cpu_ms},
};
}  // namespace

void RunRecord::add(const ScanReport& report) {
  trajectory_.add({report.stamp, report.T_world_imu});
  if (report.keyframe) keyframes_.add({report.stamp, report.T_world_imu});
  for (const auto& [stage, field] : kStageFields) stages_.add(stage, report.*field);
  newest_stamp_ = report.stamp;
  ++counters_.scans_processed;
  ++version_;
}

void RunRecord::add_vio_pose(const common::StampedPose& pose) {
  trajectory_.add(pose);
  newest_stamp_ = pose.stamp;
  ++version_;
}

}  // namespace emvlio::odometry
