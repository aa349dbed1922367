#include "sim/world.hpp"

#include <cmath>

#include "sim/world_builders.hpp"

namespace emvlio::sim {

std::size_t World::triangle_count() const {
  std::size_t n = 0;
  for (const auto& m : meshes) n += m.triangle_count();
  return n;
}

World build_world(const WorldParams& params) {
  switch (params.kind) {
    case WorldKind::kQuad: return build_quad_world(params);
    case WorldKind::kCorridor: return build_corridor_world(params);
    case WorldKind::kOpenField: return build_open_field_world(params);
    case WorldKind::kCampus: return build_campus_world(params);
  }
  return build_quad_world(params);
}

void MeshBuilder::triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const Eigen::Vector3d& c, const Eigen::Vector2d& ta,
                           const Eigen::Vector2d& tb, const Eigen::Vector2d& tc) {
  const auto base = static_cast<std::uint32_t>(mesh_.vertices.size());
  for (const auto* p : {&a, &b, &c}) mesh_.vertices.push_back(p->cast<float>());
  for (const auto* t : {&ta, &tb, &tc}) mesh_.uvs.push_back(t->cast<float>());
  for (std::uint32_t i = 0; i < 3; ++i) mesh_.indices.push_back(base + i);
}

void MeshBuilder::quad_uv(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c, const Eigen::Vector3d& d,
                          const Eigen::Vector2d& uv0, const Eigen::Vector2d& uv1) {
  const auto base = static_cast<std::uint32_t>(mesh_.vertices.size());
  for (const auto* p : {&a, &b, &c, &d}) mesh_.vertices.push_back(p->cast<float>());
  mesh_.uvs.emplace_back(static_cast<float>(uv0.x()), static_cast<float>(uv0.y()));
  mesh_.uvs.emplace_back(static_cast<float>(uv1.x()), static_cast<float>(uv0.y()));
  mesh_.uvs.emplace_back(static_cast<float>(uv1.x()), static_cast<float>(uv1.y()));
  mesh_.uvs.emplace_back(static_cast<float>(uv0.x()), static_cast<float>(uv1.y()));
  for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh_.indices.push_back(base + i);
}

void MeshBuilder::quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  // UV origin from the position, so neighbouring quads on one plane continue the pattern.
  const Eigen::Vector3d eu = (b - a).normalized(), ev = (d - a).normalized();
  const Eigen::Vector2d uv0(a.dot(eu) / tile_m_, a.dot(ev) / tile_m_);
  const Eigen::Vector2d uv1 = uv0 + Eigen::Vector2d((b - a).norm(), (d - a).norm()) / tile_m_;
  quad_uv(a, b, c, d, uv0, uv1);
}

void MeshBuilder::box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  auto P = [&](int x, int y, int z) {
    return Eigen::Vector3d(x ? hi.x() : lo.x(), y ? hi.y() : lo.y(), z ? hi.z() : lo.z());
  };
  quad(P(0, 0, 0), P(1, 0, 0), P(1, 0, 1), P(0, 0, 1));  // -y
  quad(P(1, 1, 0), P(0, 1, 0), P(0, 1, 1), P(1, 1, 1));  // +y
  quad(P(0, 1, 0), P(0, 0, 0), P(0, 0, 1), P(0, 1, 1));  // -x
  quad(P(1, 0, 0), P(1, 1, 0), P(1, 1, 1), P(1, 0, 1));  // +x
  quad(P(0, 0, 1), P(1, 0, 1), P(1, 1, 1), P(0, 1, 1));  // top
  quad(P(0, 1, 0), P(1, 1, 0), P(1, 0, 0), P(0, 0, 0));  // bottom
}

void MeshBuilder::cylinder(const Eigen::Vector3d& base, double radius, double height,
                           int segments) {
  constexpr double kTwoPi = 6.283185307179586;
  const Eigen::Vector3d up(0, 0, height);
  const double circumference = kTwoPi * radius;
  for (int i = 0; i < segments; ++i) {
    const double a0 = kTwoPi * i / segments, a1 = kTwoPi * (i + 1) / segments;
    const Eigen::Vector3d p0 = base + radius * Eigen::Vector3d(std::cos(a0), std::sin(a0), 0);
    const Eigen::Vector3d p1 = base + radius * Eigen::Vector3d(std::cos(a1), std::sin(a1), 0);
    const double u0 = circumference * i / segments / tile_m_;
    const double u1 = circumference * (i + 1) / segments / tile_m_;
    quad_uv(p0, p1, p1 + up, p0 + up, {u0, 0.0}, {u1, height / tile_m_});
    triangle(base + up, p0 + up, p1 + up, {0.5, 0.5}, {0.5 + 0.5 * std::cos(a0), 0.5 + 0.5 * std::sin(a0)},
             {0.5 + 0.5 * std::cos(a1), 0.5 + 0.5 * std::sin(a1)});
  }
}

}  // namespace emvlio::sim
