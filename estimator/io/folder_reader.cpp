// The sequence-folder reader: one cursor per stream (imu.csv, lidar/index.csv, one index per
// rig camera), merged by (stamp, stream_rank). Only the head line of each stream is held, and a
// payload (scan, image) is loaded when it is released: the read-ahead is one line per stream.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"
#include "estimator/io/csv_stream.hpp"
#include "estimator/io/folder_format.hpp"
#include "estimator/io/camera_image_file.hpp"
#include "estimator/io/point_cloud_io.hpp"
#include "estimator/io/point_fields.hpp"
#include "estimator/io/point_times.hpp"
#include "estimator/io/sequence_open.hpp"

namespace emvlio::io {

namespace fs = std::filesystem;

namespace {

class FolderSource : public SequenceSource {
 public:
  FolderSource(const std::string& dir, const common::RigParams& rig) : dir_(dir), rig_(rig) {
    if (!fs::is_directory(dir_)) throw std::runtime_error(dir + ": not a directory");
    streams_.reserve(2 + rig_.cameras.size());
    for (const auto& cam : rig_.cameras)
      if (!folder::valid_id(cam.id))
        throw std::runtime_error(dir + ": camera id '" + cam.id + "' cannot name a folder");
    streams_.emplace_back(dir_ / folder::kImuFile, 0);
    if (rig_.lidar.present) streams_.emplace_back(dir_ / folder::kLidarDir / folder::kIndexFile, 1);
    for (std::size_t i = 0; i < rig_.cameras.size(); ++i)
      streams_.emplace_back(dir_ / folder::camera_dir(rig_.cameras[i].id) / folder::kIndexFile,
                            2 + static_cast<int>(i));
    count_unused_cameras();
  }

  std::optional<Measurement> next() override {
    CsvStream* best = earliest_head(streams_);
    if (!best) return std::nullopt;
    Measurement m = load(*best);
    best->advance();
    return m;
  }

  const common::RigParams& rig() const override { return rig_; }
  SourceStats stats() const override { return stats_; }

  std::pair<common::Timestamp, common::Timestamp> time_span() const override {
    return csv_time_span(streams_);
  }

 private:
  Measurement load(const CsvStream& s) {
    if (s.rank() == 0) return load_imu(s);
    const std::string& name = s.rest();
    if (name.empty() || name.find('/') != std::string::npos || name.find(',') != std::string::npos)
      s.fail("file name '" + name + "' must be a plain name in the stream's folder");
    const fs::path file = s.path().parent_path() / name;
    if (s.rank() == 1) return load_scan(s, file);
    return load_image(s, file);
  }

  Measurement load_imu(const CsvStream& s) {
    const std::vector<double> v = s.numbers(6);
    common::ImuSample imu;
    imu.stamp = s.stamp();
    imu.acc = Eigen::Vector3d(v[0], v[1], v[2]);
    imu.gyro = Eigen::Vector3d(v[3], v[4], v[5]);
    ++stats_.imu_samples;
    return imu;
  }

  Measurement load_scan(const CsvStream& s, const fs::path& file) {
    PointCloudData cloud = read_pcd(file.string());
    const auto& lidar = rig_.lidar;
    // A missing field is derived only where the rig says the sensor has none (issue #16).
    if ((!cloud.has_time && !lidar.field_time.empty()) || (!cloud.has_ring && !lidar.field_ring.empty()))
      throw std::runtime_error(file.string() + ": a sequence scan needs fields t and ring (or a rig "
                               "with lidar.field_time / field_ring \"\" to derive them)");
    if (cloud.dropped_non_finite > 0) stats_.dropped["non_finite_points"] += cloud.dropped_non_finite;
    common::LidarScan scan;
    scan.stamp = s.stamp();
    scan.points = std::move(cloud.points);
    if (!cloud.has_ring) assign_rings_from_elevation(scan.points, lidar);
    try {
      if (!cloud.has_time) assign_times_from_azimuth(scan.points, lidar.rate_hz);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(file.string() + ": " + e.what());
    }
    ++stats_.lidar_scans;
    return scan;
  }

  Measurement load_image(const CsvStream& s, const fs::path& file) {
    const auto& cam = rig_.cameras[static_cast<std::size_t>(s.rank() - 2)];
    common::CameraImage img = read_camera_image_file(file.string(), cam, s.stamp());
    ++stats_.camera_images;
    return img;
  }

  // Camera streams in the folder that the rig does not list are not read: say so in stats.
  void count_unused_cameras() {
    std::error_code ec;
    const fs::path cams = dir_ / "cameras";
    if (!fs::is_directory(cams, ec)) return;
    for (const auto& entry : fs::directory_iterator(cams, ec)) {
      const std::string id = entry.path().filename().string();
      if (rig_.camera_index(id) >= 0) continue;
      std::string text;
      try {
        text = read_file((entry.path() / folder::kIndexFile).string());
      } catch (const std::runtime_error&) {
        continue;  // not read, so not counted
      }
      std::istringstream in(text);
      std::string line;
      while (std::getline(in, line))
        if (!line.empty() && line[0] != '#') ++stats_.dropped["camera_not_in_rig"];
    }
  }

  fs::path dir_;
  common::RigParams rig_;
  std::vector<CsvStream> streams_;
  SourceStats stats_;
};

}  // namespace

std::unique_ptr<SequenceSource> open_folder(const std::string& dir, const common::RigParams& rig) {
  return std::make_unique<FolderSource>(dir, rig);
}

std::optional<common::RigParams> recorded_rig(const std::string& path) {
  if (folder::ends_with(path, ".bag")) return std::nullopt;
  return load_params_file<common::RigParams>((fs::path(path) / folder::kRigFile).string());
}

std::string groundtruth_path(const std::string& path) {
  fs::path gt = folder::ends_with(path, ".bag")
                    ? fs::path(path.substr(0, path.size() - 4) + ".groundtruth.tum")
                    : fs::path(path) / folder::kGroundtruthFile;
  return fs::exists(gt) ? gt.string() : std::string();
}

std::unique_ptr<SequenceSource> open_sequence(const std::string& path,
                                              const common::RigParams& rig,
                                              const BagReadOptions& bag_options) {
  if (folder::ends_with(path, ".bag")) return open_bag(path, rig, bag_options);
  return open_folder(path, rig);
}

}  // namespace emvlio::io
