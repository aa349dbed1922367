// Formulas and the inverse iterations: estimator/vision/README.md.
#include "estimator/vision/camera_model.hpp"

#include <cmath>
#include <stdexcept>

namespace emvlio::vision {

namespace {

constexpr int kMaxIterations = 30;
// Newton converges quadratically, so the iteration runs until the residual or the step is at
// rounding level rather than stopping at the tolerance: the result is then the same to the
// last bits whatever the starting point, which keeps tables built from it reproducible.
constexpr double kStopResidual = 1e-15;
constexpr double kStopStep = 1e-16;
constexpr double kPi = 3.14159265358979323846;

// ---- radial-tangential, k = (k1, k2, p1, p2) ----

Eigen::Vector2d radtan(const Eigen::Vector4d& k, const Eigen::Vector2d& p) {
  const double x = p.x(), y = p.y(), r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k[0] + r2 * k[1]);
  return {x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x),
          y * radial + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y};
}

Eigen::Matrix2d radtan_jacobian(const Eigen::Vector4d& k, const Eigen::Vector2d& p) {
  const double x = p.x(), y = p.y(), r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k[0] + r2 * k[1]);
  const double dradial_dr2 = k[0] + 2.0 * k[1] * r2;  // d radial / d(r^2); d(r^2)/dx = 2x
  const double cross = 2.0 * x * y * dradial_dr2 + 2.0 * k[2] * x + 2.0 * k[3] * y;
  Eigen::Matrix2d J;
  J << radial + 2.0 * x * x * dradial_dr2 + 2.0 * k[2] * y + 6.0 * k[3] * x, cross,
      cross, radial + 2.0 * y * y * dradial_dr2 + 6.0 * k[2] * y + 2.0 * k[3] * x;
  return J;
}

UndistortResult undistort_radtan(const Eigen::Vector4d& k, const Eigen::Vector2d& d) {
  UndistortResult out;
  Eigen::Vector2d p = d;  // the distortion is a perturbation of the identity
  for (; out.iterations < kMaxIterations; ++out.iterations) {
    const Eigen::Vector2d f = radtan(k, p) - d;
    if (f.norm() <= kStopResidual) break;
    const Eigen::Matrix2d J = radtan_jacobian(k, p);
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-12)) return out;  // a fold of the lens model: no unique inverse
    const Eigen::Vector2d step(( J(1, 1) * f.x() - J(0, 1) * f.y()) / det,
                               (-J(1, 0) * f.x() + J(0, 0) * f.y()) / det);
    p -= step;
    if (!p.allFinite()) return out;
    if (step.norm() <= kStopStep) break;
  }
  out.normalized = p;
  out.converged = (radtan(k, p) - d).norm() <= kUndistortTolerance;
  return out;
}

// ---- equidistant (Kannala-Brandt), k = (k1, k2, k3, k4) ----

double kb_theta_d(const Eigen::Vector4d& k, double th) {
  const double t2 = th * th;
  return th * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

double kb_theta_d_derivative(const Eigen::Vector4d& k, double th) {
  const double t2 = th * th;
  return 1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3])));
}

// The equidistant scale theta_d / r of a normalized point at radius r, and (for the Jacobian)
// its derivative with respect to r. Both are even functions of r: below 1e-8 they are 1 and 0
// to rounding (theta_d / r = 1 + (k1 - 1/3) r^2 + O(r^4)).
struct KbScale {
  double s = 1.0, ds_dr = 0.0;
};

KbScale kb_scale(const Eigen::Vector4d& k, double r) {
  if (r < 1e-8) return {};
  const double th = std::atan(r), thd = kb_theta_d(k, th);
  const double dthd_dr = kb_theta_d_derivative(k, th) / (1.0 + r * r);
  return {thd / r, (dthd_dr * r - thd) / (r * r)};
}

struct ThetaResult {
  double theta = 0.0;
  bool converged = false;
  int iterations = 0;
};

// Newton on theta_d(theta) = r_d for the angle off the optical axis.
ThetaResult solve_theta(const Eigen::Vector4d& k, double rd) {
  ThetaResult out;
  double th = rd;  // theta_d(theta) = theta + O(theta^3)
  for (; out.iterations < kMaxIterations; ++out.iterations) {
    const double f = kb_theta_d(k, th) - rd;
    if (std::abs(f) <= kStopResidual) break;
    const double df = kb_theta_d_derivative(k, th);
    if (!(df > 1e-9)) return out;  // theta_d no longer increasing: a fold
    const double step = f / df;
    th -= step;
    if (!std::isfinite(th)) return out;
    if (std::abs(step) <= kStopStep) break;
  }
  out.theta = th;
  out.converged = th >= 0.0 && th < kPi && std::abs(kb_theta_d(k, th) - rd) <= kUndistortTolerance;
  return out;
}

}  // namespace

CameraModel::CameraModel(const common::CameraParams& p)
    : model_(p.model),
      fx_(p.intrinsics[0]),
      fy_(p.intrinsics[1]),
      cx_(p.intrinsics[2]),
      cy_(p.intrinsics[3]),
      k_(p.distortion),
      width_(p.width),
      height_(p.height) {
  if (!(fx_ > 0.0) || !(fy_ > 0.0) || !std::isfinite(fx_) || !std::isfinite(fy_) ||
      !std::isfinite(cx_) || !std::isfinite(cy_))
    throw std::invalid_argument("camera " + p.id + ": fx, fy must be > 0 and cx, cy finite");
  if (!k_.allFinite()) throw std::invalid_argument("camera " + p.id + ": distortion is not finite");
}

Eigen::Vector2d CameraModel::to_pixel(const Eigen::Vector2d& d) const {
  return {fx_ * d.x() + cx_, fy_ * d.y() + cy_};
}

Eigen::Vector2d CameraModel::from_pixel(const Eigen::Vector2d& px) const {
  return {(px.x() - cx_) / fx_, (px.y() - cy_) / fy_};
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& p) const {
  if (model_ == common::CameraModel::kPinholeRadtan) return radtan(k_, p);
  return p * kb_scale(k_, p.norm()).s;
}

Eigen::Matrix2d CameraModel::distort_jacobian(const Eigen::Vector2d& p) const {
  if (model_ == common::CameraModel::kPinholeRadtan) return radtan_jacobian(k_, p);
  // d(s(r) p)/dp = s I + p (ds/dr) (dr/dp), dr/dp = p^T / r.
  const double r = p.norm();
  const KbScale s = kb_scale(k_, r);
  Eigen::Matrix2d J = s.s * Eigen::Matrix2d::Identity();
  if (r >= 1e-8) J += (s.ds_dr / r) * p * p.transpose();
  return J;
}

UndistortResult CameraModel::undistort(const Eigen::Vector2d& d) const {
  if (model_ == common::CameraModel::kPinholeRadtan) return undistort_radtan(k_, d);
  UndistortResult out;
  const double rd = d.norm();
  if (rd < 1e-12) {  // on the axis: theta = theta_d = 0 to rounding
    out.normalized = d;
    out.converged = true;
    return out;
  }
  const ThetaResult t = solve_theta(k_, rd);
  out.iterations = t.iterations;
  // Normalized coordinates exist for rays in front of the camera only (theta < 90 deg).
  if (!t.converged || !(t.theta < 0.5 * kPi)) return out;
  out.normalized = d * (std::tan(t.theta) / rd);
  out.converged = true;
  return out;
}

ProjectResult CameraModel::project(const Eigen::Vector3d& p_cam) const {
  ProjectResult out;
  if (!(p_cam.z() > 0.0) || !p_cam.allFinite()) return out;
  out.pixel = to_pixel(distort(p_cam.head<2>() / p_cam.z()));
  out.valid = true;
  return out;
}

Eigen::Matrix<double, 2, 3> CameraModel::project_jacobian(const Eigen::Vector3d& p_cam) const {
  // pixel = K d(n), n = (x/z, y/z): J = diag(fx, fy) * D(n) * dn/dp.
  const double iz = 1.0 / p_cam.z();
  const Eigen::Vector2d n = p_cam.head<2>() * iz;
  Eigen::Matrix<double, 2, 3> dn;
  dn << iz, 0.0, -n.x() * iz, 0.0, iz, -n.y() * iz;
  const Eigen::Matrix2d D = distort_jacobian(n);
  Eigen::Matrix<double, 2, 3> J = D * dn;
  J.row(0) *= fx_;
  J.row(1) *= fy_;
  return J;
}

UnprojectResult CameraModel::unproject(const Eigen::Vector2d& pixel) const {
  UnprojectResult out;
  const Eigen::Vector2d d = from_pixel(pixel);
  if (model_ == common::CameraModel::kPinholeRadtan) {
    const UndistortResult u = undistort_radtan(k_, d);
    out.converged = u.converged;
    if (u.converged) out.bearing = Eigen::Vector3d(u.normalized.x(), u.normalized.y(), 1.0).normalized();
    return out;
  }
  // Equidistant from the angle directly, so rays at or beyond 90 deg have a bearing too.
  const double rd = d.norm();
  if (rd < 1e-12) {
    out.converged = true;
    return out;
  }
  const ThetaResult t = solve_theta(k_, rd);
  out.converged = t.converged;
  if (t.converged) {
    const double sin_over_rd = std::sin(t.theta) / rd;
    out.bearing = Eigen::Vector3d(d.x() * sin_over_rd, d.y() * sin_over_rd, std::cos(t.theta));
  }
  return out;
}

}  // namespace emvlio::vision
