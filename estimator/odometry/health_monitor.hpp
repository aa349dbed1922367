#pragma once
// Decides, scan by scan, what the odometry does with a scan's outcome: take the smoothed
// state (ok or degraded), restart the smoother, or give up. Pure bookkeeping over the
// outcomes, so its transitions are tested without running the estimator.
#include <string>

#include "estimator/odometry/odometry_params.hpp"
#include "estimator/odometry/odometry_snapshot.hpp"

namespace emvlio::odometry {

enum class HealthAction {
  kAccept,        // take the smoother's state; health ok (trusted match) or degraded
  kReinitialize,  // restart the smoother at the scan's pose
  kGiveUp,        // re-initializing does not help any more: the run has failed
};

struct HealthDecision {
  HealthAction action = HealthAction::kAccept;
  Health health = Health::kOk;
  std::string reason;  // why, for kReinitialize and kGiveUp
};

class HealthMonitor {
 public:
  explicit HealthMonitor(const HealthParams& params) : params_(params) {}

  // One matched scan: whether its match was trusted, whether the smoother diverged (and why).
  HealthDecision assess(bool trusted, bool smoother_diverged, const std::string& divergence);

 private:
  HealthParams params_;
  int consecutive_bad_ = 0;
  int reinitializations_since_trusted_ = 0;
};

}  // namespace emvlio::odometry
