#pragma once
// Marginalization shared by the LIO's fixed-lag smoother and the multi-camera sliding-window
// VIO: the factors touching the states that leave a window are linearized at the current
// estimate (in the tangent space of each block), the leaving blocks are removed from the
// Gauss-Newton system by the Schur complement, and what is left becomes a linear prior on
// the blocks that stay:
//   H = J^T J, b = J^T r,   H' = H_kk - H_km H_mm^-1 H_mk,   b' = b_k - H_km H_mm^-1 b_m,
//   r_prior = S (x boxminus x_lin) + e,  S = L^1/2 V^T, e = L^-1/2 V^T b'  (H' = V L V^T)
// so that 0.5 |r_prior|^2 = 0.5 d^T H' d + b'^T d + const. Eigenvalues are floored, so
// directions the factors did not constrain stay (almost) free instead of singular.
// First-estimate Jacobians are not enforced: the prior's linearization point is fixed, the
// other factors relinearize (as VINS-Mono and LIO-SAM's iSAM2 smoother do).
#include <vector>

#include <Eigen/Core>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

namespace emvlio::backend {

// How a parameter block is perturbed: a pose (p, q x y z w; 7 ambient, 6 tangent, the right
// perturbation of factors.hpp) or a plain vector.
enum class BlockKind { kPose, kVector };

struct BlockSpec {
  double* block = nullptr;
  BlockKind kind = BlockKind::kVector;
  int size = 0;  // ambient size (7 for a pose)
  int tangent_size() const { return kind == BlockKind::kPose ? 6 : size; }
};

// A linear prior on some blocks, linearized at `linearization` (their values then).
struct LinearPrior {
  std::vector<BlockSpec> blocks;
  std::vector<std::vector<double>> linearization;  // one per block, ambient
  Eigen::MatrixXd S;  // rows x tangent dimension
  Eigen::VectorXd e;
  bool empty() const { return blocks.empty(); }
  int tangent_dim() const;
  std::vector<double*> parameter_blocks() const;  // in order, for AddResidualBlock
};

// A diagonal prior at the blocks' current values: r = diag(inverse_sigmas) (x boxminus x_now).
// inverse_sigmas has one entry per tangent dimension, blocks in order.
LinearPrior diagonal_prior(const std::vector<BlockSpec>& blocks, const Eigen::VectorXd& inverse_sigmas);

// One factor taking part in a marginalization (neither pointer owned).
struct MarginalizationTerm {
  const ceres::CostFunction* cost = nullptr;
  const ceres::LossFunction* loss = nullptr;  // may be null; applied as Ceres does
  std::vector<double*> blocks;
};

// The Schur complement of the first `marginalized_dim` variables out of (H, b).
struct LinearSystem {
  Eigen::MatrixXd H;
  Eigen::VectorXd b;
};
LinearSystem schur_complement(const LinearSystem& full, int marginalized_dim);

// (S, e) with S^T S = H and S^T e = b (eigenvalues floored at floor_ratio times the largest).
void factor_prior(const LinearSystem& system, double floor_ratio, Eigen::MatrixXd& S, Eigen::VectorXd& e);

// Marginalizes `marginalized` out of `terms`, linearized at the blocks' current values, into a
// prior on `kept`. Every block a term touches must be in exactly one of the two lists; throws
// std::invalid_argument otherwise. An empty `kept` gives an empty prior.
LinearPrior marginalize(const std::vector<MarginalizationTerm>& terms, const std::vector<BlockSpec>& marginalized,
                        const std::vector<BlockSpec>& kept);

// The prior as a Ceres residual on its blocks (in their order), with analytic Jacobians:
// d(x boxminus x_lin)/d(delta) = blockdiag(I, Jr^-1(phi)) for a pose, lifted to the ambient
// parameters as the reprojection factor does.
class LinearPriorCost : public ceres::CostFunction {
 public:
  explicit LinearPriorCost(LinearPrior prior);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const LinearPrior& prior() const { return prior_; }

 private:
  LinearPrior prior_;
};

}  // namespace emvlio::backend
