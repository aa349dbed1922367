// A small process for the determinism tests (and a fallback golden generator):
//   render_test_helper snapshot OUT_PREFIX   writes OUT_PREFIX.<case>.png for each golden case
//                                           and OUT_PREFIX.mesh.bin (grey + depth of a camera)
//   render_test_helper update-golden DIR     writes DIR/<case>.png
#include <cstring>
#include <iostream>
#include <string>

#include "render/demo_scene.hpp"
#include "render/mesh_renderer.hpp"
#include "render/png.hpp"
#include "render/snapshot_renderer.hpp"
#include "tests/render/test_lens.hpp"
#include "tests/render/test_util.hpp"

using namespace emvlio::render;

namespace {

MeshWorld checker_world() {
  MeshWorld w;
  GreyTexture t;
  t.width = t.height = 64;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) t.pixels.push_back(((x / 8 + y / 8) % 2) ? 220 : 30);
  w.textures.push_back(t);
  TexturedMesh m;
  m.vertices = {{-20.f, -20.f, 0.f}, {20.f, -20.f, 0.f}, {20.f, 20.f, 0.f}, {-20.f, 20.f, 0.f},
                {-3.f, 5.f, 0.f}, {3.f, 5.f, 0.f}, {3.f, 5.f, 4.f}, {-3.f, 5.f, 4.f}};
  m.uvs = {{0.f, 0.f}, {10.f, 0.f}, {10.f, 10.f}, {0.f, 10.f},
           {0.f, 0.f}, {2.f, 0.f}, {2.f, 1.f}, {0.f, 1.f}};
  m.indices = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
  w.meshes.push_back(m);
  return w;
}

void write_mesh_frame(OffscreenContext& ctx, const std::string& path) {
  MeshRenderer renderer(ctx, checker_world());
  PinholeCamera cam;
  cam.fx = cam.fy = 353.0;
  cam.lens = testing::warped_lens(cam, 0.1);  // through the lens remap
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // camera 1.5 m up, looking along +y
  T.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0.2, -4.0, 1.5);
  const CameraFrame f = renderer.render(cam, T);
  std::vector<std::uint8_t> bytes = f.grey.pixels;
  const auto* d = reinterpret_cast<const std::uint8_t*>(f.depth.depth_m.data());
  bytes.insert(bytes.end(), d, d + f.depth.depth_m.size() * sizeof(float));
  testing::write_bytes(path, bytes);
  testing::write_bytes(path + ".png", encode_png(f.grey));  // for a look
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: render_test_helper snapshot OUT_PREFIX | update-golden DIR\n";
    return 2;
  }
  try {
    OffscreenContext ctx;
    SnapshotRenderer renderer(ctx);
    const Scene scene = make_demo_scene();
    const bool update = std::strcmp(argv[1], "update-golden") == 0;
    for (const GoldenCase& c : golden_cases()) {
      const std::string path = std::string(argv[2]) + (update ? "/" : ".") + c.name + ".png";
      testing::write_bytes(path, encode_png(renderer.render(scene, c.view).image));
    }
    if (!update) write_mesh_frame(ctx, std::string(argv[2]) + ".mesh.bin");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "render_test_helper: " << e.what() << "\n";
    return 1;
  }
}
