// The simulator as an io::SequenceSource: three lazily generated streams merged by stamp.
#include <limits>

#include "sim/camera_synth.hpp"
#include "sim/imu_synth.hpp"
#include "sim/lidar_synth.hpp"
#include "sim/scan_prefetcher.hpp"
#include "sim/simulation.hpp"

namespace emvlio::sim {
namespace {

constexpr common::Timestamp kNever = std::numeric_limits<common::Timestamp>::max();
constexpr std::size_t kScansAhead = 3;  // ~4.5 MB of 64 x 1024 scans waiting at most

// One RNG stream per sensor: seed and sensor index mixed by splitmix64's finalizer.
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t sensor) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (sensor + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

common::Timestamp tick(std::int64_t k, double rate_hz) {
  return common::from_seconds(static_cast<double>(k) / rate_hz);
}

class SimSource : public io::SequenceSource {
 public:
  SimSource(std::shared_ptr<const Simulation> sim, const SimOptions& options)
      : sim_(std::move(sim)), rig_(sim_->rig()), prefetch_lidar_(options.prefetch_lidar) {
    const std::uint64_t seed = options.seed ? *options.seed : static_cast<std::uint64_t>(sim_->scenario().seed);
    rig_.cameras = select_cameras(sim_->rig(), options.cameras);
    const SensorNoiseParams& noise = sim_->scenario().noise;
    imu_ = std::make_unique<ImuSynthesizer>(sim_->trajectory(), rig_.imu, noise, stream_seed(seed, 0));
    lidar_ = std::make_unique<LidarSynthesizer>(sim_->trajectory(), sim_->caster(), rig_.lidar, noise, stream_seed(seed, 1));
    for (std::size_t i = 0; i < rig_.cameras.size(); ++i) {
      const auto index = static_cast<std::uint64_t>(sim_->rig().camera_index(rig_.cameras[i].id));
      degraders_.emplace_back(noise.camera_pixel_noise, stream_seed(seed, 2 + index));
    }
    frame_k_.assign(rig_.cameras.size(), 0);
  }

  const common::RigParams& rig() const override { return rig_; }
  io::SourceStats stats() const override { return stats_; }
  std::pair<common::Timestamp, common::Timestamp> time_span() const override { return {0, sim_->end_time()}; }

  std::optional<io::Measurement> next() override {
    for (;;) {
      const common::Timestamp ti = imu_time(), tl = scan_time();
      common::Timestamp tc = kNever;
      std::size_t cam = 0;
      for (std::size_t i = 0; i < rig_.cameras.size(); ++i)
        if (frame_time(i) < tc) tc = frame_time(i), cam = i;
      if (ti == kNever && tl == kNever && tc == kNever) return std::nullopt;
      if (ti <= tl && ti <= tc) {
        if (auto m = next_imu()) return m;
      } else if (tl <= tc) {
        if (auto m = next_scan()) return m;
      } else if (auto m = next_frame(cam)) {
        return m;
      }
    }
  }

 private:
  common::Timestamp imu_time() const {
    const common::Timestamp t = tick(imu_k_, rig_.imu.rate_hz);
    return t <= sim_->end_time() ? t : kNever;
  }
  // A scan is emitted if its whole sweep ends by the end of the run.
  bool sweep_fits(common::Timestamp t) const {
    return t + common::from_seconds(1.0 / rig_.lidar.rate_hz) <= sim_->end_time();
  }
  common::Timestamp scan_time() const {
    const common::Timestamp t = tick(scan_k_, rig_.lidar.rate_hz);
    return sweep_fits(t) ? t : kNever;
  }
  // The starts next_scan() will cast, in order: every fitting sweep outside a dropout.
  std::vector<common::Timestamp> cast_scan_starts() const {
    std::vector<common::Timestamp> out;
    for (std::int64_t k = 0; sweep_fits(tick(k, rig_.lidar.rate_hz)); ++k)
      if (!sim_->fault_at("lidar", tick(k, rig_.lidar.rate_hz))) out.push_back(tick(k, rig_.lidar.rate_hz));
    return out;
  }
  common::Timestamp frame_time(std::size_t i) const {
    const common::Timestamp t = tick(frame_k_[i], rig_.cameras[i].rate_hz);
    return t <= sim_->end_time() ? t : kNever;
  }

  std::optional<io::Measurement> next_imu() {
    const common::Timestamp t = imu_time();
    ++imu_k_;
    common::ImuSample s = imu_->sample(t);  // drawn even in a gap: the noise stream stays put
    if (sim_->fault_at("imu", t)) return drop("imu_gap");
    ++stats_.imu_samples;
    return s;
  }

  std::optional<io::Measurement> next_scan() {
    const common::Timestamp t = scan_time();
    ++scan_k_;
    if (sim_->fault_at("lidar", t)) return drop("lidar_dropped_scan");
    ++stats_.lidar_scans;
    if (!prefetch_lidar_) return lidar_->scan(t);
    if (!prefetcher_) prefetcher_ = std::make_unique<ScanPrefetcher>(*lidar_, cast_scan_starts(), kScansAhead);
    return prefetcher_->take(t);
  }

  std::optional<io::Measurement> next_frame(std::size_t i) {
    const common::CameraParams& cam = rig_.cameras[i];
    const common::Timestamp stamp = frame_time(i);
    ++frame_k_[i];
    const FaultParams* fault = sim_->fault_at(cam.id, stamp);
    if (fault && fault->kind == FaultKind::kDropped) return drop("camera_dropped_frame");
    common::CameraImage img;
    img.camera_id = cam.id;
    img.stamp = stamp;
    img.width = cam.width;
    img.height = cam.height;
    if (fault && fault->kind == FaultKind::kFrozen && degraders_[i].has_last_frame()) {
      degraders_[i].apply(fault, img);  // repeats the last pixels: nothing to render
      ++stats_.camera_images;
      return img;
    }
    if (!cameras_)
      cameras_ = std::make_unique<CameraSynthesizer>(sim_->world(), rig_.cameras,
                                                     sim_->scenario().camera_texture_filter);
    // The exposure happened at t_imu = t_cam + offset (the rig's calibrated one plus the
    // scenario's injected error).
    const double offset = cam.time_offset_s + sim_->scenario().camera_time_offset_s;
    const common::Timestamp t_true = stamp + common::from_seconds(offset);
    const Eigen::Isometry3d T_world_cam = sim_->state_at(t_true).T_world_imu * cam.T_imu_cam;
    render::Image grey;
    cameras_->render_grey(i, T_world_cam, grey);
    img.width = grey.width;
    img.height = grey.height;
    img.pixels = std::move(grey.pixels);
    degraders_[i].apply(fault, img);
    ++stats_.camera_images;
    return img;
  }

  std::optional<io::Measurement> drop(const char* reason) {
    ++stats_.dropped[reason];
    return std::nullopt;
  }

  std::shared_ptr<const Simulation> sim_;
  common::RigParams rig_;
  std::unique_ptr<ImuSynthesizer> imu_;
  std::unique_ptr<LidarSynthesizer> lidar_;
  bool prefetch_lidar_ = true;
  std::unique_ptr<ScanPrefetcher> prefetcher_;  // after lidar_: stops before lidar_ dies
  std::unique_ptr<CameraSynthesizer> cameras_;
  std::vector<CameraDegrader> degraders_;
  std::int64_t imu_k_ = 0, scan_k_ = 0;
  std::vector<std::int64_t> frame_k_;
  io::SourceStats stats_;
};

}  // namespace

std::unique_ptr<io::SequenceSource> make_sim_source(std::shared_ptr<const Simulation> simulation,
                                                    const SimOptions& options) {
  return std::make_unique<SimSource>(std::move(simulation), options);
}

std::unique_ptr<io::SequenceSource> make_sim_source(const ScenarioParams& scenario,
                                                    const common::RigParams& rig,
                                                    const SimOptions& options) {
  return make_sim_source(std::make_shared<const Simulation>(scenario, rig), options);
}

}  // namespace emvlio::sim
