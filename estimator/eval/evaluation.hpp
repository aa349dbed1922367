#pragma once
// common::Trajectory evaluation exactly as evo (github.com/MichaelGrupp/evo) defines it, so that our
// numbers equal `evo_ape tum gt est -a` / `evo_rpe tum gt est -a -d N -u f|m` to 1e-6:
//
//   association  evo/core/sync.py associate_trajectories + matching_time_indices: every stamp
//                of the SHORTER trajectory (the estimate when both are equally long) takes the
//                nearest stamp of the longer one (first on ties) when |dt| <= max_diff; a pose
//                of the longer one may be taken twice. The order is the shorter one's.
//   alignment    evo/core/geometry.py umeyama_alignment on the positions, estimate -> ground
//                truth (Umeyama 1991, eqs. 34-43), applied as evo's align_trajectory does:
//                p' = R (s p) + t, R' = R R_i (s = 1 for SE(3)).
//   APE          evo/core/metrics.py APE, translation part: e_i = |p'_est,i - p_gt,i|.
//   RPE          evo/core/metrics.py RPE, translation part (TUM RGB-D definition):
//                E_i = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j), e_i = |trans(E_i)|, Q ground truth, P the
//                (aligned) estimate; pairs (i, j) chosen on the ESTIMATE's poses by
//                evo/core/filters.py filter_pairs_by_index / filter_pairs_by_path with
//                all_pairs = false.
//   statistics   evo PE.get_statistic: rmse = sqrt(mean e^2), mean, median (numpy: middle
//                two averaged), std (population, ddof 0), min, max, sse = sum e^2, n.
//
// Library code: no I/O. Errors (no matches, degenerate alignment, empty pair list) are thrown
// as EvaluationError with evo's wording where it has one.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "estimator/common/params.hpp"
#include "estimator/common/nav_state.hpp"

namespace emvlio::eval {

class EvaluationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Alignment { kNone, kSe3, kSim3 };
enum class DeltaUnit { kFrames, kMeters };

inline const common::ChoiceNames<Alignment> kAlignmentNames = {
    {"none", Alignment::kNone}, {"se3", Alignment::kSe3}, {"sim3", Alignment::kSim3}};
inline const common::ChoiceNames<DeltaUnit> kDeltaUnitNames = {{"f", DeltaUnit::kFrames},
                                                               {"m", DeltaUnit::kMeters}};

struct EvaluationParams {
  Alignment alignment = Alignment::kSe3;
  double rpe_delta = 1.0;  // frames (a whole number >= 1) or metres of path (> 0)
  DeltaUnit rpe_delta_unit = DeltaUnit::kFrames;
  double max_diff_s = 0.01;       // evo's t_max_diff
  double time_offset_s = 0.0;     // evo's t_offset, added to the estimate's stamps
  bool associate_by_time = true;  // false: pose i with pose i (KITTI), counts must agree

  template <class V>
  void visit(V& v) {
    v.choice("alignment", alignment, kAlignmentNames);
    v.field("rpe_delta", rpe_delta, common::Limits<double>{0.0, 1e9});
    v.choice("rpe_delta_unit", rpe_delta_unit, kDeltaUnitNames);
    v.field("max_diff_s", max_diff_s, common::Limits<double>{0.0, 1e6});
    v.field("time_offset_s", time_offset_s, common::Limits<double>{-1e6, 1e6});
    v.field("associate_by_time", associate_by_time);
  }
};

struct ErrorStatistics {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
  double sse = 0.0;
  std::size_t n = 0;
};

// The similarity that maps estimate positions onto ground truth: p_gt ~= scale * R p_est + t.
struct AlignmentTransform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double scale = 1.0;
};

using IndexPairs = std::vector<std::pair<std::size_t, std::size_t>>;

struct EvaluationResult {
  EvaluationParams params;
  std::size_t gt_poses = 0;   // as given
  std::size_t est_poses = 0;  // as given
  std::size_t matched = 0;    // after association
  AlignmentTransform alignment;
  common::Trajectory groundtruth;  // associated ground truth
  common::Trajectory estimate;     // associated and aligned estimate (same length)
  ErrorStatistics ape;
  std::vector<double> ape_errors;  // one per matched pose [m]
  ErrorStatistics rpe;
  std::vector<double> rpe_errors;  // one per pair [m]
  IndexPairs rpe_pairs;            // indices into groundtruth/estimate
};

// evo's matching_time_indices: for each stamps_1[i] the index of the nearest stamps_2 + offset
// (first on ties), kept when |difference| <= max_diff. O(log m) per stamp when stamps_2
// ascends, a full scan otherwise.
IndexPairs matching_time_indices(const std::vector<double>& stamps_1,
                                 const std::vector<double>& stamps_2, double max_diff,
                                 double offset_2);

// evo's associate_trajectories (offset applied to `est`); returns {gt, est}, equally long.
std::pair<common::Trajectory, common::Trajectory> associate(const common::Trajectory& gt, const common::Trajectory& est,
                                            double max_diff_s, double time_offset_s);

// Umeyama alignment of columns x onto y (3 x n each), evo's umeyama_alignment.
AlignmentTransform umeyama_alignment(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& y,
                                     bool with_scale);
// The estimate moved by the alignment: p' = R (s p) + t, R' = R R_i.
common::Trajectory apply_alignment(const common::Trajectory& est, const AlignmentTransform& a);

std::vector<double> ape_translation_errors(const common::Trajectory& gt, const common::Trajectory& est);

// evo's filter_pairs_by_index / filter_pairs_by_path, consecutive pairs (all_pairs false).
IndexPairs pairs_by_frames(std::size_t num_poses, std::size_t delta);
IndexPairs pairs_by_path(const common::Trajectory& poses, double delta_m);

std::vector<double> rpe_translation_errors(const common::Trajectory& gt, const common::Trajectory& est,
                                           const IndexPairs& pairs);

ErrorStatistics compute_statistics(const std::vector<double>& errors);

// The whole evaluation: associate (or pair by index), align, APE, RPE.
EvaluationResult evaluate(const common::Trajectory& gt, const common::Trajectory& est,
                          const EvaluationParams& params = {});

// JSON text of a result (structure in docs/EVALUATION.md). nlohmann_json lives only in
// evaluation_json.cpp. With per_pose, the error arrays and stamps are included.
std::string to_json(const EvaluationResult& result, bool per_pose = true);

// A plain-text table of APE and RPE statistics, as the CLI prints it.
std::string format_tables(const EvaluationResult& result);

// Stamp in seconds as evo has it after reading our TUM text: the double nearest to the exact
// decimal value (not ns * 1e-9, which can be one ulp off).
double evo_seconds(common::Timestamp stamp);

}  // namespace emvlio::eval
