#include "server/camera_frame.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "estimator/common/rig.hpp"

namespace emvlio::server {

namespace {

constexpr int kMaxSide = 8192;
constexpr std::size_t kMaxFeatures = 100000;
constexpr std::size_t kMaxIdBytes = 64;
constexpr std::size_t kFeatureBytes = 4 * sizeof(float) + 4 + 1;

template <class T>
void put(std::string& out, T v) {
  char buf[sizeof v];
  std::memcpy(buf, &v, sizeof v);
  out.append(buf, sizeof v);
}

// Reads fields off a payload, throwing on a short one.
class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  std::string bytes(std::size_t n) {
    need(n);
    std::string s = in_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::size_t left() const { return in_.size() - at_; }

 private:
  void need(std::size_t n) const {
    if (n > left()) throw std::runtime_error("the worker wrote a truncated camera frame");
  }
  const std::string& in_;
  std::size_t at_ = 0;
};

}  // namespace

std::string encode_camera_frame(const CameraFrame& f) {
  std::string out;
  out.reserve(32 + f.camera_id.size() + f.grey.size() + f.features.size() * kFeatureBytes);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(f.camera_id.size()));
  out += f.camera_id;
  put<std::int64_t>(out, f.stamp);
  put<std::int32_t>(out, f.width);
  put<std::int32_t>(out, f.height);
  out.append(reinterpret_cast<const char*>(f.grey.data()), f.grey.size());
  put<std::uint32_t>(out, static_cast<std::uint32_t>(f.features.size()));
  for (const auto& d : f.features) {
    for (double v : {d.x, d.y, d.dx, d.dy}) put<float>(out, static_cast<float>(v));
    put<std::int32_t>(out, d.track_length);
    out += static_cast<char>(d.has_depth ? 1 : 0);
  }
  return out;
}

CameraFrame decode_camera_frame(const std::string& payload) {
  Reader r(payload);
  CameraFrame f;
  const auto id_bytes = r.get<std::uint32_t>();
  if (id_bytes > kMaxIdBytes) throw std::runtime_error("the worker wrote a camera id over 64 bytes");
  f.camera_id = r.bytes(id_bytes);
  if (!common::is_plain_name(f.camera_id)) throw std::runtime_error("the worker wrote a camera id that is not plain");
  f.stamp = r.get<std::int64_t>();
  f.width = r.get<std::int32_t>();
  f.height = r.get<std::int32_t>();
  if (f.width < 1 || f.height < 1 || f.width > kMaxSide || f.height > kMaxSide)
    throw std::runtime_error("the worker wrote a camera frame of a bad size");
  const std::string grey = r.bytes(static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height));
  f.grey.assign(grey.begin(), grey.end());
  const auto count = r.get<std::uint32_t>();
  if (count > kMaxFeatures || count * kFeatureBytes != r.left())
    throw std::runtime_error("the worker wrote a camera frame with a bad feature list");
  f.features.resize(count);
  for (auto& d : f.features) {
    d.x = r.get<float>();
    d.y = r.get<float>();
    d.dx = r.get<float>();
    d.dy = r.get<float>();
    d.track_length = r.get<std::int32_t>();
    d.has_depth = r.get<char>() != 0;
  }
  return f;
}

}  // namespace emvlio::server
