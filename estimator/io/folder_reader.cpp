// The sequence-folder reader: one cursor per stream (imu.csv, lidar/index.csv, one index per
// rig camera), merged by (stamp, stream_rank). Only the head line of each stream is held, and a
// payload (scan, image) is loaded when it is released: the read-ahead is one line per stream.
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"
#include "estimator/io/folder_format.hpp"
#include "estimator/io/image_codec.hpp"
#include "estimator/io/point_cloud_io.hpp"
#include "estimator/io/point_fields.hpp"
#include "estimator/io/point_times.hpp"
#include "estimator/io/sequence_open.hpp"

namespace emvlio::io {

namespace fs = std::filesystem;

namespace {

bool parse_stamp(std::string_view w, common::Timestamp& t) {
  const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), t);
  return ec == std::errc() && p == w.data() + w.size();
}

// One stream's csv: the current head line (stamp and the rest), checked to increase.
class Stream {
 public:
  Stream(fs::path csv, int rank) : path_(std::move(csv)), rank_(rank) {
    if (!fs::exists(path_)) throw std::runtime_error(path_.string() + ": missing (the rig lists this stream)");
    require_regular_file(path_.string());
    in_.open(path_, std::ios::binary);
    if (!in_) throw std::runtime_error(path_.string() + ": missing (the rig lists this stream)");
    advance();
  }
  bool has_head() const { return has_head_; }
  common::Timestamp stamp() const { return stamp_; }
  int rank() const { return rank_; }
  const std::string& rest() const { return rest_; }
  int line() const { return line_; }
  const fs::path& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path_.string() + ":" + std::to_string(line_) + ": " + what);
  }

  void advance() {
    has_head_ = false;
    std::string text;
    while (std::getline(in_, text)) {
      ++line_;
      if (!text.empty() && text.back() == '\r') text.pop_back();
      if (text.empty() || text[0] == '#') continue;
      const auto comma = text.find(',');
      common::Timestamp t = 0;
      if (comma == std::string::npos || !parse_stamp(std::string_view(text).substr(0, comma), t))
        fail("expected 'stamp_ns,...', found '" + text.substr(0, 60) + "'");
      if (seen_ && t <= stamp_)
        fail("stamp " + std::to_string(t) + " ns is not after the previous one (" +
             std::to_string(stamp_) + " ns)");
      if (!seen_) first_ = t;
      seen_ = true;
      stamp_ = t;
      rest_ = text.substr(comma + 1);
      has_head_ = true;
      return;
    }
    if (in_.bad()) throw std::runtime_error(path_.string() + ": read error");
  }
  std::optional<common::Timestamp> first() const {
    return seen_ ? std::optional<common::Timestamp>(first_) : std::nullopt;
  }

 private:
  fs::path path_;
  int rank_;
  std::ifstream in_;
  int line_ = 0;
  bool has_head_ = false, seen_ = false;
  common::Timestamp stamp_ = 0, first_ = 0;
  std::string rest_;
};

// The last stamp of a csv (for time_span), read from its tail.
std::optional<common::Timestamp> last_stamp(const fs::path& csv) {
  const std::string text = read_file(csv.string());
  std::size_t end = text.size();
  while (end > 0) {
    const std::size_t start = text.rfind('\n', end - 1) == std::string::npos
                                  ? 0 : text.rfind('\n', end - 1) + 1;
    const std::string_view line(text.data() + start, end - start);
    const auto comma = line.find(',');
    common::Timestamp t = 0;
    if (!line.empty() && line[0] != '#' && comma != std::string_view::npos &&
        parse_stamp(line.substr(0, comma), t))
      return t;
    if (start == 0) break;
    end = start - 1;
  }
  return std::nullopt;
}

class FolderSource : public SequenceSource {
 public:
  FolderSource(const std::string& dir, const common::RigParams& rig) : dir_(dir), rig_(rig) {
    if (!fs::is_directory(dir_)) throw std::runtime_error(dir + ": not a directory");
    streams_.reserve(2 + rig_.cameras.size());
    for (const auto& cam : rig_.cameras)
      if (!folder::valid_id(cam.id))
        throw std::runtime_error(dir + ": camera id '" + cam.id + "' cannot name a folder");
    streams_.emplace_back(dir_ / folder::kImuFile, 0);
    streams_.emplace_back(dir_ / folder::kLidarDir / folder::kIndexFile, 1);
    for (std::size_t i = 0; i < rig_.cameras.size(); ++i)
      streams_.emplace_back(dir_ / folder::camera_dir(rig_.cameras[i].id) / folder::kIndexFile,
                            2 + static_cast<int>(i));
    count_unused_cameras();
  }

  std::optional<Measurement> next() override {
    Stream* best = nullptr;
    for (auto& s : streams_)
      if (s.has_head() && (!best || s.stamp() < best->stamp())) best = &s;  // ties: lower rank
    if (!best) return std::nullopt;
    Measurement m = load(*best);
    best->advance();
    return m;
  }

  const common::RigParams& rig() const override { return rig_; }
  SourceStats stats() const override { return stats_; }

  std::pair<common::Timestamp, common::Timestamp> time_span() const override {
    std::optional<common::Timestamp> lo, hi;
    for (const auto& s : streams_) {
      const auto f = s.first();
      if (f && (!lo || *f < *lo)) lo = f;
      const auto l = last_stamp(s.path());
      if (l && (!hi || *l > *hi)) hi = l;
    }
    return lo && hi ? std::make_pair(*lo, *hi) : std::make_pair(common::Timestamp{0}, common::Timestamp{0});
  }

 private:
  Measurement load(const Stream& s) {
    if (s.rank() == 0) return load_imu(s);
    const std::string& name = s.rest();
    if (name.empty() || name.find('/') != std::string::npos || name.find(',') != std::string::npos)
      s.fail("file name '" + name + "' must be a plain name in the stream's folder");
    const fs::path file = s.path().parent_path() / name;
    if (s.rank() == 1) return load_scan(s, file);
    return load_image(s, file);
  }

  Measurement load_imu(const Stream& s) {
    std::vector<std::string_view> cols;
    std::string_view rest = s.rest();
    for (std::size_t pos = 0; pos <= rest.size();) {
      const auto c = rest.find(',', pos);
      cols.push_back(rest.substr(pos, c == std::string_view::npos ? std::string_view::npos : c - pos));
      if (c == std::string_view::npos) break;
      pos = c + 1;
    }
    double v[6];
    if (cols.size() != 6) s.fail("expected 7 columns (stamp_ns and 6 values), found " +
                                 std::to_string(cols.size() + 1));
    for (int k = 0; k < 6; ++k)
      if (!detail::parse_number(cols[static_cast<std::size_t>(k)], v[k]))
        s.fail("'" + std::string(cols[static_cast<std::size_t>(k)]) + "' is not a number");
    common::ImuSample imu;
    imu.stamp = s.stamp();
    imu.acc = Eigen::Vector3d(v[0], v[1], v[2]);
    imu.gyro = Eigen::Vector3d(v[3], v[4], v[5]);
    ++stats_.imu_samples;
    return imu;
  }

  Measurement load_scan(const Stream& s, const fs::path& file) {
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

  Measurement load_image(const Stream& s, const fs::path& file) {
    const std::string bytes = read_file(file.string());
    GreyImage g;
    try {
      g = decode_grey(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(file.string() + ": " + e.what());
    }
    const auto& cam = rig_.cameras[static_cast<std::size_t>(s.rank() - 2)];
    if (g.width != cam.width || g.height != cam.height)
      throw std::runtime_error(file.string() + ": image is " + std::to_string(g.width) + "x" +
                               std::to_string(g.height) + ", the rig says camera " + cam.id +
                               " is " + std::to_string(cam.width) + "x" + std::to_string(cam.height));
    common::CameraImage img;
    img.camera_id = cam.id;
    img.stamp = s.stamp();
    img.width = g.width;
    img.height = g.height;
    img.pixels = std::move(g.pixels);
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
  std::vector<Stream> streams_;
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
