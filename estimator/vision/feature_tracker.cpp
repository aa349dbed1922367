#include "estimator/vision/feature_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "estimator/vision/affine_anchor.hpp"

namespace emvlio::vision {

struct FeatureTracker::Images {
  cv::Ptr<cv::CLAHE> clahe;
  cv::Mat grey;                      // this frame, owned (the pyramid may point into it)
  std::vector<cv::Mat> pyramid;      // this frame's KLT pyramid (with derivatives)
  std::vector<cv::Mat> previous;     // the previous frame's
  std::unordered_map<FeatureId, AffineAnchor> anchors;  // per live track (affine refinement)
};

namespace {

cv::Point2f to_cv(const Eigen::Vector2d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y())};
}

bool inside(const cv::Point2f& p, int width, int height, int border) {
  return p.x >= border && p.y >= border && p.x <= width - 1 - border &&
         p.y <= height - 1 - border && std::isfinite(p.x) && std::isfinite(p.y);
}

// The undistorted point on a virtual pinhole with the camera's own fx, cx, cy, so that the
// RANSAC threshold stays in (about) pixels while the epipolar geometry holds exactly
// (a distorted image has no fundamental matrix).
bool undistorted_pixel(const CameraModel& model, const cv::Point2f& p, cv::Point2f& out) {
  const UnprojectResult r = model.unproject(Eigen::Vector2d(p.x, p.y));
  if (!r.converged || r.bearing.z() < 1e-6) return false;
  out = {static_cast<float>(model.fx() * r.bearing.x() / r.bearing.z() + model.cx()),
         static_cast<float>(model.fx() * r.bearing.y() / r.bearing.z() + model.cy())};
  return true;
}

}  // namespace

FeatureTracker::FeatureTracker(const common::CameraParams& camera, std::uint32_t camera_index,
                               const FeatureTrackerParams& params)
    : model_(camera), camera_index_(camera_index), params_(params),
      images_(std::make_unique<Images>()) {
  if (params_.clahe)
    images_->clahe = cv::createCLAHE(params_.clahe_clip_limit,
                                     cv::Size(params_.clahe_tiles, params_.clahe_tiles));
}

FeatureTracker::~FeatureTracker() = default;
FeatureTracker::FeatureTracker(FeatureTracker&&) noexcept = default;
FeatureTracker& FeatureTracker::operator=(FeatureTracker&&) noexcept = default;

void FeatureTracker::reset() {
  previous_.clear();
  images_->previous.clear();
  images_->pyramid.clear();
  images_->anchors.clear();
}

namespace {

void check_image(const common::CameraImage& image, const CameraModel& model) {
  if (image.width != model.width() || image.height != model.height() ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height)
    throw std::invalid_argument("FeatureTracker: image of " + image.camera_id + " is " +
                                std::to_string(image.width) + "x" + std::to_string(image.height) +
                                ", the camera is " + std::to_string(model.width()) + "x" +
                                std::to_string(model.height()));
}

// Forward KLT, then backward from where it landed: a track is kept only when it comes back to
// within max_forward_backward_px of its start (Kalal et al. 2010, forward-backward error).
std::vector<cv::Point2f> klt_forward_backward(const std::vector<cv::Mat>& from,
                                              const std::vector<cv::Mat>& to,
                                              const std::vector<cv::Point2f>& start,
                                              const FeatureTrackerParams& p,
                                              std::vector<int>& verdict) {
  const cv::Size window(p.klt_window_px, p.klt_window_px);
  const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                              p.klt_max_iterations, p.klt_epsilon);
  std::vector<cv::Point2f> ahead, back;
  std::vector<unsigned char> ok_ahead, ok_back;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(from, to, start, ahead, ok_ahead, err, window, p.klt_pyramid_levels, stop,
                           0, p.klt_min_eigenvalue);
  back = start;  // the true start is the natural first guess of the way back
  cv::calcOpticalFlowPyrLK(to, from, ahead, back, ok_back, err, window, p.klt_pyramid_levels, stop,
                           cv::OPTFLOW_USE_INITIAL_FLOW, p.klt_min_eigenvalue);
  verdict.assign(start.size(), 0);  // 0 kept, 1 KLT lost, 2 forward-backward
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (!ok_ahead[i] || !ok_back[i]) verdict[i] = 1;
    else if (std::hypot(back[i].x - start[i].x, back[i].y - start[i].y) > p.max_forward_backward_px)
      verdict[i] = 2;
  }
  return ahead;
}

}  // namespace

TrackResult FeatureTracker::track(const common::CameraImage& image) {
  check_image(image, model_);
  Images& im = *images_;
  const cv::Mat raw(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  if (im.clahe) im.clahe->apply(raw, im.grey);
  else raw.copyTo(im.grey);
  std::swap(im.previous, im.pyramid);
  cv::buildOpticalFlowPyramid(im.grey, im.pyramid, cv::Size(params_.klt_window_px, params_.klt_window_px),
                              params_.klt_pyramid_levels, true);
  TrackResult result;
  if (!previous_.empty() && !im.previous.empty()) track_previous(image.stamp, result);
  detect_new(result);
  if (params_.affine_refinement) update_anchors(result);
  previous_ = result.features;
  previous_stamp_ = image.stamp;
  return result;
}

void FeatureTracker::track_previous(common::Timestamp stamp, TrackResult& r) {
  std::vector<cv::Point2f> start;
  start.reserve(previous_.size());
  for (const Feature& f : previous_) start.push_back(to_cv(f.pixel));
  std::vector<int> verdict;
  const std::vector<cv::Point2f> moved =
      klt_forward_backward(images_->previous, images_->pyramid, start, params_, verdict);
  const double dt = common::to_seconds(stamp - previous_stamp_);
  std::vector<Feature> before, after;
  for (std::size_t i = 0; i < previous_.size(); ++i) {
    if (verdict[i] == 0 && !inside(moved[i], model_.width(), model_.height(), params_.border_px))
      verdict[i] = 1;
    if (verdict[i] == 1) ++r.lost_klt;
    if (verdict[i] == 2) ++r.lost_forward_backward;
    if (verdict[i] != 0) continue;
    Feature f = previous_[i];
    f.pixel = Eigen::Vector2d(moved[i].x, moved[i].y);
    if (params_.affine_refinement && (f.track_length + f.id) % params_.affine_every_frames == 0 && !refine(f, r)) {
      ++r.lost_affine;
      continue;
    }
    const UnprojectResult ray = model_.unproject(f.pixel);
    if (!ray.converged) { ++r.lost_klt; continue; }
    f.bearing = ray.bearing;
    f.velocity_px_s = dt > 0.0 ? Eigen::Vector2d((f.pixel - previous_[i].pixel) / dt)
                               : Eigen::Vector2d::Zero();
    f.track_length += 1;
    f.depth_m = 0.0;
    before.push_back(previous_[i]);
    after.push_back(f);
  }
  const std::vector<bool> keep = epipolar_inliers(before, after);
  for (std::size_t i = 0; i < after.size(); ++i) {
    if (keep[i]) r.features.push_back(after[i]);
    else ++r.lost_ransac;
  }
}

AffineRefineParams FeatureTracker::affine_params() const {
  AffineRefineParams a;
  a.patch_px = params_.affine_patch_px;
  a.min_correlation = params_.affine_min_correlation;
  a.max_shift_px = params_.affine_max_shift_px;
  return a;
}

// Re-aligns a KLT position to the track's first patch (affine_anchor.hpp). False: the track
// is lost, its first patch not found again affine_max_refusals times in a row (it is occluded
// or has slid onto something else, which KLT alone would follow for metres).
bool FeatureTracker::refine(Feature& f, TrackResult& r) {
  const auto it = images_->anchors.find(f.id);
  if (it == images_->anchors.end()) return true;
  AffineAnchor& anchor = it->second;
  const std::optional<cv::Point2f> at = refine_affine(images_->grey, to_cv(f.pixel), anchor, affine_params());
  if (at) {
    f.pixel = Eigen::Vector2d(at->x, at->y);
    anchor.refusals_in_a_row = 0;
    return true;
  }
  ++r.affine_refused;
  return ++anchor.refusals_in_a_row < params_.affine_max_refusals;
}

// Anchors for the new tracks, none for the lost ones.
void FeatureTracker::update_anchors(const TrackResult& r) {
  std::unordered_map<FeatureId, AffineAnchor> next;
  next.reserve(r.features.size());
  for (const Feature& f : r.features) {
    auto it = images_->anchors.find(f.id);
    if (it != images_->anchors.end()) next.emplace(f.id, std::move(it->second));
    else next.emplace(f.id, make_anchor(images_->grey, to_cv(f.pixel), affine_params()));
  }
  images_->anchors = std::move(next);
}

std::vector<bool> FeatureTracker::epipolar_inliers(const std::vector<Feature>& before,
                                                   const std::vector<Feature>& after) const {
  std::vector<bool> keep(after.size(), true);
  if (!params_.ransac || after.size() < 8) return keep;  // the 8-point minimum
  std::vector<cv::Point2f> a, b;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < after.size(); ++i) {
    cv::Point2f ua, ub;
    if (!undistorted_pixel(model_, to_cv(before[i].pixel), ua) ||
        !undistorted_pixel(model_, to_cv(after[i].pixel), ub))
      continue;  // beyond 90 deg off axis: no pinhole point, keep it unjudged
    a.push_back(ua);
    b.push_back(ub);
    index.push_back(i);
  }
  if (a.size() < 8) return keep;
  std::vector<unsigned char> inlier;
  // OpenCV's RANSAC seeds its own generator per call: the same points give the same answer.
  cv::findFundamentalMat(a, b, cv::FM_RANSAC, params_.ransac_threshold_px,
                         params_.ransac_confidence, inlier);
  if (inlier.size() != a.size()) return keep;  // degenerate input: nothing estimated
  for (std::size_t k = 0; k < index.size(); ++k) keep[index[k]] = inlier[k] != 0;
  return keep;
}

namespace {

// The detection mask: 255 where a new corner may go, 0 within min_distance of a kept feature
// and in the border.
cv::Mat border_mask(int width, int height, int border) {
  cv::Mat mask(height, width, CV_8UC1, cv::Scalar(0));
  if (width > 2 * border && height > 2 * border)
    mask(cv::Rect(border, border, width - 2 * border, height - 2 * border)).setTo(255);
  return mask;
}

// The tracks that keep their place: longest-tracked first (ties by id, so the order is
// deterministic); one within min_distance of an older one is dropped (VINS-Mono's setMask).
std::vector<Feature> thin_by_distance(std::vector<Feature> tracks, cv::Mat& mask, double min_distance) {
  std::stable_sort(tracks.begin(), tracks.end(), [](const Feature& a, const Feature& b) {
    return a.track_length != b.track_length ? a.track_length > b.track_length : a.id < b.id;
  });
  std::vector<Feature> kept;
  const int radius = static_cast<int>(std::lround(min_distance));
  for (const Feature& f : tracks) {
    const cv::Point p(static_cast<int>(std::lround(f.pixel.x())), static_cast<int>(std::lround(f.pixel.y())));
    if (mask.at<unsigned char>(p) == 0) continue;
    kept.push_back(f);
    if (radius > 0) cv::circle(mask, p, radius, cv::Scalar(0), cv::FILLED);
  }
  return kept;
}

}  // namespace

void FeatureTracker::detect_new(TrackResult& r) {
  const int w = model_.width(), h = model_.height();
  cv::Mat mask = border_mask(w, h, params_.border_px);
  r.features = thin_by_distance(std::move(r.features), mask, params_.min_distance_px);
  r.tracked = static_cast<int>(r.features.size());
  const int cols = params_.grid_cols, rows = params_.grid_rows;
  const int share = (params_.max_features + cols * rows - 1) / (cols * rows);  // a cell's target
  std::vector<int> in_cell(static_cast<std::size_t>(cols * rows), 0);
  for (const Feature& f : r.features) {
    const int cx = std::clamp(static_cast<int>(f.pixel.x() * cols / w), 0, cols - 1);
    const int cy = std::clamp(static_cast<int>(f.pixel.y() * rows / h), 0, rows - 1);
    ++in_cell[static_cast<std::size_t>(cy * cols + cx)];
  }
  for (int c = 0; c < cols * rows; ++c) {
    const int room = params_.max_features - static_cast<int>(r.features.size());
    const int wanted = std::min(share - in_cell[static_cast<std::size_t>(c)], room);
    if (wanted <= 0) continue;
    const int x0 = (c % cols) * w / cols, x1 = (c % cols + 1) * w / cols;
    const int y0 = (c / cols) * h / rows, y1 = (c / cols + 1) * h / rows;
    detect_in_cell(cv::Rect(x0, y0, x1 - x0, y1 - y0), wanted, mask, r);
  }
}

// Shi-Tomasi corners of one grid cell (quality relative to the cell's strongest corner, which
// is what spreads features over weakly textured parts too), then the global mask, so corners
// of neighbouring cells also keep min_distance apart.
void FeatureTracker::detect_in_cell(const cv::Rect& cell, int wanted, cv::Mat& mask, TrackResult& r) {
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(images_->grey(cell), corners, wanted, params_.quality_level,
                          params_.min_distance_px, mask(cell), params_.corner_block_size);
  const int radius = static_cast<int>(std::lround(params_.min_distance_px));
  for (const cv::Point2f& q : corners) {
    const cv::Point2f p(q.x + static_cast<float>(cell.x), q.y + static_cast<float>(cell.y));
    const cv::Point pi(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
    if (!inside(p, model_.width(), model_.height(), params_.border_px) ||
        mask.at<unsigned char>(pi) == 0)
      continue;
    const UnprojectResult ray = model_.unproject(Eigen::Vector2d(p.x, p.y));
    if (!ray.converged) continue;
    Feature f;
    f.id = make_feature_id(camera_index_, next_local_id_++);
    f.camera_index = camera_index_;
    f.pixel = Eigen::Vector2d(p.x, p.y);
    f.bearing = ray.bearing;
    r.features.push_back(f);
    ++r.detected;
    if (radius > 0) cv::circle(mask, pi, radius, cv::Scalar(0), cv::FILLED);
  }
}

}  // namespace emvlio::vision
