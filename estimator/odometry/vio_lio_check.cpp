#include "estimator/odometry/vio_lio_check.hpp"

#include <sstream>

#include "estimator/common/lie.hpp"

namespace emvlio::odometry {

std::string VioLioCheck::add(common::Timestamp t, const Eigen::Isometry3d& lio, bool well_constrained,
                             const std::optional<Eigen::Isometry3d>& vio) {
  if (!params_.enabled || !well_constrained || !vio) {
    run_.clear();
    return "";
  }
  const common::Timestamp window = common::from_seconds(params_.window_s);
  // Scans a window apart are not consecutive (a LiDAR outage between them): a new run. Across
  // the gap the LIO's first match corrects what the VIO drifted while it bridged alone.
  if (!run_.empty() && t - run_.back().t > window) run_.clear();
  run_.push_back({t, lio, *vio});
  while (run_.size() > 2 && t - run_[1].t >= window) run_.pop_front();  // the newest start a window back
  if (t - run_.front().t < window) return "";
  const Eigen::Isometry3d d_lio = run_.front().lio.inverse() * lio;
  const Eigen::Isometry3d d_vio = run_.front().vio.inverse() * *vio;
  const double dp = (d_lio.translation() - d_vio.translation()).norm();
  const double dr = common::rotation_angle(d_lio.linear().transpose() * d_vio.linear());
  if (dp <= params_.max_m && dr <= params_.max_rad) return "";
  std::ostringstream why;
  why << "disagreement with the LIO: " << dp << " m, " << dr << " rad over "
      << common::to_seconds(t - run_.front().t) << " s";
  run_.clear();
  return why.str();
}

}  // namespace emvlio::odometry
