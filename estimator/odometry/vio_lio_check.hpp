#pragma once
// The VIO checked against the LIO where the LIO can be trusted (issue #14: a VIO that drifts
// within its own bounds must not keep guiding the LIO, and must not be reported healthy).
// Over a run of consecutive well-constrained scans (match `ok`) spanning window_s, the VIO's
// motion between the run's first scan end and the newest must equal the LIO's, within
// max_m and max_rad. The motions are compared in their own start frames, so the VIO's world
// (its own SfM's or the LIO's) does not matter. Deterministic: input order only.
#include <deque>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "estimator/backend/vio_params.hpp"
#include "estimator/common/time.hpp"

namespace emvlio::odometry {

using backend::VioLioCheckParams;

class VioLioCheck {
 public:
  explicit VioLioCheck(const VioLioCheckParams& params) : params_(params) {}

  // One scan end: the LIO's pose, whether its match was well constrained, and the VIO's pose
  // at the same time (none while it does not track). Returns why the two disagree ("" when
  // they agree, there is no verdict yet, or the check is disabled); the run starts again
  // after a disagreement.
  std::string add(common::Timestamp t, const Eigen::Isometry3d& lio, bool well_constrained,
                  const std::optional<Eigen::Isometry3d>& vio);
  void reset() { run_.clear(); }

 private:
  struct Sample {
    common::Timestamp t;
    Eigen::Isometry3d lio, vio;
  };
  VioLioCheckParams params_;
  std::deque<Sample> run_;
};

}  // namespace emvlio::odometry
