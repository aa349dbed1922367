// The shipped runner end to end over HTTP: a ci_* simulator scenario through the estimator,
// from POST to completed, artifacts downloaded and checked, and the final snapshot.png
// byte-identical across two runs of the same input and config.
#include <sstream>

#include "tests/server/estimator_server.hpp"

namespace emvlio::server::testing {
namespace {

int count_pose_lines(const std::string& text) {
  int n = 0;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty() && l[0] != '#') ++n;
  return n;
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

TEST(ServerEstimatorJob, CiScenarioFromPostToCompletedWithArtifacts) {
  const char* job = R"({"input": {"scenario": "ci_quad"}, "cameras": "none", "name": "ci"})";
  std::string png[2];
  for (int run = 0; run < 2; ++run) {
    const std::string dir = test_dir("estimator_job_" + std::to_string(run));
    auto app = start_estimator_server(dir);
    httplib::Client cli(app->base_url());
    cli.set_read_timeout(60, 0);
    auto r = cli.Post("/api/jobs", job, "application/json");
    ASSERT_EQ(r->status, 202) << r->body;
    const std::string id = id_of(r->body);
    ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, [](const std::string& b) {
      return state_of(b) == "completed" || state_of(b) == "failed";
    }, 600.0));
    const auto info = cli.Get(("/api/jobs/" + id).c_str());
    ASSERT_EQ(state_of(info->body), "completed") << info->body;
    EXPECT_NE(info->body.find("\"evaluation\":{"), std::string::npos) << "ground truth exists: evaluation expected";
    const std::string scans_key = "\"scans_processed\":";
    const int scans = std::stoi(info->body.substr(info->body.find(scans_key) + scans_key.size()));
    EXPECT_GT(scans, 50);

    const auto tum = cli.Get(("/api/jobs/" + id + "/trajectory.tum").c_str());
    ASSERT_EQ(tum->status, 200);
    EXPECT_EQ(count_pose_lines(tum->body), scans);
    const auto kitti = cli.Get(("/api/jobs/" + id + "/trajectory.kitti").c_str());
    EXPECT_EQ(count_pose_lines(kitti->body), scans);
    const auto glb = cli.Get(("/api/jobs/" + id + "/map.glb").c_str());
    ASSERT_EQ(glb->status, 200);
    EXPECT_EQ(glb->body.substr(0, 4), "glTF");
    EXPECT_EQ(glb->get_header_value("Content-Type"), "model/gltf-binary");
    for (const char* name : {"map.ply", "map.obj", "map.pcd", "stats.json", "evaluation.json", "config.yaml"})
      EXPECT_EQ(cli.Get(("/api/jobs/" + id + "/" + name).c_str())->status, 200) << name;

    const auto image = cli.Get(("/api/jobs/" + id + "/snapshot.png?view=top&width=640&height=360").c_str());
    ASSERT_EQ(image->status, 200);
    ASSERT_GT(image->body.size(), 1000u);
    EXPECT_EQ(image->body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n"));
    EXPECT_EQ(be32(image->body, 16), 640u);
    EXPECT_EQ(be32(image->body, 20), 360u);
    png[run] = image->body;
    app->stop();
  }
  EXPECT_TRUE(png[0] == png[1]) << "the final snapshot of the same job must be byte-identical";
}

std::int64_t loops_of(const std::string& info) {
  const std::string key = "\"loops\":";
  const auto at = info.find(key);
  return at == std::string::npos ? -1 : std::stoll(info.substr(at + key.size()));
}

// Loop closure in a job (issue #17): ci_campus closes its loop; the job's progress counts the
// accepted loops and the final snapshot draws them. Loop closure never changes the causal
// trajectory, so the only difference from the same job without it is the loop edges: the two
// images differ, while two jobs with it give the same bytes.
TEST(ServerEstimatorJob, LoopClosureJobCountsItsLoopsAndItsSnapshotDrawsThem) {
  const std::string dir = test_dir("estimator_job_loops");
  auto app = start_estimator_server(dir);
  httplib::Client cli(app->base_url());
  cli.set_read_timeout(60, 0);
  auto run = [&](bool loops) {
    const std::string job = std::string(R"({"input": {"scenario": "ci_campus"}, "cameras": "none", "config": {"lio.loop_closure.enabled": )") +
                            (loops ? "true" : "false") + "}}";
    const std::string info = run_job(cli, job);
    EXPECT_EQ(state_of(info), "completed") << info;
    const auto image = cli.Get(("/api/jobs/" + id_of(info) + "/snapshot.png?view=top&width=640&height=480").c_str());
    EXPECT_EQ(image->status, 200);
    return std::make_pair(loops_of(info), image->body);
  };
  const auto [loops_a, png_a] = run(true);
  const auto [loops_b, png_b] = run(true);
  const auto [loops_off, png_off] = run(false);
  EXPECT_GE(loops_a, 3) << "ci_campus closes its loop";
  EXPECT_EQ(loops_a, loops_b);
  EXPECT_EQ(loops_off, 0);
  EXPECT_TRUE(png_a == png_b) << "the same job must give the same snapshot bytes";
  EXPECT_FALSE(png_a == png_off) << "the loop edges must show in the snapshot";
  app->stop();
}

// scenario_config: the scenario's keys as --scenario-set gives them (a sweep's seeds and
// durations); checked against the scenario file at submission.
TEST(ServerEstimatorJob, ScenarioConfigOverridesTheScenarioKeys) {
  const std::string dir = test_dir("estimator_job_scenario_config");
  auto app = start_estimator_server(dir);
  httplib::Client cli(app->base_url());
  auto bad = cli.Post("/api/jobs", R"({"input": {"scenario": "ci_quad"}, "scenario_config": {"no_such_key": 1}})",
                      "application/json");
  EXPECT_EQ(bad->status, 400) << bad->body;
  EXPECT_NE(bad->body.find("\"field\":\"scenario_config\""), std::string::npos) << bad->body;
  EXPECT_NE(bad->body.find("no_such_key"), std::string::npos) << bad->body;
  auto r = cli.Post("/api/jobs",
                    R"({"input": {"scenario": "ci_quad"}, "scenario_config": {"duration_s": 2, "seed": 5}, "cameras": "none"})",
                    "application/json");
  ASSERT_EQ(r->status, 202) << r->body;
  const std::string id = id_of(r->body);
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, [](const std::string& b) {
    return state_of(b) == "completed" || state_of(b) == "failed";
  }, 300.0));
  const auto info = nlohmann::json::parse(cli.Get(("/api/jobs/" + id).c_str())->body);
  ASSERT_EQ(info["state"], "completed") << info.dump();
  EXPECT_EQ(info["scenario_config"]["seed"], 5);
  EXPECT_LE(info["progress"]["scans_processed"].get<int>(), 21);  // 2 s at 10 Hz, not ci_quad's 10 s
  EXPECT_GE(info["progress"]["scans_processed"].get<int>(), 15);
  app->stop();
}

}  // namespace
}  // namespace emvlio::server::testing
