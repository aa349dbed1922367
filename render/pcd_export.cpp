// PCD export: a PCD v0.7 header (the format's documented text lines) and the data packed
// x y z rgb (16 bytes a point, rgb as PCL's packed float 0x00RRGGBB) with no padding fields.
// No PCL: render depends on nothing heavy but OSMesa and assimp.
#include <cstring>
#include <string>

#include "render/export_points.hpp"

namespace emvlio::render {

std::vector<std::uint8_t> export_pcd(const ExportContent& content) {
  const auto n = static_cast<std::uint32_t>(content.points.size());
  const std::string count = std::to_string(n);
  const std::string header = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                             "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                             "WIDTH " + count + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                             "POINTS " + count + "\nDATA binary\n";
  std::vector<std::uint8_t> out(header.begin(), header.end());
  const std::size_t start = out.size();
  out.resize(start + 16 * static_cast<std::size_t>(n));
  for (std::uint32_t i = 0; i < n; ++i) {
    const PointVertex& p = content.points[i];
    const std::uint32_t rgb = (std::uint32_t{p.color.r} << 16) | (std::uint32_t{p.color.g} << 8) |
                              std::uint32_t{p.color.b};
    const float xyz[3] = {p.x, p.y, p.z};
    std::memcpy(out.data() + start + 16 * static_cast<std::size_t>(i), xyz, 12);
    std::memcpy(out.data() + start + 16 * static_cast<std::size_t>(i) + 12, &rgb, 4);
  }
  return out;
}

}  // namespace emvlio::render
