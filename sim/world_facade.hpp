#pragma once
// Building façades shared by the quad and the campus: a façade is a vertical plane seen from
// outside (the viewer's side is n), divided into bays and floors with recessed windows and
// doors, optionally pierced by an arch.
#include <random>

#include "sim/world_builders.hpp"

namespace emvlio::sim {

// s runs along u from a, z up, depth goes into the building (against n).
struct Facade {
  Eigen::Vector3d a, u, n;
  double length;
  Eigen::Vector3d at(double s, double z, double depth = 0.0) const {
    return a + s * u + Eigen::Vector3d(0, 0, z) - depth * n;
  }
};

// The façade of a wall whose viewer side is the outward normal n (horizontal, unit), starting
// at a: u is chosen so that every façade reads the same way from outside.
Facade facade_facing(const Eigen::Vector3d& a, const Eigen::Vector3d& n, double length);

// The rectangle [s0,s1]x[z0,z1] at depth behind the façade plane (nothing if degenerate).
void facade_rect(MeshBuilder b, const Facade& f, double s0, double s1, double z0, double z1,
                 double depth);

// The wall around an arch of half-width r centred at sc springing at hs, at depth.
void arch_surround(MeshBuilder b, const Facade& f, double s0, double s1, double z1, double sc,
                   double r, double hs, double depth, int segments);

struct BayStyle {
  TextureKind wall = TextureKind::kBrick;
  double height_m = 12.0;
  double bay_width_m = 4.0;   // nominal: the façade holds a whole number of bays
  double floor_height_m = 3.5;
  double white_wall_fraction = 0.0;  // share of panels that are texture-less white
  bool arch = false;                 // the middle bay's two lowest floors become an arch
  bool flat = false;  // a curtain wall: one plane, no recessed windows or doors (no arch)
};

// Where a façade's arch is: centre along the façade, half-width, springing height.
struct Arch {
  double centre_s = 0.0;
  double half_width_m = 0.0;
  double spring_m = 0.0;
};

// The bays of a façade: per panel a door (ground floor), a recessed window or a plain wall,
// drawn at random from rng. Returns where the arch is (meaningful when style.arch).
Arch facade_bays(WorldAssembler& w, const Facade& f, const BayStyle& style, std::mt19937_64& rng);

// The passage under an arch through a wall of thickness depth: side walls and barrel vault.
void arch_passage(MeshBuilder b, const Facade& f, const Arch& arch, double depth, int segments);

}  // namespace emvlio::sim
