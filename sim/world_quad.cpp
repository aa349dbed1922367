// The "quad": a courtyard enclosed by four building wings (façades with recessed windows and
// doors, one wing pierced by an arch), an arcade of pillars, raised sidewalks with kerbs, a
// central lawn with trees and bushes, lamp posts and benches. Courtyard: |x| < length/2,
// |y| < width/2, ground at z = 0.
#include <cmath>

#include "sim/world_facade.hpp"

namespace emvlio::sim {
namespace {

constexpr double kWingDepth = 10.0;

struct WingStyle {
  TextureKind wall;
  bool arch = false;
  double extend = 0.0;  // how far the wing's box reaches past the façade ends (corners)
};

void wing(WorldAssembler& w, const WorldParams& p, const Facade& f, const WingStyle& style,
          std::mt19937_64& rng) {
  BayStyle bays;
  bays.wall = style.wall;
  bays.height_m = p.height_m;
  bays.white_wall_fraction = p.white_wall_fraction;
  bays.arch = style.arch;
  const Arch arch = facade_bays(w, f, bays, rng);
  const double e = style.extend, H = p.height_m, D = kWingDepth;
  MeshBuilder outer = w.solid(TextureKind::kConcrete);
  if (style.arch) {
    arch_surround(outer, f, -e, f.length + e, H, arch.centre_s, arch.half_width_m, arch.spring_m, D, 12);
    arch_passage(w.solid(TextureKind::kStone), f, arch, D, 12);
  } else {
    facade_rect(outer, f, -e, f.length + e, 0.0, H, D);
  }
  outer.quad(f.at(-e, H, 0), f.at(f.length + e, H, 0), f.at(f.length + e, H, D), f.at(-e, H, D));
  if (e > 0.0) {
    outer.quad(f.at(-e, 0, 0), f.at(-e, 0, D), f.at(-e, H, D), f.at(-e, H, 0));
    outer.quad(f.at(f.length + e, 0, D), f.at(f.length + e, 0, 0), f.at(f.length + e, H, 0), f.at(f.length + e, H, D));
    facade_rect(w.solid(style.wall), f, -e, 0.0, 0.0, H, 0.0);  // the corners seen from the yard
    facade_rect(w.solid(style.wall), f, f.length, f.length + e, 0.0, H, 0.0);
  }
  w.extend_bounds(f.at(-e, 0, D));
  w.extend_bounds(f.at(f.length + e, H, D));
}

// A raised sidewalk of width `width` along the façade over [s0, s1], with its kerb face.
void sidewalk(WorldAssembler& w, const Facade& f, double s0, double s1, double width, double kerb) {
  if (kerb <= 0.0) return;
  MeshBuilder top = w.solid(TextureKind::kPaving, 2.0);
  top.quad(f.at(s0, kerb, -width), f.at(s1, kerb, -width), f.at(s1, kerb, 0), f.at(s0, kerb, 0));
  facade_rect(w.solid(TextureKind::kConcrete, 1.0), f, s0, s1, 0.0, kerb, -width);
}

void arcade(WorldAssembler& w, const Facade& f, int pillars) {
  if (pillars <= 0) return;
  MeshBuilder b = w.solid(TextureKind::kStone, 2.0);
  for (int i = 0; i < pillars; ++i) {
    const double s = f.length * (i + 0.5) / pillars;
    const Eigen::Vector3d c = f.at(s, 0.0, -3.0);
    b.box(c - Eigen::Vector3d(0.25, 0.25, 0.0), c + Eigen::Vector3d(0.25, 0.25, 3.5));
  }
  const Eigen::Vector3d a = f.at(0.0, 3.5, -3.3), c = f.at(f.length, 3.8, 0.0);
  b.box(a.cwiseMin(c), a.cwiseMax(c));
}

void lawn_and_furniture(WorldAssembler& w, const WorldParams& p, std::mt19937_64& rng) {
  const double lx = p.length_m / 4.0, ly = p.width_m / 6.0, kh = std::max(p.kerb_height_m, 0.05);
  w.solid(TextureKind::kGrass, 2.0).box({-lx, -ly, 0.0}, {lx, ly, kh});
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < p.trees; ++i) {
    const Eigen::Vector3d base(-lx + 1.5 + U(rng) * (2 * lx - 3), -ly + 1.5 + U(rng) * (2 * ly - 3), kh);
    const double h = 2.5 + U(rng);
    w.solid(TextureKind::kBark, 1.0).cylinder(base, 0.18, h + 1.0, 8);
    w.crown(base + Eigen::Vector3d(0, 0, h + 1.3), {1.8, 1.8, 1.4}, 600, 0.22, rng);
  }
  for (int i = 0; i < p.bushes; ++i) {
    const double t = U(rng) * 4.0;  // along the lawn's edge
    const int side = static_cast<int>(t);
    const double f = t - side;
    const Eigen::Vector3d c = side == 0 ? Eigen::Vector3d(-lx + 2 * lx * f, -ly + 0.6, kh)
                            : side == 1 ? Eigen::Vector3d(lx - 0.6, -ly + 2 * ly * f, kh)
                            : side == 2 ? Eigen::Vector3d(lx - 2 * lx * f, ly - 0.6, kh)
                                        : Eigen::Vector3d(-lx + 0.6, ly - 2 * ly * f, kh);
    w.crown(c + Eigen::Vector3d(0, 0, 0.4), {0.7, 0.7, 0.5}, 150, 0.15, rng);
  }
  MeshBuilder metal = w.solid(TextureKind::kConcrete, 1.0);
  for (int sx : {-1, 1})
    for (int sy : {-1, 1}) {
      metal.cylinder({sx * (lx + 1.0), sy * (ly + 1.0), 0.0}, 0.08, 4.0, 6);
      const Eigen::Vector3d bench(sx * lx * 0.5, sy * (ly + 1.2), 0.0);
      w.solid(TextureKind::kBark, 1.0).box(bench - Eigen::Vector3d(0.9, 0.25, 0), bench + Eigen::Vector3d(0.9, 0.25, 0.45));
    }
}

}  // namespace

World build_quad_world(const WorldParams& p) {
  WorldAssembler w(p);
  std::mt19937_64 rng(static_cast<std::uint64_t>(p.seed));
  const double L = p.length_m, W = p.width_m;
  const Facade south{{-L / 2, -W / 2, 0}, {1, 0, 0}, {0, 1, 0}, L};
  const Facade north{{L / 2, W / 2, 0}, {-1, 0, 0}, {0, -1, 0}, L};
  const Facade east{{L / 2, -W / 2, 0}, {0, 1, 0}, {-1, 0, 0}, W};
  const Facade west{{-L / 2, W / 2, 0}, {0, -1, 0}, {1, 0, 0}, W};
  wing(w, p, south, {TextureKind::kBrick, true, kWingDepth}, rng);
  wing(w, p, north, {TextureKind::kStone, false, kWingDepth}, rng);
  wing(w, p, east, {TextureKind::kBrick, false, 0.0}, rng);
  wing(w, p, west, {TextureKind::kStone, false, 0.0}, rng);
  sidewalk(w, south, 0.0, L, 2.0, p.kerb_height_m);
  sidewalk(w, north, 0.0, L, 2.0, p.kerb_height_m);
  sidewalk(w, east, 2.0, W - 2.0, 2.0, p.kerb_height_m);
  sidewalk(w, west, 2.0, W - 2.0, 2.0, p.kerb_height_m);
  arcade(w, north, p.pillars);
  lawn_and_furniture(w, p, rng);
  const double g = 150.0;  // far ground, seen through the arch
  w.solid(TextureKind::kPaving).quad({-g, -g, 0}, {g, -g, 0}, {g, g, 0}, {-g, g, 0});
  w.sky(400.0);
  return w.take();
}

}  // namespace emvlio::sim
