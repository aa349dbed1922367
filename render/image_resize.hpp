#pragma once
// Resampling an 8-bit image to another size (the camera panels' ?width=): each output pixel
// the mean of the input pixels its footprint covers (box filter), so thin feature rings and
// text survive a downscale without aliasing; upscaling repeats pixels. Deterministic.
#include "render/image.hpp"

namespace emvlio::render {

// Throws RenderError on an empty image or a non-positive size.
Image resize_image(const Image& image, int width, int height);

}  // namespace emvlio::render
