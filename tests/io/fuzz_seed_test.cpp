// The text fuzz targets' bodies on their seeds and on hostile inputs, without libFuzzer: the
// shipped rigs load and round-trip, the seed index files read, and broken ones are rejected
// with a message naming the file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/fuzz/fuzz_inputs.hpp"

namespace emvlio::fuzz {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Result config_text(const std::string& text) {
  return config_input(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

Result folder_bytes(const std::string& bytes) {
  return folder_input(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), ::testing::TempDir());
}

TEST(FuzzSeeds, ShippedRigsLoadAndRoundTrip) {
  int rigs = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(EMVLIO_SOURCE_DIR) + "/config/rigs")) {
    const Result r = config_text(slurp(e.path().string()));
    EXPECT_EQ(r.outcome, Outcome::kParsed) << e.path() << ": " << r.error;
    ++rigs;
  }
  EXPECT_GE(rigs, 3);
}

TEST(FuzzSeeds, HostileRigsAreRejectedWithFileAndKey) {
  const Result unknown = config_text("name: x\nnot_a_key: 1\n");
  EXPECT_EQ(unknown.outcome, Outcome::kRejected);
  EXPECT_NE(unknown.error.find("fuzz.yaml"), std::string::npos) << unknown.error;
  EXPECT_NE(unknown.error.find("not_a_key"), std::string::npos) << unknown.error;
  EXPECT_EQ(config_text("cameras: [{id: a, width: -5}]\n").outcome, Outcome::kRejected);
  EXPECT_EQ(config_text("{{{{").outcome, Outcome::kRejected);
  EXPECT_EQ(config_text(std::string("imu:\n  rate_hz: \x01\xff\n", 19)).outcome, Outcome::kRejected);
}

// fuzz_config's first finding (2026-12-21, 5 min into the hour): camera ids differing only in
// invalid UTF-8 bytes loaded as distinct, were written back equal, and the written rig no
// longer loaded. Strings must be printable UTF-8 and ids plain names; a rig that loads
// round-trips.
TEST(FuzzSeeds, CameraIdsThatWouldNotRoundTripAreRejected) {
  const std::string invalid_utf8 = "cameras:\n  - id: cam0 \x83\x83\n  - id: cam0 \x83\x83\x83\n";
  const Result r = config_text(invalid_utf8);
  EXPECT_EQ(r.outcome, Outcome::kRejected);
  EXPECT_NE(r.error.find("cameras[0].id"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("UTF-8"), std::string::npos) << r.error;
  for (const char* bad : {"cameras: [{id: \"a\\tb\"}]\n", "cameras: [{id: ../../etc}]\n",
                          "cameras: [{id: \"..\"}]\n", "cameras: [{id: \"a b\"}]\n",
                          "cameras: [{id: a, role: \"x/y\"}]\n", "name: \"\\x1b[2J\"\n",
                          "cameras: [{id: \"\"}]\n"})
    EXPECT_EQ(config_text(bad).outcome, Outcome::kRejected) << bad;
  EXPECT_EQ(config_text("name: \"Campus — north\"\ncameras: [{id: cam-0.left_1, role: front}]\n").outcome,
            Outcome::kParsed);
}

TEST(FuzzSeeds, FolderIndexSeedsReadAndBrokenOnesAreRejected) {
  for (const char* seed : {"imu", "lidar_index", "camera_index"}) {
    const Result r = folder_bytes(slurp(std::string(EMVLIO_SOURCE_DIR) + "/tests/fuzz/corpus/folder/" + seed));
    EXPECT_EQ(r.outcome, Outcome::kParsed) << seed << ": " << r.error;
  }
  const Result backwards = folder_bytes(std::string("\x01# stamp_ns,file\n1100000000,1100000000.pcd\n1000000000,1000000000.pcd\n"));
  EXPECT_EQ(backwards.outcome, Outcome::kRejected);
  EXPECT_NE(backwards.error.find("index.csv"), std::string::npos) << backwards.error;
  const Result escape = folder_bytes(std::string("\x02# stamp_ns,file\n1000000000,../../etc/passwd\n"));
  EXPECT_EQ(escape.outcome, Outcome::kRejected);
  const Result garbage = folder_bytes(std::string("\x00# stamp_ns\nabc,def\n", 20));
  EXPECT_EQ(garbage.outcome, Outcome::kRejected);
  EXPECT_NE(garbage.error.find("imu.csv"), std::string::npos) << garbage.error;
  // After each input the folder is restored: the seed reads again.
  EXPECT_EQ(folder_bytes(slurp(std::string(EMVLIO_SOURCE_DIR) + "/tests/fuzz/corpus/folder/imu")).outcome,
            Outcome::kParsed);
}

Result asl_bytes(const std::string& bytes) {
  return asl_input(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), ::testing::TempDir());
}

TEST(FuzzSeeds, AslSeedsReadAndBrokenOnesAreRejected) {
  for (const char* seed : {"imu_sensor", "imu_data", "cam_sensor", "cam_data", "groundtruth"}) {
    const Result r = asl_bytes(slurp(std::string(EMVLIO_SOURCE_DIR) + "/tests/fuzz/corpus/asl/" + seed));
    EXPECT_EQ(r.outcome, Outcome::kParsed) << seed << ": " << r.error;
  }
  const Result deep = asl_bytes("\x02T_BS: " + std::string(100000, '['));
  EXPECT_EQ(deep.outcome, Outcome::kRejected);
  EXPECT_NE(deep.error.find("cam0/sensor.yaml"), std::string::npos) << deep.error;
  const Result escape = asl_bytes("\x03#\n1000000000,../../../etc/passwd\n");
  EXPECT_EQ(escape.outcome, Outcome::kRejected);
  const Result few = asl_bytes("\x04#\n1000000000,0,0,0,1,0,0\n");
  EXPECT_EQ(few.outcome, Outcome::kRejected);
  EXPECT_NE(few.error.find("at least 8 columns"), std::string::npos) << few.error;
  // After each input the dataset is restored: a seed reads again.
  EXPECT_EQ(asl_bytes(slurp(std::string(EMVLIO_SOURCE_DIR) + "/tests/fuzz/corpus/asl/imu_data")).outcome,
            Outcome::kParsed);
}

}  // namespace
}  // namespace emvlio::fuzz
