#pragma once
// Textured triangle meshes seen by a pinhole camera (the simulator's cameras): 8-bit grey
// image + metric depth. A MeshRenderer uploads a world once and renders many poses.
//
// Camera frame: x right, y down, z forward; pose T_world_cam. Pixel (u, v) = (0, 0) is the
// centre of the top-left pixel: u = fx * x / z + cx (OpenCV convention). A lens (distortion)
// comes in as data, a LensTable of the ray each pixel sees (render/ has no camera model): the
// pinhole image is rendered wide enough to cover those rays, then each output pixel samples
// it bilinearly at its ray (the remap is built once per lens, cached), so a world point
// appears where the table says. Depth is sampled nearest (no blending across edges), z in the
// camera.
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/image.hpp"
#include "render/lens.hpp"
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

struct PinholeCamera {
  int width = 720;
  int height = 540;
  double fx = 400.0, fy = 400.0, cx = 359.5, cy = 269.5;
  // null: an ideal pinhole. Otherwise a table of this width x height (checked), shared so a
  // camera is cheap to copy; the renderer recognises a lens by its content.
  std::shared_ptr<const LensTable> lens;
  double near_m = 0.1;
  double far_m = 500.0;
};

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
