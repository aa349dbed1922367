// emvlio rig import-kalibr CAMCHAIN --out RIG [--rig BASE]: the cameras of a Kalibr
// camchain-imucam.yaml written into a rig file (IMU and LiDAR from BASE, or the defaults).
#include <iostream>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"
#include "estimator/io/kalibr_import.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {

namespace {

int import_kalibr(const Args& args) {
  std::string out, base;
  ArgParser p("rig import-kalibr CAMCHAIN",
              "The cameras of a Kalibr camchain-imucam.yaml as a rig file: T_imu_cam is the\n"
              "inverse of Kalibr's T_cam_imu, time_offset_s its timeshift_cam_imu; the IMU and\n"
              "LiDAR come from --rig (default: the built-in defaults).");
  p.option("--out", out, "the rig YAML to write", "FILE")
      .option("--rig", base, "a rig whose imu, lidar and frames are kept", "FILE");
  if (args.empty() || args[0].rfind("--", 0) == 0) {
    if (!p.parse(args)) return 0;
    throw UsageError("the camchain file is required");
  }
  if (!p.parse(Args(args.begin() + 1, args.end()))) return 0;
  if (out.empty()) throw UsageError("--out is required");
  common::RigParams rig = base.empty() ? common::RigParams{} : io::load_params_file<common::RigParams>(base);
  std::vector<common::CameraParams> cameras = io::read_kalibr_camchain(args[0]);
  for (auto& c : cameras) {  // Kalibr knows no roles: keep the base rig's for the same id
    const int same = rig.camera_index(c.id);
    if (same >= 0) c.role = rig.cameras[static_cast<std::size_t>(same)].role;
  }
  rig.cameras = std::move(cameras);
  const std::string yaml = io::params_to_yaml(rig);
  io::load_params_text<common::RigParams>(yaml, out);  // what we write must load back
  io::write_file_atomically(out, yaml);
  std::cout << "rig import-kalibr: " << rig.cameras.size() << " camera(s) from " << args[0]
            << " -> " << out << "\n";
  return 0;
}

}  // namespace

int run_rig(const Args& args) {
  if (!args.empty() && args[0] == "import-kalibr") return import_kalibr(Args(args.begin() + 1, args.end()));
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::cout << "usage: emvlio rig import-kalibr CAMCHAIN --out RIG [--rig BASE]\n";
    return 0;
  }
  throw UsageError("rig: expected 'import-kalibr'");
}

}  // namespace emvlio::tools
