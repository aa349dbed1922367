#include "estimator/registration/keyframe_map.hpp"

#include <chrono>
#include <unordered_set>

#include "estimator/common/lie.hpp"
#include "estimator/map/map_factory.hpp"
#include "estimator/map/voxel.hpp"

namespace emvlio::registration {
namespace {
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void append_transformed(const common::PointVector& in, const Eigen::Isometry3d& T, common::PointVector& out) {
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (const auto& p : in) out.push_back(Tf * p);
}

// LIO-SAM (methods A-C): both maps rebuilt before every scan from the keyframes within
// surrounding_radius_m of the guess, in the world frame ("keyframe extraction").
class KeyframeRebuildMaps : public ScanMatchMaps {
 public:
  KeyframeRebuildMaps(std::unique_ptr<map::NearestNeighborMap> edges,
                      std::unique_ptr<map::NearestNeighborMap> planar, const KeyframeParams& params,
                      double voxel_m)
      : edges_(std::move(edges)), planar_(std::move(planar)), params_(params), voxel_m_(voxel_m) {}

  double prepare(const Eigen::Isometry3d& T_guess, const std::deque<Keyframe>& keyframes) override {
    const auto t0 = Clock::now();
    if (keyframes.empty()) return ms_since(t0);
    edge_buffer_.clear();
    planar_buffer_.clear();
    in_local_map_ = 0;
    const double r2 = params_.surrounding_radius_m * params_.surrounding_radius_m;
    for (const auto& kf : keyframes) {
      if ((kf.T_world_imu.translation() - T_guess.translation()).squaredNorm() > r2) continue;
      append_transformed(kf.edges, kf.T_world_imu, edge_buffer_);
      append_transformed(kf.planar, kf.T_world_imu, planar_buffer_);
      ++in_local_map_;
    }
    edges_->rebuild(edge_buffer_);
    planar_->rebuild(planar_buffer_);
    return ms_since(t0);
  }

  void add(const Keyframe&) override {}  // used from the next prepare() on

  // The union of every stored keyframe, one point per map voxel (the first in keyframe order).
  common::PointVector all_points(const std::deque<Keyframe>& keyframes) const override {
    common::PointVector all, out;
    for (const auto& kf : keyframes) {
      append_transformed(kf.planar, kf.T_world_imu, all);
      append_transformed(kf.edges, kf.T_world_imu, all);
    }
    std::unordered_set<map::VoxelKey, map::VoxelKeyHash> seen;
    for (const auto& p : all)
      if (seen.insert(map::voxel_key(p, static_cast<float>(voxel_m_))).second) out.push_back(p);
    return out;
  }

  const map::NearestNeighborMap& edge_map() const override { return *edges_; }
  const map::NearestNeighborMap& planar_map() const override { return *planar_; }
  std::size_t keyframes_in_local_map() const override { return in_local_map_; }
  bool reads_keyframe_clouds() const override { return true; }

 private:
  std::unique_ptr<map::NearestNeighborMap> edges_, planar_;
  KeyframeParams params_;
  double voxel_m_;
  common::PointVector edge_buffer_, planar_buffer_;
  std::size_t in_local_map_ = 0;
};

// FAST-LIO2 (method D): a keyframe's points are inserted into incremental maps once; a
// local-map cube (map::LocalMap) box-deletes what the sensor leaves behind.
class IncrementalMaps : public ScanMatchMaps {
 public:
  IncrementalMaps(std::unique_ptr<map::NearestNeighborMap> edges,
                  std::unique_ptr<map::NearestNeighborMap> planar, const map::LocalMapParams& local)
      : edges_(local, std::move(edges)), planar_(local, std::move(planar)) {}

  double prepare(const Eigen::Isometry3d& T_guess, const std::deque<Keyframe>&) override {
    const auto t0 = Clock::now();
    const map::Point sensor = T_guess.translation().cast<float>();
    edges_.update(sensor);
    planar_.update(sensor);
    return ms_since(t0);
  }

  void add(const Keyframe& kf) override {
    if (!edges_.initialized()) {
      edges_.update(kf.T_world_imu.translation().cast<float>());
      planar_.update(kf.T_world_imu.translation().cast<float>());
    }
    edge_buffer_.clear();
    planar_buffer_.clear();
    append_transformed(kf.edges, kf.T_world_imu, edge_buffer_);
    append_transformed(kf.planar, kf.T_world_imu, planar_buffer_);
    edges_.insert(edge_buffer_);
    planar_.insert(planar_buffer_);
  }

  common::PointVector all_points(const std::deque<Keyframe>&) const override {
    common::PointVector out = planar_.map().points();
    const common::PointVector edges = edges_.map().points();
    out.insert(out.end(), edges.begin(), edges.end());
    return out;
  }

  const map::NearestNeighborMap& edge_map() const override { return edges_.map(); }
  const map::NearestNeighborMap& planar_map() const override { return planar_.map(); }
  bool reads_keyframe_clouds() const override { return false; }

 private:
  map::LocalMap edges_, planar_;
  common::PointVector edge_buffer_, planar_buffer_;
};

}  // namespace

bool KeyframeSelector::is_keyframe(const Eigen::Isometry3d& T) const {
  if (!has_last_) return true;
  const Eigen::Isometry3d d = last_.inverse() * T;
  return d.translation().norm() >= params_.distance_m ||
         common::rotation_angle(d.linear()) >= params_.angle_rad;
}

void KeyframeSelector::accept(const Eigen::Isometry3d& T) {
  last_ = T;
  has_last_ = true;
}

KeyframeMap::KeyframeMap(map::MapStructure structure, const map::MapParams& map_params,
                         KeyframeParams params)
    : KeyframeMap(structure, map_params, params, [structure, map_params](double voxel) {
        map::MapParams p = map_params;
        p.voxel_size_m = voxel;
        return map::make_nearest_neighbor_map(structure, p);
      }) {}

KeyframeMap::KeyframeMap(map::MapStructure structure, const map::MapParams& map_params,
                         KeyframeParams params, const MapFactory& factory)
    : params_(params), selector_(params) {
  auto edges = factory(params.edge_leaf_m);
  auto planar = factory(map_params.voxel_size_m);
  if (structure == map::MapStructure::kIkdTree)
    maps_ = std::make_unique<IncrementalMaps>(std::move(edges), std::move(planar), map_params.local_map);
  else
    maps_ = std::make_unique<KeyframeRebuildMaps>(std::move(edges), std::move(planar), params,
                                                  map_params.voxel_size_m);
}

bool KeyframeMap::add_if_keyframe(common::Timestamp stamp, const Eigen::Isometry3d& T,
                                  const common::PointVector& edges, const common::PointVector& planar) {
  if (!selector_.is_keyframe(T)) return false;
  selector_.accept(T);
  keyframes_.push_back({stamp, T, edges, planar});
  if (static_cast<int>(keyframes_.size()) > params_.max_keyframes) keyframes_.pop_front();
  maps_->add(keyframes_.back());
  if (!maps_->reads_keyframe_clouds()) {  // ikd_tree: the points live in the map already
    common::PointVector().swap(keyframes_.back().edges);
    common::PointVector().swap(keyframes_.back().planar);
  }
  return true;
}

}  // namespace emvlio::registration
