#pragma once
// Point cloud files: PCD (ascii, binary, binary_compressed) and PLY (ascii,
// binary_little_endian, binary_big_endian) in, PCD and PLY out. Our own parser, no PCL: it keeps
// VTK out of the build. Fields are found by name with their own size, type and count; x, y, z
// are required, intensity, per-point time, ring and colour are optional. See docs/FORMATS.md.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "estimator/common/measurements.hpp"

namespace emvlio::io {

struct PointCloudData {
  std::vector<common::LidarPoint> points;
  // Empty, or one RGB colour per point (PCD rgb/rgba, PLY red/green/blue).
  std::vector<std::array<std::uint8_t, 3>> colors;
  bool has_intensity = false;
  bool has_time = false;
  bool has_ring = false;
  // The file's WIDTH x HEIGHT (PLY: vertex count x 1), before dropping points.
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  // Points with a NaN/inf coordinate, dropped (organized PCDs mark missing returns so).
  std::int64_t dropped_non_finite = 0;
};

struct PointCloudReadOptions {
  std::string field_intensity = "intensity";  // PLY also accepts "scalar_" + this (CloudCompare)
  std::string field_time = "t";
  double time_scale_to_ns = 1.0;  // file unit -> ns (1 for Ouster's uint32 ns, 1e9 for s)
  std::string field_ring = "ring";
  bool drop_non_finite = true;
  // Caps on what a file states, checked before anything of that size is allocated (a
  // 100-byte PCD can claim gigabytes, issue #22): points (PCD POINTS, PLY vertex count) and
  // bytes of decoded point data (PCD POINTS x point size, binary_compressed raw size).
  std::uint64_t max_points = 100'000'000;
  std::uint64_t max_data_bytes = std::uint64_t{1} << 30;
};

enum class PcdFormat { kAscii, kBinary, kBinaryCompressed };
enum class PlyFormat { kAscii, kBinaryLittleEndian };

// By extension (.pcd or .ply, any case). Throws std::runtime_error naming the file (and the
// header line where one is at fault) on missing or malformed input.
PointCloudData read_point_cloud(const std::string& path, const PointCloudReadOptions& options = {});

PointCloudData read_pcd(const std::string& path, const PointCloudReadOptions& options = {});
PointCloudData read_ply(const std::string& path, const PointCloudReadOptions& options = {});
// The same from bytes in memory; source_name is used in error messages.
PointCloudData parse_pcd(std::string_view bytes, const std::string& source_name,
                         const PointCloudReadOptions& options = {});
PointCloudData parse_ply(std::string_view bytes, const std::string& source_name,
                         const PointCloudReadOptions& options = {});

// Writers store x y z and whichever of intensity (float32), time (field "t", int32 ns), ring
// (field "ring", uint16) and colour the cloud has. Files are written atomically.
std::string pcd_bytes(const PointCloudData& cloud, PcdFormat format = PcdFormat::kBinary);
std::string ply_bytes(const PointCloudData& cloud,
                      PlyFormat format = PlyFormat::kBinaryLittleEndian);
void write_pcd(const std::string& path, const PointCloudData& cloud,
               PcdFormat format = PcdFormat::kBinary);
void write_ply(const std::string& path, const PointCloudData& cloud,
               PlyFormat format = PlyFormat::kBinaryLittleEndian);

// A cloud of a scan's points with intensity, time and ring marked present.
PointCloudData cloud_from_scan(const common::LidarScan& scan);

}  // namespace emvlio::io
