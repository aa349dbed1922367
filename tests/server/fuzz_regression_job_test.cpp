// The bags fuzzing found (issue #22, ../shared/data/fuzz_regressions/) as server jobs: each
// job ends `failed` with a message naming the bag, and the server keeps serving. The rig is
// one whose topics are the fuzz bags' (/imu, /points, an 8x6 camera on /cam0/compressed), so
// the reader gets as far into each file as it can.
#include <fstream>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"
#include "tests/server/estimator_server.hpp"
#include "tests/support/fuzz_rig.hpp"

namespace emvlio::server::testing {
namespace {

namespace fs = std::filesystem;
const std::string kRegressions = std::string(EMVLIO_SOURCE_DIR) + "/../shared/data/fuzz_regressions";

// The shipped config with one more rig, rigs/fuzz.yaml.
std::string config_with_fuzz_rig(const std::string& dir) {
  const std::string config = dir + "/config";
  fs::copy(std::string(EMVLIO_SOURCE_DIR) + "/config", config, fs::copy_options::recursive);
  const common::RigParams rig = emvlio::testing::fuzz_bag_rig();
  io::write_file_atomically(config + "/rigs/fuzz.yaml", io::params_to_yaml(rig));
  return config;
}

TEST(FuzzRegressionJobs, EachBagFailsItsJobAndTheServerKeepsServing) {
  if (!fs::is_directory(kRegressions)) GTEST_SKIP() << "fuzz regression inputs absent: " << kRegressions;
  const std::string dir = test_dir("fuzz_regression_jobs");
  const std::string data = dir + "/datasets";
  fs::create_directories(data);
  int bags = 0;
  for (const auto& e : fs::directory_iterator(kRegressions))
    if (e.path().filename().string().rfind("bag_", 0) == 0) {
      fs::copy_file(e.path(), data + "/" + e.path().filename().string() + ".bag");
      ++bags;
    }
  ASSERT_GE(bags, 10);
  auto app = start_estimator_server(dir + "/server", {data}, config_with_fuzz_rig(dir));
  httplib::Client cli(app->base_url());
  cli.set_read_timeout(60, 0);
  for (const auto& e : fs::directory_iterator(data)) {
    const std::string name = e.path().filename().string();
    SCOPED_TRACE(name);
    auto r = cli.Post("/api/jobs", R"({"input": {"bag": ")" + name + R"("}, "rig": "fuzz"})",
                      "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    const std::string id = id_of(r->body);
    ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, [](const std::string& b) {
      return state_of(b) == "completed" || state_of(b) == "failed";
    }, 120.0));
    const std::string job = cli.Get(("/api/jobs/" + id).c_str())->body;
    EXPECT_EQ(state_of(job), "failed") << job;
    EXPECT_NE(job.find(name + ": "), std::string::npos) << "the error names the bag: " << job;
    const auto live = cli.Get("/livez");
    ASSERT_TRUE(live);
    EXPECT_EQ(live->status, 200);
  }
  app->stop();
}

}  // namespace
}  // namespace emvlio::server::testing
