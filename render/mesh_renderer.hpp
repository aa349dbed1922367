#pragma once
// Textured triangle meshes seen by a pinhole camera (the simulator's cameras): 8-bit grey
// image + metric depth. A MeshRenderer uploads a world once and renders many poses.
//
// Camera frame: x right, y down, z forward; pose T_world_cam. Pixel (u, v) = (0, 0) is the
// centre of the top-left pixel: u = fx * x / z + cx (OpenCV convention). Lens distortion is
// applied after rendering by remapping: the pinhole image is rendered wide enough to cover the
// distorted field of view, then each output pixel is undistorted (iteratively, once per camera
// model, cached) and sampled bilinearly, so a world point appears where the camera model's
// project() puts it. Depth is sampled nearest (no blending across edges), z in the camera.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/image.hpp"
#include "render/offscreen_context.hpp"

namespace emvlio::render {

struct GreyTexture {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // width * height, top row first (uv (0,0) = top-left)
};

struct TexturedMesh {
  std::vector<Eigen::Vector3f> vertices;  // world, m
  std::vector<Eigen::Vector2f> uvs;       // one per vertex; repeat wrapping (tiles)
  std::vector<std::uint32_t> indices;     // triangles, 3 per face
  int texture = 0;                        // index into MeshWorld::textures
};

struct MeshWorld {
  std::vector<GreyTexture> textures;  // per material
  std::vector<TexturedMesh> meshes;
};

enum class LensModel { kPinhole, kRadtan, kEquidistant };

struct PinholeCamera {
  int width = 720;
  int height = 540;
  double fx = 400.0, fy = 400.0, cx = 359.5, cy = 269.5;
  LensModel lens = LensModel::kPinhole;
  // radtan: k1 k2 p1 p2 (OpenCV order); equidistant (Kannala-Brandt): k1 k2 k3 k4.
  std::array<double, 4> distortion{0.0, 0.0, 0.0, 0.0};
  double near_m = 0.1;
  double far_m = 500.0;
};

// The camera models as the renderer applies them (tests and the simulator use the same maths):
// normalized pinhole coordinates (x/z, y/z) -> distorted normalized coordinates.
Eigen::Vector2d distort(const PinholeCamera& camera, const Eigen::Vector2d& undistorted);
// Inverse of distort() by Gauss-Newton; returns false if it did not converge.
bool undistort(const PinholeCamera& camera, const Eigen::Vector2d& distorted,
               Eigen::Vector2d& undistorted);
// Pixel of a camera-frame point (z > 0), with distortion.
Eigen::Vector2d project(const PinholeCamera& camera, const Eigen::Vector3d& p_cam);

struct CameraFrame {
  Image grey;        // 1 channel, width x height
  DepthImage depth;  // metric z (m); 0 = no surface
};

// How minified textures are sampled. Trilinear blends the two nearest mip levels, so the
// sharpness changes smoothly with distance. Mip-nearest samples one level bilinearly: about a
// third cheaper per frame on llvmpipe (docs/BENCHMARKS.md, sim), with a step in sharpness where
// the level changes (a faint line across receding surfaces).
enum class TextureFilter { kTrilinear, kMipmapNearest };

struct MeshRendererOptions {
  TextureFilter filter = TextureFilter::kTrilinear;
};

class MeshRenderer {
 public:
  // Uploads the world's meshes and textures (mipmapped) once. Throws RenderError on bad
  // indices, uv counts or texture references.
  MeshRenderer(OffscreenContext& ctx, const MeshWorld& world, MeshRendererOptions options = {});
  ~MeshRenderer();
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;

  // Renders the world from T_world_cam. Background (no surface) is grey 0, depth 0.
  CameraFrame render(const PinholeCamera& camera, const Eigen::Isometry3d& T_world_cam);
  // The grey image of render() alone, pixel for pixel the same, into `grey` (resized; its
  // storage is reused): no depth is drawn, read back or remapped, and the GL readback goes to
  // a scratch buffer kept between calls (the simulator's cameras, 60 frames a second).
  void render_grey(const PinholeCamera& camera, const Eigen::Isometry3d& T_world_cam,
                   Image& grey);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace emvlio::render
