// `emvlio eval` on the real binary: hand-computed cases through files, JSON and exit codes.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

// One directory per test: CTest runs the tests of this file as parallel processes.
std::string test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(EMVLIO_TEST_OUTPUT_DIR) + "/evaluation_cli/" + info->name();
}

std::string write(const std::string& name, const std::string& text) {
  std::filesystem::create_directories(test_dir());
  const std::string path = test_dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `emvlio eval ARGS`, returns the exit code; stdout and stderr land in files.
int run_eval(const std::string& args, std::string* err = nullptr) {
  const std::string cmd =
      std::string(EMVLIO_BIN) + " eval " + args + " >" + test_dir() + "/out.txt 2>" + test_dir() + "/err.txt";
  const int status = std::system(cmd.c_str());
  if (err) *err = slurp(test_dir() + "/err.txt");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The L-shaped path of the library tests, 10 Hz from t = 100 s; `dx`, `dy` added to x, y,
// `scale` applied to positions, `jitter` added to each stamp text (in ms).
std::string tum(double dx, double dy, double scale, int jitter_ms) {
  const double p[6][3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {2, 2, 0.5}, {1, 2, 1}};
  std::ostringstream s;
  s << "# t x y z qx qy qz qw\n";
  char line[160];
  for (int i = 0; i < 6; ++i) {
    std::snprintf(line, sizeof line, "100.%03d %.17g %.17g %.17g 0 0 0 1\n", 100 * i + jitter_ms,
                  scale * p[i][0] + dx, scale * p[i][1] + dy, scale * p[i][2]);
    s << line;
  }
  return s.str();
}

TEST(EvalCli, KnownOffsetWithJitterAndAnUnmatchedPose) {
  const std::string gt = write("gt.tum", tum(0, 0, 1, 0));
  // +2 ms jitter; one extra pose 0.6 s after the last ground truth (no match within 10 ms).
  const std::string est = write("est.tum", tum(0.3, 0.4, 1, 2) + "101.100 9 9 9 0 0 0 1\n");
  const std::string json = test_dir() + "/offset.json";
  ASSERT_EQ(run_eval("--gt " + gt + " --est " + est + " --align none --json " + json), 0);
  EXPECT_NE(slurp(test_dir() + "/out.txt").find("APE w.r.t. translation part"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j["poses"]["estimate"], 7);
  EXPECT_EQ(j["poses"]["matched"], 6);
  EXPECT_NEAR(j["ape"]["stats"]["rmse"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["ape"]["stats"]["std"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["rpe"]["stats"]["max"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["rpe"]["stats"]["n"], 5);
  // SE(3) alignment removes the offset.
  ASSERT_EQ(run_eval("--gt " + gt + " --est " + est + " --json " + json), 0);
  EXPECT_NEAR(nlohmann::json::parse(slurp(json))["ape"]["stats"]["max"].get<double>(), 0.0, 1e-9);
}

TEST(EvalCli, Sim3FindsScaleTwo) {
  const std::string gt = write("gt.tum", tum(0, 0, 1, 0));
  const std::string half = write("half.tum", tum(3, 0, 0.5, 0));
  const std::string json = test_dir() + "/sim3.json";
  ASSERT_EQ(run_eval("--gt " + gt + " --est " + half +
                     " --align sim3 --delta 1 --delta-unit m --json " + json),
            0);
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  EXPECT_NEAR(j["alignment"]["scale"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["ape"]["stats"]["max"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(j["rpe"]["delta_unit"], "m");
  EXPECT_EQ(j["params"]["alignment"], "sim3");
}

TEST(EvalCli, KittiPairsByIndexAndNewerCollegeCsvGroundTruth) {
  // KITTI 3x4 rows: identity rotation, translations (i, 0, 0) vs (i, 0.1, 0).
  std::string a, b, csv = "# sec,nsec,x,y,z,qx,qy,qz,qw\n";
  for (int i = 0; i < 4; ++i) {
    a += "1 0 0 " + std::to_string(i) + " 0 1 0 " + std::to_string(i % 2) + " 0 0 1 0\n";
    b += "1 0 0 " + std::to_string(i) + " 0 1 0 " + std::to_string(i % 2) + ".1 0 0 1 0\n";
    csv += "100," + std::to_string(100'000'000 * i) + "," + std::to_string(i) + "," +
           std::to_string(i % 2) + ",0,0,0,0,1\n";
  }
  const std::string json = test_dir() + "/kitti.json";
  ASSERT_EQ(run_eval("--gt " + write("a.kitti", a) + " --est " + write("b.kitti", b) +
                     " --format kitti --align none --json " + json),
            0);
  nlohmann::json j = nlohmann::json::parse(slurp(json));
  EXPECT_FALSE(j["params"]["associate_by_time"].get<bool>());
  EXPECT_NEAR(j["ape"]["stats"]["mean"].get<double>(), 0.1, 1e-12);
  // The same ground truth as a Newer College csv (auto-detected by .csv), estimate as TUM.
  std::string est_tum;
  for (int i = 0; i < 4; ++i)
    est_tum += "100." + std::to_string(i) + " " + std::to_string(i) + " " + std::to_string(i % 2) +
               ".1 0 0 0 0 1\n";
  ASSERT_EQ(run_eval("--gt " + write("gt.csv", csv) + " --est " + write("e.tum", est_tum) +
                     " --align none --json " + json),
            0);
  j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j["poses"]["matched"], 4);
  EXPECT_NEAR(j["ape"]["stats"]["mean"].get<double>(), 0.1, 1e-12);
}

TEST(EvalCli, BadInputExitCodes) {
  const std::string gt = write("gt.tum", tum(0, 0, 1, 0));
  const std::string bad = write("bad.tum", "# h\n1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 1\n");
  std::string err;
  EXPECT_EQ(run_eval("--gt " + gt + " --est " + bad, &err), 1);
  EXPECT_NE(err.find("bad.tum:3: expected 8 fields"), std::string::npos) << err;
  EXPECT_EQ(run_eval("--gt " + gt + " --est " + gt + " --align foo", &err), 2);
  EXPECT_NE(err.find("--align must be"), std::string::npos) << err;
  EXPECT_EQ(run_eval("--gt " + gt, &err), 2);
  const std::string far = write("far.tum", "500.0 0 0 0 0 0 0 1\n");
  EXPECT_EQ(run_eval("--gt " + gt + " --est " + far, &err), 1);
  EXPECT_NE(err.find("found no matching timestamps"), std::string::npos) << err;
}

TEST(EvalCli, RigMovesBaseFrameGroundTruthToTheImu) {
  // ncd_multi.yaml: T_imu_groundtruth = [diag(1, -1, -1) | (-0.038, -0.0084, 0.065103)], so
  // T_gt_imu = [diag(1, -1, -1) | (0.038, -0.0084, 0.065103)]: an IMU pose is the base pose
  // moved by that offset and turned 180 deg about x (quaternion x = 1).
  std::string csv = "# sec,nsec,x,y,z,qx,qy,qz,qw\n", est;
  for (int i = 0; i < 5; ++i) {
    const int x = i, y = i * i % 3;
    csv += "100," + std::to_string(100'000'000 * i) + "," + std::to_string(x) + "," +
           std::to_string(y) + ",0,0,0,0,1\n";
    char line[128];
    std::snprintf(line, sizeof line, "100.%d %.17g %.17g %.17g 1 0 0 0\n", i, x + 0.038, y - 0.0084,
                  0.065103);
    est += line;
  }
  const std::string gt = write("base.csv", csv), e = write("imu.tum", est);
  const std::string json = test_dir() + "/rig.json";
  const std::string rig = std::string(EMVLIO_SOURCE_DIR) + "/config/rigs/ncd_multi.yaml";
  ASSERT_EQ(
      run_eval("--gt " + gt + " --est " + e + " --align none --rig " + rig + " --json " + json), 0);
  nlohmann::json j = nlohmann::json::parse(slurp(json));
  EXPECT_NEAR(j["ape"]["stats"]["max"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["rpe"]["stats"]["max"].get<double>(), 0.0, 1e-12);
  ASSERT_EQ(run_eval("--gt " + gt + " --est " + e + " --align none --json " + json), 0);
  j = nlohmann::json::parse(slurp(json));
  const double offset = std::sqrt(0.038 * 0.038 + 0.0084 * 0.0084 + 0.065103 * 0.065103);
  EXPECT_NEAR(j["ape"]["stats"]["min"].get<double>(), offset, 1e-12);
}

}  // namespace
