#pragma once
// A global pose graph over keyframes (issue #17, deliver 3): odometry edges between
// consecutive keyframes and loop edges between revisits, each a relative pose T_from_to with
// its 6x6 information in the tangent (rho, phi) of the right perturbation T_from_to exp(xi),
// the same tangent as a scan match's Hessian. Solved by Ceres (pose_graph.cpp) with the first
// node fixed (the gauge), one thread (deterministic).
//
// One wrong loop must not bend the graph: after each solve the loop whose whitened squared
// residual is largest is rejected when it exceeds loop_rejection_chi2 (a chi-square bound of 6
// degrees of freedom); the graph is then solved again from the initial poses without it, until
// every remaining loop agrees. Loops are plain least squares by default: before the solve a
// true loop after real drift is hundreds of sigmas off (1.6 m against 1 cm in the tests), and a
// robust loss (loop_cauchy_scale > 0) would give it almost no weight, so it would never pull
// the graph and then be rejected itself.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "estimator/common/lie.hpp"
#include "estimator/common/params.hpp"

namespace emvlio::backend {

struct PoseGraphParams {
  int max_iterations = 100;           // Levenberg-Marquardt iterations per solve
  double loop_cauchy_scale = 0.0;     // Cauchy loss on loops, in whitened units; 0: none
  // chi2(6) at 99.9 %: a loop this far off after the solve contradicts the rest of the graph.
  double loop_rejection_chi2 = 22.46;

  template <class V>
  void visit(V& v) {
    v.field("max_iterations", max_iterations, common::Limits<int>{1, 100000});
    v.field("loop_cauchy_scale", loop_cauchy_scale, common::Limits<double>{0.0, 1e6});
    v.field("loop_rejection_chi2", loop_rejection_chi2, common::Limits<double>{0.0, 1e12});
  }
};

struct PoseGraphEdge {
  int from = 0, to = 0;
  Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();
  common::Matrix6d information = common::Matrix6d::Identity();
  bool loop = false;
};

struct PoseGraphGravityPrior {
  int node = 0;
  Eigen::Vector3d up_in_node = Eigen::Vector3d::UnitZ();  // the world's up in the node frame
  double sigma_rad = 1.0;
};

struct LoopVerdict {
  int edge = 0;          // index into PoseGraph::edges()
  bool accepted = true;  // false: rejected as inconsistent with the graph
  double chi2 = 0.0;     // whitened squared residual after the last solve it took part in
};

struct PoseGraphResult {
  bool converged = false;  // the last solve reported convergence
  int solves = 0;          // 1 + loops rejected
  int iterations = 0;      // summed over the solves
  double initial_cost = 0.0, final_cost = 0.0;  // of the last solve (Ceres' 1/2 sum r^2)
  double solve_ms = 0.0;
  std::vector<LoopVerdict> loops;
  std::string message;     // Ceres' report of the last solve
};

class PoseGraph {
 public:
  explicit PoseGraph(PoseGraphParams params = {}) : params_(params) {}

  // Returns the node's id (0, 1, ...). Throws std::invalid_argument for a non-finite pose.
  int add_node(const Eigen::Isometry3d& T_world_node);
  // Throws std::invalid_argument for an unknown node, from == to, a non-finite transform or an
  // information matrix that is not symmetric positive definite. Returns the edge's index.
  int add_odometry(int from, int to, const Eigen::Isometry3d& T_from_to, const common::Matrix6d& information);
  int add_loop(int from, int to, const Eigen::Isometry3d& T_from_to, const common::Matrix6d& information);

  // Holds node's roll and pitch to T_world_node_odometry's within sigma_rad (yaw and position
  // free): GravityPriorFactor.
  void add_gravity_prior(int node, const Eigen::Isometry3d& T_world_node_odometry, double sigma_rad);

  // Optimizes every node but node 0 and writes the result into the poses.
  PoseGraphResult optimize();
  // Edge's whitened squared residual at the current poses (no loss): how far a new loop is
  // from what the graph already says.
  double edge_chi2(int edge) const;

  std::size_t size() const { return poses_.size(); }
  const Eigen::Isometry3d& pose(int id) const { return poses_.at(static_cast<std::size_t>(id)); }
  const std::vector<Eigen::Isometry3d>& poses() const { return poses_; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  const PoseGraphParams& params() const { return params_; }

 private:
  int add_edge(PoseGraphEdge edge);

  PoseGraphParams params_;
  std::vector<Eigen::Isometry3d> poses_;
  std::vector<PoseGraphEdge> edges_;
  std::vector<PoseGraphGravityPrior> gravity_priors_;
};

}  // namespace emvlio::backend
