#include "estimator/backend/pose_graph.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <ceres/ceres.h>

#include <Eigen/Cholesky>

#include "estimator/backend/pose_graph_factor.hpp"

namespace emvlio::backend {
namespace {

using Block = PoseBlock;

bool finite(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

// The upper-triangular factor U with U^T U = information: r = U e gives r^T r = e^T I e.
common::Matrix6d sqrt_information(const common::Matrix6d& information) {
  const Eigen::LLT<common::Matrix6d> llt(information);
  return llt.matrixU();
}

RelativePoseFactor factor_of(const PoseGraphEdge& e) {
  return {e.T_from_to.translation(), Eigen::Quaterniond(e.T_from_to.linear()).normalized(),
          sqrt_information(e.information)};
}

// The whitened squared residual of an edge between its two nodes' blocks (no loss).
double chi2(const PoseGraphEdge& e, const Block& from, const Block& to) {
  const RelativePoseFactor f = factor_of(e);
  Eigen::Matrix<double, 6, 1> r;
  f(from.data(), to.data(), r.data());
  return r.squaredNorm();
}

double chi2(const PoseGraphEdge& e, const std::vector<Block>& blocks) {
  return chi2(e, blocks[static_cast<std::size_t>(e.from)], blocks[static_cast<std::size_t>(e.to)]);
}

struct SolveOutcome {
  ceres::Solver::Summary summary;
};

// One solve from `blocks` (updated in place) over the odometry edges and the active loops.
SolveOutcome solve(const std::vector<PoseGraphEdge>& edges, const std::vector<bool>& active,
                   const std::vector<PoseGraphGravityPrior>& priors, const PoseGraphParams& params,
                   std::vector<Block>& blocks) {
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  PoseManifold manifold;
  for (auto& b : blocks) problem.AddParameterBlock(b.data(), 7, &manifold);
  problem.SetParameterBlockConstant(blocks.front().data());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!active[i]) continue;
    const PoseGraphEdge& e = edges[i];
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseFactor, 6, 7, 7>(new RelativePoseFactor(factor_of(e)));
    ceres::LossFunction* loss =
        e.loop && params.loop_cauchy_scale > 0.0 ? new ceres::CauchyLoss(params.loop_cauchy_scale) : nullptr;
    problem.AddResidualBlock(cost, loss, blocks[static_cast<std::size_t>(e.from)].data(),
                             blocks[static_cast<std::size_t>(e.to)].data());
  }
  for (const PoseGraphGravityPrior& g : priors)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GravityPriorFactor, 3, 7>(
                                 new GravityPriorFactor{g.up_in_node, 1.0 / g.sigma_rad}),
                             nullptr, blocks[static_cast<std::size_t>(g.node)].data());
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
                                   ? ceres::SPARSE_NORMAL_CHOLESKY
                                   : ceres::DENSE_NORMAL_CHOLESKY;
  options.max_num_iterations = params.max_iterations;
  options.initial_trust_region_radius = 1e8;  // close to Gauss-Newton: odometry starts near the answer
  options.num_threads = 1;  // deterministic
  options.logging_type = ceres::SILENT;
  options.function_tolerance = 1e-8;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-8;
  SolveOutcome out;
  ceres::Solve(options, &problem, &out.summary);
  return out;
}

}  // namespace

int PoseGraph::add_node(const Eigen::Isometry3d& T_world_node) {
  if (!finite(T_world_node)) throw std::invalid_argument("PoseGraph: node " + std::to_string(poses_.size()) + " is not finite");
  poses_.push_back(T_world_node);
  return static_cast<int>(poses_.size()) - 1;
}

int PoseGraph::add_edge(PoseGraphEdge edge) {
  const std::string what = std::string("PoseGraph: ") + (edge.loop ? "loop" : "odometry") + " edge " +
                           std::to_string(edge.from) + " -> " + std::to_string(edge.to);
  const int n = static_cast<int>(poses_.size());
  if (edge.from < 0 || edge.to < 0 || edge.from >= n || edge.to >= n) throw std::invalid_argument(what + ": unknown node");
  if (edge.from == edge.to) throw std::invalid_argument(what + ": joins a node to itself");
  if (!finite(edge.T_from_to)) throw std::invalid_argument(what + ": transform is not finite");
  const common::Matrix6d& I = edge.information;
  const Eigen::LLT<common::Matrix6d> llt(I);
  if (!I.allFinite() || (I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, I.cwiseAbs().maxCoeff()) ||
      llt.info() != Eigen::Success || !common::Matrix6d(llt.matrixU()).allFinite())
    throw std::invalid_argument(what + ": information is not symmetric positive definite");
  edges_.push_back(std::move(edge));
  return static_cast<int>(edges_.size()) - 1;
}

int PoseGraph::add_odometry(int from, int to, const Eigen::Isometry3d& T_from_to, const common::Matrix6d& information) {
  return add_edge({from, to, T_from_to, information, false});
}

int PoseGraph::add_loop(int from, int to, const Eigen::Isometry3d& T_from_to, const common::Matrix6d& information) {
  return add_edge({from, to, T_from_to, information, true});
}

double PoseGraph::edge_chi2(int edge) const {
  const PoseGraphEdge& e = edges_.at(static_cast<std::size_t>(edge));
  return chi2(e, to_pose_block(poses_.at(static_cast<std::size_t>(e.from))), to_pose_block(poses_.at(static_cast<std::size_t>(e.to))));
}

void PoseGraph::add_gravity_prior(int node, const Eigen::Isometry3d& T_world_node_odometry, double sigma_rad) {
  const std::string what = "PoseGraph: gravity prior on node " + std::to_string(node);
  if (node < 0 || node >= static_cast<int>(poses_.size())) throw std::invalid_argument(what + ": unknown node");
  if (!finite(T_world_node_odometry)) throw std::invalid_argument(what + ": pose is not finite");
  if (!(sigma_rad > 0.0) || !std::isfinite(sigma_rad)) throw std::invalid_argument(what + ": sigma must be positive");
  const Eigen::Vector3d up = T_world_node_odometry.linear().transpose() * Eigen::Vector3d::UnitZ();
  gravity_priors_.push_back({node, up.normalized(), sigma_rad});
}

// Solves; while the worst remaining loop is beyond loop_rejection_chi2, rejects it and solves
// again from the initial poses (a rejected loop's pull must not stay in the answer).
PoseGraphResult PoseGraph::optimize() {
  const auto start = std::chrono::steady_clock::now();
  PoseGraphResult result;
  if (poses_.size() < 2) {
    result.converged = true;
    return result;
  }
  std::vector<Block> initial;
  for (const auto& T : poses_) initial.push_back(to_pose_block(T));
  std::vector<bool> active(edges_.size(), true);
  std::vector<Block> blocks;
  for (;;) {
    blocks = initial;
    const SolveOutcome out = solve(edges_, active, gravity_priors_, params_, blocks);
    ++result.solves;
    result.iterations += static_cast<int>(out.summary.iterations.size());
    result.converged = out.summary.termination_type == ceres::CONVERGENCE;
    result.initial_cost = out.summary.initial_cost;
    result.final_cost = out.summary.final_cost;
    result.message = out.summary.BriefReport();
    int worst = -1;
    double worst_chi2 = params_.loop_rejection_chi2;
    for (std::size_t i = 0; i < edges_.size(); ++i) {
      if (!edges_[i].loop || !active[i]) continue;
      const double c = chi2(edges_[i], blocks);
      if (c > worst_chi2) worst_chi2 = c, worst = static_cast<int>(i);
    }
    if (worst < 0) break;
    active[static_cast<std::size_t>(worst)] = false;
    result.loops.push_back({worst, false, worst_chi2});
  }
  for (std::size_t i = 0; i < edges_.size(); ++i)
    if (edges_[i].loop && active[i]) result.loops.push_back({static_cast<int>(i), true, chi2(edges_[i], blocks)});
  std::sort(result.loops.begin(), result.loops.end(), [](const LoopVerdict& a, const LoopVerdict& b) { return a.edge < b.edge; });
  for (std::size_t i = 0; i < poses_.size(); ++i) poses_[i] = from_pose_block(blocks[i]);
  result.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace emvlio::backend
