// The health transitions, outcome by outcome, without running the estimator.
#include "estimator/odometry/health_monitor.hpp"

#include <gtest/gtest.h>

namespace emvlio::odometry {
namespace {

HealthParams params(int bad, int reinits) {
  HealthParams p;
  p.max_consecutive_bad_scans = bad;
  p.max_reinitializations_without_recovery = reinits;
  return p;
}

TEST(HealthMonitor, TrustedIsOkUntrustedIsDegraded) {
  HealthMonitor m(params(3, 2));
  EXPECT_EQ(m.assess(true, false, "").health, Health::kOk);
  const HealthDecision d = m.assess(false, false, "");
  EXPECT_EQ(d.action, HealthAction::kAccept);
  EXPECT_EQ(d.health, Health::kDegraded);
}

TEST(HealthMonitor, BadScansInARowReinitializeAndTrustResetsTheCount) {
  HealthMonitor m(params(3, 5));
  EXPECT_EQ(m.assess(false, false, "").action, HealthAction::kAccept);
  EXPECT_EQ(m.assess(false, false, "").action, HealthAction::kAccept);
  const HealthDecision d = m.assess(false, false, "");
  EXPECT_EQ(d.action, HealthAction::kReinitialize);
  EXPECT_EQ(d.health, Health::kReinitializing);
  EXPECT_EQ(d.reason, "3 bad scans in a row");
  // The count starts again after a re-initialization and after a trusted scan.
  EXPECT_EQ(m.assess(false, false, "").action, HealthAction::kAccept);
  EXPECT_EQ(m.assess(true, false, "").action, HealthAction::kAccept);
  EXPECT_EQ(m.assess(false, false, "").action, HealthAction::kAccept);
  EXPECT_EQ(m.assess(false, false, "").action, HealthAction::kAccept);
  EXPECT_EQ(m.assess(false, false, "").action, HealthAction::kReinitialize);
}

TEST(HealthMonitor, DivergenceReinitializesAtOnceWithItsReason) {
  HealthMonitor m(params(3, 5));
  const HealthDecision d = m.assess(true, true, "velocity 41 m/s > 30");
  EXPECT_EQ(d.action, HealthAction::kReinitialize);
  EXPECT_EQ(d.reason, "smoother diverged: velocity 41 m/s > 30");
}

TEST(HealthMonitor, GivesUpWhenReinitializingStopsHelping) {
  HealthMonitor m(params(1, 2));
  EXPECT_EQ(m.assess(false, false, "").action, HealthAction::kReinitialize);
  EXPECT_EQ(m.assess(false, false, "").action, HealthAction::kReinitialize);
  const HealthDecision d = m.assess(false, false, "");
  EXPECT_EQ(d.action, HealthAction::kGiveUp);
  EXPECT_EQ(d.health, Health::kFailed);
  EXPECT_NE(d.reason.find("after 2 re-initializations"), std::string::npos) << d.reason;
}

TEST(HealthMonitor, ATrustedScanBetweenReinitializationsKeepsItAlive) {
  HealthMonitor m(params(1, 1));
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(m.assess(false, false, "").action, HealthAction::kReinitialize) << i;
    EXPECT_EQ(m.assess(true, false, "").health, Health::kOk);
  }
}

TEST(HealthMonitor, ZeroAllowedReinitializationsFailsAtTheFirstNeed) {
  HealthMonitor m(params(2, 0));
  m.assess(false, false, "");
  EXPECT_EQ(m.assess(false, false, "").action, HealthAction::kGiveUp);
}

}  // namespace
}  // namespace emvlio::odometry
