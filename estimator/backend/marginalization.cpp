#include "estimator/backend/marginalization.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "estimator/backend/reprojection_factor.hpp"
#include "estimator/common/lie.hpp"

namespace emvlio::backend {

int total_tangent(const std::vector<BlockSpec>& blocks) {
  int n = 0;
  for (const auto& b : blocks) n += b.tangent_size();
  return n;
}

int LinearPrior::tangent_dim() const { return total_tangent(blocks); }

std::vector<double*> LinearPrior::parameter_blocks() const {
  std::vector<double*> out;
  for (const auto& b : blocks) out.push_back(b.block);
  return out;
}

namespace {

std::vector<std::vector<double>> current_values(const std::vector<BlockSpec>& blocks) {
  std::vector<std::vector<double>> out;
  for (const auto& b : blocks) out.emplace_back(b.block, b.block + b.size);
  return out;
}

// x boxminus x_lin of one block, and its Jacobian w.r.t. the tangent perturbation of x.
Eigen::VectorXd block_minus(const BlockSpec& spec, const double* x, const std::vector<double>& lin,
                            Eigen::MatrixXd* jacobian) {
  const int n = spec.tangent_size();
  Eigen::VectorXd d(n);
  if (jacobian) jacobian->setIdentity(n, n);
  if (spec.kind == BlockKind::kVector) {
    for (int i = 0; i < n; ++i) d[i] = x[i] - lin[i];
    return d;
  }
  const Eigen::Quaterniond q = Eigen::Map<const Eigen::Quaterniond>(x + 3).normalized();
  const Eigen::Quaterniond q_lin = Eigen::Map<const Eigen::Quaterniond>(lin.data() + 3).normalized();
  for (int i = 0; i < 3; ++i) d[i] = x[i] - lin[i];
  const Eigen::Vector3d phi = common::so3_log((q_lin.conjugate() * q).toRotationMatrix());
  d.tail<3>() = phi;
  if (jacobian) jacobian->bottomRightCorner<3, 3>() = common::so3_right_jacobian_inverse(phi);
  return d;
}

// The Jacobian w.r.t. the tangent of a pose block from the ambient one: J_amb * PlusJacobian,
// PlusJacobian = blockdiag(I, M) with M = 1/2 [q_w I + [q_v]x; -q_v^T] (x y z w order), the
// derivative of q Exp(d_phi) at d_phi = 0.
Eigen::MatrixXd tangent_jacobian(const BlockSpec& spec, const double* x, const Eigen::MatrixXd& J_amb) {
  if (spec.kind == BlockKind::kVector) return J_amb;
  const Eigen::Quaterniond q = Eigen::Map<const Eigen::Quaterniond>(x + 3);
  Eigen::Matrix<double, 4, 3> M;
  M.topRows<3>() = 0.5 * (q.w() * Eigen::Matrix3d::Identity() + common::hat(q.vec()));
  M.row(3) = -0.5 * q.vec().transpose();
  Eigen::MatrixXd J(J_amb.rows(), 6);
  J.leftCols(3) = J_amb.leftCols(3);
  J.rightCols(3) = J_amb.rightCols(4) * M;
  return J;
}

// A robust loss applied to (r, J) as Ceres' solver sees it (its Corrector): with s = |r|^2 and
// rho', rho'', r <- sqrt(rho') / (1 - a) r and J <- sqrt(rho') (I - a r r^T / s) J, where
// a solves a^2/2 - a = s rho''/rho' (a = 0 when rho'' <= 0, as for Huber).
void apply_loss(const ceres::LossFunction* loss, Eigen::VectorXd& r, std::vector<Eigen::MatrixXd>& J) {
  if (!loss) return;
  const double sq = r.squaredNorm();
  double rho[3];
  loss->Evaluate(sq, rho);
  const double sqrt_rho1 = std::sqrt(rho[1]);
  double alpha = 0.0;
  if (sq > 0.0 && rho[2] > 0.0) alpha = 1.0 - std::sqrt(1.0 + 2.0 * sq * rho[2] / rho[1]);
  for (auto& Jk : J) Jk = sqrt_rho1 * (Jk - (alpha / (sq > 0 ? sq : 1.0)) * r * (r.transpose() * Jk));
  r *= sqrt_rho1 / (1.0 - alpha);
}

struct Column {
  int offset = 0;
  const BlockSpec* spec = nullptr;
};

// H = sum J^T J, b = sum J^T r over the terms, in the tangent columns of `order`, term by term
// (each term touches few blocks, so nothing of the size rows x columns is ever formed).
LinearSystem normal_equations(const std::vector<MarginalizationTerm>& terms, const std::vector<BlockSpec>& order) {
  std::map<const double*, Column> columns;
  int n = 0;
  for (const auto& b : order) {
    columns[b.block] = {n, &b};
    n += b.tangent_size();
  }
  LinearSystem sys{Eigen::MatrixXd::Zero(n, n), Eigen::VectorXd::Zero(n)};
  for (const auto& t : terms) {
    const int rows = t.cost->num_residuals();
    std::vector<std::vector<double>> amb(t.blocks.size());
    std::vector<double*> jac_ptrs;
    for (std::size_t k = 0; k < t.blocks.size(); ++k) {
      amb[k].assign(static_cast<std::size_t>(rows) * columns.at(t.blocks[k]).spec->size, 0.0);
      jac_ptrs.push_back(amb[k].data());
    }
    Eigen::VectorXd r(rows);
    if (!t.cost->Evaluate(t.blocks.data(), r.data(), jac_ptrs.data()))
      throw std::runtime_error("marginalize: a factor failed to evaluate");
    std::vector<Eigen::MatrixXd> J;
    for (std::size_t k = 0; k < t.blocks.size(); ++k) {
      const BlockSpec& spec = *columns.at(t.blocks[k]).spec;
      const Eigen::MatrixXd J_amb =
          Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(amb[k].data(), rows, spec.size);
      J.push_back(tangent_jacobian(spec, t.blocks[k], J_amb));
    }
    apply_loss(t.loss, r, J);
    for (std::size_t a = 0; a < J.size(); ++a) {
      const Column& ca = columns.at(t.blocks[a]);
      sys.b.segment(ca.offset, J[a].cols()) += J[a].transpose() * r;
      for (std::size_t c = 0; c < J.size(); ++c) {
        const Column& cc = columns.at(t.blocks[c]);
        sys.H.block(ca.offset, cc.offset, J[a].cols(), J[c].cols()) += J[a].transpose() * J[c];
      }
    }
  }
  return sys;
}

void check_blocks(const std::vector<MarginalizationTerm>& terms, const std::vector<BlockSpec>& all) {
  std::map<const double*, int> seen;
  for (const auto& b : all)
    if (++seen[b.block] > 1) throw std::invalid_argument("marginalize: a block is listed twice");
  for (const auto& t : terms)
    for (const double* p : t.blocks)
      if (!seen.count(p)) throw std::invalid_argument("marginalize: a term touches a block in neither list");
}


}  // namespace

LinearPrior diagonal_prior(const std::vector<BlockSpec>& blocks, const Eigen::VectorXd& inverse_sigmas) {
  LinearPrior p;
  p.blocks = blocks;
  p.linearization = current_values(blocks);
  if (inverse_sigmas.size() != p.tangent_dim())
    throw std::invalid_argument("diagonal_prior: one inverse sigma per tangent dimension");
  p.S = inverse_sigmas.asDiagonal();
  p.e = Eigen::VectorXd::Zero(inverse_sigmas.size());
  return p;
}

LinearSystem schur_complement(const LinearSystem& full, int m) {
  const int k = static_cast<int>(full.H.rows()) - m;
  const Eigen::LDLT<Eigen::MatrixXd> Hmm(full.H.topLeftCorner(m, m));
  const Eigen::MatrixXd Hkm = full.H.bottomLeftCorner(k, m);
  LinearSystem out;
  out.H = full.H.bottomRightCorner(k, k) - Hkm * Hmm.solve(full.H.topRightCorner(m, k));
  out.b = full.b.tail(k) - Hkm * Hmm.solve(full.b.head(m));
  return out;
}

void factor_prior(const LinearSystem& system, double floor_ratio, Eigen::MatrixXd& S, Eigen::VectorXd& e) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (system.H + system.H.transpose()));
  const double floor = floor_ratio * std::max(1.0, es.eigenvalues().maxCoeff());
  const Eigen::VectorXd lambda = es.eigenvalues().cwiseMax(floor);
  const Eigen::MatrixXd Vt = es.eigenvectors().transpose();
  S = lambda.cwiseSqrt().asDiagonal() * Vt;
  e = lambda.cwiseSqrt().cwiseInverse().asDiagonal() * (Vt * system.b);
}

LinearPrior marginalize(const std::vector<MarginalizationTerm>& terms, const std::vector<BlockSpec>& marginalized,
                        const std::vector<BlockSpec>& kept) {
  std::vector<BlockSpec> order = marginalized;
  order.insert(order.end(), kept.begin(), kept.end());
  check_blocks(terms, order);
  LinearPrior prior;
  if (kept.empty()) return prior;
  const LinearSystem reduced = schur_complement(normal_equations(terms, order), total_tangent(marginalized));
  prior.blocks = kept;
  prior.linearization = current_values(kept);
  factor_prior(reduced, 1e-8, prior.S, prior.e);
  return prior;
}

LinearPriorCost::LinearPriorCost(LinearPrior prior) : prior_(std::move(prior)) {
  if (prior_.S.cols() != prior_.tangent_dim() || prior_.S.rows() != prior_.e.size())
    throw std::invalid_argument("LinearPriorCost: S and e do not match the blocks");
  set_num_residuals(static_cast<int>(prior_.e.size()));
  for (const auto& b : prior_.blocks) mutable_parameter_block_sizes()->push_back(b.size);
}

bool LinearPriorCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const int n = prior_.tangent_dim();
  Eigen::VectorXd d(n);
  std::vector<Eigen::MatrixXd> D(prior_.blocks.size());
  int offset = 0;
  for (std::size_t k = 0; k < prior_.blocks.size(); ++k) {
    const BlockSpec& spec = prior_.blocks[k];
    d.segment(offset, spec.tangent_size()) =
        block_minus(spec, parameters[k], prior_.linearization[k], jacobians ? &D[k] : nullptr);
    offset += spec.tangent_size();
  }
  const int rows = static_cast<int>(prior_.e.size());
  Eigen::Map<Eigen::VectorXd>(residuals, rows) = prior_.S * d + prior_.e;
  if (!jacobians) return true;
  offset = 0;
  for (std::size_t k = 0; k < prior_.blocks.size(); ++k) {
    const BlockSpec& spec = prior_.blocks[k];
    const int t = spec.tangent_size();
    if (jacobians[k]) {
      const Eigen::MatrixXd J_tan = prior_.S.middleCols(offset, t) * D[k];
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[k], rows, spec.size);
      if (spec.kind == BlockKind::kVector) J = J_tan;
      else
        for (int row = 0; row < rows; ++row)
          J.row(row) = lift_to_ambient(Eigen::Matrix<double, 1, 6>(J_tan.row(row)), parameters[k]);
    }
    offset += t;
  }
  return true;
}

}  // namespace emvlio::backend
