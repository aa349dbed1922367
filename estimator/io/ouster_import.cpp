#include "estimator/io/ouster_import.hpp"

#include <algorithm>
#include <cmath>
#include <regex>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "estimator/io/atomic_file.hpp"

namespace emvlio::io {

namespace {

struct Source {
  const std::string& name;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(name + ": " + key + ": " + what);
  }
};

// JSON is YAML: yaml-cpp reads the file. A key in firmware 2.x's section, else at the top.
YAML::Node find(const YAML::Node& root, const std::string& section, const std::string& key, std::string& where) {
  if (root[section] && root[section].IsMap() && root[section][key]) {
    where = section + "." + key;
    return root[section][key];
  }
  where = key;
  return root[key];
}

std::vector<double> altitudes_deg(const YAML::Node& root, const Source& src) {
  std::string where;
  const YAML::Node n = find(root, "beam_intrinsics", "beam_altitude_angles", where);
  if (!n) src.fail("beam_intrinsics.beam_altitude_angles", "missing (neither it nor beam_altitude_angles is there)");
  if (!n.IsSequence() || n.size() < 1 || n.size() > 1024) src.fail(where, "expected a list of 1 to 1024 angles [deg]");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double a = 0.0;
    try {
      a = n[i].as<double>();
    } catch (const YAML::Exception&) {
      src.fail(where + "[" + std::to_string(i) + "]", "not a number");
    }
    if (!(std::abs(a) <= 90.0)) src.fail(where + "[" + std::to_string(i) + "]", std::to_string(a) + " is outside +-90 deg");
    out.push_back(a);
  }
  return out;
}

int integer(const YAML::Node& n, const std::string& where, int lo, int hi, const Source& src) {
  int v = 0;
  try {
    v = n.as<int>();
  } catch (const YAML::Exception&) {
    src.fail(where, "not an integer");
  }
  if (v < lo || v > hi) src.fail(where, std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

// lidar_mode "1024x10": columns and rotation rate.
void apply_mode(const YAML::Node& root, const Source& src, common::LidarParams& lidar) {
  std::string where;
  const YAML::Node n = find(root, "config_params", "lidar_mode", where);
  if (!n) return;
  static const std::regex mode(R"(^(\d{2,4})x(\d{1,2})$)");
  std::smatch m;
  const std::string text = n.IsScalar() ? n.Scalar() : std::string();
  if (!std::regex_match(text, m, mode)) src.fail(where, "'" + text + "' is not <columns>x<rate> (e.g. 1024x10)");
  lidar.columns = std::stoi(m[1]);
  lidar.rate_hz = std::stoi(m[2]);
  if (lidar.columns < 16 || lidar.columns > 8192 || lidar.rate_hz < 1) src.fail(where, "'" + text + "' is out of range");
}

}  // namespace

OusterMetadata parse_ouster_metadata(const std::string& text, const std::string& source_name,
                                     const common::LidarParams& base) {
  const Source src{source_name};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source_name + ": " + e.what());
  }
  if (!root.IsMap()) throw std::runtime_error(source_name + ": expected a JSON object");
  OusterMetadata out;
  out.lidar = base;
  std::vector<double> alt = altitudes_deg(root, src);
  std::string where;
  if (const YAML::Node ppc = find(root, "lidar_data_format", "pixels_per_column", where); ppc) {
    const int n = integer(ppc, where, 1, 1024, src);
    if (n != static_cast<int>(alt.size()))
      src.fail(where, std::to_string(n) + " but the altitude table lists " + std::to_string(alt.size()) + " beams");
  }
  apply_mode(root, src, out.lidar);
  if (const YAML::Node cols = find(root, "lidar_data_format", "columns_per_frame", where); cols)
    out.lidar.columns = integer(cols, where, 16, 8192, src);
  std::sort(alt.begin(), alt.end());  // Ouster lists the top beam first; the rig the lowest
  out.lidar.rings = static_cast<int>(alt.size());
  out.lidar.vertical_angles_rad.clear();
  for (double a : alt) out.lidar.vertical_angles_rad.push_back(a * M_PI / 180.0);
  out.lidar.vertical_fov_min_rad = out.lidar.vertical_angles_rad.front();
  out.lidar.vertical_fov_max_rad = std::max(out.lidar.vertical_angles_rad.back(), out.lidar.vertical_fov_min_rad + 1e-6);
  if (const YAML::Node p = find(root, "sensor_info", "prod_line", where); p && p.IsScalar()) out.prod_line = p.Scalar();
  return out;
}

OusterMetadata read_ouster_metadata(const std::string& path, const common::LidarParams& base) {
  require_regular_file(path);
  return parse_ouster_metadata(read_file(path), path, base);
}

}  // namespace emvlio::io
