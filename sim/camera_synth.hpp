#pragma once
// The rig's cameras rendered through render::MeshRenderer (textured world, pinhole + lens
// distortion by remapping, the lens a table built from vision::CameraModel), then degraded: sensor noise and the scenario's faults. Owns the
// OSMesa context, so it must be created and used on one thread (render/ checks this), and
// nothing of it exists in a run without cameras.
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/vision/camera_model.hpp"
#include "render/mesh_renderer.hpp"
#include "sim/scenario_params.hpp"
#include "sim/world.hpp"

namespace emvlio::sim {

// The ray of every pixel of the model's image (and a one-pixel frame), as the renderer takes
// a lens: vision::CameraModel::undistort of the pixel, none where it does not converge.
render::LensTable lens_table(const vision::CameraModel& model);
// The renderer's camera for a rig camera: its intrinsics and its lens table.
render::PinholeCamera to_pinhole(const common::CameraParams& camera);
render::MeshWorld to_mesh_world(const World& world, bool with_sky = true);

class CameraSynthesizer {
 public:
  CameraSynthesizer(const World& world, std::vector<common::CameraParams> cameras,
                    CameraTextureFilter filter = CameraTextureFilter::kTrilinear);
  ~CameraSynthesizer();
  CameraSynthesizer(const CameraSynthesizer&) = delete;
  CameraSynthesizer& operator=(const CameraSynthesizer&) = delete;

  const std::vector<common::CameraParams>& cameras() const { return cameras_; }
  // The noiseless grey image and depth of camera i seen from T_world_cam.
  render::CameraFrame render(std::size_t i, const Eigen::Isometry3d& T_world_cam);
  // Its grey image alone (the same pixels, no depth: what the sequence streams carry).
  void render_grey(std::size_t i, const Eigen::Isometry3d& T_world_cam, render::Image& grey);

 private:
  std::vector<common::CameraParams> cameras_;
  std::vector<render::PinholeCamera> pinholes_;
  std::unique_ptr<render::OffscreenContext> context_;
  std::unique_ptr<render::MeshRenderer> renderer_;
};

// Sensor noise and faults on one camera's stream, frame by frame, with its own RNG stream.
class CameraDegrader {
 public:
  CameraDegrader(double pixel_noise, std::uint64_t seed);
  // Applies noise and the active fault (nullptr: none). Returns false when the frame is
  // dropped. A frozen camera repeats its last delivered pixels.
  bool apply(const FaultParams* fault, common::CameraImage& image);
  bool has_last_frame() const { return !last_.empty(); }

 private:
  static constexpr std::size_t kNoiseTableSize = std::size_t{1} << 20;
  double pixel_noise_;
  std::mt19937_64 rng_;
  std::vector<float> noise_;  // N(0, 1) samples, drawn once
  std::vector<std::uint8_t> last_;
};

}  // namespace emvlio::sim
