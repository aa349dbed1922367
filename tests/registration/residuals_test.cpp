#include "estimator/registration/residuals.hpp"

#include <random>

#include <gtest/gtest.h>

#include "estimator/registration/feature_fit.hpp"
#include "tests/registration/grid_map.hpp"

namespace emvlio::registration {
namespace {

Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  common::Vector6d xi;
  for (int i = 0; i < 6; ++i) xi(i) = n(rng);
  return common::se3_exp(xi);
}

// Central differences of f(T exp(xi)) over the six coordinates of xi.
template <int Rows, class F>
Eigen::Matrix<double, Rows, 6> numeric_jacobian(F f, const Eigen::Isometry3d& T) {
  Eigen::Matrix<double, Rows, 6> J;
  const double h = 1e-6;
  for (int i = 0; i < 6; ++i) {
    common::Vector6d d = common::Vector6d::Zero();
    d(i) = h;
    J.col(i) = (f(T * common::se3_exp(d)) - f(T * common::se3_exp(-d))) / (2 * h);
  }
  return J;
}

TEST(Residuals, PlaneJacobianMatchesNumericDifferentiation) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 5.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d T = random_pose(rng);
    Plane plane{Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized(), n(rng)};
    const Eigen::Vector3d p(n(rng), n(rng), n(rng));
    Jacobian1x6 J;
    plane_residual(plane, T, p, &J);
    const auto Jn = numeric_jacobian<1>(
        [&](const Eigen::Isometry3d& X) { return Eigen::Matrix<double, 1, 1>(plane_residual(plane, X, p)); }, T);
    EXPECT_LT((J - Jn).norm(), 1e-6 * (1 + J.norm())) << J << "\n" << Jn;
  }
}

TEST(Residuals, LineJacobianMatchesNumericDifferentiation) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0.0, 5.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d T = random_pose(rng);
    Line line{Eigen::Vector3d(n(rng), n(rng), n(rng)), Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized()};
    const Eigen::Vector3d p(n(rng), n(rng), n(rng));
    Jacobian3x6 J;
    line_residual(line, T, p, &J);
    const auto Jn = numeric_jacobian<3>([&](const Eigen::Isometry3d& X) { return line_residual(line, X, p); }, T);
    EXPECT_LT((J - Jn).norm(), 1e-6 * (1 + J.norm()));
  }
}

TEST(Residuals, LineResidualNormIsTheDistance) {
  const Line line{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::UnitZ()};
  const Eigen::Vector3d p(4, 6, -10);
  EXPECT_NEAR(line_residual(line, Eigen::Isometry3d::Identity(), p).norm(), 5.0, 1e-12);
}

std::vector<map::Neighbor> as_neighbors(const std::vector<Eigen::Vector3f>& pts) {
  std::vector<map::Neighbor> out;
  for (const auto& p : pts) out.push_back({p, 0.f});
  return out;
}

TEST(FeatureFit, PlaneAndLineValidity) {
  const auto plane_pts = as_neighbors({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}, {0.5f, 0.5f, 1.05f}});
  const auto plane = fit_plane(plane_pts, 0.2);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(std::abs(plane->normal.z()), 1.0, 1e-2);
  EXPECT_NEAR(std::abs(plane->offset), 1.01, 1e-2);
  // A bump of 0.5 m breaks the 0.2 m plane test.
  EXPECT_FALSE(fit_plane(as_neighbors({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5f, 0.5f, 0.5f}}), 0.2));
  // Collinear points are a line, not a plane.
  const auto line_pts = as_neighbors({{0, 0, 0}, {0.2f, 0, 0}, {0.4f, 0.01f, 0}, {0.6f, 0, 0}, {0.8f, 0, 0.01f}});
  EXPECT_FALSE(fit_plane(line_pts, 0.2));
  const auto line = fit_line(line_pts, 3.0);
  ASSERT_TRUE(line);
  EXPECT_NEAR(std::abs(line->direction.x()), 1.0, 1e-3);
  EXPECT_FALSE(fit_line(plane_pts, 3.0));
}

TEST(GridMap, KnnMatchesBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-5.f, 5.f);
  common::PointVector pts(2000);
  for (auto& p : pts) p = common::Point(u(rng), u(rng), u(rng));
  testing::GridMap grid(0.7f);
  grid.insert(pts);
  std::vector<map::Neighbor> out;
  for (int q = 0; q < 100; ++q) {
    const common::Point query(u(rng), u(rng), u(rng));
    grid.knn(query, 5, 1.5f, out);
    std::vector<float> brute;
    for (const auto& p : pts)
      if ((p - query).squaredNorm() <= 2.25f) brute.push_back((p - query).squaredNorm());
    std::sort(brute.begin(), brute.end());
    brute.resize(std::min<std::size_t>(5, brute.size()));
    ASSERT_EQ(out.size(), brute.size());
    for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].squared_distance, brute[i]);
  }
}

}  // namespace
}  // namespace emvlio::registration
