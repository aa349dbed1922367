#include "sim/world_facade.hpp"

#include <algorithm>
#include <cmath>

namespace emvlio::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A panel [s0,s1]x[z0,z1] with a recessed opening [os0,os1]x[oz0,oz1]: surround, four reveals
// (the LiDAR's edges and corners) and a back face showing one full repeat of `back`.
void opening(WorldAssembler& w, TextureKind wall, TextureKind back, const Facade& f, double s0,
             double s1, double z0, double z1, double os0, double os1, double oz0, double oz1,
             double depth) {
  facade_rect(w.solid(wall), f, s0, os0, z0, z1, 0.0);
  facade_rect(w.solid(wall), f, os1, s1, z0, z1, 0.0);
  facade_rect(w.solid(wall), f, os0, os1, z0, oz0, 0.0);
  facade_rect(w.solid(wall), f, os0, os1, oz1, z1, 0.0);
  MeshBuilder r = w.solid(TextureKind::kConcrete, 1.0);
  r.quad(f.at(os0, oz0, 0), f.at(os0, oz0, depth), f.at(os0, oz1, depth), f.at(os0, oz1, 0));
  r.quad(f.at(os1, oz0, depth), f.at(os1, oz0, 0), f.at(os1, oz1, 0), f.at(os1, oz1, depth));
  r.quad(f.at(os0, oz1, 0), f.at(os0, oz1, depth), f.at(os1, oz1, depth), f.at(os1, oz1, 0));
  if (oz0 > z0) r.quad(f.at(os0, oz0, depth), f.at(os0, oz0, 0), f.at(os1, oz0, 0), f.at(os1, oz0, depth));
  w.solid(back).quad_uv(f.at(os0, oz0, depth), f.at(os1, oz0, depth), f.at(os1, oz1, depth),
                        f.at(os0, oz1, depth), {0, 0}, {1, 1});
}

}  // namespace

Facade facade_facing(const Eigen::Vector3d& a, const Eigen::Vector3d& n, double length) {
  return Facade{a, Eigen::Vector3d(n.y(), -n.x(), 0.0), n, length};
}

void facade_rect(MeshBuilder b, const Facade& f, double s0, double s1, double z0, double z1,
                 double depth) {
  if (s1 - s0 < 1e-6 || z1 - z0 < 1e-6) return;
  b.quad(f.at(s0, z0, depth), f.at(s1, z0, depth), f.at(s1, z1, depth), f.at(s0, z1, depth));
}

void arch_surround(MeshBuilder b, const Facade& f, double s0, double s1, double z1, double sc,
                   double r, double hs, double depth, int segments) {
  facade_rect(b, f, s0, sc - r, 0.0, z1, depth);
  facade_rect(b, f, sc + r, s1, 0.0, z1, depth);
  for (int i = 0; i < segments; ++i) {
    const double t0 = kPi * (1.0 - static_cast<double>(i) / segments);
    const double t1 = kPi * (1.0 - static_cast<double>(i + 1) / segments);
    const double x0 = sc + r * std::cos(t0), x1 = sc + r * std::cos(t1);
    b.quad(f.at(x0, hs + r * std::sin(t0), depth), f.at(x1, hs + r * std::sin(t1), depth),
           f.at(x1, z1, depth), f.at(x0, z1, depth));
  }
}

Arch facade_bays(WorldAssembler& w, const Facade& f, const BayStyle& style, std::mt19937_64& rng) {
  if (style.flat) {
    facade_rect(w.solid(style.wall), f, 0.0, f.length, 0.0, style.height_m, 0.0);
    return Arch{};
  }
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int bays = std::max(1, static_cast<int>(f.length / style.bay_width_m));
  const int floors = std::max(1, static_cast<int>(style.height_m / style.floor_height_m));
  const double bw = f.length / bays, fh = style.height_m / floors;
  const int arch_bay = style.arch ? bays / 2 : -1;
  const double r = std::min(0.4 * bw, 1.8), hs = std::min(2.6, 2.0 * fh - r - 0.3);
  for (int i = 0; i < bays; ++i) {
    for (int j = 0; j < floors; ++j) {
      const double s0 = i * bw, s1 = s0 + bw, z0 = j * fh, z1 = z0 + fh;
      if (i == arch_bay && j < 2) {
        if (j == 0) arch_surround(w.solid(style.wall), f, s0, s1, std::min(2.0 * fh, style.height_m), s0 + 0.5 * bw, r, hs, 0.0, 12);
        continue;
      }
      const double roll = U(rng);
      const TextureKind wall = U(rng) < style.white_wall_fraction ? TextureKind::kWhite : style.wall;
      if (j == 0 && roll < 0.25) {
        const double c = s0 + 0.5 * bw;
        opening(w, wall, TextureKind::kConcrete, f, s0, s1, z0, z1, c - 0.6, c + 0.6, z0, z0 + 2.3, 0.3);
      } else if (roll < 0.75) {
        opening(w, wall, TextureKind::kWindow, f, s0, s1, z0, z1, s0 + 0.22 * bw, s1 - 0.22 * bw,
                z0 + 0.3 * fh, z1 - 0.18 * fh, 0.25);
      } else {
        facade_rect(w.solid(wall), f, s0, s1, z0, z1, 0.0);
      }
    }
  }
  return Arch{(arch_bay + 0.5) * bw, r, hs};
}

void arch_passage(MeshBuilder b, const Facade& f, const Arch& arch, double depth, int segments) {
  const double sc = arch.centre_s, r = arch.half_width_m, hs = arch.spring_m;
  b.quad(f.at(sc - r, 0, 0), f.at(sc - r, 0, depth), f.at(sc - r, hs, depth), f.at(sc - r, hs, 0));
  b.quad(f.at(sc + r, 0, depth), f.at(sc + r, 0, 0), f.at(sc + r, hs, 0), f.at(sc + r, hs, depth));
  for (int i = 0; i < segments; ++i) {
    const double t0 = kPi * (1.0 - static_cast<double>(i) / segments);
    const double t1 = kPi * (1.0 - static_cast<double>(i + 1) / segments);
    const double x0 = sc + r * std::cos(t0), x1 = sc + r * std::cos(t1);
    const double z0 = hs + r * std::sin(t0), z1 = hs + r * std::sin(t1);
    b.quad(f.at(x0, z0, 0), f.at(x0, z0, depth), f.at(x1, z1, depth), f.at(x1, z1, 0));
  }
}

}  // namespace emvlio::sim
