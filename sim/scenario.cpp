#include "sim/scenario.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace emvlio::sim {

namespace fs = std::filesystem;

std::string default_scenarios_dir() { return EMVLIO_SCENARIOS_DIR; }

static bool looks_like_path(const std::string& s) {
  return s.find('/') != std::string::npos ||
         (s.size() > 5 && s.compare(s.size() - 5, 5, ".yaml") == 0);
}

std::vector<std::string> scenario_names(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string resolve_scenario(const std::string& name_or_path, const std::string& dir) {
  if (looks_like_path(name_or_path)) return name_or_path;
  const fs::path p = fs::path(dir) / (name_or_path + ".yaml");
  if (fs::exists(p)) return p.string();
  std::string known;
  for (const auto& n : scenario_names(dir)) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown scenario '" + name_or_path + "' (known: " + known + ")");
}

std::vector<double> default_waypoints(const WorldParams& w) {
  switch (w.kind) {
    case WorldKind::kCorridor: {
      const double x = w.length_m / 2 - 6.0;
      return {-x, 0.0, x, 0.0};
    }
    case WorldKind::kQuad: {
      const double x = w.length_m / 2 - 6.0, y = w.width_m / 2 - 6.0;
      return {-x, -y, x, -y, x, y, -x, y};
    }
    case WorldKind::kOpenField: {
      const double x = w.length_m / 4, y = w.width_m / 4;
      return {-x, -y, x, -y, x, y, -x, y};
    }
    case WorldKind::kCampus: {  // the streets round the first block
      const double px = w.length_m + w.street_width_m, py = w.width_m + w.street_width_m;
      const double x0 = -0.5 * w.blocks_x * px, y0 = -0.5 * w.blocks_y * py;
      return {x0, y0, x0 + px, y0, x0 + px, y0 + py, x0, y0 + py};
    }
  }
  return {};
}

ScenarioParams load_scenario(const std::string& name_or_path,
                             const std::vector<io::ConfigOverride>& overrides,
                             const std::string& dir) {
  const std::string path = resolve_scenario(name_or_path, dir);
  ScenarioParams s = io::load_params_file<ScenarioParams>(path, overrides);
  if (s.name == ScenarioParams{}.name) s.name = fs::path(path).stem().string();
  if (s.trajectory.waypoints_xy.empty()) s.trajectory.waypoints_xy = default_waypoints(s.world);
  return s;
}

}  // namespace emvlio::sim
