// The tracker against the simulator's ground truth: a corner found in the first image is a
// world point (its pixel's ray cast against the world's meshes); after ten frames of the walk its
// track must lie within 1 px of where the true pose projects that point, for >= 90 % of the
// tracks, in each of the three cameras.
//
// Measured finding (2026-12-16): with KLT alone, tracks on the ground within ~5 m drifted
// ~0.12 px per frame from the geometric truth (71.5 / 76.5 / 86.9 % within 1 px after ten
// frames). The renderer is not the cause: warping the first image's patch by the true local
// affine map (from ray casts) matches the tenth image at offsets of 0-0.5 px, while the best
// translation-only match sits 1-3 px off, the patch having grown and sheared by ~30 %. That is
// KLT's translation model; the tracker's affine re-alignment to each track's first patch
// (affine_anchor.hpp, on by default) removes the accumulation (97-100 % here, 2026-12-21).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "estimator/vision/camera_model.hpp"
#include "estimator/vision/feature_tracker.hpp"
#include "sim_frames.hpp"

namespace emvlio::vision {
namespace {

// The world point under a pixel, when the surface is smooth over the KLT window's core. A
// corner where a near edge crosses a far surface is no point of the world: it slides along
// both as the camera moves, so it has no true projection to compare with. Smooth = the
// inverse depth is locally affine in the pixel (exact for a plane seen by a pinhole): its
// second differences stay within 1 % of it, which a depth step breaks at once.
constexpr int kSmoothRadiusPx = 5;

bool smooth_surface(const render::DepthImage& d, int u, int v) {
  constexpr int r = kSmoothRadiusPx;
  const double w0 = 1.0 / d.at(u, v);
  for (int y = v - r; y <= v + r; ++y)
    for (int x = u - r; x <= u + r; ++x) {
      const float z[5] = {d.at(x - 1, y), d.at(x, y), d.at(x + 1, y), d.at(x, y - 1), d.at(x, y + 1)};
      for (float zi : z)
        if (!(zi > 0.f)) return false;
      const double ddx = 1.0 / z[0] - 2.0 / z[1] + 1.0 / z[2];
      const double ddy = 1.0 / z[3] - 2.0 / z[1] + 1.0 / z[4];
      if (std::abs(ddx) > 0.01 * w0 || std::abs(ddy) > 0.01 * w0) return false;
    }
  return true;
}

// The world point seen at a sub-pixel position: the pixel's ray cast against the world's
// meshes (exact geometry). The rendered depth is only a check that the ray hit the surface
// the image shows there: the lens remap samples depth at the nearest source pixel, which on
// the ground near the feet is centimetres off the ray and would make the truth, not the track,
// wrong.
bool world_point(const testing::SimFrame& f, const CameraModel& model, const sim::RayCaster& caster,
                 const Eigen::Vector2d& px, Eigen::Vector3d& out) {
  const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
  constexpr int m = kSmoothRadiusPx + 1;
  if (u < m || v < m || u >= f.depth.width - m || v >= f.depth.height - m) return false;
  if (!smooth_surface(f.depth, u, v)) return false;
  const UnprojectResult ray = model.unproject(px);
  if (!ray.converged) return false;
  const Eigen::Vector3d dir = f.T_world_cam.linear() * ray.bearing.normalized();
  const sim::RayHit hit = caster.cast(f.T_world_cam.translation(), dir, 0.05, 500.0);
  if (!hit.hit) return false;
  const double z = hit.range * ray.bearing.normalized().z();
  if (std::abs(z - f.depth.at(u, v)) > 0.02 * z) return false;  // not the surface rendered there
  out = f.T_world_cam.translation() + hit.range * dir;
  return true;
}

struct Accuracy {
  int judged = 0, within = 0, within3 = 0;
  double worst = 0.0;
  void add(double e) {
    ++judged;
    within += e <= 1.0;
    within3 += e <= 3.0;
    worst = std::max(worst, e);
  }
  double percent() const { return 100.0 * within / std::max(1, judged); }
};

// Closer than this a point is on the ground near the walker's feet (the cameras sit ~1.5 m up).
constexpr double kNearGroundM = 5.0;

struct CameraAccuracy {
  std::string id;
  Accuracy all, far;
  std::size_t corners = 0;
};

// Each camera's tracks over two ten-frame stretches of ci_quad's walk, judged against geometry.
std::vector<CameraAccuracy> track_accuracy(const FeatureTrackerParams& params) {
  testing::SimCameras sim("ci_quad");
  const common::Timestamp dt = common::from_seconds(0.05);
  std::vector<CameraAccuracy> out;
  for (std::size_t c = 0; c < sim.cameras().size(); ++c) {
    const CameraModel model(sim.cameras()[c]);
    CameraAccuracy a;
    a.id = sim.cameras()[c].id;
    for (const double start_s : {3.0, 6.0}) {  // two stretches of the walk, for more tracks
      const common::Timestamp t0 = common::from_seconds(start_s);
      FeatureTracker tracker(sim.cameras()[c], static_cast<std::uint32_t>(c), params);
      std::map<FeatureId, Eigen::Vector3d> truth;
      const testing::SimFrame first = sim.frame(c, t0);
      for (const Feature& f : tracker.track(first.image).features) {
        Eigen::Vector3d p;
        if (world_point(first, model, sim.simulation().caster(), f.pixel, p)) truth[f.id] = p;
      }
      a.corners += truth.size();
      TrackResult last;
      testing::SimFrame frame;
      constexpr int frames = 10;
      for (int k = 1; k <= frames; ++k) {
        frame = sim.frame(c, t0 + k * dt);
        last = tracker.track(frame.image);
      }
      for (const Feature& f : last.features) {
        const auto it = truth.find(f.id);
        if (it == truth.end() || f.track_length != frames + 1) continue;
        const Eigen::Vector3d p_cam = frame.T_world_cam.inverse() * it->second;
        const ProjectResult p = model.project(p_cam);
        if (!p.valid) continue;
        const double e = (p.pixel - f.pixel).norm();
        a.all.add(e);
        if (p_cam.norm() >= kNearGroundM) a.far.add(e);
      }
    }
    std::printf("%s: %d of %zu first-frame corners tracked 10 frames: %.1f %% within 1 px (worst %.2f px); "
                "beyond %.0f m: %d, %.1f %% within 1 px (worst %.2f px)\n",
                a.id.c_str(), a.all.judged, a.corners, a.all.percent(), a.all.worst, kNearGroundM, a.far.judged,
                a.far.percent(), a.far.worst);
    out.push_back(a);
  }
  return out;
}

// The defaults (affine re-alignment every 2nd frame): above the bar of >= 90 % within
// 1 px over all tracks, with a margin (97.6-100 % measured).
TEST(TrackerSim, AffineTracksStayWithinOnePixelOfTheTrueProjectionOverTenFrames) {
  for (const CameraAccuracy& a : track_accuracy(FeatureTrackerParams{})) {  // the default
    RecordProperty(a.id + "_within_1px_percent", std::to_string(a.all.percent()));
    EXPECT_GE(a.all.judged, 50) << a.id;
    EXPECT_GE(a.all.percent(), 95.0) << a.id;
    EXPECT_GE(a.far.percent(), 95.0) << a.id;
    EXPECT_GE(a.all.within3, 0.97 * a.all.judged) << a.id;
  }
}

// KLT alone (affine_refinement off): sub-pixel beyond 5 m, bounded drift on the near ground.
TEST(TrackerSim, KltTracksDriftOnlyOnTheNearGround) {
  FeatureTrackerParams klt_only;
  klt_only.affine_refinement = false;
  for (const CameraAccuracy& a : track_accuracy(klt_only)) {
    EXPECT_GE(a.all.judged, 50) << a.id;
    EXPECT_GE(a.far.judged, 25) << a.id;
    EXPECT_GE(a.far.percent(), 90.0) << a.id;
    EXPECT_GE(a.all.percent(), 60.0) << a.id;
    EXPECT_GE(a.all.within3, 0.95 * a.all.judged) << a.id;
  }
}

// A track whose first patch is not found again affine_max_refusals times in a row is dropped
// (counted in lost_affine), not left to KLT alone: with an unreachable correlation bar every
// refinement is refused, so the first frame's tracks survive one refusal and die at the second.
TEST(TrackerSim, TracksRefusedTooOftenInARowAreDropped) {
  testing::SimCameras sim("ci_quad");
  FeatureTrackerParams params;
  params.affine_every_frames = 1;
  params.affine_min_correlation = 1.0;  // noise keeps every correlation below 1
  params.affine_max_refusals = 2;
  FeatureTracker tracker(sim.cameras()[0], 0, params);
  const common::Timestamp t0 = common::from_seconds(3.0), dt = common::from_seconds(0.05);
  const TrackResult first = tracker.track(sim.frame(0, t0).image);
  ASSERT_GE(first.features.size(), 50u);
  const TrackResult second = tracker.track(sim.frame(0, t0 + dt).image);
  EXPECT_EQ(second.lost_affine, 0);
  EXPECT_GE(second.affine_refused, static_cast<int>(first.features.size() / 2));
  std::size_t survivors_of_first = 0;
  for (const Feature& f : second.features) survivors_of_first += f.track_length == 2;
  const TrackResult third = tracker.track(sim.frame(0, t0 + 2 * dt).image);
  EXPECT_GE(third.lost_affine, static_cast<int>(survivors_of_first) - 5);  // a few KLT loses first
  for (const Feature& f : third.features) EXPECT_LT(f.track_length, 3) << "a first-frame track survived";
}

}  // namespace
}  // namespace emvlio::vision
