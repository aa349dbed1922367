// The server's parsers of what clients and worker processes send, on arbitrary bytes (issue
// #15): POST /api/jobs bodies (parse_job_request), the Host/Origin guards, and the frames a
// job's worker writes on its pipe (FrameReader, decode_snapshot_message, decode_stage_message,
// decode_camera_frame).
// Each must give a value or throw a std::exception (RequestError is one), nothing else.
// Properties beyond "no crash":
//  - an accepted request survives the store: job_record_to_json then job_record_from_json
//    gives the same spec;
//  - a decoded snapshot message or camera frame re-encodes to bytes that decode and re-encode
//    identically.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>

#include "server/camera_frame.hpp"
#include "server/http_guards.hpp"
#include "server/job_json.hpp"
#include "server/worker_protocol.hpp"

namespace {

using namespace emvlio::server;

void check(bool ok) {
  if (!ok) std::abort();  // a broken property is a finding
}

void fuzz_request(const std::string& text) {
  JobSpec spec;
  try {
    spec = parse_job_request(text);
  } catch (const std::exception&) {
    return;
  }
  JobInfo info;
  info.id = make_job_id(1);
  info.spec = spec;
  const JobInfo back = job_record_from_json(job_record_to_json(info));
  check(back.spec.name == spec.name && back.spec.input == spec.input &&
        back.spec.input_kind == spec.input_kind && back.spec.rig == spec.rig &&
        back.spec.overrides == spec.overrides && back.spec.scenario_overrides == spec.scenario_overrides &&
        back.spec.cameras == spec.cameras);
}

void fuzz_guards(const std::string& text) {
  const auto nl = text.find('\n');
  const std::string host = text.substr(0, nl);
  const std::string origin = nl == std::string::npos ? "" : text.substr(nl + 1);
  ServerParams params;
  (void)host_refusal(host, params);
  params.host = "0.0.0.0";
  params.allowed_hosts = {"example.org"};
  (void)host_refusal(host, params);
  (void)cross_site_refusal("POST", origin, host, "application/json", text.size());
  (void)cross_site_refusal("DELETE", origin, host, "", 0);
}

void fuzz_snapshot(const std::string& payload) {
  SnapshotMessage m;
  try {
    m = decode_snapshot_message(payload);
  } catch (const std::exception&) {
    return;
  }
  const std::string once = encode_snapshot_message(m.snapshot, m.fraction, m.sensor_time_s);
  const SnapshotMessage again = decode_snapshot_message(once);
  check(encode_snapshot_message(again.snapshot, again.fraction, again.sensor_time_s) == once);
}

void fuzz_camera(const std::string& payload) {
  CameraFrame f;
  try {
    f = decode_camera_frame(payload);
  } catch (const std::exception&) {
    return;
  }
  check(f.grey.size() == static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height));
  const std::string once = encode_camera_frame(f);
  check(encode_camera_frame(decode_camera_frame(once)) == once);
}

void fuzz_frames(const std::string& bytes) {
  FrameReader reader(1 << 20);
  try {
    // In two pieces: a frame split across reads must come out whole.
    reader.feed(bytes.data(), bytes.size() / 2);
    reader.feed(bytes.data() + bytes.size() / 2, bytes.size() - bytes.size() / 2);
  } catch (const std::exception&) {
  }
  while (auto frame = reader.next()) {
    if (frame->kind == FrameKind::kSnapshot) fuzz_snapshot(frame->payload);
    if (frame->kind == FrameKind::kCamera) fuzz_camera(frame->payload);
    if (frame->kind == FrameKind::kStage) {
      try {
        (void)decode_stage_message(frame->payload);
      } catch (const std::exception&) {
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz_request(text);
  fuzz_guards(text);
  fuzz_frames(text);
  fuzz_snapshot(text);
  fuzz_camera(text);
  return 0;
}
