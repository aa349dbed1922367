#include "server/worker_protocol.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "server/job_json.hpp"
#include "server/snapshot_file.hpp"

namespace emvlio::server {

namespace {

constexpr std::size_t kHeaderBytes = 5;  // kind + u32 length

void put_u32(std::string& out, std::uint32_t v) {
  for (int shift = 0; shift < 32; shift += 8) out += static_cast<char>((v >> shift) & 0xffu);
}

std::uint32_t get_u32(const char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

// Doubles travel as their bytes: both ends are this build on this machine.
void put_double(std::string& out, double v) {
  char buf[sizeof v];
  std::memcpy(buf, &v, sizeof v);
  out.append(buf, sizeof v);
}

double get_double(const std::string& in, std::size_t at) {
  double v = 0.0;
  std::memcpy(&v, in.data() + at, sizeof v);
  return v;
}

bool known_kind(char c) {
  return c == static_cast<char>(FrameKind::kSnapshot) || c == static_cast<char>(FrameKind::kStage) ||
         c == static_cast<char>(FrameKind::kError) || c == static_cast<char>(FrameKind::kCamera);
}

}  // namespace

std::string encode_frame(FrameKind kind, const std::string& payload) {
  std::string out;
  out.reserve(kHeaderBytes + payload.size());
  out += static_cast<char>(kind);
  put_u32(out, static_cast<std::uint32_t>(payload.size()));
  out += payload;
  return out;
}

void FrameReader::feed(const char* data, std::size_t size) {
  buffer_.append(data, size);
  split();
}

void FrameReader::split() {
  std::size_t at = 0;
  while (buffer_.size() - at >= kHeaderBytes) {
    const char kind = buffer_[at];
    if (!known_kind(kind)) throw std::runtime_error("the worker wrote an unknown message kind");
    const std::size_t length = get_u32(buffer_.data() + at + 1);
    if (length > max_frame_bytes_)
      throw std::runtime_error("the worker wrote a message of " + std::to_string(length) +
                               " bytes (limit " + std::to_string(max_frame_bytes_) + ")");
    if (buffer_.size() - at - kHeaderBytes < length) break;
    frames_.push_back({static_cast<FrameKind>(kind), buffer_.substr(at + kHeaderBytes, length)});
    at += kHeaderBytes + length;
  }
  buffer_.erase(0, at);
}

std::optional<Frame> FrameReader::next() {
  if (frames_.empty()) return std::nullopt;
  Frame f = std::move(frames_.front());
  frames_.pop_front();
  return f;
}

std::string encode_snapshot_message(const odometry::OdometrySnapshot& snapshot, double fraction,
                                    double sensor_time_s) {
  const std::string extras = snapshot_extras_to_json(snapshot);
  std::string out;
  put_double(out, fraction);
  put_double(out, sensor_time_s);
  put_u32(out, static_cast<std::uint32_t>(extras.size()));
  out += extras;
  out += encode_snapshot(snapshot);
  return out;
}

SnapshotMessage decode_snapshot_message(const std::string& payload) {
  constexpr std::size_t kFixed = 2 * sizeof(double) + 4;
  if (payload.size() < kFixed) throw std::runtime_error("the worker wrote a truncated snapshot message");
  SnapshotMessage m;
  m.fraction = get_double(payload, 0);
  m.sensor_time_s = get_double(payload, sizeof(double));
  if (!std::isfinite(m.fraction) || !std::isfinite(m.sensor_time_s))
    throw std::runtime_error("the worker wrote a non-finite progress value");
  const std::size_t extras_bytes = get_u32(payload.data() + 2 * sizeof(double));
  if (extras_bytes > payload.size() - kFixed)
    throw std::runtime_error("the worker wrote a truncated snapshot message");
  m.snapshot = decode_snapshot(payload.substr(kFixed + extras_bytes), "the worker's snapshot");
  snapshot_extras_from_json(payload.substr(kFixed, extras_bytes), m.snapshot);
  return m;
}

std::string encode_stage_message(const std::string& stage, double seconds) {
  std::string out;
  put_double(out, seconds);
  return out + stage;
}

std::pair<std::string, double> decode_stage_message(const std::string& payload) {
  if (payload.size() <= sizeof(double) || payload.size() > sizeof(double) + 64)
    throw std::runtime_error("the worker wrote a bad stage message");
  const std::string stage = payload.substr(sizeof(double));
  for (char c : stage)
    if (!((c >= 'a' && c <= 'z') || c == '_')) throw std::runtime_error("the worker wrote a bad stage name");
  const double seconds = get_double(payload, 0);
  if (!std::isfinite(seconds) || seconds < 0.0) throw std::runtime_error("the worker wrote a bad stage time");
  return {stage, seconds};
}

}  // namespace emvlio::server
