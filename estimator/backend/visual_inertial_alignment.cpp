#include "estimator/backend/visual_inertial_alignment.hpp"

#include <cmath>
#include <sstream>

#include "estimator/common/lie.hpp"

namespace emvlio::backend {

namespace {

// min_bg sum_k |Log(dR_k(bg)^T R_k^T R_k+1)|^2 with dR_k(bg) ~ dR_k Exp(J_k dbg), one
// Gauss-Newton step from each interval's linearization bias (VINS-Mono eq. 9).
Eigen::Vector3d estimate_gyro_bias(const std::vector<SfmFrame>& f, const std::vector<imu::Preintegration>& pre) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg0 = pre.front().linearization_bias().gyro;
  for (std::size_t k = 0; k + 1 < f.size(); ++k) {
    const Eigen::Matrix3d R_ij = f[k].R_c0_imu.transpose() * f[k + 1].R_c0_imu;
    const Eigen::Vector3d offset = pre[k].linearization_bias().gyro - bg0;  // J (bg - bg_k)
    const Eigen::Matrix3d& J = pre[k].dR_dbg();
    const Eigen::Vector3d r = common::so3_log(pre[k].delta().dR.transpose() * R_ij) + J * offset;
    A += J.transpose() * J;
    b += J.transpose() * r;
  }
  return bg0 + A.ldlt().solve(b);
}

struct Increments {
  std::vector<Eigen::Vector3d> dp, dv;
  std::vector<double> dt;
};

Increments corrected_increments(const std::vector<imu::Preintegration>& pre, const Eigen::Vector3d& bg) {
  Increments out;
  for (const auto& p : pre) {
    common::ImuBias bias = p.linearization_bias();
    bias.gyro = bg;
    const imu::PreintegratedDelta d = p.corrected(bias);
    out.dp.push_back(d.dp);
    out.dv.push_back(d.dv);
    out.dt.push_back(p.delta_t());
  }
  return out;
}

// The linear system in x = (v_0 .. v_N-1 in c0, g_c0, [s]) of
//   s (pc_k+1 - pc_k) - (R_k+1 - R_k) p_ic = v_k dt + g dt^2 / 2 + R_k dp_k
//   v_k+1 - v_k - g dt = R_k dv_k
// where pc are camera centres and p_ic the camera's position on the IMU. With a known scale,
// or with gravity = g_dir * |g| + B w (refinement), the columns are substituted by the caller
// through `gravity_basis` (3 x m) and `gravity_offset`.
struct LinearSystem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
};

LinearSystem build_system(const std::vector<SfmFrame>& f, const Increments& inc, const Eigen::Vector3d& p_ic,
                          double known_scale, const Eigen::MatrixXd& gravity_basis,
                          const Eigen::Vector3d& gravity_offset) {
  const int n = static_cast<int>(f.size());
  const int m = static_cast<int>(gravity_basis.cols());
  const int g0 = 3 * n, s0 = 3 * n + m;
  const int cols = s0 + (known_scale > 0 ? 0 : 1);
  LinearSystem sys{Eigen::MatrixXd::Zero(6 * (n - 1), cols), Eigen::VectorXd::Zero(6 * (n - 1))};
  for (int k = 0; k + 1 < n; ++k) {
    const double dt = inc.dt[static_cast<std::size_t>(k)];
    const Eigen::Matrix3d& Rk = f[static_cast<std::size_t>(k)].R_c0_imu;
    const Eigen::Vector3d dpc = f[static_cast<std::size_t>(k + 1)].p_c0_cam - f[static_cast<std::size_t>(k)].p_c0_cam;
    const int r = 6 * k;
    auto P = sys.A.middleRows(r, 3);
    P.block<3, 3>(0, 3 * k) = -dt * Eigen::Matrix3d::Identity();
    P.middleCols(g0, m) = -0.5 * dt * dt * gravity_basis;
    Eigen::Vector3d rhs = Rk * inc.dp[static_cast<std::size_t>(k)] +
                          (f[static_cast<std::size_t>(k + 1)].R_c0_imu - Rk) * p_ic + 0.5 * dt * dt * gravity_offset;
    if (known_scale > 0) rhs -= known_scale * dpc;
    else P.col(s0) = dpc;
    sys.b.segment<3>(r) = rhs;
    auto V = sys.A.middleRows(r + 3, 3);
    V.block<3, 3>(0, 3 * k) = -Eigen::Matrix3d::Identity();
    V.block<3, 3>(0, 3 * (k + 1)) = Eigen::Matrix3d::Identity();
    V.middleCols(g0, m) = -dt * gravity_basis;
    sys.b.segment<3>(r + 3) = Rk * inc.dv[static_cast<std::size_t>(k)] + dt * gravity_offset;
  }
  return sys;
}

Eigen::Matrix<double, 3, 2> tangent_of(const Eigen::Vector3d& g) {
  const Eigen::Vector3d d = g.normalized();
  const Eigen::Vector3d helper = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = (helper - d * d.dot(helper)).normalized();
  B.col(1) = d.cross(B.col(0));
  return B;
}

Eigen::VectorXd solve(const LinearSystem& s) { return s.A.colPivHouseholderQr().solve(s.b); }

// The frames' states in the world: z up (gravity -z), c0's heading kept; velocities from x.
std::vector<common::NavState> states_in_world(const std::vector<SfmFrame>& frames,
                                              const std::vector<imu::Preintegration>& pre, const Eigen::VectorXd& x,
                                              const Alignment& a, const Eigen::Vector3d& p_ic, double gravity_mps2) {
  const Eigen::Matrix3d R_w_c0 =
      Eigen::Quaterniond::FromTwoVectors(a.gravity_c0, Eigen::Vector3d(0, 0, -gravity_mps2)).toRotationMatrix();
  std::vector<common::NavState> out;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const SfmFrame& f = frames[k];
    common::NavState s;
    s.stamp = f.stamp;
    s.q_world_imu = Eigen::Quaterniond(R_w_c0 * f.R_c0_imu).normalized();
    s.p_world_imu = R_w_c0 * (a.scale * f.p_c0_cam - f.R_c0_imu * p_ic);
    s.v_world = R_w_c0 * x.segment<3>(3 * static_cast<Eigen::Index>(k));
    s.bias = pre[std::min(k, pre.size() - 1)].linearization_bias();
    s.bias.gyro = a.gyro_bias;
    out.push_back(s);
  }
  return out;
}

}  // namespace

Alignment align_visual_inertial(const std::vector<SfmFrame>& frames, const std::vector<imu::Preintegration>& pre,
                                const Eigen::Isometry3d& T_imu_cam, double known_scale,
                                const AlignmentParams& params) {
  Alignment out;
  if (frames.size() < 3 || pre.size() + 1 != frames.size()) {
    out.failure = "alignment needs three frames or more and one IMU interval between each two";
    return out;
  }
  out.gyro_bias = estimate_gyro_bias(frames, pre);
  const Increments inc = corrected_increments(pre, out.gyro_bias);
  const Eigen::Vector3d p_ic = T_imu_cam.translation();
  const int n = static_cast<int>(frames.size());
  Eigen::VectorXd x = solve(build_system(frames, inc, p_ic, known_scale, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()));
  Eigen::Vector3d g = x.segment<3>(3 * n);
  out.scale = known_scale > 0 ? known_scale : x(3 * n + 3);
  std::ostringstream why;
  if (!x.allFinite() || !(out.scale > params.min_scale)) {
    why << "scale " << out.scale << " not positive";
  } else if (std::abs(g.norm() - params.gravity_mps2) > params.max_gravity_error_mps2) {
    why << "gravity " << g.norm() << " m/s^2 is not " << params.gravity_mps2;
  }
  out.failure = why.str();
  if (!out.ok()) return out;
  // Gravity on its sphere: g = |g| d + B w, re-linearized a few times (VINS-Mono's RefineGravity).
  for (int it = 0; it < params.gravity_refinements; ++it) {
    const Eigen::Vector3d offset = params.gravity_mps2 * g.normalized();
    const Eigen::Matrix<double, 3, 2> B = tangent_of(g);
    const LinearSystem sys = build_system(frames, inc, p_ic, known_scale, B, offset);
    x = solve(sys);
    out.residual_rms = std::sqrt((sys.A * x - sys.b).squaredNorm() / static_cast<double>(sys.b.size()));
    g = (offset + B * x.segment<2>(3 * n)).normalized() * params.gravity_mps2;
    if (known_scale <= 0) out.scale = x(3 * n + 2);
  }
  if (!x.allFinite() || !(out.scale > params.min_scale)) {
    out.failure = "scale not positive after the gravity refinement";
    return out;
  }
  if (!(out.residual_rms <= params.max_residual_rms)) {
    out.failure = "residual " + std::to_string(out.residual_rms) + " > " + std::to_string(params.max_residual_rms);
    return out;
  }
  out.gravity_c0 = g;
  out.states = states_in_world(frames, pre, x, out, p_ic, params.gravity_mps2);
  return out;
}

}  // namespace emvlio::backend
