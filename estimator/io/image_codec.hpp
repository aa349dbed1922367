#pragma once
// Image bytes <-> 8-bit grey pixels. OpenCV (imgcodecs, imgproc) stays inside image_codec.cpp.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace emvlio::io {

struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, no padding
};

// The width and height a PNG (IHDR) or JPEG (SOFn marker) states, read without decoding;
// throws std::runtime_error when the bytes are neither.
struct ImageSize {
  std::uint32_t width = 0, height = 0;
};
ImageSize stated_image_size(const std::uint8_t* data, std::size_t size);

// PNG or JPEG (any channel count, 8 or 16 bit) -> grey. Throws std::runtime_error when the
// bytes are not a decodable image, or when the stated width x height exceeds max_pixels
// (checked before the decoder allocates it).
GreyImage decode_grey(const std::uint8_t* data, std::size_t size,
                      std::uint64_t max_pixels = std::uint64_t{1} << 26);

// Lossless 8-bit grey PNG (deterministic: same pixels, same bytes).
std::vector<std::uint8_t> encode_png(const GreyImage& image);

// A raw sensor_msgs/Image buffer -> grey. encoding: mono8, mono16, bgr8, rgb8, bgra8, rgba8
// (colour converted with OpenCV's BT.601 weights). step = bytes per row (>= width * bpp).
// Throws std::runtime_error naming the encoding or the size mismatch.
GreyImage grey_from_raw(const std::string& encoding, int width, int height, std::size_t step,
                        bool big_endian, const std::uint8_t* data, std::size_t size);

}  // namespace emvlio::io
