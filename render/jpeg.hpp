#pragma once
// JPEG encode/decode in memory (libjpeg): the status page's camera panels (issue #20), where a
// PNG of a camera image would be several times larger. Encoding is deterministic (fixed
// quality, no timestamps), so the same pixels give the same bytes.
#include <cstdint>
#include <vector>

#include "render/image.hpp"

namespace emvlio::render {

// Grey (1) or RGB (3) channels (RGBA: the alpha is dropped); quality 1..100. Throws RenderError.
std::vector<std::uint8_t> encode_jpeg(const Image& image, int quality = 85);
// Grey or RGB as stored. Throws RenderError on bytes that are not a baseline/progressive JPEG.
Image decode_jpeg(const std::vector<std::uint8_t>& bytes);

}  // namespace emvlio::render
