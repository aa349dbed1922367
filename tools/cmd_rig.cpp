// emvlio rig import-kalibr CAMCHAIN --out RIG [--rig BASE]: the cameras of a Kalibr
// camchain-imucam.yaml written into a rig file (IMU and LiDAR from BASE, or the defaults).
// emvlio rig import-asl MAV0 --out RIG: the rig an ASL dataset's sensor.yaml files describe.
// emvlio rig import-ouster METADATA --out RIG [--rig BASE]: an Ouster's beam table as BASE's LiDAR.
#include <iostream>

#include "estimator/io/asl_reader.hpp"
#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"
#include "estimator/io/kalibr_import.hpp"
#include "estimator/io/ouster_import.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {

namespace {

void write_rig(const common::RigParams& rig, const std::string& out) {
  const std::string yaml = io::params_to_yaml(rig);
  io::load_params_text<common::RigParams>(yaml, out);  // what we write must load back
  io::write_file_atomically(out, yaml);
}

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
  write_rig(rig, out);
  std::cout << "rig import-kalibr: " << rig.cameras.size() << " camera(s) from " << args[0]
            << " -> " << out << "\n";
  return 0;
}

int import_asl(const Args& args) {
  std::string out;
  ArgParser p("rig import-asl MAV0",
              "The rig of an ASL dataset (EuRoC, TUM-VI): the IMU's noise from imu0/sensor.yaml,\n"
              "every camera cam<N> with T_imu_cam = T_BS(imu)^-1 * T_BS(cam), the ground truth's\n"
              "frame, and no LiDAR (lidar.present false). MAV0 may be the folder holding mav0/.");
  p.option("--out", out, "the rig YAML to write", "FILE");
  if (args.empty() || args[0].rfind("--", 0) == 0) {
    if (!p.parse(args)) return 0;
    throw UsageError("the dataset folder is required");
  }
  if (!p.parse(Args(args.begin() + 1, args.end()))) return 0;
  if (out.empty()) throw UsageError("--out is required");
  const common::RigParams rig = io::read_asl_rig(args[0]);
  write_rig(rig, out);
  std::cout << "rig import-asl: " << rig.cameras.size() << " camera(s) from " << args[0] << " -> " << out << "\n";
  return 0;
}

int import_ouster(const Args& args) {
  std::string out, base;
  ArgParser p("rig import-ouster METADATA",
              "An Ouster sensor's metadata JSON (legacy or firmware 2.x layout) as the rig's LiDAR:\n"
              "rings and their elevations from beam_altitude_angles (lowest first), the columns and\n"
              "rotation rate from lidar_mode / columns_per_frame. The rest (IMU, extrinsics, ranges,\n"
              "field names, cameras) comes from --rig (default: the built-in defaults).");
  p.option("--out", out, "the rig YAML to write", "FILE")
      .option("--rig", base, "a rig whose other keys are kept", "FILE");
  if (args.empty() || args[0].rfind("--", 0) == 0) {
    if (!p.parse(args)) return 0;
    throw UsageError("the metadata file is required");
  }
  if (!p.parse(Args(args.begin() + 1, args.end()))) return 0;
  if (out.empty()) throw UsageError("--out is required");
  common::RigParams rig = base.empty() ? common::RigParams{} : io::load_params_file<common::RigParams>(rig_path(base));
  const io::OusterMetadata meta = io::read_ouster_metadata(args[0], rig.lidar);
  rig.lidar = meta.lidar;
  write_rig(rig, out);
  std::cout << "rig import-ouster: " << (meta.prod_line.empty() ? "an Ouster" : meta.prod_line) << ", "
            << rig.lidar.rings << " beams, " << rig.lidar.columns << " columns at " << rig.lidar.rate_hz
            << " Hz from " << args[0] << " -> " << out << "\n";
  return 0;
}

}  // namespace

int run_rig(const Args& args) {
  if (!args.empty() && args[0] == "import-kalibr") return import_kalibr(Args(args.begin() + 1, args.end()));
  if (!args.empty() && args[0] == "import-asl") return import_asl(Args(args.begin() + 1, args.end()));
  if (!args.empty() && args[0] == "import-ouster") return import_ouster(Args(args.begin() + 1, args.end()));
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::cout << "usage: emvlio rig import-kalibr CAMCHAIN --out RIG [--rig BASE]\n"
                 "       emvlio rig import-asl MAV0 --out RIG\n"
                 "       emvlio rig import-ouster METADATA --out RIG [--rig BASE]\n";
    return 0;
  }
  throw UsageError("rig: expected 'import-kalibr', 'import-asl' or 'import-ouster'");
}

}  // namespace emvlio::tools
