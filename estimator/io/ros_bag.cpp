// The only translation unit that includes rosbag and sensor_msgs (see ros_bag.hpp).
#include "estimator/io/ros_bag.hpp"

#include <algorithm>
#include <stdexcept>

#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>

namespace emvlio::io::ros {

namespace {

common::Timestamp to_ns(const ::ros::Time& t) { return static_cast<common::Timestamp>(t.toNSec()); }

::ros::Time from_ns(common::Timestamp ns, const char* what) {
  if (ns < 0) throw std::runtime_error(std::string(what) + " " + std::to_string(ns) +
                                       " ns: ROS1 time cannot be negative");
  ::ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(ns));
  return t;
}

Header from_ros(const std_msgs::Header& h) { return {h.seq, to_ns(h.stamp), h.frame_id}; }

std_msgs::Header to_ros(const Header& h) {
  std_msgs::Header r;
  r.seq = h.seq;
  r.stamp = from_ns(h.stamp, "header stamp");
  r.frame_id = h.frame_id;
  return r;
}

template <class A, class B>
void copy_array(const A& from, B& to) {
  std::copy(from.begin(), from.end(), to.begin());
}

Message from_ros(const sensor_msgs::Imu& m) {
  Imu o;
  o.header = from_ros(m.header);
  o.orientation_xyzw = {m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w};
  copy_array(m.orientation_covariance, o.orientation_covariance);
  o.angular_velocity = {m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z};
  copy_array(m.angular_velocity_covariance, o.angular_velocity_covariance);
  o.linear_acceleration = {m.linear_acceleration.x, m.linear_acceleration.y,
                           m.linear_acceleration.z};
  copy_array(m.linear_acceleration_covariance, o.linear_acceleration_covariance);
  return o;
}

Message from_ros(const sensor_msgs::PointCloud2& m) {
  PointCloud2 o;
  o.header = from_ros(m.header);
  o.height = m.height;
  o.width = m.width;
  for (const auto& f : m.fields) o.fields.push_back({f.name, f.offset, f.datatype, f.count});
  o.is_bigendian = m.is_bigendian != 0;
  o.point_step = m.point_step;
  o.row_step = m.row_step;
  o.data = m.data;
  o.is_dense = m.is_dense != 0;
  return o;
}

Message from_ros(const sensor_msgs::Image& m) {
  return Image{from_ros(m.header), m.height, m.width, m.encoding, m.is_bigendian != 0, m.step,
               m.data};
}

Message from_ros(const sensor_msgs::CompressedImage& m) {
  return CompressedImage{from_ros(m.header), m.format, m.data};
}

sensor_msgs::Imu to_ros(const Imu& o) {
  sensor_msgs::Imu m;
  m.header = to_ros(o.header);
  m.orientation.x = o.orientation_xyzw[0];
  m.orientation.y = o.orientation_xyzw[1];
  m.orientation.z = o.orientation_xyzw[2];
  m.orientation.w = o.orientation_xyzw[3];
  copy_array(o.orientation_covariance, m.orientation_covariance);
  m.angular_velocity.x = o.angular_velocity[0];
  m.angular_velocity.y = o.angular_velocity[1];
  m.angular_velocity.z = o.angular_velocity[2];
  copy_array(o.angular_velocity_covariance, m.angular_velocity_covariance);
  m.linear_acceleration.x = o.linear_acceleration[0];
  m.linear_acceleration.y = o.linear_acceleration[1];
  m.linear_acceleration.z = o.linear_acceleration[2];
  copy_array(o.linear_acceleration_covariance, m.linear_acceleration_covariance);
  return m;
}

sensor_msgs::PointCloud2 to_ros(const PointCloud2& o) {
  sensor_msgs::PointCloud2 m;
  m.header = to_ros(o.header);
  m.height = o.height;
  m.width = o.width;
  for (const auto& f : o.fields) {
    sensor_msgs::PointField r;
    r.name = f.name;
    r.offset = f.offset;
    r.datatype = f.datatype;
    r.count = f.count;
    m.fields.push_back(r);
  }
  m.is_bigendian = o.is_bigendian;
  m.point_step = o.point_step;
  m.row_step = o.row_step;
  m.data = o.data;
  m.is_dense = o.is_dense;
  return m;
}

sensor_msgs::Image to_ros(const Image& o) {
  sensor_msgs::Image m;
  m.header = to_ros(o.header);
  m.height = o.height;
  m.width = o.width;
  m.encoding = o.encoding;
  m.is_bigendian = o.is_bigendian;
  m.step = o.step;
  m.data = o.data;
  return m;
}

sensor_msgs::CompressedImage to_ros(const CompressedImage& o) {
  sensor_msgs::CompressedImage m;
  m.header = to_ros(o.header);
  m.format = o.format;
  m.data = o.data;
  return m;
}

template <class T>
bool try_instantiate(const rosbag::MessageInstance& mi, Message& out) {
  if (mi.getDataType() != ::ros::message_traits::datatype<T>()) return false;
  const auto p = mi.instantiate<T>();
  if (!p)
    throw std::runtime_error("topic " + mi.getTopic() + ": " + mi.getDataType() +
                             " with an unexpected definition (md5 " + mi.getMD5Sum() + ")");
  out = from_ros(*p);
  return true;
}

}  // namespace

struct BagReader::Impl {
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
};

const std::vector<bag::CheckedType>& checked_types() {
  static const std::vector<bag::CheckedType> types = {
      {::ros::message_traits::datatype<sensor_msgs::Imu>(),
       ::ros::message_traits::md5sum<sensor_msgs::Imu>(), bag::Layout::kImu},
      {::ros::message_traits::datatype<sensor_msgs::PointCloud2>(),
       ::ros::message_traits::md5sum<sensor_msgs::PointCloud2>(), bag::Layout::kPointCloud2},
      {::ros::message_traits::datatype<sensor_msgs::Image>(),
       ::ros::message_traits::md5sum<sensor_msgs::Image>(), bag::Layout::kImage},
      {::ros::message_traits::datatype<sensor_msgs::CompressedImage>(),
       ::ros::message_traits::md5sum<sensor_msgs::CompressedImage>(),
       bag::Layout::kCompressedImage}};
  return types;
}

BagReader::BagReader(const std::string& path, const bag::Limits& limits)
    : path_(path), impl_(std::make_unique<Impl>()) {
  bag::validate_bag(path, checked_types(), limits);
  try {
    impl_->bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    throw std::runtime_error(path + ": the bag has no index: truncated or not closed "
                                    "(`rosbag reindex` can repair it)");
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot open as a ROS1 bag: " + e.what());
  }
}

BagReader::~BagReader() = default;

std::vector<TopicInfo> BagReader::topics() const {
  try {
    rosbag::View all(impl_->bag);
    std::vector<TopicInfo> out;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      auto it = std::find_if(out.begin(), out.end(),
                             [&](const TopicInfo& t) { return t.topic == c->topic; });
      if (it != out.end()) continue;
      rosbag::View one(impl_->bag, rosbag::TopicQuery(c->topic));
      out.push_back({c->topic, c->datatype, static_cast<std::int64_t>(one.size())});
    }
    return out;
  } catch (const std::exception& e) {
    throw std::runtime_error(path_ + ": corrupt bag index: " + e.what());
  }
}

std::int64_t BagReader::total_messages() const {
  rosbag::View all(impl_->bag);
  return static_cast<std::int64_t>(all.size());
}

std::pair<common::Timestamp, common::Timestamp> BagReader::time_span() const {
  rosbag::View all(impl_->bag);
  if (all.size() == 0) return {0, 0};
  return {to_ns(all.getBeginTime()), to_ns(all.getEndTime())};
}

void BagReader::select(const std::vector<std::string>& topics) {
  impl_->view = std::make_unique<rosbag::View>(impl_->bag, rosbag::TopicQuery(topics));
  impl_->it = impl_->view->begin();
}

bool BagReader::next(std::string& topic, Message& message, common::Timestamp& record_time) {
  if (!impl_->view) throw std::logic_error("BagReader::next before select");
  if (impl_->it == impl_->view->end()) return false;
  std::string where = "a message";
  try {
    const rosbag::MessageInstance& mi = *impl_->it;
    topic = mi.getTopic();
    record_time = to_ns(mi.getTime());
    where = "topic " + topic + " at record time " + std::to_string(record_time) + " ns";
    if (!try_instantiate<sensor_msgs::Imu>(mi, message) &&
        !try_instantiate<sensor_msgs::PointCloud2>(mi, message) &&
        !try_instantiate<sensor_msgs::Image>(mi, message) &&
        !try_instantiate<sensor_msgs::CompressedImage>(mi, message))
      throw std::runtime_error("unsupported message type " + mi.getDataType());
    ++impl_->it;
  } catch (const std::exception& e) {
    throw std::runtime_error(path_ + ": " + where + ": " + e.what());
  }
  return true;
}

struct BagWriter::Impl {
  rosbag::Bag bag;
  bool open = false;
};

BagWriter::BagWriter(const std::string& path) : path_(path), impl_(std::make_unique<Impl>()) {
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
    impl_->open = true;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot create the bag: " + e.what());
  }
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() reports errors when called
  }
}

void BagWriter::write(const std::string& topic, common::Timestamp record_time,
                      const Message& message) {
  if (!impl_->open) throw std::runtime_error(path_ + ": write after close");
  try {
    const ::ros::Time t = from_ns(std::max<common::Timestamp>(record_time, 1), "record time");
    std::visit([&](const auto& m) { impl_->bag.write(topic, t, to_ros(m)); }, message);
  } catch (const std::exception& e) {
    throw std::runtime_error(path_ + ": topic " + topic + ": " + e.what());
  }
}

void BagWriter::close() {
  if (!impl_->open) return;
  impl_->open = false;
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    throw std::runtime_error(path_ + ": cannot finish the bag: " + e.what());
  }
}

}  // namespace emvlio::io::ros
