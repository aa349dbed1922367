#include "server/snapshot_file.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace emvlio::server {

namespace {

// Version 2 appends the loop edges; version 1 files (written before) still read.
constexpr char kMagic[8] = {'E', 'M', 'V', 'S', 'N', 'A', 'P', '2'};
constexpr std::size_t kMagicVersionAt = 7;

class Writer {
 public:
  template <class T>
  void put(T v) {
    char buf[sizeof(T)];
    std::memcpy(buf, &v, sizeof(T));
    out_.append(buf, sizeof(T));
  }
  void poses(const std::vector<common::StampedPose>& poses) {
    put<std::uint64_t>(poses.size());
    for (const auto& p : poses) {
      put<std::int64_t>(p.stamp);
      // The 3x4 matrix as is (row-major): lossless, so a reloaded snapshot renders the same.
      const Eigen::Matrix<double, 3, 4> m = p.T_world_imu.matrix().topRows<3>();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) put<double>(m(r, c));
    }
  }
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, const std::string& source) : bytes_(bytes), source_(source) {}
  template <class T>
  T get() {
    if (pos_ + sizeof(T) > bytes_.size()) throw std::runtime_error(source_ + ": truncated snapshot");
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::uint64_t count(std::size_t item_bytes) {
    const auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - pos_) / item_bytes) throw std::runtime_error(source_ + ": bad count");
    return n;
  }
  std::vector<common::StampedPose> poses() {
    std::vector<common::StampedPose> out(count(8 + 12 * 8));
    for (auto& p : out) {
      p.stamp = get<std::int64_t>();
      p.T_world_imu = Eigen::Isometry3d::Identity();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) p.T_world_imu.matrix()(r, c) = get<double>();
    }
    return out;
  }
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  const std::string& bytes_;
  const std::string& source_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string encode_snapshot(const odometry::OdometrySnapshot& s) {
  Writer w;
  w.out_.append(kMagic, sizeof kMagic);
  w.put<std::uint64_t>(s.version);
  w.put<std::int64_t>(s.stamp);
  w.put<std::int64_t>(s.scans_processed);
  w.put<std::int32_t>(static_cast<std::int32_t>(s.health));
  w.poses(s.trajectory.to_vector());
  w.poses(s.keyframes.to_vector());
  w.put<std::uint64_t>(s.map_points.size());
  s.map_points.for_each([&w](const common::Point& p) {
    for (float v : {p.x(), p.y(), p.z()}) w.put<float>(v);
  });
  w.put<std::uint64_t>(s.loops.size());
  for (const auto& l : s.loops)
    for (const Eigen::Vector3d& p : {l.from, l.to})
      for (int k = 0; k < 3; ++k) w.put<double>(p[k]);
  return w.out_;
}

odometry::OdometrySnapshot decode_snapshot(const std::string& bytes, const std::string& source) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, kMagicVersionAt) != 0 ||
      (bytes[kMagicVersionAt] != '1' && bytes[kMagicVersionAt] != '2'))
    throw std::runtime_error(source + ": not an emvlio snapshot");
  const bool has_loops = bytes[kMagicVersionAt] == '2';
  Reader r(bytes, source);
  for (std::size_t i = 0; i < sizeof kMagic; ++i) r.get<char>();
  odometry::OdometrySnapshot s;
  s.version = r.get<std::uint64_t>();
  s.stamp = r.get<std::int64_t>();
  s.scans_processed = r.get<std::int64_t>();
  const auto health = r.get<std::int32_t>();
  if (health < 0 || health > static_cast<int>(odometry::Health::kFailed))
    throw std::runtime_error(source + ": bad health value");
  s.health = static_cast<odometry::Health>(health);
  s.trajectory = common::PoseChunks(r.poses());
  s.keyframes = common::PoseChunks(r.poses());
  const std::size_t points = r.count(12);
  for (std::size_t i = 0; i < points; ++i) {
    const float x = r.get<float>(), y = r.get<float>(), z = r.get<float>();
    s.map_points.push_back(common::Point(x, y, z));
  }
  if (has_loops) {
    s.loops.resize(r.count(6 * 8));
    for (auto& l : s.loops)
      for (Eigen::Vector3d* p : {&l.from, &l.to})
        for (int k = 0; k < 3; ++k) (*p)[k] = r.get<double>();
  }
  if (!r.at_end()) throw std::runtime_error(source + ": trailing bytes in snapshot");
  s.state.stamp = s.stamp;
  if (!s.trajectory.empty()) {
    s.state.p_world_imu = s.trajectory.back().T_world_imu.translation();
    s.state.q_world_imu = Eigen::Quaterniond(s.trajectory.back().T_world_imu.linear());
  }
  return s;
}

}  // namespace emvlio::server
