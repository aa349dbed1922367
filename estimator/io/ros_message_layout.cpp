// Walks the ROS1 serialization of the four message types we read (little-endian fixed-size
// fields; strings and arrays as a uint32 element count then the elements) without building
// them: ROS's deserializers resize a vector to a stated count and copy that many bytes before
// looking at how many there are, so a count past the message's bytes must be refused first.
#include <stdexcept>
#include <string>

#include "estimator/io/bag_format.hpp"

namespace emvlio::io::bag {

namespace {

class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}

  void skip(std::size_t k, const char* what) {
    if (k > left())
      throw std::runtime_error(std::string(what) + " needs " + std::to_string(k) +
                               " bytes, the message has " + std::to_string(left()) + " left");
    at_ += k;
  }

  std::uint32_t count(const char* what) {
    skip(4, what);
    std::uint32_t v = 0;
    for (int b = 3; b >= 0; --b) v = v << 8 | p_[at_ - 4 + static_cast<std::size_t>(b)];
    return v;
  }

  // A uint32 count of elements of at least elem_bytes each, all within the message.
  std::uint32_t bounded_count(std::size_t elem_bytes, const char* what) {
    const std::uint32_t n = count(what);
    if (n > left() / elem_bytes)
      throw std::runtime_error(std::string(what) + " states " + std::to_string(n) +
                               " elements of " + std::to_string(elem_bytes) +
                               " bytes, the message has " + std::to_string(left()) + " left");
    return n;
  }

  void bytes(const char* what) { at_ += bounded_count(1, what); }

  void finish() const {
    if (left() != 0)
      throw std::runtime_error(std::to_string(left()) + " bytes after the end of the message");
  }

 private:
  std::size_t left() const { return n_ - at_; }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t at_ = 0;
};

void header(Cursor& c) {
  c.skip(12, "header seq and stamp");
  c.bytes("header.frame_id");
}

void imu(Cursor& c) {
  header(c);
  // orientation 4, its covariance 9, angular_velocity 3 + 9, linear_acceleration 3 + 9 doubles
  c.skip(37 * 8, "Imu orientation, rates, accelerations and covariances");
}

void point_cloud2(Cursor& c) {
  header(c);
  c.skip(8, "PointCloud2 height and width");
  constexpr std::size_t kMinField = 4 + 4 + 1 + 4;  // empty name, offset, datatype, count
  const std::uint32_t fields = c.bounded_count(kMinField, "PointCloud2 fields");
  for (std::uint32_t i = 0; i < fields; ++i) {
    c.bytes("PointField.name");
    c.skip(9, "PointField offset, datatype and count");
  }
  c.skip(9, "PointCloud2 is_bigendian, point_step and row_step");
  c.bytes("PointCloud2 data");
  c.skip(1, "PointCloud2 is_dense");
}

void image(Cursor& c) {
  header(c);
  c.skip(8, "Image height and width");
  c.bytes("Image encoding");
  c.skip(5, "Image is_bigendian and step");
  c.bytes("Image data");
}

void compressed_image(Cursor& c) {
  header(c);
  c.bytes("CompressedImage format");
  c.bytes("CompressedImage data");
}

}  // namespace

void check_layout(Layout layout, const std::uint8_t* data, std::size_t size) {
  Cursor c(data, size);
  switch (layout) {
    case Layout::kImu: imu(c); break;
    case Layout::kPointCloud2: point_cloud2(c); break;
    case Layout::kImage: image(c); break;
    case Layout::kCompressedImage: compressed_image(c); break;
  }
  c.finish();
}

}  // namespace emvlio::io::bag
