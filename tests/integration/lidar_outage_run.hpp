#pragma once
// A scenario run with every LiDAR scan dropped over [start_s, end_s) and all cameras, the
// health seen at every bridged pose, and the checks both outage tests make.
#include <gtest/gtest.h>

#include <cstdio>

#include "lio_scenario.hpp"

namespace emvlio::testing {

struct OutageRun {
  runner::RunResult run;
  eval::EvaluationResult evaluation;
  std::vector<std::pair<common::Timestamp, odometry::Health>> health;  // at each observed call
};

class HealthWatcher : public runner::RunObserver {
 public:
  explicit HealthWatcher(std::vector<std::pair<common::Timestamp, odometry::Health>>& out) : out_(out) {}
  void on_scans(const std::vector<odometry::ScanReport>&, const odometry::Odometry& odo,
                const runner::RunProgress&) override {
    out_.emplace_back(odo.snapshot()->stamp, odo.health());
  }

 private:
  std::vector<std::pair<common::Timestamp, odometry::Health>>& out_;
};

inline OutageRun run_with_outage(const std::string& scenario_name, double start_s, double end_s,
                                 const std::vector<io::ConfigOverride>& scenario_sets = {}) {
  const runner::RunConfig cfg = shipped_config();
  sim::ScenarioParams scenario = sim::load_scenario(scenario_name, scenario_sets);
  sim::FaultParams outage;
  outage.sensor = "lidar";
  outage.kind = sim::FaultKind::kDroppedScans;
  outage.start_s = start_s;
  outage.end_s = end_s;
  scenario.faults.push_back(outage);
  auto sim = std::make_shared<const sim::Simulation>(scenario, cfg.rig);
  auto source = sim::make_sim_source(sim);  // all cameras
  OutageRun out;
  HealthWatcher watcher(out.health);
  out.run = runner::run_estimator(*source, cfg.estimator, source->rig().cameras, &watcher);
  out.evaluation = eval::evaluate(sim->ground_truth(200.0), out.run.trajectory);
  return out;
}

// Everything but the accuracy bound, which each test states.
inline void expect_bridged(const OutageRun& r, double start_s, double end_s) {
  const auto& c = r.run.counters;
  std::size_t inside = 0;
  for (const auto& p : r.run.trajectory) {
    const double t = common::to_seconds(p.stamp);
    inside += t > start_s && t < end_s;
  }
  int degraded = 0, ok = 0;
  for (const auto& [stamp, h] : r.health) {
    const double t = common::to_seconds(stamp);
    if (t <= start_s + 0.5 || t >= end_s) continue;
    degraded += h == odometry::Health::kDegraded;
    ok += h == odometry::Health::kOk;
  }
  std::printf("outage %.0f-%.0f s: ATE %.4f m over %zu poses (%zu inside), outages %lld, bridged poses %lld, "
              "hand-backs %lld, VIO resets %lld, re-initializations %lld; health inside: %d degraded, %d ok\n",
              start_s, end_s, r.evaluation.ape.rmse, r.run.trajectory.size(), inside,
              static_cast<long long>(c.lidar_outages), static_cast<long long>(c.outage_frame_sets),
              static_cast<long long>(c.lio_handbacks_from_vio), static_cast<long long>(c.vio_resets),
              static_cast<long long>(c.reinitializations), degraded, ok);
  EXPECT_EQ(c.lidar_outages, 1);
  EXPECT_EQ(c.lio_handbacks_from_vio, 1);
  EXPECT_EQ(c.vio_resets, 0);
  EXPECT_EQ(c.reinitializations, 0);
  EXPECT_GE(inside, static_cast<std::size_t>(18.0 * (end_s - start_s)));  // the cameras' 20 Hz, less the detection
  EXPECT_GT(degraded, 100);
  EXPECT_EQ(ok, 0);
  EXPECT_EQ(r.run.final_health, odometry::Health::kOk);  // back after it
  for (std::size_t i = 1; i < r.run.trajectory.size(); ++i)
    ASSERT_GT(r.run.trajectory[i].stamp, r.run.trajectory[i - 1].stamp) << i;
}

}  // namespace emvlio::testing
