// A ROS1 bag as a SequenceSource: the rig's topics read in record order, decoded, and released
// in (header stamp, stream_rank) order through a bounded reorder buffer (BagReadOptions).
#include <algorithm>
#include <map>
#include <stdexcept>
#include <tuple>

#include "estimator/io/camera_image_file.hpp"
#include "estimator/io/image_codec.hpp"
#include "estimator/io/pointcloud2_codec.hpp"
#include "estimator/io/ros_bag.hpp"
#include "estimator/io/sequence_open.hpp"

namespace emvlio::io {

namespace {

struct TopicRole {
  int rank;                 // stream_rank: 0 imu, 1 lidar, 2 + camera index
  const char* expected[2];  // accepted datatypes
  std::string key;          // the rig key naming the topic, for messages
};

bag::Limits limits(const BagReadOptions& o) {
  bag::Limits l;
  l.max_chunk_bytes = o.max_chunk_bytes;
  return l;
}

class BagSource : public SequenceSource {
 public:
  BagSource(const std::string& path, const common::RigParams& rig, const BagReadOptions& o)
      : rig_(rig), options_(o), bag_(path, limits(o)) {
    if (o.reorder_window_ns < 0 || o.max_buffered < 1)
      throw std::invalid_argument("BagReadOptions: reorder_window_ns >= 0, max_buffered >= 1");
    add_role(rig_.imu.topic, {0, {"sensor_msgs/Imu", ""}, "imu.topic"});
    if (rig_.lidar.present) add_role(rig_.lidar.topic, {1, {"sensor_msgs/PointCloud2", ""}, "lidar.topic"});
    for (std::size_t i = 0; i < rig_.cameras.size(); ++i)
      add_role(rig_.cameras[i].topic,
               {2 + static_cast<int>(i), {"sensor_msgs/Image", "sensor_msgs/CompressedImage"},
                "cameras." + std::to_string(i) + ".topic"});
    check_topics();
    last_stamp_.resize(2 + rig_.cameras.size());
  }

  std::optional<Measurement> next() override {
    fill();
    if (buffer_.empty()) return std::nullopt;
    auto node = buffer_.extract(buffer_.begin());
    released_ = std::get<0>(node.key());
    any_released_ = true;
    Measurement m = std::move(node.mapped());
    if (std::holds_alternative<common::ImuSample>(m)) ++stats_.imu_samples;
    else if (std::holds_alternative<common::LidarScan>(m)) ++stats_.lidar_scans;
    else ++stats_.camera_images;
    return m;
  }

  const common::RigParams& rig() const override { return rig_; }
  SourceStats stats() const override { return stats_; }
  std::pair<common::Timestamp, common::Timestamp> time_span() const override {
    return bag_.time_span();
  }

 private:
  void add_role(const std::string& topic, TopicRole role) {
    if (roles_.count(topic))
      throw std::runtime_error(bag_.path() + ": rig " + role.key + " '" + topic +
                               "' is also rig " + roles_.at(topic).key + ": topics must differ");
    roles_.emplace(topic, std::move(role));
  }

  void check_topics() {
    const auto topics = bag_.topics();
    std::string listing;
    for (const auto& t : topics) listing += "\n  " + t.topic + " (" + t.datatype + ")";
    std::vector<std::string> selected;
    std::int64_t selected_messages = 0;
    for (const auto& entry : roles_) {
      const std::string& topic = entry.first;  // a plain name: clang cannot capture bindings
      const TopicRole& role = entry.second;
      const auto it = std::find_if(topics.begin(), topics.end(),
                                   [&](const ros::TopicInfo& t) { return t.topic == topic; });
      if (it == topics.end())
        throw std::runtime_error(bag_.path() + ": topic '" + topic + "' (rig " + role.key +
                                 ") is not in the bag; it has:" + (listing.empty() ? " nothing" : listing));
      if (it->datatype != role.expected[0] && it->datatype != role.expected[1])
        throw std::runtime_error(bag_.path() + ": topic '" + topic + "' (rig " + role.key +
                                 ") is " + it->datatype + ", expected " + role.expected[0] +
                                 (role.expected[1][0] ? std::string(" or ") + role.expected[1] : ""));
      selected.push_back(topic);
      selected_messages += it->messages;
    }
    const std::int64_t others = bag_.total_messages() - selected_messages;
    if (others > 0) stats_.dropped["other_topics"] = others;
    bag_.select(selected);
  }

  // Reads until the oldest held measurement is reorder_window_ns behind the newest stamp read
  // (nothing older can still come, unless the bag is out of order by more than that).
  void fill() {
    while (!eof_ && static_cast<int>(buffer_.size()) < options_.max_buffered &&
           (buffer_.empty() ||
            newest_ - std::get<0>(buffer_.begin()->first) < options_.reorder_window_ns))
      read_one();
  }

  [[noreturn]] void fail(const std::string& topic, common::Timestamp rt, const std::string& what) {
    throw std::runtime_error(bag_.path() + ": topic " + topic + " at record time " +
                             std::to_string(rt) + " ns: " + what);
  }

  void read_one() {
    std::string topic;
    ros::Message msg;
    common::Timestamp rt = 0;
    if (!bag_.next(topic, msg, rt)) {
      eof_ = true;
      return;
    }
    const TopicRole& role = roles_.at(topic);
    std::optional<Measurement> m;
    try {
      m = decode(msg, role.rank);
    } catch (const std::runtime_error& e) {
      fail(topic, rt, e.what());
    }
    if (!m) return;
    const common::Timestamp t = stamp_of(*m);
    auto& last = last_stamp_[static_cast<std::size_t>(role.rank)];
    if (last && t == *last) {
      ++stats_.dropped["duplicate_stamp"];
      return;
    }
    if (last && t < *last)
      fail(topic, rt, "header stamp " + std::to_string(t) + " ns is before the previous one (" +
                          std::to_string(*last) + " ns): non-monotonic timestamps");
    if (any_released_ && t < released_)
      fail(topic, rt, "header stamp " + std::to_string(t) + " ns arrives after " +
                          std::to_string(released_) + " ns was released: out of order by more "
                          "than the read-ahead (reorder_window_ns / max_buffered)");
    last = t;
    newest_ = std::max(newest_, t);
    buffer_.emplace(std::make_tuple(t, role.rank, serial_++), std::move(*m));
  }

  std::optional<Measurement> decode(const ros::Message& msg, int rank) {
    if (const auto* imu = std::get_if<ros::Imu>(&msg)) {
      common::ImuSample s;
      s.stamp = imu->header.stamp;
      s.acc = Eigen::Vector3d(imu->linear_acceleration.data());
      s.gyro = Eigen::Vector3d(imu->angular_velocity.data());
      if (!s.acc.allFinite() || !s.gyro.allFinite()) {
        ++stats_.dropped["non_finite_imu"];
        return std::nullopt;
      }
      return s;
    }
    if (const auto* pc = std::get_if<ros::PointCloud2>(&msg)) {
      auto d = decode_pointcloud2(*pc, rig_.lidar);
      if (d.zero_range) stats_.dropped["zero_range_points"] += d.zero_range;
      if (d.non_finite) stats_.dropped["non_finite_points"] += d.non_finite;
      return std::move(d.scan);
    }
    const auto& cam = rig_.cameras[static_cast<std::size_t>(rank - 2)];
    GreyImage g;
    common::Timestamp stamp = 0;
    if (const auto* raw = std::get_if<ros::Image>(&msg)) {
      g = grey_from_raw(raw->encoding, static_cast<int>(raw->width), static_cast<int>(raw->height),
                        raw->step, raw->is_bigendian, raw->data.data(), raw->data.size());
      stamp = raw->header.stamp;
    } else {
      const auto& c = std::get<ros::CompressedImage>(msg);
      g = decode_grey(c.data.data(), c.data.size(), options_.max_image_pixels);
      stamp = c.header.stamp;
    }
    return camera_image_from(std::move(g), cam, stamp);
  }

  common::RigParams rig_;
  BagReadOptions options_;
  ros::BagReader bag_;
  std::map<std::string, TopicRole> roles_;
  std::map<std::tuple<common::Timestamp, int, std::int64_t>, Measurement> buffer_;
  std::vector<std::optional<common::Timestamp>> last_stamp_;
  common::Timestamp newest_ = std::numeric_limits<common::Timestamp>::min();
  common::Timestamp released_ = 0;
  bool any_released_ = false;
  bool eof_ = false;
  std::int64_t serial_ = 0;
  SourceStats stats_;
};

}  // namespace

std::unique_ptr<SequenceSource> open_bag(const std::string& path, const common::RigParams& rig,
                                         const BagReadOptions& options) {
  return std::make_unique<BagSource>(path, rig, options);
}

}  // namespace emvlio::io
