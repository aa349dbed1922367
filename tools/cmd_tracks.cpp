// emvlio tracks: one camera's image of the N-th frame set with the visual frontend's tracked
// features drawn on it (colour by track length, a tail along the motion, a filled centre where
// a LiDAR depth was associated): what the frontend sees, on any input `emvlio run` reads.
#include <algorithm>
#include <deque>
#include <filesystem>
#include <iostream>

#include "estimator/io/atomic_file.hpp"
#include "estimator/odometry/odometry.hpp"
#include "render/feature_overlay.hpp"
#include "render/png.hpp"
#include "runner/run_config.hpp"
#include "runner/run_input.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {
namespace {

struct TracksArgs {
  std::string config = default_config_dir() + "/estimator.yaml";
  std::string rig, input, scenario, out, camera;
  int frame = 30;
  std::vector<std::string> sets, scenario_sets;
};

std::vector<render::DrawnFeature> drawn(const vision::CameraObservations& cam, double frame_interval_s) {
  std::vector<render::DrawnFeature> out;
  for (const auto& f : cam.features)
    out.push_back({f.pixel.x(), f.pixel.y(), f.velocity_px_s.x() * frame_interval_s,
                   f.velocity_px_s.y() * frame_interval_s, f.track_length, f.depth_m > 0.0});
  return out;
}

// Feeds the input until the frontend completed `frame` frame sets; that set's observations of
// the camera, drawn on its image.
render::Image tracks_image(io::SequenceSource& source, const runner::RunConfig& cfg, const TracksArgs& a) {
  const auto& cameras = source.rig().cameras;
  const auto it = std::find_if(cameras.begin(), cameras.end(), [&](const auto& c) { return c.id == a.camera; });
  if (it == cameras.end()) throw UsageError("--camera: the rig has no camera '" + a.camera + "'");
  odometry::Odometry odo(cfg.estimator, source.rig(), cameras);
  std::deque<common::CameraImage> recent;  // of the camera: a frame set completes a few images later
  common::Timestamp last_set = -1;
  int sets = 0;
  while (auto m = source.next()) {
    if (const auto* img = std::get_if<common::CameraImage>(&*m); img && img->camera_id == a.camera) {
      recent.push_back(*img);
      if (recent.size() > 8) recent.pop_front();
    }
    std::visit([&odo](const auto& x) { odo.process(x); }, *m);
    const vision::FrameSetResult* set = odo.last_frame_set();
    if (!set || set->stamp == last_set) continue;
    last_set = set->stamp;
    if (++sets < a.frame) continue;
    for (const auto& cam : set->cameras)
      for (const auto& img : recent)
        if (cam.camera_id == a.camera && cam.has_image && img.stamp == cam.stamp)
          return render::draw_features(img.pixels, img.width, img.height, drawn(cam, 1.0 / it->rate_hz));
    throw std::runtime_error("frame set " + std::to_string(sets) + " has no image of camera " + a.camera);
  }
  throw std::runtime_error("the input ends after " + std::to_string(sets) + " frame sets (--frame " +
                           std::to_string(a.frame) + ")");
}

}  // namespace

int run_tracks(const Args& args) {
  TracksArgs a;
  ArgParser p("tracks", "Draws one camera's tracked features on its image of the N-th frame set: rings\n"
                        "coloured by track length (turbo, blue = new, red = 30 frames or more), a tail\n"
                        "along the motion, a filled centre where a LiDAR depth was associated.");
  p.option("--config", a.config, "estimator tuning YAML", "FILE")
      .option("--rig", a.rig, "sensor rig YAML or a shipped rig's name (default: as emvlio run)", "FILE")
      .option("--input", a.input, "ROS1 bag, sequence folder or ASL dataset", "PATH")
      .option("--scenario", a.scenario, "simulator scenario instead of --input", "NAME")
      .repeated("--scenario-set", a.scenario_sets, "override a scenario key", "KEY=VALUE")
      .option("--camera", a.camera, "camera id (default: the rig's first)", "ID")
      .option("--frame", a.frame, "frame set to draw (1 = the first; default 30)")
      .repeated("--set", a.sets, "override a config key (rig keys as rig.a.b=v)", "KEY=VALUE")
      .option("--out", a.out, "PNG to write", "FILE");
  if (!p.parse(args)) return 0;
  if (a.out.empty()) throw UsageError("--out is required");
  if (a.input.empty() == a.scenario.empty()) throw UsageError("give exactly one of --input or --scenario");
  if (a.frame < 1) throw UsageError("--frame must be at least 1");
  const runner::InputSpec spec = input_spec_of(a.input, a.scenario, a.scenario_sets);
  const runner::RunConfig cfg = runner::load_input_run_config(
      spec, a.config, a.rig.empty() ? std::string() : rig_path(a.rig), default_config_dir(), a.sets);
  if (cfg.rig.cameras.empty()) throw UsageError("the rig has no cameras");
  if (a.camera.empty()) a.camera = cfg.rig.cameras.front().id;
  runner::OpenedInput in = runner::open_input(spec, cfg);
  const render::Image img = tracks_image(*in.source, cfg, a);
  const auto png = render::encode_png(img);
  io::write_file_atomically(a.out, std::string(png.begin(), png.end()));
  std::cout << "tracks: camera " << a.camera << ", frame set " << a.frame << " -> " << a.out << "\n";
  return 0;
}

}  // namespace emvlio::tools
