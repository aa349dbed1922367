#include "server/snapshot_scene.hpp"

#include <filesystem>
#include <memory>

#include "estimator/io/atomic_file.hpp"
#include "render/mesh_export.hpp"
#include "render/offscreen_context.hpp"
#include "render/png.hpp"
#include "render/snapshot_renderer.hpp"

namespace emvlio::server {

namespace {

// Camera (x right, y down, z forward) in the body frame (x forward, y left, z up).
Eigen::Isometry3d T_imu_cam() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);  // cam x = -body y
  R.col(1) = Eigen::Vector3d(0, 0, -1);  // cam y = -body z
  R.col(2) = Eigen::Vector3d(1, 0, 0);   // cam z = body x
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  return T;
}

std::string as_string(const std::vector<std::uint8_t>& bytes) {
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace

render::Scene scene_from_snapshot(const odometry::OdometrySnapshot& snapshot) {
  render::Scene scene;
  scene.points.reserve(snapshot.map_points.size());
  snapshot.map_points.for_each([&scene](const common::Point& p) { scene.points.push_back(p); });
  scene.trajectory.points.reserve(snapshot.trajectory.size());
  snapshot.trajectory.for_each(
      [&scene](const common::StampedPose& p) { scene.trajectory.points.push_back(p.T_world_imu.translation()); });
  if (!snapshot.trajectory.empty()) scene.current_pose = snapshot.trajectory.back().T_world_imu;
  for (const auto& l : snapshot.loops) scene.loop_edges.emplace_back(l.from, l.to);
  const Eigen::Isometry3d T_bc = T_imu_cam();
  snapshot.keyframes.for_each(
      [&](const common::StampedPose& k) { scene.keyframes.push_back(k.T_world_imu * T_bc); });
  return scene;
}

render::View view_for(const RenderRequest& request) {
  render::View view;
  view.mode = request.view == SnapshotView::kOrbit    ? render::ViewMode::kOrbit
              : request.view == SnapshotView::kFollow ? render::ViewMode::kFollow
                                                      : render::ViewMode::kTop;
  view.width = request.width;
  view.height = request.height;
  return view;
}

RenderFactory make_snapshot_render_factory(const render::RenderParams& params) {
  return [params] {
    // Members destroyed in reverse order: the renderer before its context, on this thread.
    struct Gl {
      explicit Gl(const render::RenderParams& p) : renderer(context, p) {}
      render::OffscreenContext context;
      render::SnapshotRenderer renderer;
    };
    auto gl = std::make_shared<Gl>(params);
    return RenderFunction([gl](const odometry::OdometrySnapshot& s, const RenderRequest& r) {
      const render::SnapshotResult result = gl->renderer.render(scene_from_snapshot(s), view_for(r));
      return as_string(render::encode_png(result.image));
    });
  };
}

void write_mesh_exports(const odometry::OdometrySnapshot& snapshot, const std::string& dir,
                        const render::RenderParams& params) {
  const render::Scene scene = scene_from_snapshot(snapshot);
  if (scene.points.empty() && scene.trajectory.points.empty()) return;  // nothing to export
  const auto write = [&](render::ExportFormat format, const std::string& name) {
    const render::ExportedFile file = render::export_scene(scene, format, params);
    io::write_file_atomically(dir + "/" + name, as_string(file.bytes));
    if (!file.mtl_bytes.empty()) io::write_file_atomically(dir + "/map.mtl", as_string(file.mtl_bytes));
  };
  write(render::ExportFormat::kGlb2, "map.glb");
  write(render::ExportFormat::kPlyBinary, "map.ply");
  write(render::ExportFormat::kObj, "map.obj");
}

}  // namespace emvlio::server
