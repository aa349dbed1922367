// Body of the ASL dataset fuzz target (fuzz_inputs.hpp): a small valid EuRoC-layout dataset
// (imu0, one 8x6 camera cam0, ground truth) with one of its text files replaced by the bytes.
// The server reads these files at submit (the rig from the sensor.yaml files) and in the job,
// so every byte of them is hostile.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <string_view>

#include <unistd.h>

#include "estimator/io/asl_reader.hpp"
#include "estimator/io/image_codec.hpp"
#include "tests/fuzz/fuzz_inputs.hpp"

namespace emvlio::fuzz {

namespace fs = std::filesystem;

namespace {

constexpr const char* kIdentity = "T_BS:\n  cols: 4\n  rows: 4\n  data: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]\n";

void put(const fs::path& path, std::string_view bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_base_dataset(const fs::path& mav) {
  put(mav / "imu0/sensor.yaml", std::string("%YAML:1.0\nsensor_type: imu\n") + kIdentity +
                                    "rate_hz: 200\ngyroscope_noise_density: 1.7e-4\ngyroscope_random_walk: 1.9e-5\n"
                                    "accelerometer_noise_density: 2.0e-3\naccelerometer_random_walk: 3.0e-3\n");
  put(mav / "imu0/data.csv", "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n1000000000,0,0,0,0,0,9.81\n"
                             "1005000000,0,0,0,0,0,9.81\n1010000000,0,0,0,0,0,9.81\n");
  put(mav / "cam0/sensor.yaml", std::string("%YAML:1.0\nsensor_type: camera\n") + kIdentity +
                                    "rate_hz: 20\nresolution: [8, 6]\ncamera_model: pinhole\n"
                                    "intrinsics: [4.0, 4.0, 4.0, 3.0]\ndistortion_model: radial-tangential\n"
                                    "distortion_coefficients: [0.0, 0.0, 0.0, 0.0]\n");
  put(mav / "cam0/data.csv", "#timestamp [ns],filename\n1000000000,1000000000.png\n1005000000,1005000000.png\n");
  io::GreyImage g{8, 6, std::vector<std::uint8_t>(48, 90)};
  const auto png = io::encode_png(g);
  for (const char* name : {"1000000000.png", "1005000000.png"})
    put(mav / "cam0/data" / name, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  put(mav / "state_groundtruth_estimate0/data.csv", "#timestamp, p_RS_R_x [m], ...\n1000000000,0,0,0,1,0,0,0\n");
}

}  // namespace

Result asl_input(const std::uint8_t* data, std::size_t size, const std::string& scratch_dir) {
  if (size < 1) return {Outcome::kRejected, "empty input"};
  const fs::path mav = fs::path(scratch_dir) / ("emvlio_fuzz_asl_" + std::to_string(::getpid())) / "mav0";
  static const char* const kFiles[] = {"imu0/sensor.yaml", "imu0/data.csv", "cam0/sensor.yaml", "cam0/data.csv",
                                       "state_groundtruth_estimate0/data.csv"};
  if (!fs::exists(mav / "imu0/data.csv")) write_base_dataset(mav);
  const fs::path target = mav / kFiles[data[0] % 5];
  static std::map<std::string, std::string> good;  // the valid file, kept in memory
  if (!good.count(target.string())) good[target.string()] = slurp(target);
  put(target, std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
  Result result{Outcome::kParsed, ""};
  try {
    const common::RigParams rig = io::read_asl_rig(mav.string());
    auto source = io::open_asl(mav.string(), rig);
    common::Timestamp last = 0;
    bool first = true;
    while (auto m = source->next()) {
      const common::Timestamp t = io::stamp_of(*m);
      if (!first && t < last) throw RoundTripFailure("an ASL dataset's measurements came out of time order");
      last = t;
      first = false;
    }
    (void)io::read_asl_groundtruth(io::asl_groundtruth_path(mav.string()));
  } catch (const std::runtime_error& e) {
    result = {Outcome::kRejected, e.what()};
  }
  put(target, good[target.string()]);  // the next input starts clean
  return result;
}

}  // namespace emvlio::fuzz
