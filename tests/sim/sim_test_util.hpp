#pragma once
// Shared fixtures of the simulator tests: the default rig, noiseless scenarios, streams as bytes.
#include <string>
#include <variant>

#include "estimator/common/rig.hpp"
#include "estimator/io/config.hpp"
#include "estimator/io/sequence_source.hpp"
#include "sim/scenario.hpp"

namespace emvlio::sim::testing {

inline common::RigParams default_rig() {
  return io::load_params_file<common::RigParams>(std::string(EMVLIO_SOURCE_DIR) +
                                                 "/config/rigs/sim_default.yaml");
}

// The scenario with every sensor imperfection switched off.
inline ScenarioParams noiseless(ScenarioParams s) {
  s.noise.imu_noise_scale = 0.0;
  s.noise.lidar_range_noise_m = 0.0;
  s.noise.lidar_grazing_cos = 0.0;
  s.noise.lidar_spurious_rate = 0.0;
  s.noise.camera_pixel_noise = 0.0;
  return s;
}

// Every field of every measurement, as bytes: equal bytes <=> identical streams.
inline std::string serialize(io::SequenceSource& src) {
  std::string out;
  auto put = [&](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
  while (auto m = src.next()) {
    const auto t = io::stamp_of(*m);
    put(&t, sizeof t);
    if (const auto* imu = std::get_if<common::ImuSample>(&*m)) {
      put(imu->acc.data(), 3 * sizeof(double));
      put(imu->gyro.data(), 3 * sizeof(double));
    } else if (const auto* scan = std::get_if<common::LidarScan>(&*m)) {
      for (const auto& p : scan->points) {
        put(&p.x, 3 * sizeof(float));
        put(&p.intensity, sizeof(float));
        put(&p.time_offset_ns, sizeof(std::int32_t));
        put(&p.ring, sizeof(std::uint16_t));
      }
    } else if (const auto* img = std::get_if<common::CameraImage>(&*m)) {
      out += img->camera_id;
      put(img->pixels.data(), img->pixels.size());
    }
  }
  return out;
}

}  // namespace emvlio::sim::testing
