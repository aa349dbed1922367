#pragma once
// Loop closure over the LIO's keyframes (issue #17): every keyframe becomes a pose-graph node
// joined to the previous one by its odometry; a revisit is found by Scan Context (on the
// keyframe's points levelled by its roll and pitch) or, as LIO-SAM does, by the nearest older
// keyframe within radius_search_m of the corrected pose; each candidate is verified by the
// project's own scan matcher (the keyframe's features against the candidate's neighbouring
// keyframes) and becomes a loop edge only with verdict ok and an RMS residual within
// max_rms_m. The graph is then solved (backend::PoseGraph, which also rejects loops that
// contradict the rest). The odometry itself is never changed: corrected poses are asked for.
//
// In a run it works on a thread of its own (loop_closure_worker.hpp). Not yet: the ikd-Tree
// re-anchored after a correction (the LIO keeps its causal map; the run layer writes the
// corrected trajectory and the loops).
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "estimator/backend/pose_graph.hpp"
#include "estimator/common/point.hpp"
#include "estimator/common/time.hpp"
#include "estimator/map/map_params.hpp"
#include "estimator/registration/scan_context.hpp"
#include "estimator/registration/scan_match_params.hpp"

namespace emvlio::odometry {

// Off by default until the campus world shows what it corrects and an hour's memory is
// measured (issue #17); `lio.loop_closure.enabled: true` turns it on.
struct LoopClosureParams {
  bool enabled = false;
  registration::ScanContextParams scan_context;
  double radius_search_m = 5.0;     // LIO-SAM's historyKeyframeSearchRadius (15 m there)
  double min_time_gap_s = 30.0;     // a candidate is at least this much older
  // A keyframe looks for a loop only this long after the last one that looked (LIO-SAM's
  // loopClosureFrequency, 1 Hz): consecutive keyframes would find the same place, and the
  // search and its verifying match are the loop closure's main cost (74 ms a keyframe on
  // quad_medium, 13 % of a core at a walk's 1.8 keyframes/s).
  double search_interval_s = 1.0;
  int submap_keyframes = 5;         // the candidate's neighbours either side form its map
  double max_rms_m = 0.1;           // the verifying match's fitness bound
  // A verified loop must agree with the graph: the correction it asks of the newest keyframe
  // (against the pose the graph predicts from the candidate) within max_correction_m plus
  // max_correction_per_m of the path between the two. Repetitive scenes (the quad's alike
  // facades) give matches that converge 20-30 m away with an ok verdict.
  double max_correction_m = 1.0;
  double max_correction_per_m = 0.05;
  double odometry_sigma_m = 0.02;   // per odometry edge
  double odometry_sigma_rad = 0.002;
  double loop_sigma_m = 0.02;
  double loop_sigma_rad = 0.002;
  // Each keyframe's roll and pitch held to the odometry's within this sigma (0: off): gravity
  // makes them observable to the LIO, so a loop's correction must not be bought with a tilt.
  // Without it, campus_loop's loops (all on the south street) tilted the rest of the walk by
  // 0.35 deg and raised the north street 1.1 m (docs/BENCHMARKS.md "Loop closure").
  double gravity_sigma_rad = 0.1 * M_PI / 180.0;
  // A new loop re-solves the graph only when it disagrees with it: its chi2 at the current
  // poses above this (0: every loop solves). An hour of laps round one courtyard finds a loop
  // at nearly every keyframe, and a solve's cost grows with the graph; loops that agree
  // change the answer by less than their noise and wait for the next solve.
  double solve_min_chi2 = 6.0;
  backend::PoseGraphParams graph;

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled);
    v.section("scan_context", scan_context);
    v.field("radius_search_m", radius_search_m, common::Limits<double>{0.0, 1000.0});
    v.field("min_time_gap_s", min_time_gap_s, common::Limits<double>{0.0, 1e6});
    v.field("search_interval_s", search_interval_s, common::Limits<double>{0.0, 1e6});
    v.field("submap_keyframes", submap_keyframes, common::Limits<int>{0, 1000});
    v.field("max_rms_m", max_rms_m, common::Limits<double>{1e-4, 10.0});
    v.field("max_correction_m", max_correction_m, common::Limits<double>{0.0, 1e6});
    v.field("max_correction_per_m", max_correction_per_m, common::Limits<double>{0.0, 100.0});
    v.field("odometry_sigma_m", odometry_sigma_m, common::Limits<double>{1e-6, 100.0});
    v.field("odometry_sigma_rad", odometry_sigma_rad, common::Limits<double>{1e-8, 10.0});
    v.field("loop_sigma_m", loop_sigma_m, common::Limits<double>{1e-6, 100.0});
    v.field("loop_sigma_rad", loop_sigma_rad, common::Limits<double>{1e-8, 10.0});
    v.degrees("gravity_sigma_deg", gravity_sigma_rad, common::Limits<double>{0.0, 90.0});
    v.field("solve_min_chi2", solve_min_chi2, common::Limits<double>{0.0, 1e12});
    v.section("graph", graph);
  }
};

struct LoopRecord {
  int from = 0, to = 0;  // older keyframe, newer keyframe
  common::Timestamp from_stamp = 0, to_stamp = 0;
  Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();
  std::string source;     // scan_context | radius
  double scan_context_distance = 1.0;
  double rms_m = 0.0;     // of the verifying match
  double inlier_fraction = 0.0;
  double min_relative_eigenvalue = 0.0;  // the match's weakest direction (scaled, in [0, ~1])
  bool accepted = true;   // false: rejected by the graph as inconsistent
};

class LoopClosure {
 public:
  // `match` and `map` as the LIO's own scan matching uses them; edge_leaf_m the edge map's
  // voxel (lio.keyframes.edge_leaf_m).
  LoopClosure(LoopClosureParams params, registration::ScanMatchParams match, map::MapParams map, double edge_leaf_m);

  // A new keyframe: its causal (odometry) pose and its features in the IMU frame. Returns the
  // loops it closed (verified, before the graph's own check), empty when none.
  std::vector<LoopRecord> add_keyframe(common::Timestamp stamp, const Eigen::Isometry3d& T_world_imu,
                                       const common::PointVector& edges, const common::PointVector& planar);

  std::size_t keyframes() const { return keyframes_.size(); }
  // The corrected pose of keyframe k (its odometry pose before the first loop).
  Eigen::Isometry3d corrected(std::size_t k) const;
  // Keyframe k's pose as the odometry gave it.
  const Eigen::Isometry3d& odometry_pose(std::size_t k) const { return keyframes_.at(k).T_odometry; }
  // A pose of the odometry at `stamp`, corrected like the newest keyframe at or before it.
  Eigen::Isometry3d correct(common::Timestamp stamp, const Eigen::Isometry3d& T_world_imu_odometry) const;
  const std::vector<LoopRecord>& loops() const { return loops_; }
  const backend::PoseGraph& graph() const { return graph_; }
  // Every keyframe's features at its corrected pose, voxel-downsampled at leaf_m: the map
  // the loops correct (world frame).
  common::PointVector corrected_map(float leaf_m) const;
  int candidates_tried() const { return candidates_tried_; }
  // Solves the graph if loops were added since the last solve (they agreed with it and waited:
  // solve_min_chi2); the end of a run calls it so that the answer has every loop. True if it
  // solved.
  bool solve_pending();
  int solves() const { return static_cast<int>(solve_ms_.size()); }
  const std::vector<double>& solve_ms() const { return solve_ms_; }  // wall time of each solve
  double search_ms() const { return search_ms_; }  // wall time finding and verifying candidates

 private:
  struct Keyframe {
    common::Timestamp stamp = 0;
    Eigen::Isometry3d T_odometry = Eigen::Isometry3d::Identity();
    common::PointVector edges, planar;
    double path_m = 0.0;  // odometry path length from the first keyframe
  };
  struct Candidate {
    std::size_t index = 0;
    Eigen::Isometry3d T_world_guess = Eigen::Isometry3d::Identity();  // the new keyframe's pose
    std::string source;
    double distance = 1.0;
  };
  std::vector<Candidate> candidates(const Keyframe& kf, const registration::ScanContext& sc) const;
  std::optional<LoopRecord> verify(std::size_t newest, const Candidate& c) const;
  std::optional<LoopRecord> first_verified_loop(std::size_t newest, const registration::ScanContext& sc);
  void solve();

  LoopClosureParams params_;
  registration::ScanMatchParams match_params_;
  map::MapParams map_params_;
  double edge_leaf_m_ = 0.2;
  std::vector<Keyframe> keyframes_;
  registration::ScanContextDatabase places_;
  backend::PoseGraph graph_;
  std::vector<LoopRecord> loops_;
  int candidates_tried_ = 0;
  std::vector<double> solve_ms_;
  double search_ms_ = 0.0;
  std::optional<common::Timestamp> last_search_;  // the newest keyframe that looked for a loop
  std::size_t loops_solved_ = 0;  // loops_ before this index took part in a solve
};

}  // namespace emvlio::odometry
