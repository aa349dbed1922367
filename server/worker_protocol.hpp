#pragma once
// What a job worker process (`emvlio worker`, job_worker.hpp) tells the server on its progress
// pipe: a stream of frames, each one kind byte, a little-endian u32 payload length and the
// payload. The server reads them incrementally (FrameReader) and never trusts them: a frame
// over the size cap or a payload that does not decode fails the job, not the server.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "estimator/odometry/odometry_snapshot.hpp"

namespace emvlio::server {

enum class FrameKind : char {
  kSnapshot = 'S',  // fraction, sensor time, extras JSON, snapshot.bin bytes
  kStage = 'T',     // one stage observation for /metrics: seconds, then the stage's name
  kError = 'E',     // why the job failed, as text (the worker then exits with code 1)
  kCamera = 'C',    // one camera's newest image and features (camera_frame.hpp)
};

struct Frame {
  FrameKind kind = FrameKind::kError;
  std::string payload;
};

std::string encode_frame(FrameKind kind, const std::string& payload);

// Splits a byte stream into frames. feed() throws std::runtime_error on an unknown kind or a
// length over max_frame_bytes (a worker gone wrong must not make the server allocate at will).
class FrameReader {
 public:
  explicit FrameReader(std::size_t max_frame_bytes) : max_frame_bytes_(max_frame_bytes) {}
  void feed(const char* data, std::size_t size);
  std::optional<Frame> next();
  // Bytes of a frame begun but not finished (non-zero at EOF: the worker died mid-write).
  std::size_t pending_bytes() const { return buffer_.size(); }

 private:
  void split();
  std::size_t max_frame_bytes_;
  std::string buffer_;
  std::deque<Frame> frames_;
};

struct SnapshotMessage {
  double fraction = 0.0;
  double sensor_time_s = 0.0;
  odometry::OdometrySnapshot snapshot;
};

std::string encode_snapshot_message(const odometry::OdometrySnapshot& snapshot, double fraction,
                                    double sensor_time_s);
// Throws std::runtime_error on a payload that is not one.
SnapshotMessage decode_snapshot_message(const std::string& payload);

std::string encode_stage_message(const std::string& stage, double seconds);
// Throws std::runtime_error on a payload that is not one (or a stage name that is not plain).
std::pair<std::string, double> decode_stage_message(const std::string& payload);

}  // namespace emvlio::server
