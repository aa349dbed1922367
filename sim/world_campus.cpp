// The campus: a grid of blocks_x × blocks_y city blocks between straight streets, ringed by a
// border of buildings facing in. Each block is, at random from world.seed, one to three
// buildings of varied height and façade with alleys between them, a ring building around a
// courtyard entered through an arch, or a park with trees. Raised sidewalks with kerbs, street
// trees, lamp posts and parked cars line the streets. Street centre lines lie at
// x = (k − blocks_x/2)·(length_m + street_width_m), k = 0..blocks_x (likewise y), so a walk's
// waypoints are easy to write; the ground is z = 0.
#include <algorithm>
#include <array>
#include <cmath>

#include "sim/world_facade.hpp"

namespace emvlio::sim {
namespace {

constexpr double kSidewalkM = 2.5;
constexpr double kBorderDepthM = 8.0;

using Box2 = Eigen::AlignedBox2d;
using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

TextureKind facade_texture(Rng& rng) {
  const TextureKind looks[] = {TextureKind::kBrick, TextureKind::kStone, TextureKind::kConcrete,
                               TextureKind::kBrick, TextureKind::kStone};
  return looks[std::uniform_int_distribution<int>(0, 4)(rng)];
}

// The four façades of a footprint, each seen from outside, counter-clockwise from the south.
std::array<Facade, 4> outward_facades(const Box2& b) {
  const Eigen::Vector2d lo = b.min(), hi = b.max(), size = b.sizes();
  return {facade_facing({hi.x(), lo.y(), 0}, {0, -1, 0}, size.x()),
          facade_facing({hi.x(), hi.y(), 0}, {1, 0, 0}, size.y()),
          facade_facing({lo.x(), hi.y(), 0}, {0, 1, 0}, size.x()),
          facade_facing({lo.x(), lo.y(), 0}, {-1, 0, 0}, size.y())};
}

BayStyle random_bay_style(const WorldParams& p, Rng& rng) {
  BayStyle s;
  s.wall = facade_texture(rng);
  s.height_m = p.height_m * uniform(rng, 0.4, 1.0);
  s.bay_width_m = uniform(rng, 3.0, 5.5);
  s.floor_height_m = uniform(rng, 3.1, 4.2);
  s.white_wall_fraction = p.white_wall_fraction;
  s.flat = uniform(rng, 0.0, 1.0) < p.flat_facade_fraction;
  if (s.flat) s.wall = uniform(rng, 0.0, 1.0) < 0.5 ? TextureKind::kWindow : TextureKind::kConcrete;
  return s;
}

void roof(WorldAssembler& w, const Box2& b, double height) {
  const Eigen::Vector2d lo = b.min(), hi = b.max();
  w.solid(TextureKind::kConcrete).quad({lo.x(), lo.y(), height}, {hi.x(), lo.y(), height},
                                       {hi.x(), hi.y(), height}, {lo.x(), hi.y(), height});
  w.extend_bounds({lo.x(), lo.y(), 0.0});
  w.extend_bounds({hi.x(), hi.y(), height});
}

// A closed building: bays on all four sides and a flat roof.
void building(WorldAssembler& w, const WorldParams& p, const Box2& footprint, Rng& rng) {
  const BayStyle style = random_bay_style(p, rng);
  for (const Facade& f : outward_facades(footprint)) facade_bays(w, f, style, rng);
  roof(w, footprint, style.height_m);
}

// One to three buildings side by side along the block's longer axis, alleys between them.
void building_block(WorldAssembler& w, const WorldParams& p, const Box2& lot, Rng& rng) {
  const int count = std::uniform_int_distribution<int>(1, 3)(rng);
  const int axis = lot.sizes().x() >= lot.sizes().y() ? 0 : 1;
  const double alley = 3.5, span = lot.sizes()[axis];
  const double each = (span - alley * (count - 1)) / count;
  for (int i = 0; i < count; ++i) {
    Box2 b = lot;
    b.min()[axis] = lot.min()[axis] + i * (each + alley);
    b.max()[axis] = b.min()[axis] + each;
    building(w, p, b, rng);
  }
}

void tree(WorldAssembler& w, const Eigen::Vector3d& base, double height, Rng& rng) {
  w.solid(TextureKind::kBark, 1.0).cylinder(base, 0.2, height, 8);
  w.crown(base + Eigen::Vector3d(0, 0, height + 0.6), {2.0, 2.0, 1.6}, 500, 0.25, rng);
}

// A ring building around a yard: bays outside, plain walls inside, one outer façade pierced
// by an arch through which the LiDAR sees the yard's tree.
void courtyard_block(WorldAssembler& w, const WorldParams& p, const Box2& lot, Rng& rng) {
  BayStyle style = random_bay_style(p, rng);
  const double depth = std::min(9.0, 0.3 * lot.sizes().minCoeff());
  const int arch_side = std::uniform_int_distribution<int>(0, 3)(rng);
  const std::array<Facade, 4> outer = outward_facades(lot);
  Box2 yard(lot.min() + Eigen::Vector2d(depth, depth), lot.max() - Eigen::Vector2d(depth, depth));
  for (int side = 0; side < 4; ++side) {
    style.arch = side == arch_side && !style.flat;
    const Arch arch = facade_bays(w, outer[side], style, rng);
    // The yard's walls face in: the outer façade moved in by depth, its normal reversed.
    const Facade& o = outer[side];
    const Facade inner = facade_facing(o.at(o.length - depth, 0, depth), -o.n, o.length - 2 * depth);
    if (!style.arch) {
      facade_rect(w.solid(TextureKind::kConcrete), inner, 0.0, inner.length, 0.0, style.height_m, 0.0);
      continue;
    }
    // inner.at(s) is o.at(o.length - depth - s, depth): the arch's centre seen from the yard.
    arch_surround(w.solid(TextureKind::kConcrete), inner, 0.0, inner.length, style.height_m,
                  o.length - depth - arch.centre_s, arch.half_width_m, arch.spring_m, 0.0, 12);
    arch_passage(w.solid(TextureKind::kStone), o, arch, depth, 12);
  }
  for (const Box2& wing : {Box2(lot.min(), Eigen::Vector2d(lot.max().x(), yard.min().y())),
                           Box2(Eigen::Vector2d(lot.min().x(), yard.max().y()), lot.max()),
                           Box2(Eigen::Vector2d(lot.min().x(), yard.min().y()), Eigen::Vector2d(yard.min().x(), yard.max().y())),
                           Box2(Eigen::Vector2d(yard.max().x(), yard.min().y()), Eigen::Vector2d(lot.max().x(), yard.max().y()))})
    roof(w, wing, style.height_m);
  const Eigen::Vector2d c = yard.center();
  w.solid(TextureKind::kGrass, 2.0).quad({yard.min().x(), yard.min().y(), 0.02}, {yard.max().x(), yard.min().y(), 0.02},
                                         {yard.max().x(), yard.max().y(), 0.02}, {yard.min().x(), yard.max().y(), 0.02});
  tree(w, {c.x(), c.y(), 0.0}, 3.5, rng);
}

// A lawn with scattered trees and benches.
void park_block(WorldAssembler& w, const WorldParams& p, const Box2& lot, Rng& rng) {
  const double kh = std::max(p.kerb_height_m, 0.05);
  w.solid(TextureKind::kGrass, 2.0).box({lot.min().x(), lot.min().y(), 0.0}, {lot.max().x(), lot.max().y(), kh});
  const int trees = std::max(2, static_cast<int>(lot.volume() / 150.0));
  for (int i = 0; i < trees; ++i) {
    const Eigen::Vector3d base(uniform(rng, lot.min().x() + 2, lot.max().x() - 2),
                               uniform(rng, lot.min().y() + 2, lot.max().y() - 2), kh);
    tree(w, base, uniform(rng, 2.5, 4.5), rng);
  }
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d c(uniform(rng, lot.min().x() + 2, lot.max().x() - 2),
                            uniform(rng, lot.min().y() + 2, lot.max().y() - 2), kh);
    w.solid(TextureKind::kBark, 1.0).box(c - Eigen::Vector3d(0.9, 0.25, 0), c + Eigen::Vector3d(0.9, 0.25, 0.45));
  }
  w.extend_bounds({lot.min().x(), lot.min().y(), 0.0});
  w.extend_bounds({lot.max().x(), lot.max().y(), 6.0});
}

// The raised sidewalk ring of a block: paving top and the kerb faces toward the street.
void sidewalk_ring(WorldAssembler& w, const WorldParams& p, const Box2& block) {
  const double kh = p.kerb_height_m;
  if (kh <= 0.0) return;
  const Eigen::Vector2d lo = block.min(), hi = block.max();
  w.solid(TextureKind::kPaving, 2.0).quad({lo.x(), lo.y(), kh}, {hi.x(), lo.y(), kh}, {hi.x(), hi.y(), kh}, {lo.x(), hi.y(), kh});
  for (const Facade& f : outward_facades(block))
    facade_rect(w.solid(TextureKind::kConcrete, 1.0), f, 0.0, f.length, 0.0, kh, 0.0);
}

// Street furniture along one side of a block: trees and lamp posts on the sidewalk, cars
// parked at the kerb. The façade f is the block's kerb line seen from the street.
void street_side(WorldAssembler& w, const WorldParams& p, const Facade& f, double tree_share,
                 double car_share, Rng& rng) {
  const double kh = p.kerb_height_m;
  for (double s = 4.0; s + 4.0 < f.length; s += uniform(rng, 7.0, 11.0)) {
    const double roll = uniform(rng, 0.0, 1.0);
    if (roll < tree_share) tree(w, f.at(s, kh, 1.0), uniform(rng, 2.5, 4.0), rng);
    else if (roll < tree_share + 0.15) w.solid(TextureKind::kConcrete, 1.0).cylinder(f.at(s, kh, 0.5), 0.08, 4.5, 6);
  }
  for (double s = 3.0; s + 5.0 < f.length; s += uniform(rng, 5.0, 9.0)) {
    if (uniform(rng, 0.0, 1.0) >= car_share) continue;
    const Eigen::Vector3d a = f.at(s, 0.0, -1.2), b = f.at(s + 4.3, 0.6, -3.0);
    w.solid(TextureKind::kConcrete, 1.0).box(a.cwiseMin(b), a.cwiseMax(b));
    const Eigen::Vector3d c = f.at(s + 1.0, 0.6, -1.4), d = f.at(s + 3.3, 1.45, -2.8);
    w.solid(TextureKind::kWindow).box(c.cwiseMin(d), c.cwiseMax(d));
    s += 4.3;
  }
}

Box2 block_box(const WorldParams& p, int i, int j) {
  const double px = p.length_m + p.street_width_m, py = p.width_m + p.street_width_m;
  const Eigen::Vector2d c((i - 0.5 * (p.blocks_x - 1)) * px, (j - 0.5 * (p.blocks_y - 1)) * py);
  const Eigen::Vector2d half(0.5 * p.length_m, 0.5 * p.width_m);
  return Box2(c - half, c + half);
}

void block(WorldAssembler& w, const WorldParams& p, const Box2& b, Rng& rng) {
  sidewalk_ring(w, p, b);
  const Box2 lot(b.min() + Eigen::Vector2d::Constant(kSidewalkM), b.max() - Eigen::Vector2d::Constant(kSidewalkM));
  const double roll = uniform(rng, 0.0, 1.0);
  if (roll < 0.15) park_block(w, p, lot, rng);
  else if (roll < 0.35 && lot.sizes().minCoeff() > 24.0) courtyard_block(w, p, lot, rng);
  else building_block(w, p, lot, rng);
  // Shares of the furniture slots (about 9 m apart for trees, 11 m for cars) that are used,
  // varied per block around the world's means per 100 m of kerb.
  const double trees = std::min(0.9, p.trees * 0.09 * uniform(rng, 0.3, 1.7));
  const double cars = std::min(1.0, p.cars * 0.113 * uniform(rng, 0.3, 1.7));
  for (const Facade& f : outward_facades(b)) street_side(w, p, f, trees, cars, rng);
}

// The campus border: façades facing in across the outer streets, so no street is open.
void border(WorldAssembler& w, const WorldParams& p, Rng& rng) {
  const Box2 all = block_box(p, 0, 0).extend(block_box(p, p.blocks_x - 1, p.blocks_y - 1));
  const Box2 inner(all.min() - Eigen::Vector2d::Constant(p.street_width_m), all.max() + Eigen::Vector2d::Constant(p.street_width_m));
  for (const Facade& o : outward_facades(inner)) {
    const Facade in = facade_facing(o.at(o.length, 0.0), -o.n, o.length);
    BayStyle style = random_bay_style(p, rng);
    facade_bays(w, in, style, rng);
    roof(w, Box2(in.at(0, 0).head<2>()).extend(in.at(in.length, 0, kBorderDepthM).head<2>()), style.height_m);
  }
}

}  // namespace

World build_campus_world(const WorldParams& p) {
  WorldAssembler w(p);
  Rng rng(static_cast<std::uint64_t>(p.seed));
  for (int j = 0; j < p.blocks_y; ++j)
    for (int i = 0; i < p.blocks_x; ++i) block(w, p, block_box(p, i, j), rng);
  border(w, p, rng);
  const Eigen::Vector3d size = w.bounds().sizes();
  const double g = 0.5 * std::max(size.x(), size.y()) + 150.0;  // far ground
  w.solid(TextureKind::kPaving).quad({-g, -g, 0}, {g, -g, 0}, {g, g, 0}, {-g, g, 0});
  w.sky(g + 250.0);
  return w.take();
}

}  // namespace emvlio::sim
