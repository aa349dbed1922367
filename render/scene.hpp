#pragma once
// What the snapshot renderer draws: a plain scene (no estimator types; the server adapts its
// OdometrySnapshot into one), a view (how to look at it) and RenderParams (config-level
// settings, visit() protocol of estimator/common/params.hpp).
//
// Frames: everything in the world frame (z up, m). Poses are T_world_imu (body x forward,
// z up) for the current pose, T_world_cam (camera x right, y down, z forward) for keyframes.
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/params_limits.hpp"

namespace emvlio::render {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba& x, const Rgba& y) {
    return x.r == y.r && x.g == y.g && x.b == y.b && x.a == y.a;
  }
};

// The trajectory colours of snapshots and exports.
inline constexpr Rgba kTrajectoryColor{40, 220, 70, 255};  // the paper's Fig. 1 green
inline constexpr Rgba kGroundTruthColor{200, 200, 210, 255};
inline constexpr Rgba kLoopEdgeColor{255, 60, 200, 255};  // magenta: apart from map and paths

struct Polyline {
  std::vector<Eigen::Vector3d> points;  // world, m
};

struct Scene {
  std::vector<Eigen::Vector3f> points;  // map points, world, m
  std::vector<Rgba> colors;             // empty: colour by height; else one per point
  Polyline trajectory;                  // estimated path (green, the paper's Fig. 1 look)
  Polyline ground_truth;                // optional reference path (empty: not drawn)
  std::optional<Eigen::Isometry3d> current_pose;  // T_world_imu: a marker
  std::vector<Eigen::Isometry3d> keyframes;       // T_world_cam: small frusta
  // Loop closures: segments between the two keyframes' positions (world, m).
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> loop_edges;
};

enum class ViewMode { kTop, kOrbit, kFollow };
inline const ChoiceNames<ViewMode> kViewModeNames = {
    {"top", ViewMode::kTop}, {"orbit", ViewMode::kOrbit}, {"follow", ViewMode::kFollow}};

// How to look at a scene. Per request (the server builds one per snapshot URL).
struct View {
  ViewMode mode = ViewMode::kTop;
  int width = 1280;  // px, 1..4096
  int height = 720;  // px, 1..4096
  Rgba background{18, 18, 22, 255};
  double point_size_px = 2.0;
  // top: orthographic, looking down -z, north (+y) up; auto-fit to the scene bounds.
  // orbit: perspective around the bounds centre.
  double azimuth_rad = -2.35619449;   // from +x towards +y, of the eye around the target
  double elevation_rad = 0.61086524;  // above the horizon (35 deg)
  double distance_m = 0.0;            // 0: auto-fit the bounding sphere
  double fov_y_rad = 0.78539816;      // perspective views (45 deg)
  // Auto-fit framing robust to far returns (issue #16): the centred fit_fraction quantiles
  // of the map points per axis (0.96: 2-98 %, as the height colours), widened by fit_margin x
  // their size on each side but never beyond the points' full extent; trajectories are
  // always contained. A compact map is framed whole, exactly as with fit_fraction 1; a real
  // scan with a few returns 200 m out is framed on its bulk. fit_fraction 1: every point.
  double fit_fraction = 0.96;
  double fit_margin = 0.5;
  // follow: perspective from behind the current pose (or the trajectory's last point).
  double follow_back_m = 15.0;
  double follow_up_m = 8.0;
  bool show_grid = true;
  bool show_trajectory = true;
  bool show_frusta = true;
};

enum class Colormap { kTurbo, kViridis };
inline const ChoiceNames<Colormap> kColormapNames = {{"turbo", Colormap::kTurbo},
                                                     {"viridis", Colormap::kViridis}};

// Renderer-wide settings (the server's config 'render' section).
struct RenderParams {
  int max_display_points = 2000000;  // display budget: larger maps are decimated (stride)
  Colormap colormap = Colormap::kTurbo;
  double height_percentile_low = 0.02;   // colour-by-height range from robust percentiles ...
  double height_percentile_high = 0.98;  // ... clamped outside
  double trajectory_width_px = 3.0;
  double frustum_size_m = 0.0;       // 0: 1.5 % of the scene extent
  double marker_size_m = 0.0;        // current-pose arrow length; 0: 3 % of the extent
  double grid_target_cells = 10.0;   // grid spacing: a 1-2-5 step giving about this many cells
  bool round_points = false;         // discs instead of squares (slower on llvmpipe)

  template <class V>
  void visit(V& v) {
    v.field("max_display_points", max_display_points, Limits<int>{1000, 100000000});
    v.choice("colormap", colormap, kColormapNames);
    v.field("height_percentile_low", height_percentile_low, Limits<double>{0.0, 0.5});
    v.field("height_percentile_high", height_percentile_high, Limits<double>{0.5, 1.0});
    v.field("trajectory_width_px", trajectory_width_px, Limits<double>{0.5, 32.0});
    v.field("frustum_size_m", frustum_size_m, Limits<double>{0.0, 1000.0});
    v.field("marker_size_m", marker_size_m, Limits<double>{0.0, 1000.0});
    v.field("grid_target_cells", grid_target_cells, Limits<double>{1.0, 100.0});
    v.field("round_points", round_points);
  }
};

// Checks a view's sizes and angles; throws RenderError naming the field.
void validate(const View& view);

}  // namespace emvlio::render
