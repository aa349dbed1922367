// Clouds without ring and time fields through the whole LIO (issue #16, deliver 3): a
// simulated ci_quad sequence folder whose scans lose their t and ring fields (as KITTI's do),
// with a rig that says the sensor has none, runs with rings from the beam table and times from
// azimuth, as accurately as with the fields; with every time zero instead the deskew is gone. A cloud out of firing order is refused, naming the file.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "estimator/io/point_cloud_io.hpp"

namespace emvlio {
namespace {

namespace fs = std::filesystem;
const std::string kBin = EMVLIO_BIN;

int run(const std::string& command, const std::string& log) {
  const int rc = std::system((command + " > " + log + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// APE RMSE from an evaluation.json (the first "rmse" is the APE's).
double ate_of(const std::string& run_dir) {
  std::smatch m;
  const std::string text = slurp(run_dir + "/evaluation.json");
  EXPECT_TRUE(std::regex_search(text, m, std::regex("\"rmse\":\\s*([0-9.eE+-]+)"))) << run_dir;
  return m.empty() ? 1e9 : std::stod(m[1]);
}

enum class Spoil { kDropFields, kZeroTimes, kShuffle };

// A copy of `from` whose scans are spoiled, with a rig naming no ring or time field.
void spoiled_copy(const std::string& from, const std::string& to, Spoil spoil) {
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
  std::string rig = slurp(to + "/rig.yaml");
  rig = std::regex_replace(rig, std::regex("field_time: t"), "field_time: \"\"");
  rig = std::regex_replace(rig, std::regex("field_ring: ring"), "field_ring: \"\"");
  std::ofstream(to + "/rig.yaml") << rig;
  std::mt19937 rng(3);
  for (const auto& f : fs::directory_iterator(to + "/lidar")) {
    if (f.path().extension() != ".pcd") continue;
    io::PointCloudData cloud = io::read_pcd(f.path().string());
    if (spoil == Spoil::kZeroTimes) {
      for (auto& p : cloud.points) p.time_offset_ns = 0;  // the fields stay: times really 0
    } else {
      cloud.has_time = cloud.has_ring = false;
      if (spoil == Spoil::kShuffle) std::shuffle(cloud.points.begin(), cloud.points.end(), rng);
    }
    io::write_pcd(f.path().string(), cloud);
  }
}

// On the default rig (64 x 1024) and the paper's OS0-128 rig (128 x 1024, +-45 deg).
class PointTimesRun : public ::testing::TestWithParam<const char*> {};

TEST_P(PointTimesRun, ScansWithoutRingAndTimeRunAsAccuratelyAsWithThem) {
  const std::string rig = GetParam();
  const std::string dir = std::string(EMVLIO_TEST_OUTPUT_DIR) + "/point_times_run_" + rig;
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(run(kBin + " sim --scenario ci_quad --cameras none --rig " + std::string(EMVLIO_SOURCE_DIR) +
                    "/config/rigs/" + rig + ".yaml --out " + dir + "/with",
                dir + "/sim.log"),
            0);
  spoiled_copy(dir + "/with", dir + "/without", Spoil::kDropFields);
  spoiled_copy(dir + "/with", dir + "/zero", Spoil::kZeroTimes);
  spoiled_copy(dir + "/with", dir + "/shuffled", Spoil::kShuffle);
  for (const char* name : {"with", "without", "zero"})
    ASSERT_EQ(run(kBin + " run --input " + dir + "/" + name + " --out " + dir + "/run_" + name,
                  dir + "/run_" + name + ".log"),
              0)
        << slurp(dir + "/run_" + name + ".log");
  const double with = ate_of(dir + "/run_with"), without = ate_of(dir + "/run_without"),
               zero = ate_of(dir + "/run_zero");
  std::printf("ci_quad on %s, ATE: with t and ring %.4f m, both derived %.4f m, times all zero %.4f m\n",
              rig.c_str(), with, without, zero);
  EXPECT_LE(without, 0.10);                  // the bound for sparse and odd sensors
  EXPECT_LE(without, 1.25 * with + 0.002);   // and close to the run with the fields
  // Derived times do deskew: on the quiet default IMU, ignoring them costs 3x. (On ncd_multi's
  // noisier IMU, ci_quad's slow walk comes out better with every point at the scan start,
  // 0.023 against 0.034 m, with the real times as with the derived ones: not this test's
  // question.)
  if (rig == "sim_default") EXPECT_GT(zero, 2.0 * without);
  EXPECT_NE(run(kBin + " run --input " + dir + "/shuffled --out " + dir + "/run_shuffled", dir + "/shuffled.log"), 0);
  EXPECT_NE(slurp(dir + "/shuffled.log").find("not in firing order"), std::string::npos) << slurp(dir + "/shuffled.log");
  EXPECT_NE(slurp(dir + "/shuffled.log").find(".pcd"), std::string::npos) << "the error names the file";
}

INSTANTIATE_TEST_SUITE_P(Rigs, PointTimesRun, ::testing::Values("sim_default", "ncd_multi"));

}  // namespace
}  // namespace emvlio
