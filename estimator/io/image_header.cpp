// The size a PNG or JPEG states, read from its header alone: decoders allocate width x height
// as stated before they see whether the pixel data is there, so decode_grey checks it against
// a cap first (issue #22).
#include <algorithm>
#include <stdexcept>
#include <string>

#include "estimator/io/image_codec.hpp"

namespace emvlio::io {

namespace {

std::uint32_t be32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

std::uint32_t be16(const std::uint8_t* p) { return std::uint32_t{p[0]} << 8 | p[1]; }

bool is_png(const std::uint8_t* d, std::size_t n) {
  static const std::uint8_t kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return n >= 8 && std::equal(kSig, kSig + 8, d);
}

// The first chunk of a PNG is IHDR: length, "IHDR", width, height (big endian).
ImageSize png_size(const std::uint8_t* d, std::size_t n) {
  if (n < 24 || std::string(reinterpret_cast<const char*>(d) + 12, 4) != "IHDR")
    throw std::runtime_error("PNG without an IHDR chunk");
  return {be32(d + 16), be32(d + 20)};
}

// Start-of-frame markers (baseline, progressive, lossless, arithmetic): C0-CF except DHT (C4),
// JPG (C8) and DAC (CC).
bool is_sof(std::uint8_t m) { return m >= 0xc0 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc; }

// Walks the marker segments (0xFF, marker, big-endian length including itself) to the frame
// header: precision, height, width.
ImageSize jpeg_size(const std::uint8_t* d, std::size_t n) {
  std::size_t at = 2;
  while (at + 1 < n) {
    if (d[at] != 0xff) throw std::runtime_error("JPEG marker expected at byte " + std::to_string(at));
    const std::uint8_t m = d[at + 1];
    if (m == 0xff) {  // fill byte
      ++at;
      continue;
    }
    if (m == 0x01 || (m >= 0xd0 && m <= 0xd8)) {  // markers without a segment
      at += 2;
      continue;
    }
    if (m == 0xd9 || m == 0xda) break;  // end of image or start of scan before any frame
    if (at + 4 > n) break;
    const std::size_t len = be16(d + at + 2);
    if (len < 2 || at + 2 + len > n) break;
    if (is_sof(m)) {
      if (len < 7) throw std::runtime_error("JPEG frame header too short");
      return {be16(d + at + 7), be16(d + at + 5)};
    }
    at += 2 + len;
  }
  throw std::runtime_error("JPEG without a frame header (truncated or corrupt)");
}

}  // namespace

ImageSize stated_image_size(const std::uint8_t* data, std::size_t size) {
  if (is_png(data, size)) return png_size(data, size);
  if (size >= 3 && data[0] == 0xff && data[1] == 0xd8 && data[2] == 0xff) return jpeg_size(data, size);
  throw std::runtime_error("compressed image is not a PNG or JPEG");
}

}  // namespace emvlio::io
