#include "estimator/odometry/visual_sfm_init.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "estimator/backend/sfm_bundle_adjustment.hpp"
#include "estimator/backend/vio_features.hpp"
#include "estimator/common/lie.hpp"
#include "estimator/vision/two_view.hpp"

namespace emvlio::odometry {

namespace {

using Seen = SfmSeen;
using Tracks = SfmTracks;
using Poses = SfmPoses;
using Points = SfmPoints;

Tracks tracks_of(const std::deque<backend::VioFrame>& frames, std::uint32_t camera) {
  Tracks out;
  for (std::size_t k = 0; k < frames.size(); ++k)
    for (const auto& o : frames[k].observations)
      if (o.camera == camera && o.bearing.allFinite() && o.bearing.norm() > 0.5)
        out[o.feature_id].push_back({static_cast<int>(k), o.bearing.normalized(), o.depth_m});
  return out;
}

const Seen* in_frame(const std::vector<Seen>& track, int frame) {
  for (const auto& s : track)
    if (s.frame == frame) return &s;
  return nullptr;
}

// Every track seen from two or more posed frames, by the midpoint of its rays.
Points triangulate(const Tracks& tracks, const Poses& poses, double min_angle_rad) {
  Points out;
  for (const auto& [id, track] : tracks) {
    std::vector<Eigen::Vector3d> centres, dirs;
    for (const auto& s : track) {
      const auto& T = poses[static_cast<std::size_t>(s.frame)];
      if (!T) continue;
      centres.push_back(T->translation());
      dirs.push_back(T->linear() * s.bearing);
    }
    const auto X = backend::triangulate_midpoint(centres, dirs, min_angle_rad);
    if (!X) continue;
    bool in_front = true;  // of every posed camera that sees it
    for (std::size_t k = 0; k < centres.size(); ++k) in_front = in_front && dirs[k].dot(*X - centres[k]) > 0;
    if (in_front) out[id] = *X;
  }
  return out;
}

std::vector<backend::SfmTrack> bundle_tracks(const Tracks& tracks, const Poses& poses, const Points& points,
                                             std::vector<std::uint64_t>& ids) {
  std::vector<backend::SfmTrack> out;
  for (const auto& [id, X] : points) {
    backend::SfmTrack t;
    t.anchor = -1;
    for (const auto& s : tracks.at(id)) {
      if (!poses[static_cast<std::size_t>(s.frame)]) continue;
      if (t.anchor < 0) {
        t.anchor = s.frame;
        t.anchor_bearing = s.bearing;
        t.inverse_depth = 1.0 / (poses[static_cast<std::size_t>(s.frame)]->inverse() * X).norm();
      } else {
        t.seen.emplace_back(s.frame, s.bearing);
      }
    }
    if (t.seen.empty()) continue;
    out.push_back(t);
    ids.push_back(id);
  }
  return out;
}

// The median of LiDAR range over SfM range, over every observation with a LiDAR depth.
std::optional<double> lidar_scale(const Tracks& tracks, const Poses& poses, const Points& points, int min_count) {
  std::vector<double> ratios;
  for (const auto& [id, X] : points)
    for (const auto& s : tracks.at(id)) {
      if (!(s.depth_m > 0) || !poses[static_cast<std::size_t>(s.frame)]) continue;
      const double range = (poses[static_cast<std::size_t>(s.frame)]->inverse() * X).norm();
      if (range > 1e-9) ratios.push_back(s.depth_m / range);
    }
  if (static_cast<int>(ratios.size()) < min_count) return std::nullopt;
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2), ratios.end());
  return ratios[ratios.size() / 2];
}

// The order PnP poses the other frames in: outwards from the pair, towards the newest first.
std::vector<int> pnp_order(int reference, int newest) {
  std::vector<int> order;
  for (int k = reference + 1; k < newest; ++k) order.push_back(k);
  for (int k = reference - 1; k >= 0; --k) order.push_back(k);
  return order;
}

}  // namespace

VisualSfmInitializer::VisualSfmInitializer(const backend::SfmInitParams& params, const common::ImuParams& imu,
                                           std::vector<backend::VioCamera> cameras)
    : params_(params), imu_(imu), cameras_(std::move(cameras)) {}

void VisualSfmInitializer::reset() {
  frames_.clear();
  pre_.clear();
  failure_.clear();
}

std::optional<SfmInitResult> VisualSfmInitializer::add(const backend::VioFrame& frame, const imu::ImuBuffer& imu) {
  if (!frames_.empty()) {
    const common::Timestamp last = frames_.back().stamp;
    if (frame.stamp <= last || common::to_seconds(frame.stamp - last) < params_.frame_interval_s) return std::nullopt;
    pre_.push_back(imu::preintegrate(imu, last, frame.stamp, imu_, common::ImuBias{}));
  }
  frames_.push_back(frame);
  while (static_cast<int>(frames_.size()) > params_.frames) {
    frames_.pop_front();
    pre_.pop_front();
  }
  if (static_cast<int>(frames_.size()) < params_.frames) return std::nullopt;
  return try_initialize();
}

// Per camera, the oldest frame sharing min_correspondences features with the newest at a mean
// parallax of min_parallax_px or more; of those, the camera with the largest parallax.
VisualSfmInitializer::Choice VisualSfmInitializer::choose_pair() const {
  Choice best;
  const int newest = static_cast<int>(frames_.size()) - 1;
  for (std::uint32_t c = 0; c < cameras_.size(); ++c) {
    const Tracks tracks = tracks_of(frames_, c);
    for (int l = 0; l < newest; ++l) {
      int count = 0;
      double sum = 0.0;
      for (const auto& [id, track] : tracks) {
        const Seen *a = in_frame(track, l), *b = in_frame(track, newest);
        if (!a || !b) continue;
        ++count;
        sum += std::acos(std::clamp(a->bearing.dot(b->bearing), -1.0, 1.0)) * cameras_[c].focal_px;
      }
      const double parallax = count > 0 ? sum / count : 0.0;
      if (count < params_.min_correspondences || parallax < params_.min_parallax_px) continue;
      if (parallax > best.parallax_px) best = {static_cast<int>(c), l, parallax};
      break;  // the oldest qualifying frame of this camera
    }
  }
  return best;
}

// The structure of one camera's window: the pair's five-point motion, the other frames by
// PnP against the points triangulated so far, then the bundle adjustment. Writes why it failed.
std::optional<VisualSfmInitializer::Structure> VisualSfmInitializer::reconstruct(const Choice& pair) {
  const auto& cam = cameras_[static_cast<std::size_t>(pair.camera)];
  vision::TwoViewParams tv;
  tv.threshold_rad = params_.ransac_px / cam.focal_px;
  tv.min_inliers = params_.min_correspondences;
  const int n = static_cast<int>(frames_.size()), newest = n - 1;
  const Tracks tracks = tracks_of(frames_, static_cast<std::uint32_t>(pair.camera));
  std::vector<Eigen::Vector3d> a, b;
  for (const auto& [id, track] : tracks)
    if (const Seen *sa = in_frame(track, pair.frame), *sb = in_frame(track, newest); sa && sb) {
      a.push_back(sa->bearing);
      b.push_back(sb->bearing);
    }
  const auto rel = vision::relative_pose_five_point(a, b, tv);
  if (!rel) return fail("five-point: no relative pose");
  Poses poses(static_cast<std::size_t>(n));
  poses[static_cast<std::size_t>(pair.frame)] = Eigen::Isometry3d::Identity();
  poses[static_cast<std::size_t>(newest)] = common::make_isometry(rel->R_b_a, rel->t_b_a).inverse();
  const double min_angle = params_.min_triangulation_angle_deg * M_PI / 180.0;
  Points points = triangulate(tracks, poses, min_angle);
  for (int k : pnp_order(pair.frame, newest)) {
    std::vector<Eigen::Vector3d> X, x;
    for (const auto& [id, P] : points)
      if (const Seen* s = in_frame(tracks.at(id), k)) {
        X.push_back(P);
        x.push_back(s->bearing);
      }
    const auto T_cam_ref = vision::pose_from_points(X, x, tv);
    if (!T_cam_ref)
      return fail("pnp: frame " + std::to_string(k) + " could not be posed from " + std::to_string(X.size()) + " points");
    poses[static_cast<std::size_t>(k)] = T_cam_ref->inverse();
    points = triangulate(tracks, poses, min_angle);
  }
  return refine(pair, tracks, poses, points);
}

std::optional<VisualSfmInitializer::Structure> VisualSfmInitializer::refine(const Choice& pair, const Tracks& tracks,
                                                                              Poses& poses, Points& points) {
  std::vector<std::uint64_t> ids;
  std::vector<backend::SfmTrack> bundle = bundle_tracks(tracks, poses, points, ids);
  Structure out;
  for (const auto& T : poses) out.T_ref_cam.push_back(*T);
  backend::SfmBundleParams bp;
  bp.focal_px = cameras_[static_cast<std::size_t>(pair.camera)].focal_px;
  bp.huber_px = params_.ransac_px;
  if (!backend::bundle_adjust(out.T_ref_cam, bundle, pair.frame, static_cast<int>(poses.size()) - 1, bp))
    return fail("bundle adjustment failed");
  for (std::size_t k = 0; k < poses.size(); ++k) poses[k] = out.T_ref_cam[k];
  for (std::size_t t = 0; t < bundle.size(); ++t)
    points[ids[t]] = out.T_ref_cam[static_cast<std::size_t>(bundle[t].anchor)] *
                     (bundle[t].anchor_bearing / bundle[t].inverse_depth);
  out.lidar_scale = lidar_scale(tracks, poses, points, params_.min_lidar_depths);
  out.points = static_cast<int>(bundle.size());
  return out;
}

std::optional<SfmInitResult> VisualSfmInitializer::try_initialize() {
  const Choice pair = choose_pair();
  if (pair.camera < 0) return fail("parallax: no frame pair with enough shared features and parallax");
  const auto structure = reconstruct(pair);
  if (!structure) return std::nullopt;
  const auto& cam = cameras_[static_cast<std::size_t>(pair.camera)];
  std::vector<backend::SfmFrame> sfm;
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    const Eigen::Isometry3d& T = structure->T_ref_cam[k];
    sfm.push_back({frames_[k].stamp, T.linear() * cam.T_imu_cam.linear().transpose(), T.translation()});
  }
  backend::AlignmentParams ap;
  ap.gravity_mps2 = imu_.gravity_mps2;
  ap.max_gravity_error_mps2 = params_.max_gravity_error_mps2;
  const backend::Alignment al =
      backend::align_visual_inertial(sfm, std::vector<imu::Preintegration>(pre_.begin(), pre_.end()), cam.T_imu_cam,
                                     structure->lidar_scale.value_or(0.0), ap);
  if (!al.ok()) return fail("alignment: " + al.failure);
  failure_.clear();
  SfmInitResult r;
  r.window_states = al.states;
  r.window_frames.assign(frames_.begin(), frames_.end());
  r.window_pre.assign(pre_.begin(), pre_.end());
  r.camera = pair.camera;
  r.points = structure->points;
  r.scale = al.scale;
  r.scale_from_lidar = structure->lidar_scale.has_value();
  return r;
}

std::nullopt_t VisualSfmInitializer::fail(const std::string& why) {
  failure_ = why;
  return std::nullopt;
}

}  // namespace emvlio::odometry
