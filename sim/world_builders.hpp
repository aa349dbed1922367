#pragma once
// The procedural world builders behind build_world() and the assembler they share: one mesh
// per texture kind (few draw calls, one Embree geometry each) plus vegetation meshes.
#include <deque>
#include <map>
#include <random>
#include <string>

#include "sim/world.hpp"

namespace emvlio::sim {

class WorldAssembler {
 public:
  explicit WorldAssembler(const WorldParams& params) : params_(params) {}
  // The builder of the solid mesh textured with kind (created on first use).
  MeshBuilder solid(TextureKind kind, double tile_m = 0.0);
  // Loose leaf triangles inside an ellipsoid: vegetation whose LiDAR points are sparse clutter.
  void crown(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, int leaves,
             double leaf_size_m, std::mt19937_64& rng);
  // A far sky box (cameras only) of half-size half_m around the origin.
  void sky(double half_m);
  void extend_bounds(const Eigen::Vector3d& p) { bounds_.extend(p); }
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }
  World take();

 private:
  int texture_index(TextureKind kind);
  const WorldParams& params_;
  std::deque<Mesh> meshes_;  // deque: builders keep references while meshes are added
  std::map<TextureKind, int> texture_of_kind_;
  std::map<std::pair<TextureKind, int>, Mesh*> solid_of_kind_;
  std::vector<GreyTexture> textures_;
  Mesh* leaves_ = nullptr;
  Eigen::AlignedBox3d bounds_;
};

World build_quad_world(const WorldParams& params);
World build_corridor_world(const WorldParams& params);
World build_open_field_world(const WorldParams& params);
World build_campus_world(const WorldParams& params);

}  // namespace emvlio::sim
