#pragma once
// A camera image with its tracked features drawn on it (issue #21's picture of the tracks on a
// real frame; the seed of the status page's camera panels): the grey image as RGB, each
// feature a ring coloured by its track length (turbo, 1 frame blue to `long_track_frames` and
// more red), a tail along its motion since the previous frame, and a filled centre where it
// has a LiDAR depth. CPU only, pixel-exact and deterministic.
#include <cstdint>
#include <vector>

#include "render/image.hpp"

namespace emvlio::render {

struct DrawnFeature {
  double x = 0.0, y = 0.0;        // pixel
  double dx = 0.0, dy = 0.0;      // motion since the previous frame [px]
  int track_length = 1;           // frames
  bool has_depth = false;
};

struct FeatureOverlayParams {
  int radius_px = 4;
  int long_track_frames = 30;
  int tail_scale = 3;  // the tail is the motion drawn this many times longer
};

// Throws std::invalid_argument unless grey holds width * height pixels.
Image draw_features(const std::vector<std::uint8_t>& grey, int width, int height,
                    const std::vector<DrawnFeature>& features, const FeatureOverlayParams& params = {});

}  // namespace emvlio::render
