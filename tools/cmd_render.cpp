// emvlio render: a snapshot PNG of a map (.pcd/.ply) and trajectory (TUM), a mesh export of
// them, or the golden images of tests/data/golden regenerated. render/ does no I/O: files are
// read and written here (estimator/io readers, atomic writes).
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"
#include "estimator/io/point_cloud_io.hpp"
#include "estimator/io/trajectory_io.hpp"
#include "render/demo_scene.hpp"
#include "render/mesh_export.hpp"
#include "render/png.hpp"
#include "render/snapshot_renderer.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {

namespace {

struct RenderCli {
  std::string map, trajectory, ground_truth, view = "top", out, export_format, config;
  std::string background = "18,18,22", colormap, golden_dir;
  std::vector<std::string> sets;
  int width = 1280, height = 720, max_points = 0;
  double fit_fraction = render::View{}.fit_fraction, fit_margin = render::View{}.fit_margin;
  double point_size = 2.0, azimuth_deg = -135.0, elevation_deg = 35.0, distance = 0.0;
  bool demo = false, update_golden = false, no_grid = false;
};

render::Rgba parse_rgb(const std::string& text) {
  std::istringstream in(text);
  int c[3] = {0, 0, 0};
  char comma1 = 0, comma2 = 0;
  if (!(in >> c[0] >> comma1 >> c[1] >> comma2 >> c[2]) || comma1 != ',' || comma2 != ',')
    throw UsageError("--background must be R,G,B (0-255), not '" + text + "'");
  for (int v : c)
    if (v < 0 || v > 255) throw UsageError("--background values must be in 0..255");
  return render::Rgba{static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
                      static_cast<std::uint8_t>(c[2]), 255};
}

render::Polyline read_path(const std::string& path, std::optional<Eigen::Isometry3d>* last) {
  const io::Trajectory poses = io::read_tum(path);
  render::Polyline line;
  for (const auto& pose : poses) line.points.push_back(pose.T_world_imu.translation());
  if (last != nullptr && !poses.empty()) *last = poses.back().T_world_imu;
  return line;
}

render::Scene load_scene(const RenderCli& c) {
  if (c.demo) return render::make_demo_scene(200000);
  if (c.map.empty() && c.trajectory.empty())
    throw UsageError("give --map FILE (.pcd|.ply) and/or --trajectory FILE.tum, or --demo");
  render::Scene scene;
  if (!c.map.empty()) {
    const io::PointCloudData cloud = io::read_point_cloud(c.map);
    scene.points.reserve(cloud.points.size());
    for (const auto& p : cloud.points) scene.points.emplace_back(p.x, p.y, p.z);
  }
  if (!c.trajectory.empty()) scene.trajectory = read_path(c.trajectory, &scene.current_pose);
  if (!c.ground_truth.empty()) scene.ground_truth = read_path(c.ground_truth, nullptr);
  return scene;
}

render::RenderParams load_params(const RenderCli& c) {
  std::vector<io::ConfigOverride> overrides;
  for (const auto& s : c.sets) overrides.push_back(io::parse_override(s));
  render::RenderParams params =
      c.config.empty() ? io::load_params_text<render::RenderParams>("{}", "--set", overrides)
                       : io::load_params_file<render::RenderParams>(c.config, overrides);
  if (!c.colormap.empty())
    params.colormap = parse_choice(render::kColormapNames, c.colormap, "--colormap");
  if (c.max_points > 0) params.max_display_points = c.max_points;
  return params;
}

render::View make_view(const RenderCli& c) {
  render::View v;
  v.mode = parse_choice(render::kViewModeNames, c.view, "--view");
  v.width = c.width;
  v.height = c.height;
  v.point_size_px = c.point_size;
  v.azimuth_rad = c.azimuth_deg * M_PI / 180.0;
  v.elevation_rad = c.elevation_deg * M_PI / 180.0;
  v.distance_m = c.distance;
  v.fit_fraction = c.fit_fraction;
  v.fit_margin = c.fit_margin;
  v.background = parse_rgb(c.background);
  v.show_grid = !c.no_grid;
  return v;
}

std::string_view as_text(const std::vector<std::uint8_t>& bytes) {
  return std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

int update_golden(const RenderCli& c) {
  const std::string dir = c.golden_dir.empty() ? default_config_dir() + "/../tests/data/golden"
                                               : c.golden_dir;
  render::OffscreenContext ctx;
  render::SnapshotRenderer renderer(ctx);
  const render::Scene scene = render::make_demo_scene();
  for (const auto& g : render::golden_cases()) {
    const std::string path = dir + "/" + g.name + ".png";
    io::write_file_atomically(path, as_text(render::encode_png(renderer.render(scene, g.view).image)));
    std::cout << "wrote " << path << "\n";
  }
  return 0;
}

int export_mesh(const RenderCli& c, const render::Scene& scene, const render::RenderParams& params) {
  render::ExportFormat format;
  try {
    format = render::parse_export_format(c.export_format);
  } catch (const render::RenderError& e) {
    throw UsageError(std::string("--export: ") + e.what());
  }
  const render::ExportedFile file = render::export_scene(scene, format, params);
  io::write_file_atomically(c.out, as_text(file.bytes));
  if (!file.mtl_bytes.empty()) {
    const std::string mtl = c.out.substr(0, c.out.rfind('.')) + ".mtl";
    io::write_file_atomically(mtl, as_text(file.mtl_bytes));
  }
  std::cout << "wrote " << c.out << " (" << file.bytes.size() << " bytes)\n";
  return 0;
}

}  // namespace

int run_render(const Args& args) {
  RenderCli c;
  ArgParser p("render",
              "A snapshot PNG of a map and trajectory (OSMesa, llvmpipe: the same bytes on any\n"
              "machine), a mesh export of them, or the golden test images regenerated.\n"
              "  emvlio render --map FILE.pcd [--trajectory FILE.tum] --view top --out snap.png\n"
              "  emvlio render --map FILE.ply --export glb --out map.glb\n"
              "  emvlio render --update-golden");
  p.option("--map", c.map, "map points (.pcd ascii/binary/binary_compressed or .ply)", "FILE")
      .option("--trajectory", c.trajectory, "estimated trajectory, TUM (green; last pose marked)", "FILE")
      .option("--ground-truth", c.ground_truth, "reference trajectory, TUM (grey)", "FILE")
      .flag("--demo", c.demo, "draw the built-in synthetic scene instead of files")
      .option("--view", c.view, "top | orbit | follow", "MODE")
      .option("--width", c.width, "image width in pixels (1..4096)")
      .option("--height", c.height, "image height in pixels (1..4096)")
      .option("--point-size", c.point_size, "point size in pixels (1..64)")
      .option("--azimuth-deg", c.azimuth_deg, "orbit: eye azimuth from +x towards +y")
      .option("--elevation-deg", c.elevation_deg, "orbit: eye elevation above the horizon")
      .option("--distance", c.distance, "orbit: eye distance in m (0: fit the scene)")
      .option("--fit-fraction", c.fit_fraction,
              "auto-fit to this centred fraction of the points per axis (0.5..1; 1: all; default 0.96)")
      .option("--fit-margin", c.fit_margin,
              "widen that fit by this fraction of its size per side, within the points (default 0.5)")
      .option("--background", c.background, "background colour", "R,G,B")
      .flag("--no-grid", c.no_grid, "no ground grid and scale bar")
      .option("--colormap", c.colormap, "turbo | viridis (colour by height)", "NAME")
      .option("--max-points", c.max_points, "display budget: decimate larger maps (stride)")
      .option("--config", c.config, "YAML with render settings (RenderParams keys)", "FILE")
      .repeated("--set", c.sets, "override a render setting, e.g. --set trajectory_width_px=4", "K=V")
      .option("--export", c.export_format, "write a mesh instead: glb | plyb | ply | obj | pcd", "FMT")
      .option("--out", c.out, "output file (PNG for snapshots)", "FILE")
      .flag("--update-golden", c.update_golden, "rewrite tests/data/golden/*.png")
      .option("--golden-dir", c.golden_dir, "with --update-golden: where to write", "DIR");
  if (!p.parse(args)) return 0;
  if (c.update_golden) return update_golden(c);
  if (c.out.empty()) throw UsageError("--out FILE is required");
  const render::RenderParams params = load_params(c);
  const render::Scene scene = load_scene(c);
  if (!c.export_format.empty()) return export_mesh(c, scene, params);
  const render::View view = make_view(c);
  try {
    render::validate(view);
  } catch (const render::RenderError& e) {
    throw UsageError(e.what());
  }
  const render::Image image = render::render_snapshot(scene, view, params);
  io::write_file_atomically(c.out, as_text(render::encode_png(image)));
  std::cout << "wrote " << c.out << " (" << view.width << "x" << view.height << ", "
            << scene.points.size() << " points)\n";
  return 0;
}

}  // namespace emvlio::tools
