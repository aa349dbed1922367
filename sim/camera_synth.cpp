#include "sim/camera_synth.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace emvlio::sim {

render::LensTable lens_table(const vision::CameraModel& model) {
  auto ray = [&model](double u, double v) -> std::optional<Eigen::Vector2d> {
    const vision::UndistortResult r = model.undistort(model.from_pixel({u, v}));
    if (!r.converged) return std::nullopt;
    return r.normalized;
  };
  return render::make_lens_table(model.width(), model.height(), ray);
}

render::PinholeCamera to_pinhole(const common::CameraParams& c) {
  const vision::CameraModel model(c);
  render::PinholeCamera p;
  p.width = c.width;
  p.height = c.height;
  p.fx = model.fx();
  p.fy = model.fy();
  p.cx = model.cx();
  p.cy = model.cy();
  p.lens = std::make_shared<const render::LensTable>(lens_table(model));
  p.near_m = 0.05;
  p.far_m = 2000.0;  // the sky box
  return p;
}

namespace {

// Cameras with one lens share its table: it is built once, and the renderer finds its remap
// by pointer.
bool same_lens(const common::CameraParams& a, const common::CameraParams& b) {
  return a.model == b.model && a.intrinsics == b.intrinsics && a.distortion == b.distortion &&
         a.width == b.width && a.height == b.height;
}

}  // namespace

render::MeshWorld to_mesh_world(const World& world, bool with_sky) {
  render::MeshWorld out;
  out.textures = world.textures;
  for (const Mesh& m : world.meshes) {
    if (m.surface == SurfaceKind::kSky && !with_sky) continue;
    render::TexturedMesh t;
    t.vertices = m.vertices;
    t.uvs = m.uvs;
    t.indices = m.indices;
    t.texture = m.texture;
    out.meshes.push_back(std::move(t));
  }
  return out;
}

CameraSynthesizer::CameraSynthesizer(const World& world, std::vector<common::CameraParams> cameras,
                                     CameraTextureFilter filter)
    : cameras_(std::move(cameras)) {
  for (std::size_t i = 0; i < cameras_.size(); ++i) {
    std::size_t j = 0;
    while (j < i && !same_lens(cameras_[j], cameras_[i])) ++j;
    pinholes_.push_back(j < i ? pinholes_[j] : to_pinhole(cameras_[i]));
  }
  context_ = std::make_unique<render::OffscreenContext>();
  render::MeshRendererOptions options;
  options.filter = filter == CameraTextureFilter::kTrilinear ? render::TextureFilter::kTrilinear
                                                             : render::TextureFilter::kMipmapNearest;
  renderer_ = std::make_unique<render::MeshRenderer>(*context_, to_mesh_world(world), options);
}

CameraSynthesizer::~CameraSynthesizer() = default;

render::CameraFrame CameraSynthesizer::render(std::size_t i, const Eigen::Isometry3d& T_world_cam) {
  return renderer_->render(pinholes_.at(i), T_world_cam);
}

void CameraSynthesizer::render_grey(std::size_t i, const Eigen::Isometry3d& T_world_cam,
                                    render::Image& grey) {
  renderer_->render_grey(pinholes_.at(i), T_world_cam, grey);
}

CameraDegrader::CameraDegrader(double pixel_noise, std::uint64_t seed)
    : pixel_noise_(pixel_noise), rng_(seed), noise_(kNoiseTableSize) {
  std::normal_distribution<float> N(0.f, 1.f);
  for (auto& x : noise_) x = N(rng_);
}

bool CameraDegrader::apply(const FaultParams* fault, common::CameraImage& image) {
  const FaultKind kind = fault ? fault->kind : FaultKind::kGap;  // kGap: no camera fault
  if (kind == FaultKind::kDropped) return false;
  if (kind == FaultKind::kFrozen && !last_.empty()) {
    image.pixels = last_;
    return true;
  }
  // Per-pixel noise: a window of the camera's Gaussian table at a random offset per frame
  // (the table is longer than a frame, so no pattern repeats within one image).
  const std::size_t offset = static_cast<std::size_t>(rng_() % kNoiseTableSize);
  const std::size_t n = image.pixels.size();
  const double a = kind == FaultKind::kSaturated ? 3.0 : kind == FaultKind::kBlack ? 0.0 : 1.0;
  const double b = kind == FaultKind::kSaturated ? 120.0 : kind == FaultKind::kBlack ? 18.0 : 0.0;
  // g' = a g + b: saturated (strong light: washed out) 3g + 120, black (a wall right in front
  // of the lens) 18; then the noise. The window wraps around the table end at most once, so
  // the loop runs in (at most) two straight pieces instead of a modulo per pixel.
  std::size_t i = 0;
  while (i < n) {
    const std::size_t start = (offset + i) % kNoiseTableSize;
    const std::size_t stop = std::min(n, i + (kNoiseTableSize - start));
    const float* noise = noise_.data() + start;
    for (std::size_t j = 0; i < stop; ++i, ++j) {
      const double g = a * image.pixels[i] + b + pixel_noise_ * noise[j];
      image.pixels[i] = static_cast<std::uint8_t>(std::clamp(g + 0.5, 0.0, 255.0));
    }
  }
  last_ = image.pixels;
  return true;
}

}  // namespace emvlio::sim
