#include "estimator/io/pointcloud2_codec.hpp"

#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "estimator/io/point_fields.hpp"
#include "estimator/io/point_times.hpp"

namespace emvlio::io {

namespace {

using detail::ScalarKind;
using detail::ScalarType;

// nullopt for a datatype outside 1..8 (such a field is ignored unless we need it).
std::optional<ScalarType> scalar_of(std::uint8_t datatype) {
  switch (datatype) {
    case ros::kInt8: return ScalarType{ScalarKind::kInt, 1};
    case ros::kUint8: return ScalarType{ScalarKind::kUint, 1};
    case ros::kInt16: return ScalarType{ScalarKind::kInt, 2};
    case ros::kUint16: return ScalarType{ScalarKind::kUint, 2};
    case ros::kInt32: return ScalarType{ScalarKind::kInt, 4};
    case ros::kUint32: return ScalarType{ScalarKind::kUint, 4};
    case ros::kFloat32: return ScalarType{ScalarKind::kFloat, 4};
    case ros::kFloat64: return ScalarType{ScalarKind::kFloat, 8};
    default: return std::nullopt;
  }
}

std::string field_list(const ros::PointCloud2& m) {
  std::string s;
  for (const auto& f : m.fields) s += (s.empty() ? "" : " ") + f.name;
  return s.empty() ? "none" : s;
}

// Checks the sizes agree so that every field access of every point stays inside data.
void check_geometry(const ros::PointCloud2& m, const detail::PointLayout& L) {
  for (const auto* f : {&L.x, &L.y, &L.z, &L.intensity, &L.time, &L.ring})
    if (f->present && f->offset + static_cast<std::size_t>(f->type.size) > m.point_step)
      throw std::runtime_error("a field at offset " + std::to_string(f->offset) + " of " +
                               std::to_string(f->type.size) + " bytes does not fit point_step " +
                               std::to_string(m.point_step));
  const std::uint64_t row = std::uint64_t{m.width} * m.point_step;
  if (m.height > 1 && m.row_step < row)
    throw std::runtime_error("row_step " + std::to_string(m.row_step) + " < width x point_step " +
                             std::to_string(row));
  const std::uint64_t step = m.height > 1 ? m.row_step : row;
  const std::uint64_t need = m.height == 0 || m.width == 0 ? 0 : step * (m.height - 1) + row;
  if (m.data.size() < need)
    throw std::runtime_error("data has " + std::to_string(m.data.size()) + " bytes, " +
                             std::to_string(m.width) + "x" + std::to_string(m.height) +
                             " points need " + std::to_string(need));
}

template <class T>
void put(std::vector<std::uint8_t>& d, std::size_t at, T v) {
  std::memcpy(d.data() + at, &v, sizeof(T));
}

}  // namespace

PointCloud2Decoded decode_pointcloud2(const ros::PointCloud2& m, const common::LidarParams& lidar) {
  std::vector<detail::NamedField> fields;
  for (const auto& f : m.fields) {
    const auto type = scalar_of(f.datatype);
    if (!type) continue;
    detail::FieldAccess a;
    a.present = true;
    a.type = *type;
    a.offset = f.offset;
    a.stride = m.point_step;
    fields.push_back({f.name, a});
  }
  detail::FieldNames names;
  names.intensity = {lidar.field_intensity};
  names.time = lidar.field_time;
  names.ring = lidar.field_ring;
  detail::PointLayout layout;
  try {
    layout = detail::pick_fields(fields, names);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("PointCloud2 ") + e.what() + "; fields: " + field_list(m));
  }
  auto require = [&](const std::string& name, bool present, const char* key) {
    if (!name.empty() && !present)
      throw std::runtime_error("PointCloud2 has no field '" + name + "' (rig lidar." + key +
                               "; fields: " + field_list(m) + ")");
  };
  require(lidar.field_time, layout.time.present, "field_time");
  require(lidar.field_ring, layout.ring.present, "field_ring");
  require(lidar.field_intensity, layout.intensity.present, "field_intensity");
  layout.big_endian = m.is_bigendian;
  check_geometry(m, layout);

  PointCloud2Decoded out;
  out.scan.stamp = m.header.stamp;
  detail::DecodeOptions opt;
  opt.time_scale_to_ns = lidar.time_field_scale_to_ns;
  opt.drop_non_finite = true;
  opt.drop_zero_range = true;
  detail::DecodeCounts counts;
  const std::size_t step = m.height > 1 ? m.row_step : std::size_t{m.width} * m.point_step;
  out.scan.points.reserve(std::size_t{m.width} * m.height);
  for (std::uint32_t r = 0; r < m.height && m.width > 0; ++r)
    detail::decode_points(m.data.data() + r * step, m.width, layout, opt, out.scan.points,
                          nullptr, counts);
  out.zero_range = counts.zero_range;
  out.non_finite = counts.non_finite;
  // A rig that names no ring or time field has clouds without them (issue #16): rings from
  // the beam table, times from azimuth (point_times.hpp), so the scan is still deskewed.
  if (lidar.field_ring.empty()) assign_rings_from_elevation(out.scan.points, lidar);
  if (lidar.field_time.empty()) assign_times_from_azimuth(out.scan.points, lidar.rate_hz);
  return out;
}

ros::PointCloud2 encode_ouster_pointcloud2(const common::LidarScan& scan,
                                           const std::string& frame_id) {
  constexpr std::uint32_t kStep = 48;
  ros::PointCloud2 m;
  m.header.stamp = scan.stamp;
  m.header.frame_id = frame_id;
  m.height = 1;
  m.width = static_cast<std::uint32_t>(scan.points.size());
  m.fields = {{"x", 0, ros::kFloat32, 1},          {"y", 4, ros::kFloat32, 1},
              {"z", 8, ros::kFloat32, 1},          {"intensity", 16, ros::kFloat32, 1},
              {"t", 20, ros::kUint32, 1},          {"reflectivity", 24, ros::kUint16, 1},
              {"ring", 26, ros::kUint8, 1},        {"ambient", 28, ros::kUint16, 1},
              {"range", 32, ros::kUint32, 1}};
  m.point_step = kStep;
  m.row_step = kStep * m.width;
  m.is_dense = true;
  m.data.assign(std::size_t{kStep} * m.width, 0);
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const auto& p = scan.points[i];
    if (p.time_offset_ns < 0)
      throw std::runtime_error("the Ouster layout stores t as uint32: point time offset " +
                               std::to_string(p.time_offset_ns) + " ns is negative");
    if (p.ring > 255)
      throw std::runtime_error("the Ouster layout stores ring as uint8: ring " +
                               std::to_string(p.ring) + " is too large");
    const std::size_t b = i * kStep;
    put(m.data, b + 0, p.x);
    put(m.data, b + 4, p.y);
    put(m.data, b + 8, p.z);
    put(m.data, b + 16, p.intensity);
    put(m.data, b + 20, static_cast<std::uint32_t>(p.time_offset_ns));
    put(m.data, b + 26, static_cast<std::uint8_t>(p.ring));
    const double range_mm =
        1000.0 * std::sqrt(double{p.x} * p.x + double{p.y} * p.y + double{p.z} * p.z);
    const bool ok = std::isfinite(range_mm) && range_mm < 4.0e9;
    put(m.data, b + 32, ok ? static_cast<std::uint32_t>(std::lround(range_mm)) : 0u);
  }
  return m;
}

}  // namespace emvlio::io
