#include "estimator/common/rig.hpp"

#include <algorithm>
#include <set>

namespace emvlio::common {

bool is_plain_name(const std::string& s) {
  if (s.empty() || s.size() > 64 || s == "." || s == "..") return false;
  for (const char c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

std::vector<double> LidarParams::ring_elevations_rad() const {
  if (!vertical_angles_rad.empty()) return vertical_angles_rad;
  std::vector<double> out(static_cast<std::size_t>(rings));
  const double step = rings > 1 ? (vertical_fov_max_rad - vertical_fov_min_rad) / (rings - 1) : 0.0;
  for (int r = 0; r < rings; ++r) out[static_cast<std::size_t>(r)] = vertical_fov_min_rad + r * step;
  return out;
}

int LidarParams::nearest_ring(const std::vector<double>& elevations_rad, double elevation_rad) {
  const auto it = std::lower_bound(elevations_rad.begin(), elevations_rad.end(), elevation_rad);
  if (it == elevations_rad.begin()) return 0;
  if (it == elevations_rad.end()) return static_cast<int>(elevations_rad.size()) - 1;
  const auto lo = it - 1;
  return static_cast<int>((elevation_rad - *lo < *it - elevation_rad ? lo : it) - elevations_rad.begin());
}

bool RigParams::cameras_have_unique_ids() const {
  std::set<std::string> ids;
  for (const auto& c : cameras)
    if (!ids.insert(c.id).second) return false;
  return true;
}

bool RigParams::camera_roles_are_unambiguous() const {
  std::set<std::string> roles;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const std::string& role = cameras[i].role;
    if (role.empty()) continue;
    if (!roles.insert(role).second) return false;
    const int owner = camera_index(role);
    if (owner >= 0 && owner != static_cast<int>(i)) return false;
  }
  return true;
}

int RigParams::camera_index_by_id_or_role(const std::string& id_or_role) const {
  const int by_id = camera_index(id_or_role);
  if (by_id >= 0 || id_or_role.empty()) return by_id;
  for (std::size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].role == id_or_role) return static_cast<int>(i);
  return -1;
}

int RigParams::camera_index(const std::string& id) const {
  for (std::size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].id == id) return static_cast<int>(i);
  return -1;
}

}  // namespace emvlio::common
