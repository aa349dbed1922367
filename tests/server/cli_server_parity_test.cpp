// The same input through `emvlio run` (the real binary) and through a server job gives the
// same results: identical trajectory.tum and evaluation.json bytes and the same stats.json
// layout. The input is a bag of the Newer College rig (ncd_multi, whose ground truth is the
// base frame, a 180 degree turn and an offset from the IMU) without camera topics, run with
// --cameras none; and a LiDAR-only sequence folder, whose own rig.yaml a job uses by default.
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/server/estimator_server.hpp"

namespace emvlio::server::testing {
namespace {

namespace fs = std::filesystem;
const std::string kBin = EMVLIO_BIN;
const std::string kConfig = std::string(EMVLIO_SOURCE_DIR) + "/config";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs a command line (output to log); its exit status.
int run(const std::string& command, const std::string& log) {
  const int rc = std::system((command + " > " + log + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Every key path of a JSON document ("stages.total.median_ms", "scans[].health", ...).
void key_paths(const nlohmann::json& j, const std::string& at, std::set<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      out.insert(at + k);
      key_paths(v, at + k + ".", out);
    }
  } else if (j.is_array()) {
    for (const auto& v : j) key_paths(v, at.substr(0, at.size() - 1) + "[].", out);
  }
}

std::set<std::string> key_paths(const std::string& text) {
  std::set<std::string> out;
  key_paths(nlohmann::json::parse(text), "", out);
  return out;
}

std::string artifact(httplib::Client& cli, const std::string& job_json, const std::string& name) {
  const auto r = cli.Get(("/api/jobs/" + id_of(job_json) + "/" + name).c_str());
  EXPECT_EQ(r->status, 200) << name;
  return r->body;
}

TEST(CliServerParity, NewerCollegeBagWithoutCamerasGivesIdenticalResults) {
  const std::string dir = test_dir("parity_bag");
  const std::string data = dir + "/datasets";
  ASSERT_EQ(run(kBin + " sim --scenario ci_quad --set duration_s=6 --cameras none --format bag --rig " +
                    kConfig + "/rigs/ncd_multi.yaml --out " + data, dir + "/sim.log"), 0)
      << slurp(dir + "/sim.log");
  const std::string bag = data + "/ci_quad.bag";
  ASSERT_TRUE(fs::exists(bag));
  ASSERT_EQ(run(kBin + " run --input " + bag + " --rig " + kConfig + "/rigs/ncd_multi.yaml --cameras none --out " +
                    dir + "/cli", dir + "/run.log"), 0)
      << slurp(dir + "/run.log");

  auto app = start_estimator_server(dir + "/server", {data});
  httplib::Client cli(app->base_url());
  cli.set_read_timeout(60, 0);
  const std::string job = run_job(cli, R"({"input": {"bag": "ci_quad.bag"}, "rig": "ncd_multi", "cameras": "none"})");
  ASSERT_EQ(state_of(job), "completed") << job;

  const std::string cli_eval = slurp(dir + "/cli/evaluation.json");
  ASSERT_FALSE(cli_eval.empty());
  EXPECT_EQ(artifact(cli, job, "evaluation.json"), cli_eval);
  EXPECT_EQ(artifact(cli, job, "trajectory.tum"), slurp(dir + "/cli/trajectory.tum"));
  EXPECT_EQ(artifact(cli, job, "map.pcd"), slurp(dir + "/cli/map.pcd"));
  EXPECT_EQ(artifact(cli, job, "scans.jsonl"), slurp(dir + "/cli/scans.jsonl"));
  EXPECT_EQ(key_paths(artifact(cli, job, "stats.json")), key_paths(slurp(dir + "/cli/stats.json")));
  // Both evaluated against the ground truth moved to the IMU frame, not the bag's base-frame
  // file as it is (the old server's mistake: SE(3) alignment hides most of the 180 degree
  // turn and 0.1 m lever arm on a short walk, so compare the references themselves).
  const std::string reference = artifact(cli, job, "groundtruth.tum");
  EXPECT_EQ(reference, slurp(dir + "/cli/groundtruth.tum"));
  EXPECT_NE(reference, slurp(data + "/ci_quad.groundtruth.tum"));
  const auto ev = nlohmann::json::parse(cli_eval);
  EXPECT_LT(ev["ape"]["stats"]["rmse"].get<double>(), 0.1);
  app->stop();
}

TEST(CliServerParity, LidarOnlyFolderRunsWithItsOwnRig) {
  const std::string dir = test_dir("parity_folder");
  const std::string data = dir + "/datasets";
  ASSERT_EQ(run(kBin + " sim --scenario ci_quad --set duration_s=4 --cameras none --rig " + kConfig +
                    "/rigs/ncd_multi.yaml --out " + data + "/lidar_only", dir + "/sim.log"), 0)
      << slurp(dir + "/sim.log");
  ASSERT_EQ(run(kBin + " run --input " + data + "/lidar_only --out " + dir + "/cli", dir + "/run.log"), 0)
      << slurp(dir + "/run.log");
  auto app = start_estimator_server(dir + "/server", {data});
  httplib::Client cli(app->base_url());
  cli.set_read_timeout(60, 0);
  // No rig and no camera selection: the folder's rig.yaml (ncd_multi, no camera streams).
  const std::string job = run_job(cli, R"({"input": {"folder": "lidar_only"}})");
  ASSERT_EQ(state_of(job), "completed") << job;
  EXPECT_EQ(artifact(cli, job, "rig.yaml"), slurp(dir + "/cli/rig.yaml"));
  EXPECT_NE(artifact(cli, job, "rig.yaml").find("ncd_multi"), std::string::npos);
  EXPECT_EQ(artifact(cli, job, "evaluation.json"), slurp(dir + "/cli/evaluation.json"));
  EXPECT_EQ(artifact(cli, job, "trajectory.tum"), slurp(dir + "/cli/trajectory.tum"));
  app->stop();
}

// An ASL dataset (issue #21): the real EuRoC sample as {"asl": ...} inside the roots runs with
// the rig its sensor.yaml files describe and gives `emvlio run --input`'s bytes; a folder that
// is not one is a 400 naming input.asl.
TEST(CliServerParity, AslDatasetRunsWithTheRigOfItsSensorYamlFiles) {
  const std::string euroc = std::string(EMVLIO_SHARED_DATA_DIR) + "/euroc_v1_01_micro";
  if (!fs::exists(euroc + "/mav0/imu0/data.csv")) GTEST_SKIP() << "no real data at " << euroc;
  const std::string dir = test_dir("parity_asl");
  ASSERT_EQ(run(kBin + " run --input " + euroc + "/mav0 --out " + dir + "/cli", dir + "/run.log"), 0)
      << slurp(dir + "/run.log");
  auto app = start_estimator_server(dir + "/server", {std::string(EMVLIO_SHARED_DATA_DIR)});
  httplib::Client cli(app->base_url());
  cli.set_read_timeout(60, 0);
  const std::string job = run_job(cli, R"({"input": {"asl": "euroc_v1_01_micro/mav0"}})");
  ASSERT_EQ(state_of(job), "completed") << job;
  EXPECT_NE(artifact(cli, job, "rig.yaml").find("present: false"), std::string::npos);
  EXPECT_EQ(artifact(cli, job, "rig.yaml"), slurp(dir + "/cli/rig.yaml"));
  EXPECT_EQ(artifact(cli, job, "trajectory.tum"), slurp(dir + "/cli/trajectory.tum"));
  EXPECT_EQ(artifact(cli, job, "evaluation.json"), slurp(dir + "/cli/evaluation.json"));
  const auto r = cli.Post("/api/jobs", R"({"input": {"asl": "euroc_v1_01_micro/mav0/cam0"}})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  EXPECT_NE(r->body.find("input.asl"), std::string::npos) << r->body;
  app->stop();
}

}  // namespace
}  // namespace emvlio::server::testing
