#include "sim/preview.hpp"

#include <algorithm>
#include <cmath>

#include "estimator/vision/camera_model.hpp"
#include "sim/camera_synth.hpp"

namespace emvlio::sim {
namespace {

void dot(render::Image& img, const Eigen::Vector2d& px, int radius, std::uint8_t grey) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = static_cast<int>(std::lround(px.x())) + dx, y = static_cast<int>(std::lround(px.y())) + dy;
      if (dx * dx + dy * dy > radius * radius || x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
      *img.at(x, y) = grey;
    }
}

}  // namespace

render::Image top_view(const Simulation& sim, int size_px) {
  const Eigen::AlignedBox3d& b = sim.world().bounds;
  const Eigen::Vector3d centre = b.center();
  const double half = 0.55 * std::max(b.sizes().x(), b.sizes().y());
  // A narrow lens from high up (nearly orthographic), ideal pinhole: no lens table.
  const double height = 3.0 * half;
  common::CameraParams top;
  top.width = top.height = size_px;
  top.intrinsics << size_px / 2.0 * height / half, size_px / 2.0 * height / half,
      (size_px - 1) / 2.0, (size_px - 1) / 2.0;
  top.distortion.setZero();
  const vision::CameraModel model(top);
  render::PinholeCamera cam;
  cam.width = cam.height = size_px;
  cam.fx = model.fx();
  cam.fy = model.fy();
  cam.cx = model.cx();
  cam.cy = model.cy();
  cam.far_m = height + 50.0;
  // Camera x right = world x, y down = world -y, z forward = world -z.
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  T_world_cam.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  T_world_cam.translation() = Eigen::Vector3d(centre.x(), centre.y(), b.max().z() + height);
  render::OffscreenContext ctx;
  render::MeshRenderer renderer(ctx, to_mesh_world(sim.world(), false));
  render::Image img = renderer.render(cam, T_world_cam).grey;
  const Eigen::Isometry3d T_cam_world = T_world_cam.inverse();
  const auto poses = sim.ground_truth(20.0);
  auto pixel = [&](const common::StampedPose& p) {
    return model.project(T_cam_world * p.T_world_imu.translation());
  };
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& p : poses)
      if (const vision::ProjectResult px = pixel(p); px.valid)
        dot(img, px.pixel, pass == 0 ? 3 : 1, pass == 0 ? 255 : 0);
  if (!poses.empty())
    if (const vision::ProjectResult px = pixel(poses.front()); px.valid) dot(img, px.pixel, 7, 255);
  return img;
}

std::vector<render::Image> camera_frames(const Simulation& sim, common::Timestamp t) {
  CameraSynthesizer cams(sim.world(), sim.rig().cameras, sim.scenario().camera_texture_filter);
  std::vector<render::Image> out;
  const Eigen::Isometry3d T_world_imu = sim.state_at(t).T_world_imu;
  for (std::size_t i = 0; i < sim.rig().cameras.size(); ++i)
    out.push_back(cams.render(i, T_world_imu * sim.rig().cameras[i].T_imu_cam).grey);
  return out;
}

}  // namespace emvlio::sim
