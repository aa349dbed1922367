#include "estimator/eval/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include <Eigen/SVD>

namespace emvlio::eval {

namespace {

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// numpy's pairwise summation (what np.sum / np.mean use on a contiguous float64 array): below
// 8 elements a plain loop; up to 128 eight interleaved partial sums combined as
// ((r0+r1)+(r2+r3))+((r4+r5)+(r6+r7)) plus the tail; above, split at half rounded down to a
// multiple of 8. Following it keeps our sums within a few ulps of evo's (far below the 1e-6
// we promise) instead of the O(n eps) drift of a plain running sum.
double pairwise_sum(const double* a, std::size_t n) {
  if (n < 8) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += a[i];
    return s;
  }
  if (n <= 128) {
    double r[8];
    for (int k = 0; k < 8; ++k) r[k] = a[k];
    std::size_t i = 8;
    for (; i + 8 <= n; i += 8)
      for (int k = 0; k < 8; ++k) r[k] += a[i + k];
    double s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) s += a[i];
    return s;
  }
  std::size_t half = n / 2;
  half -= half % 8;
  return pairwise_sum(a, half) + pairwise_sum(a + half, n - half);
}

double sum(const std::vector<double>& v) { return pairwise_sum(v.data(), v.size()); }

Eigen::Matrix3Xd positions(const common::Trajectory& t) {
  Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i)
    p.col(static_cast<Eigen::Index>(i)) = t[i].T_world_imu.translation();
  return p;
}

void check_params(const EvaluationParams& p) {
  if (p.rpe_delta_unit == DeltaUnit::kFrames &&
      (p.rpe_delta < 1.0 || std::floor(p.rpe_delta) != p.rpe_delta))
    throw EvaluationError("delta must be a whole number of frames >= 1, not " +
                          number_text(p.rpe_delta));
  if (!(p.rpe_delta >= 0.0) || !std::isfinite(p.rpe_delta))
    throw EvaluationError("delta must be a positive number");
  if (!(p.max_diff_s >= 0.0)) throw EvaluationError("max_diff must not be negative");
}

}  // namespace

double evo_seconds(common::Timestamp stamp) {
  return std::strtod(common::format_seconds(stamp).c_str(), nullptr);
}

IndexPairs matching_time_indices(const std::vector<double>& stamps_1,
                                 const std::vector<double>& stamps_2, double max_diff,
                                 double offset_2) {
  // evo adds the offset to a copy of stamps_2, then for each stamp_1 takes np.argmin of
  // |stamps_2 - stamp_1| (the first minimum). As stamps_2 ascends, the rounded differences
  // ascend too, so the minimum sits next to the first stamp >= stamp_1; equal neighbours (only
  // possible for equal shifted stamps) are walked back to keep argmin's first index.
  std::vector<double> s2(stamps_2);
  for (double& s : s2) s += offset_2;
  IndexPairs out;
  if (s2.empty()) return out;
  // In-memory trajectories need not be sorted: then scan all stamps as evo does.
  const bool sorted = std::is_sorted(s2.begin(), s2.end());
  for (std::size_t i = 0; i < stamps_1.size(); ++i) {
    const double s1 = stamps_1[i];
    auto d = [&](std::size_t k) { return std::abs(s2[k] - s1); };
    if (!sorted) {
      std::size_t best = 0;
      for (std::size_t k = 1; k < s2.size(); ++k)
        if (d(k) < d(best)) best = k;
      if (d(best) <= max_diff) out.emplace_back(i, best);
      continue;
    }
    const std::size_t j =
        static_cast<std::size_t>(std::lower_bound(s2.begin(), s2.end(), s1) - s2.begin());
    std::size_t best = 0;
    if (j == s2.size()) {
      best = j - 1;
    } else if (j == 0 || d(j - 1) > d(j)) {
      best = j;
    } else {
      best = j - 1;
    }
    while (best > 0 && d(best - 1) == d(best)) --best;
    if (d(best) <= max_diff) out.emplace_back(i, best);
  }
  return out;
}

std::pair<common::Trajectory, common::Trajectory> associate(const common::Trajectory& gt, const common::Trajectory& est,
                                            double max_diff_s, double time_offset_s) {
  // sync.associate_trajectories(traj_ref, traj_est): the shorter trajectory is searched in the
  // longer; with equal lengths the estimate is the shorter one.
  const bool est_longer = est.size() > gt.size();
  const common::Trajectory& longer = est_longer ? est : gt;
  const common::Trajectory& shorter = est_longer ? gt : est;
  std::vector<double> s_short, s_long;
  for (const auto& p : shorter) s_short.push_back(evo_seconds(p.stamp));
  for (const auto& p : longer) s_long.push_back(evo_seconds(p.stamp));
  const IndexPairs m = matching_time_indices(s_short, s_long, max_diff_s,
                                             est_longer ? time_offset_s : -time_offset_s);
  if (m.empty())
    throw EvaluationError(
        "found no matching timestamps between ground truth and estimate with "
        "max. time diff " +
        number_text(max_diff_s) + " (s) and time offset " + number_text(time_offset_s) + " (s)");
  common::Trajectory a_short, a_long;
  for (const auto& [is, il] : m) {
    a_short.push_back(shorter[is]);
    a_long.push_back(longer[il]);
  }
  return est_longer ? std::make_pair(a_short, a_long) : std::make_pair(a_long, a_short);
}

AlignmentTransform umeyama_alignment(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& y,
                                     bool with_scale) {
  if (x.cols() != y.cols() || x.cols() == 0)
    throw EvaluationError("data matrices must have the same, non-zero number of points");
  const double n = static_cast<double>(x.cols());
  const Eigen::Vector3d mean_x = x.rowwise().mean();  // eq. 34
  const Eigen::Vector3d mean_y = y.rowwise().mean();  // eq. 35
  const Eigen::Matrix3Xd xc = x.colwise() - mean_x;
  const Eigen::Matrix3Xd yc = y.colwise() - mean_y;
  const double sigma_x = xc.squaredNorm() / n;            // eq. 36
  const Eigen::Matrix3d cov = (yc * xc.transpose()) / n;  // eq. 38
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  // evo: fewer than m - 1 singular values above machine epsilon -> degenerate.
  const int rank = static_cast<int>((d.array() > std::numeric_limits<double>::epsilon()).count());
  if (rank < 2)
    throw EvaluationError("Degenerate covariance rank, Umeyama alignment is not possible");
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();  // eq. 43
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  AlignmentTransform a;
  a.R = svd.matrixU() * S * svd.matrixV().transpose();                  // eq. 40
  a.scale = with_scale ? (d.asDiagonal() * S).trace() / sigma_x : 1.0;  // eq. 42
  a.t = mean_y - a.scale * (a.R * mean_x);                              // eq. 41
  return a;
}

common::Trajectory apply_alignment(const common::Trajectory& est, const AlignmentTransform& a) {
  // align_trajectory: scale(s) then transform(se3(R, t)) from the left.
  common::Trajectory out = est;
  for (auto& p : out) {
    const Eigen::Vector3d scaled = a.scale * p.T_world_imu.translation();
    p.T_world_imu.linear() = a.R * p.T_world_imu.linear();
    p.T_world_imu.translation() = a.R * scaled + a.t;
  }
  return out;
}

std::vector<double> ape_translation_errors(const common::Trajectory& gt, const common::Trajectory& est) {
  if (gt.size() != est.size()) throw EvaluationError("trajectories must have same number of poses");
  std::vector<double> e(gt.size());
  for (std::size_t i = 0; i < gt.size(); ++i)
    e[i] = (est[i].T_world_imu.translation() - gt[i].T_world_imu.translation()).norm();
  return e;
}

IndexPairs pairs_by_frames(std::size_t num_poses, std::size_t delta) {
  // ids = arange(0, n, delta); pairs of consecutive ids.
  IndexPairs out;
  if (delta == 0) throw EvaluationError("delta must be at least one frame");
  for (std::size_t i = 0; i + delta < num_poses; i += delta) out.emplace_back(i, i + delta);
  return out;
}

IndexPairs pairs_by_path(const common::Trajectory& poses, double delta_m) {
  // filter_pairs_by_path, all_pairs false: walk the path from pose 0 (which adds nothing), and
  // each time the path since the last reset reaches delta, that pose becomes an id and the
  // path restarts at zero. Pose 0 is an id only when delta is 0.
  std::vector<std::size_t> ids;
  double path = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::size_t prev = i == 0 ? 0 : i - 1;
    path += (poses[i].T_world_imu.translation() - poses[prev].T_world_imu.translation()).norm();
    if (path >= delta_m) {
      ids.push_back(i);
      path = 0.0;
    }
  }
  IndexPairs out;
  for (std::size_t k = 0; k + 1 < ids.size(); ++k) out.emplace_back(ids[k], ids[k + 1]);
  return out;
}

std::vector<double> rpe_translation_errors(const common::Trajectory& gt, const common::Trajectory& est,
                                           const IndexPairs& pairs) {
  if (gt.size() != est.size()) throw EvaluationError("trajectories must have same number of poses");
  std::vector<double> e;
  e.reserve(pairs.size());
  for (const auto& [i, j] : pairs) {
    // RPE.rpe_base: E_i = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) (Sturm et al. 2012, eq. 1).
    const Eigen::Isometry3d Q_rel = gt[i].T_world_imu.inverse() * gt[j].T_world_imu;
    const Eigen::Isometry3d P_rel = est[i].T_world_imu.inverse() * est[j].T_world_imu;
    e.push_back((Q_rel.inverse() * P_rel).translation().norm());
  }
  return e;
}

ErrorStatistics compute_statistics(const std::vector<double>& errors) {
  if (errors.empty()) throw EvaluationError("no errors to compute statistics of");
  ErrorStatistics s;
  const double n = static_cast<double>(errors.size());
  s.n = errors.size();
  std::vector<double> sq(errors.size());
  for (std::size_t i = 0; i < errors.size(); ++i) sq[i] = errors[i] * errors[i];
  s.sse = sum(sq);
  s.rmse = std::sqrt(s.sse / n);
  s.mean = sum(errors) / n;
  // np.std: mean first, then the mean of squared deviations (ddof 0).
  std::vector<double> dev(errors.size());
  for (std::size_t i = 0; i < errors.size(); ++i)
    dev[i] = (errors[i] - s.mean) * (errors[i] - s.mean);
  s.std = std::sqrt(sum(dev) / n);
  std::vector<double> sorted(errors);
  std::sort(sorted.begin(), sorted.end());
  const std::size_t m = sorted.size() / 2;
  // np.median averages the two middle values as mean([a, b]) = (a + b) / 2.
  s.median = sorted.size() % 2 ? sorted[m] : (sorted[m - 1] + sorted[m]) / 2.0;
  s.min = sorted.front();
  s.max = sorted.back();
  return s;
}

EvaluationResult evaluate(const common::Trajectory& gt, const common::Trajectory& est,
                          const EvaluationParams& params) {
  check_params(params);
  if (gt.empty()) throw EvaluationError("the ground-truth trajectory has no poses");
  if (est.empty()) throw EvaluationError("the estimated trajectory has no poses");
  EvaluationResult r;
  r.params = params;
  r.gt_poses = gt.size();
  r.est_poses = est.size();
  if (params.associate_by_time) {
    std::tie(r.groundtruth, r.estimate) =
        associate(gt, est, params.max_diff_s, params.time_offset_s);
  } else {
    if (gt.size() != est.size())
      throw EvaluationError("trajectories must have same number of poses (ground truth " +
                            std::to_string(gt.size()) + ", estimate " + std::to_string(est.size()) +
                            ")");
    r.groundtruth = gt;
    r.estimate = est;
  }
  r.matched = r.groundtruth.size();
  if (params.alignment != Alignment::kNone) {
    r.alignment = umeyama_alignment(positions(r.estimate), positions(r.groundtruth),
                                    params.alignment == Alignment::kSim3);
    r.estimate = apply_alignment(r.estimate, r.alignment);
  }
  r.ape_errors = ape_translation_errors(r.groundtruth, r.estimate);
  r.ape = compute_statistics(r.ape_errors);
  r.rpe_pairs = params.rpe_delta_unit == DeltaUnit::kFrames
                    ? pairs_by_frames(r.estimate.size(), static_cast<std::size_t>(params.rpe_delta))
                    : pairs_by_path(r.estimate, params.rpe_delta);
  if (r.rpe_pairs.empty())
    throw EvaluationError("delta = " + number_text(params.rpe_delta) + " (" +
                          std::string(common::choice_name(kDeltaUnitNames, params.rpe_delta_unit)) +
                          ") produced an empty index list - try lower values");
  r.rpe_errors = rpe_translation_errors(r.groundtruth, r.estimate, r.rpe_pairs);
  r.rpe = compute_statistics(r.rpe_errors);
  return r;
}

std::string format_tables(const EvaluationResult& r) {
  std::ostringstream o;
  const char* how = r.params.alignment == Alignment::kSe3    ? "with SE(3) Umeyama alignment"
                    : r.params.alignment == Alignment::kSim3 ? "with Sim(3) Umeyama alignment"
                                                             : "not aligned";
  o << "poses: ground truth " << r.gt_poses << ", estimate " << r.est_poses << ", matched "
    << r.matched << "\n";
  if (r.params.alignment == Alignment::kSim3)
    o << "scale correction: " << number_text(r.alignment.scale) << "\n";
  auto table = [&](const char* title, const ErrorStatistics& s) {
    o << "\n" << title << " (" << how << ")\n";
    const std::pair<const char*, double> rows[] = {
        {"max", s.max},   {"mean", s.mean}, {"median", s.median}, {"min", s.min},
        {"rmse", s.rmse}, {"sse", s.sse},   {"std", s.std}};
    char line[96];
    for (const auto& [name, v] : rows) {
      std::snprintf(line, sizeof line, "%10s  %.9f\n", name, v);
      o << line;
    }
    std::snprintf(line, sizeof line, "%10s  %zu\n", "n", s.n);
    o << line;
  };
  table("APE w.r.t. translation part (m)", r.ape);
  std::string rpe_title =
      "RPE w.r.t. translation part (m) for delta = " + number_text(r.params.rpe_delta) + " (" +
      (r.params.rpe_delta_unit == DeltaUnit::kFrames ? "frames" : "m") +
      ") using consecutive pairs";
  table(rpe_title.c_str(), r.rpe);
  return o.str();
}

}  // namespace emvlio::eval
