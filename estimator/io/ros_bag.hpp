#pragma once
// ROS1 bag access through librosbag-storage, behind plain structs: ros_bag.cpp is the one
// translation unit that includes rosbag and sensor_msgs (they cost ~5 s of compile each and
// pull boost in). Decoding the messages into measurements happens elsewhere, ROS-free.
// Internal to estimator/io.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "estimator/common/time.hpp"
#include "estimator/io/bag_format.hpp"

namespace emvlio::io::ros {

struct Header {
  std::uint32_t seq = 0;
  common::Timestamp stamp = 0;  // ns
  std::string frame_id;
};

// sensor_msgs/PointField datatypes.
enum PointFieldType : std::uint8_t {
  kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6, kFloat32 = 7,
  kFloat64 = 8
};

struct PointField {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = kFloat32;
  std::uint32_t count = 1;
};

struct PointCloud2 {
  Header header;
  std::uint32_t height = 1, width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0, row_step = 0;
  std::vector<std::uint8_t> data;
  bool is_dense = false;
};

struct Imu {
  Header header;
  std::array<double, 4> orientation_xyzw{0, 0, 0, 1};
  std::array<double, 9> orientation_covariance{-1, 0, 0, 0, 0, 0, 0, 0, 0};  // -1: unknown
  std::array<double, 3> angular_velocity{};
  std::array<double, 9> angular_velocity_covariance{};
  std::array<double, 3> linear_acceleration{};
  std::array<double, 9> linear_acceleration_covariance{};
};

struct Image {
  Header header;
  std::uint32_t height = 0, width = 0;
  std::string encoding;
  bool is_bigendian = false;
  std::uint32_t step = 0;
  std::vector<std::uint8_t> data;
};

struct CompressedImage {
  Header header;
  std::string format;  // "jpeg", "png", "mono8; jpeg compressed ", ...
  std::vector<std::uint8_t> data;
};

using Message = std::variant<Imu, PointCloud2, Image, CompressedImage>;

struct TopicInfo {
  std::string topic;
  std::string datatype;  // "sensor_msgs/PointCloud2", ...
  std::int64_t messages = 0;
};

// The layouts bag::validate_bag walks: the four types above with the definitions (md5sum)
// we instantiate.
const std::vector<bag::CheckedType>& checked_types();

// A bag open for reading. Every method throws std::runtime_error naming the file on a
// truncated, unindexed or corrupt bag. The whole file is checked (bag::validate_bag) before
// rosbag reads any of it, since rosbag trusts its lengths and offsets.
class BagReader {
 public:
  explicit BagReader(const std::string& path, const bag::Limits& limits = {});
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const std::string& path() const { return path_; }
  std::vector<TopicInfo> topics() const;
  std::int64_t total_messages() const;
  // [first, last] record time (ns) of the whole bag.
  std::pair<common::Timestamp, common::Timestamp> time_span() const;

  // Restricts reading to these topics (in bag order: record time across all of them).
  void select(const std::vector<std::string>& topics);
  // The next selected message; false at the end. Messages of other types than the four above
  // throw (a rig topic of the wrong type).
  bool next(std::string& topic, Message& message, common::Timestamp& record_time);

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

class BagWriter {
 public:
  explicit BagWriter(const std::string& path);  // creates or truncates
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // record_time must be >= 1 ns (ROS time starts at 0 s 1 ns for records).
  void write(const std::string& topic, common::Timestamp record_time, const Message& message);
  // Writes the bag's index; the destructor closes too (swallowing errors).
  void close();

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace emvlio::io::ros
