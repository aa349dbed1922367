#include "estimator/vision/two_view.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace emvlio::vision {

namespace {

constexpr double kMinForwardZ = 0.1;

bool forward(const Eigen::Vector3d& b) { return b.allFinite() && b.z() > kMinForwardZ * b.norm(); }

cv::Point2d normalized(const Eigen::Vector3d& b) { return {b.x() / b.z(), b.y() / b.z()}; }

Eigen::Matrix3d to_eigen(const cv::Mat& m) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m.at<double>(r, c);
  return out;
}

}  // namespace

std::optional<RelativePose> relative_pose_five_point(const std::vector<Eigen::Vector3d>& bearings_a,
                                                      const std::vector<Eigen::Vector3d>& bearings_b,
                                                      const TwoViewParams& params) {
  std::vector<cv::Point2d> a, b;
  std::vector<std::size_t> index;
  for (std::size_t k = 0; k < bearings_a.size() && k < bearings_b.size(); ++k) {
    if (!forward(bearings_a[k]) || !forward(bearings_b[k])) continue;
    a.push_back(normalized(bearings_a[k]));
    b.push_back(normalized(bearings_b[k]));
    index.push_back(k);
  }
  if (static_cast<int>(a.size()) < std::max(params.min_inliers, 5)) return std::nullopt;
  const cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat mask;
  const cv::Mat E = cv::findEssentialMat(a, b, K, cv::RANSAC, params.confidence, params.threshold_rad, mask);
  if (E.rows != 3 || E.cols != 3) return std::nullopt;  // several solutions stacked: ambiguous
  cv::Mat R, t;
  const int good = cv::recoverPose(E, a, b, K, R, t, mask);
  if (good < params.min_inliers) return std::nullopt;
  RelativePose out;
  out.R_b_a = to_eigen(R);
  out.t_b_a = Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2)).normalized();
  out.inliers.assign(bearings_a.size(), false);
  for (int k = 0; k < mask.rows; ++k)
    if (mask.at<unsigned char>(k)) out.inliers[index[static_cast<std::size_t>(k)]] = true;
  out.inlier_count = good;
  return out;
}

std::optional<Eigen::Isometry3d> pose_from_points(const std::vector<Eigen::Vector3d>& points_ref,
                                                  const std::vector<Eigen::Vector3d>& bearings,
                                                  const TwoViewParams& params) {
  std::vector<cv::Point3d> X;
  std::vector<cv::Point2d> x;
  for (std::size_t k = 0; k < points_ref.size() && k < bearings.size(); ++k) {
    if (!forward(bearings[k]) || !points_ref[k].allFinite()) continue;
    X.emplace_back(points_ref[k].x(), points_ref[k].y(), points_ref[k].z());
    x.push_back(normalized(bearings[k]));
  }
  if (static_cast<int>(X.size()) < std::max(params.min_inliers, 6)) return std::nullopt;
  const cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  const bool ok = cv::solvePnPRansac(X, x, K, cv::noArray(), rvec, tvec, false, 100,
                                     static_cast<float>(params.threshold_rad), params.confidence, inliers,
                                     cv::SOLVEPNP_EPNP);
  if (!ok || static_cast<int>(inliers.size()) < params.min_inliers) return std::nullopt;
  std::vector<cv::Point3d> Xi;
  std::vector<cv::Point2d> xi;
  for (int k : inliers) {
    Xi.push_back(X[static_cast<std::size_t>(k)]);
    xi.push_back(x[static_cast<std::size_t>(k)]);
  }
  cv::solvePnPRefineLM(Xi, xi, K, cv::noArray(), rvec, tvec);
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = to_eigen(R);
  T.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  if (!T.matrix().allFinite()) return std::nullopt;
  return T;
}

}  // namespace emvlio::vision
