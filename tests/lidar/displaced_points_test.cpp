// Points displaced from their range-image pixel (issue #16, deliver 3): the real OS0-128 frame
// in an image of half its columns, as an unorganized cloud denser than the image would be.
// Every collision is listed; the displaced points kept as planar candidates lie on the surface
// their pixel's point is on, judged by a plane fitted to their nearest kept neighbours (brute
// force, independent of the extractor's labels).
#include <algorithm>
#include <fstream>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "estimator/io/config.hpp"
#include "estimator/io/point_cloud_io.hpp"
#include "estimator/lidar/feature_extractor.hpp"
#include "estimator/lidar/noise_removal.hpp"
#include "estimator/lidar/range_image.hpp"

namespace emvlio::lidar {
namespace {

const std::string kFrame = std::string(EMVLIO_SHARED_DATA_DIR) + "/ouster_os0_128/frame_0000.pcd";

// Distance of q to the plane through its k nearest points of `cloud` (PCA normal).
double plane_distance(const Eigen::Vector3f& q, const common::PointVector& cloud, std::size_t k) {
  std::vector<std::pair<float, std::size_t>> d;
  d.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) d.push_back({(cloud[i] - q).squaredNorm(), i});
  std::partial_sort(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < k; ++j) mean += cloud[d[j].second].cast<double>();
  mean /= static_cast<double>(k);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < k; ++j) {
    const Eigen::Vector3d v = cloud[d[j].second].cast<double>() - mean;
    cov += v * v.transpose();
  }
  const Eigen::Vector3d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  return std::abs(normal.dot(q.cast<double>() - mean));
}

TEST(DisplacedPoints, KeptOnesLieOnTheirPixelsSurface) {
  if (!std::ifstream(kFrame)) GTEST_SKIP() << "no real data at " << kFrame;
  auto lidar = io::load_params_file<common::RigParams>(std::string(EMVLIO_SOURCE_DIR) +
                                                       "/config/rigs/ouster_os0_128.yaml").lidar;
  lidar.columns = 512;
  RangeImage image(lidar);
  image.project(io::read_pcd(kFrame).points);
  EXPECT_GT(image.collisions(), 30000u) << "half the columns: about every other point collides";
  EXPECT_EQ(image.displaced().size(), image.collisions());
  NoiseRemoval noise;
  noise.apply(image);

  FeatureParams off;
  off.displaced_max_range_ratio = 0.0;
  FeatureExtractor without(off), with{FeatureParams{}};
  FeatureCloud a, b;
  without.extract(image, noise, Eigen::Isometry3d::Identity(), a);
  with.extract(image, noise, Eigen::Isometry3d::Identity(), b);
  EXPECT_EQ(without.displaced_kept(), 0u);
  EXPECT_GT(with.displaced_kept(), image.collisions() / 3);
  EXPECT_EQ(with.planar_candidates(), without.planar_candidates() + with.displaced_kept());

  // Every 50th kept point against a plane through its 10 nearest points of the image's
  // planar candidates (without the displaced ones).
  const auto& all = with.planar_candidate_points();
  const common::PointVector image_planar(all.begin(), all.end() - static_cast<std::ptrdiff_t>(with.displaced_kept()));
  std::vector<double> dist;
  for (std::size_t i = all.size() - with.displaced_kept(); i < all.size(); i += 50)
    dist.push_back(plane_distance(all[i], image_planar, 10));
  std::sort(dist.begin(), dist.end());
  const double median = dist[dist.size() / 2], p90 = dist[dist.size() * 9 / 10];
  std::printf("displaced %zu, kept %zu; plane distance of %zu kept: median %.3f m, p90 %.3f m\n",
              image.collisions(), with.displaced_kept(), dist.size(), median, p90);
  EXPECT_LT(median, 0.02);
  EXPECT_LT(p90, 0.08);
}

}  // namespace
}  // namespace emvlio::lidar
