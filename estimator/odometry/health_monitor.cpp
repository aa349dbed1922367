#include "estimator/odometry/health_monitor.hpp"

namespace emvlio::odometry {

HealthDecision HealthMonitor::assess(bool trusted, bool smoother_diverged,
                                     const std::string& divergence) {
  consecutive_bad_ = trusted ? 0 : consecutive_bad_ + 1;
  if (trusted) reinitializations_since_trusted_ = 0;
  HealthDecision d;
  if (smoother_diverged) {
    d.reason = "smoother diverged: " + divergence;
  } else if (consecutive_bad_ >= params_.max_consecutive_bad_scans) {
    d.reason = std::to_string(consecutive_bad_) + " bad scans in a row";
  } else {
    d.health = trusted ? Health::kOk : Health::kDegraded;
    return d;
  }
  consecutive_bad_ = 0;
  if (reinitializations_since_trusted_ >= params_.max_reinitializations_without_recovery) {
    d.action = HealthAction::kGiveUp;
    d.health = Health::kFailed;
    d.reason += " after " + std::to_string(reinitializations_since_trusted_) +
                " re-initializations without a trusted scan";
    return d;
  }
  ++reinitializations_since_trusted_;
  d.action = HealthAction::kReinitialize;
  d.health = Health::kReinitializing;
  return d;
}

}  // namespace emvlio::odometry
