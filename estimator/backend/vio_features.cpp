#include "estimator/backend/vio_features.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace emvlio::backend {

const TrackObservation* FeatureTrack::at(std::int64_t node) const {
  for (const auto& o : observations)
    if (o.node == node) return &o;
  return nullptr;
}

std::optional<Eigen::Vector3d> triangulate_midpoint(const std::vector<Eigen::Vector3d>& centres,
                                                    const std::vector<Eigen::Vector3d>& directions,
                                                    double min_angle_rad) {
  if (centres.size() < 2 || centres.size() != directions.size()) return std::nullopt;
  double min_cos = 1.0;
  for (std::size_t a = 0; a < directions.size(); ++a)
    for (std::size_t b = a + 1; b < directions.size(); ++b)
      min_cos = std::min(min_cos, directions[a].dot(directions[b]));
  if (std::acos(std::clamp(min_cos, -1.0, 1.0)) < min_angle_rad) return std::nullopt;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - directions[k] * directions[k].transpose();
    A += P;
    rhs += P * centres[k];
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::Vector3d X = lu.solve(rhs);
  if (!X.allFinite()) return std::nullopt;
  return X;
}

std::optional<double> inverse_depth_of(const Eigen::Vector3d& point_world, const Eigen::Isometry3d& T_world_cam,
                                       const Eigen::Vector3d& bearing, double min_depth_m, double max_depth_m) {
  const Eigen::Vector3d p_cam = T_world_cam.inverse() * point_world;
  const double along = p_cam.dot(bearing);
  const double distance = p_cam.norm();
  if (!(along > 0.0) || distance < min_depth_m || distance > max_depth_m) return std::nullopt;
  return 1.0 / distance;
}

void FeatureBook::add(std::uint64_t id, std::uint32_t camera, const TrackObservation& obs) {
  FeatureTrack& t = tracks_[id];
  if (t.observations.empty()) {
    t.id = id;
    t.camera = camera;
  }
  t.observations.push_back(obs);
}

void FeatureBook::remove_node(std::int64_t node) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    auto& obs = it->second.observations;
    obs.erase(std::remove_if(obs.begin(), obs.end(), [&](const TrackObservation& o) { return o.node == node; }),
              obs.end());
    it = obs.empty() ? tracks_.erase(it) : std::next(it);
  }
}

}  // namespace emvlio::backend
