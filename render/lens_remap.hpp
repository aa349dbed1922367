#pragma once
// The lens remap of MeshRenderer (no GL): which wide pinhole image to render for a camera
// with a LensTable, and per output pixel where to sample it.
#include <cstdint>
#include <vector>

#include "render/image.hpp"
#include "render/mesh_renderer.hpp"

namespace emvlio::render {

struct LensRemap {
  PinholeCamera source;  // the pinhole camera that is rendered (no lens)
  struct Tap {
    std::int32_t base = -1;  // index of the top-left of 4 bilinear taps in source; -1: none
    float wx = 0.0f, wy = 0.0f;
    std::int32_t nearest = -1;  // nearest source pixel (depth)
  };
  std::vector<Tap> taps;  // one per output pixel
  // Per tap: index of the top-left tap in the source as GL reads it back (bottom row first),
  // so the grey remap needs no row flip; -1 where base is -1. The tap below is at - width.
  std::vector<std::int32_t> base_bottom_up;
};

// Same intrinsics, clip range and lens (the same table, or equal content).
bool same_camera(const PinholeCamera& a, const PinholeCamera& b);

// For a camera with a lens. Throws RenderError when a pixel has no ray or the rays cannot be
// covered by a pinhole image of at most max_side pixels (e.g. fisheye beyond ~170 deg).
LensRemap make_lens_remap(const PinholeCamera& camera, int max_side);

// Applies the remap to a rendered source frame (grey bilinear, depth nearest).
CameraFrame apply_lens_remap(const LensRemap& remap, const PinholeCamera& camera,
                             const CameraFrame& source);

// The grey half of apply_lens_remap (the same pixels) from a bottom-up source of
// remap.source's size into `out` (resized to the camera's size).
void apply_lens_remap_grey_bottom_up(const LensRemap& remap, const PinholeCamera& camera,
                                     const std::uint8_t* source, Image& out);

}  // namespace emvlio::render
