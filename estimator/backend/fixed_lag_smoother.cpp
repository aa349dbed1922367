#include "estimator/backend/fixed_lag_smoother.hpp"

#include <cmath>
#include <deque>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "estimator/backend/factors.hpp"
#include "estimator/backend/marginalization.hpp"
#include "estimator/backend/window_state.hpp"

namespace emvlio::backend {

ImuFactor::ImuFactor(const imu::Preintegration& pre, const Eigen::Vector3d& g)
    : dt(pre.delta_t()),
      dq_lin(Eigen::Quaterniond(pre.delta().dR).normalized()),
      dv_lin(pre.delta().dv),
      dp_lin(pre.delta().dp),
      ba_lin(pre.linearization_bias().acc),
      bg_lin(pre.linearization_bias().gyro),
      gravity(g),
      dR_dbg(pre.dR_dbg()),
      dv_dba(pre.dv_dba()),
      dv_dbg(pre.dv_dbg()),
      dp_dba(pre.dp_dba()),
      dp_dbg(pre.dp_dbg()) {
  // Information of (preintegration, bias random walk over dt); a floor keeps it invertible
  // for very short intervals.
  Matrix15d cov = Matrix15d::Zero();
  cov.topLeftCorner<9, 9>() = pre.covariance();
  const auto& n = pre.noise();
  cov.block<3, 3>(9, 9).diagonal().setConstant(n.acc_random_walk * n.acc_random_walk * dt);
  cov.block<3, 3>(12, 12).diagonal().setConstant(n.gyro_random_walk * n.gyro_random_walk * dt);
  cov.diagonal().array() += 1e-12;
  const Matrix15d info = cov.inverse();
  sqrt_info = Eigen::LLT<Matrix15d>(0.5 * (info + info.transpose())).matrixL().transpose();
}

namespace {

struct Node : StateBlocks {
  bool has_measurement = false;
  PoseMeasurement measurement;
};

Eigen::Matrix<double, 6, 6> pose_sqrt_info(double sigma_m, double sigma_rad) {
  Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();
  S.diagonal() << 1 / sigma_m, 1 / sigma_m, 1 / sigma_m, 1 / sigma_rad, 1 / sigma_rad,
      1 / sigma_rad;
  return S;
}

}  // namespace

struct FixedLagSmoother::Impl {
  SmootherParams params;
  common::ImuParams imu;
  Eigen::Vector3d g;
  std::deque<std::unique_ptr<Node>> nodes;
  std::deque<ImuFactor> edges;  // edges[k] links nodes[k] and nodes[k + 1]
  LinearPrior prior;  // on nodes[0]
  common::NavState newest;
  PoseManifold manifold;

  ceres::CostFunction* pose_cost(const Node& n) const {
    PoseFactor f;
    f.p_meas = n.measurement.T_world_imu.translation();
    f.q_meas = Eigen::Quaterniond(n.measurement.T_world_imu.linear()).normalized();
    f.sqrt_info = measurement_sqrt_info(n.measurement, f.q_meas);
    return new ceres::AutoDiffCostFunction<PoseFactor, 6, 7>(new PoseFactor(f));
  }
  Eigen::Matrix<double, 6, 6> measurement_sqrt_info(const PoseMeasurement& m, const Eigen::Quaterniond& q) const;
  static ceres::CostFunction* imu_cost(const ImuFactor& f) {
    return new ceres::AutoDiffCostFunction<ImuFactor, 15, 7, 9, 7, 9>(new ImuFactor(f));
  }
  static ceres::Problem::Options problem_options() {
    ceres::Problem::Options o;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }

  void set_prior_from_sigmas(Node& n) {
    prior = diagonal_prior(n.blocks(), params.init.inverse_sigmas());
  }

  SmootherResult solve();
  void marginalize_oldest();
  std::string divergence_reason(const common::NavState& s) const;
};

// The pose factor's weight. A degenerate scan guided by the VIO is tight where it constrains the
// pose (P's range) and carries the VIO's value, at the guided sigmas, elsewhere: Lambda = P^T Lc P + (I - P)^T Ld (I - P) in the match's tangent
// (rho, phi), then in the factor's residual (p - p_m in the world, rotation in the body):
// r ~ (R_m rho, phi), so Lambda_r = M^T Lambda M with M = blockdiag(R_m^T, I).
Eigen::Matrix<double, 6, 6> FixedLagSmoother::Impl::measurement_sqrt_info(const PoseMeasurement& m,
                                                                         const Eigen::Quaterniond& q) const {
  using M6 = Eigen::Matrix<double, 6, 6>;
  const auto& p = params;
  const M6 tight = pose_sqrt_info(p.pose_sigma_m, p.pose_sigma_rad);
  const M6 loose = m.guided ? pose_sqrt_info(p.guided_pose_sigma_m, p.guided_pose_sigma_rad)
                            : pose_sqrt_info(p.degenerate_pose_sigma_m, p.degenerate_pose_sigma_rad);
  if (!m.degenerate) return tight;
  if (!m.guided || m.constrained_projection.isIdentity(0.0)) return loose;  // LIO only: as before
  const M6& P = m.constrained_projection;
  const M6 I = M6::Identity();
  const M6 info_xi = (tight * P).transpose() * (tight * P) + (loose * (I - P)).transpose() * (loose * (I - P));
  M6 Mt = M6::Identity();
  Mt.topLeftCorner<3, 3>() = q.toRotationMatrix().transpose();
  const M6 info_r = Mt.transpose() * info_xi * Mt;
  return Eigen::LLT<M6>(0.5 * (info_r + info_r.transpose())).matrixU();
}

SmootherResult FixedLagSmoother::Impl::solve() {
  ceres::Problem problem(problem_options());
  for (auto& n : nodes) {
    problem.AddParameterBlock(n->pose, 7, &manifold);
    problem.AddParameterBlock(n->sb, 9);
    if (n->has_measurement) problem.AddResidualBlock(pose_cost(*n), nullptr, n->pose);
  }
  problem.AddResidualBlock(new LinearPriorCost(prior), nullptr, prior.parameter_blocks());
  for (std::size_t k = 0; k < edges.size(); ++k) {
    Node& a = *nodes[k];
    Node& b = *nodes[k + 1];
    problem.AddResidualBlock(imu_cost(edges[k]), nullptr, a.pose, a.sb, b.pose, b.sb);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  options.max_num_iterations = params.max_iterations;
  options.num_threads = 1;  // determinism, and the machine is shared
  // Near-linear problem from a good guess: start close to Gauss-Newton.
  options.initial_trust_region_radius = 1e8;
  options.function_tolerance = 1e-5;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  SmootherResult r;
  r.iterations = static_cast<int>(summary.iterations.size());
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  newest = load(*nodes.back());
  r.state = newest;
  r.reason = divergence_reason(newest);
  r.diverged = !r.reason.empty();
  return r;
}

std::string FixedLagSmoother::Impl::divergence_reason(const common::NavState& s) const {
  return backend::divergence_reason(s, params.bounds);
}

// Schur complement of the oldest state out of the factors touching it (its prior, its pose
// factor and the IMU factor to the next state), leaving a linear prior on the next state
// (estimator/backend/marginalization.hpp, shared with the VIO).
void FixedLagSmoother::Impl::marginalize_oldest() {
  Node& x0 = *nodes[0];
  Node& x1 = *nodes[1];
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::vector<MarginalizationTerm> terms;
  auto add = [&](ceres::CostFunction* c, std::vector<double*> blocks) {
    costs.emplace_back(c);
    terms.push_back({c, nullptr, std::move(blocks)});
  };
  add(new LinearPriorCost(prior), prior.parameter_blocks());
  if (x0.has_measurement) add(pose_cost(x0), {x0.pose});
  add(imu_cost(edges[0]), {x0.pose, x0.sb, x1.pose, x1.sb});
  prior = marginalize(terms, x0.blocks(), x1.blocks());
  nodes.pop_front();
  edges.pop_front();
}

FixedLagSmoother::FixedLagSmoother(const SmootherParams& params, const common::ImuParams& imu)
    : impl_(std::make_unique<Impl>()) {
  impl_->params = params;
  impl_->imu = imu;
  impl_->g = Eigen::Vector3d(0.0, 0.0, -imu.gravity_mps2);
}

FixedLagSmoother::~FixedLagSmoother() = default;

void FixedLagSmoother::initialize(const common::NavState& state) {
  reset();
  auto n = std::make_unique<Node>();
  store(state, *n);
  impl_->set_prior_from_sigmas(*n);
  impl_->nodes.push_back(std::move(n));
  impl_->newest = load(*impl_->nodes.back());
}

bool FixedLagSmoother::initialized() const { return !impl_->nodes.empty(); }

void FixedLagSmoother::reset() {
  impl_->nodes.clear();
  impl_->edges.clear();
}

SmootherResult FixedLagSmoother::add(const imu::Preintegration& pre, const PoseMeasurement& pose) {
  if (!initialized()) throw std::logic_error("FixedLagSmoother::add before initialize");
  // Initial guess: the IMU prediction. It satisfies the (very confident) IMU factor, so the
  // solver starts from the small pose-factor mismatch instead of a huge IMU residual.
  common::NavState guess = pre.predict(impl_->newest, impl_->newest.bias, impl_->g);
  guess.stamp = pose.stamp;
  auto n = std::make_unique<Node>();
  store(guess, *n);
  n->has_measurement = true;
  n->measurement = pose;
  impl_->nodes.push_back(std::move(n));
  impl_->edges.emplace_back(pre, impl_->g);
  SmootherResult r = impl_->solve();
  if (!r.diverged && static_cast<int>(impl_->nodes.size()) > impl_->params.window_size)
    impl_->marginalize_oldest();
  return r;
}

const common::NavState& FixedLagSmoother::newest() const { return impl_->newest; }
int FixedLagSmoother::size() const { return static_cast<int>(impl_->nodes.size()); }
Eigen::Vector3d FixedLagSmoother::gravity() const { return impl_->g; }

}  // namespace emvlio::backend
