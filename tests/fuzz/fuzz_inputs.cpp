// Bodies of the fuzz targets (see fuzz_inputs.hpp). Round trips: a point cloud through
// binary_compressed PCD; a PointCloud2 scan through the Ouster layout; a bag's measurements
// through our bag writer. Where the target format cannot hold what was read (time offsets
// below 0 or, for bags, beyond the 0.4 s the default reorder window tolerates; rings above
// 255; PCD times outside int32), the round trip is not attempted: those are the writers'
// documented limits, not findings.
#include "tests/fuzz/fuzz_inputs.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string_view>
#include <vector>

#include <unistd.h>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/point_cloud_io.hpp"
#include "estimator/io/pointcloud2_codec.hpp"
#include "estimator/io/sequence_open.hpp"
#include "estimator/io/sequence_writer.hpp"

namespace emvlio::fuzz {

namespace {

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

bool same_point(const common::LidarPoint& a, const common::LidarPoint& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z) &&
         same_bits(a.intensity, b.intensity) && a.time_offset_ns == b.time_offset_ns &&
         a.ring == b.ring;
}

bool same_points(const std::vector<common::LidarPoint>& a,
                 const std::vector<common::LidarPoint>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_point(a[i], b[i])) return false;
  return true;
}

bool ouster_can_hold(const std::vector<common::LidarPoint>& points, std::int32_t max_offset) {
  for (const auto& p : points)
    if (p.time_offset_ns < 0 || p.time_offset_ns > max_offset || p.ring > 255) return false;
  return true;
}

bool same_measurement(const io::Measurement& a, const io::Measurement& b) {
  if (a.index() != b.index()) return false;
  if (const auto* s = std::get_if<common::ImuSample>(&a)) {
    const auto& t = std::get<common::ImuSample>(b);
    return s->stamp == t.stamp && s->acc == t.acc && s->gyro == t.gyro;
  }
  if (const auto* s = std::get_if<common::LidarScan>(&a)) {
    const auto& t = std::get<common::LidarScan>(b);
    return s->stamp == t.stamp && same_points(s->points, t.points);
  }
  const auto& s = std::get<common::CameraImage>(a);
  const auto& t = std::get<common::CameraImage>(b);
  return s.camera_id == t.camera_id && s.stamp == t.stamp && s.width == t.width &&
         s.height == t.height && s.pixels == t.pixels;
}


std::vector<io::Measurement> seed_measurements() {
  std::vector<io::Measurement> out;
  for (int i = 0; i < 4; ++i) {
    common::ImuSample s;
    s.stamp = 1000 + i * 10;
    out.push_back(s);
  }
  out.push_back(common::LidarScan{1005, {{1, 2, 3, 4, 5, 6}, {0, 0, 0, 1, 2, 3}}});
  common::CameraImage img;
  img.camera_id = "cam0";
  img.stamp = 1007;
  img.width = 8;
  img.height = 6;
  img.pixels.assign(48, 9);
  out.push_back(img);
  return out;
}

void write_bag(const std::string& path, const std::vector<io::Measurement>& ms) {
  auto w = io::create_bag_writer(path, fuzz_rig());
  for (const auto& m : ms) w->write(m);
  w->close();
}

std::vector<io::Measurement> read_bag(const std::string& path) {
  auto source = io::open_bag(path, fuzz_rig());
  std::vector<io::Measurement> out;
  while (out.size() < 1000) {
    auto m = source->next();
    if (!m) break;
    out.push_back(std::move(*m));
  }
  return out;
}

std::string bag_bytes(const std::uint8_t* data, std::size_t size, const std::string& dir) {
  static const std::string magic = "#ROSBAG";
  if (size >= magic.size() && std::memcmp(data, magic.data(), magic.size()) == 0)
    return std::string(reinterpret_cast<const char*>(data), size);
  static const std::string seed = [&] {
    const std::string path = dir + "/emvlio_fuzz_seed_" + std::to_string(::getpid()) + ".bag";
    write_bag(path, seed_measurements());
    std::string bytes = io::read_file(path);
    std::remove(path.c_str());
    return bytes;
  }();
  std::string bag = seed;
  for (std::size_t i = 0; i + 2 < size; i += 3) {
    const std::size_t at = (data[i] | (data[i + 1] << 8)) % (bag.size() + 1);
    if (at == bag.size()) bag.resize(data[i + 2] % 2 ? bag.size() / 2 : bag.size());  // truncation
    else bag[at] = static_cast<char>(data[i + 2]);
  }
  return bag;
}

}  // namespace

common::RigParams fuzz_rig() {
  common::RigParams rig;
  rig.imu.topic = "/imu";
  rig.lidar.topic = "/points";
  common::CameraParams cam;
  cam.id = "cam0";
  cam.width = 8;
  cam.height = 6;
  cam.topic = "/cam0/compressed";
  rig.cameras.push_back(cam);
  return rig;
}

Result bag_input(const std::uint8_t* data, std::size_t size, const std::string& dir) {
  const std::string path = dir + "/emvlio_fuzz_" + std::to_string(::getpid()) + ".bag";
  {
    const std::string bag = bag_bytes(data, size, dir);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bag.data(), static_cast<std::streamsize>(bag.size()));
  }
  std::vector<io::Measurement> read;
  try {
    read = read_bag(path);
  } catch (const std::runtime_error& e) {
    return {Outcome::kRejected, e.what()};
  }
  for (const auto& m : read)
    if (const auto* scan = std::get_if<common::LidarScan>(&m))
      if (!ouster_can_hold(scan->points, 400'000'000)) return {Outcome::kParsed, ""};
  const std::string again = path + ".rt.bag";
  try {
    write_bag(again, read);
    if (const auto back = read_bag(again); back.size() != read.size() ||
        !std::equal(back.begin(), back.end(), read.begin(), same_measurement))
      throw RoundTripFailure("the bag's measurements read back different");
  } catch (const std::runtime_error& e) {
    throw RoundTripFailure(std::string("a bag that read does not round-trip: ") + e.what());
  }
  return {Outcome::kParsed, ""};
}

Result point_cloud_input(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return {Outcome::kRejected, "empty input"};
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  io::PointCloudReadOptions options;
  options.drop_non_finite = (data[0] & 2) != 0;
  options.time_scale_to_ns = (data[0] & 4) ? 1e9 : 1.0;
  io::PointCloudData cloud;
  try {
    cloud = (data[0] & 1) ? io::parse_ply(bytes, "fuzz.ply", options)
                          : io::parse_pcd(bytes, "fuzz.pcd", options);
  } catch (const std::runtime_error& e) {
    return {Outcome::kRejected, e.what()};
  }
  // parse stores times in int32 ns already; the PCD writer holds every cloud that parses.
  io::PointCloudReadOptions written;  // the writer's field names, times in ns
  written.drop_non_finite = options.drop_non_finite;
  try {
    const auto back = io::parse_pcd(io::pcd_bytes(cloud, io::PcdFormat::kBinaryCompressed),
                                    "rt.pcd", written);
    if (!same_points(back.points, cloud.points) || back.colors != cloud.colors ||
        back.has_intensity != cloud.has_intensity || back.has_time != cloud.has_time ||
        back.has_ring != cloud.has_ring)
      throw RoundTripFailure("the cloud reads back different from binary_compressed PCD");
  } catch (const std::runtime_error& e) {
    throw RoundTripFailure(std::string("a cloud that parsed does not round-trip: ") + e.what());
  }
  return {Outcome::kParsed, ""};
}

namespace {

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  std::uint32_t u8() { return n ? (--n, *p++) : 0; }
  std::uint32_t u16() { return u8() | (u8() << 8); }
};

}  // namespace

// height, width, point_step, row_step (uint16 each), flags, a field count, fields (name index,
// offset, datatype), then the data bytes.
Result pointcloud2_input(const std::uint8_t* data, std::size_t size) {
  static const char* kNames[] = {"x", "y", "z", "intensity", "t", "ring", "time", "other"};
  Reader r{data, size};
  io::ros::PointCloud2 m;
  m.height = r.u16() % 64;
  m.width = r.u16();
  m.point_step = r.u16() % 128;
  m.row_step = r.u16();
  const std::uint32_t flags = r.u8();
  m.is_bigendian = flags & 1;
  const std::uint32_t fields = r.u8() % 12;
  for (std::uint32_t i = 0; i < fields; ++i)
    m.fields.push_back({kNames[r.u8() % 8], r.u8(), static_cast<std::uint8_t>(r.u8() % 10), 1});
  m.data.assign(r.p, r.p + r.n);
  common::LidarParams lidar;
  if (flags & 2) lidar.field_intensity = "";
  if (flags & 4) lidar.field_time = "time", lidar.time_field_scale_to_ns = 1e9;
  if (flags & 8) lidar.field_ring = "";
  common::LidarScan scan;
  try {
    scan = io::decode_pointcloud2(m, lidar).scan;
  } catch (const std::runtime_error& e) {
    return {Outcome::kRejected, e.what()};
  }
  if (!ouster_can_hold(scan.points, std::numeric_limits<std::int32_t>::max()))
    return {Outcome::kParsed, ""};
  try {  // the Ouster layout with the default field names
    const auto back = io::decode_pointcloud2(io::encode_ouster_pointcloud2(scan, "rt"), {});
    if (back.scan.stamp != scan.stamp || !same_points(back.scan.points, scan.points))
      throw RoundTripFailure("the scan reads back different from the Ouster layout");
  } catch (const std::runtime_error& e) {
    throw RoundTripFailure(std::string("a scan that decoded does not round-trip: ") + e.what());
  }
  return {Outcome::kParsed, ""};
}

}  // namespace emvlio::fuzz
