#pragma once
// A server on 127.0.0.1:ephemeral running the shipped estimator runner (the real thing, as
// `emvlio serve` wires it), for the end-to-end server tests.
#include "server/estimator_job_runner.hpp"
#include "server/snapshot_scene.hpp"
#include "tests/server/test_support.hpp"

namespace emvlio::server::testing {

// Submits a job and waits for it; the finished job's JSON.
inline std::string run_job(httplib::Client& cli, const std::string& body) {
  auto r = cli.Post("/api/jobs", body, "application/json");
  EXPECT_EQ(r->status, 202) << r->body;
  const std::string id = id_of(r->body);
  EXPECT_TRUE(wait_for(cli, "/api/jobs/" + id, [](const std::string& b) {
    return state_of(b) == "completed" || state_of(b) == "failed";
  }, 600.0));
  return cli.Get(("/api/jobs/" + id).c_str())->body;
}

// config_dir: estimator.yaml, rigs/ and scenarios/ (default: the shipped config/); runner:
// one wrapping the estimator's (default: EstimatorJobRunner itself).
inline std::unique_ptr<ServerApp> start_estimator_server(const std::string& dir,
                                                         const std::vector<std::string>& roots = {},
                                                         std::string config_dir = {},
                                                         std::unique_ptr<JobRunner> runner = nullptr,
                                                         double snapshot_period_s = 0.2) {
  ServerParams params = test_params(dir);
  if (!roots.empty()) params.dataset_roots = roots;
  params.snapshot_period_s = snapshot_period_s;
  ServerComponents c;
  if (config_dir.empty()) config_dir = std::string(EMVLIO_SOURCE_DIR) + "/config";
  c.runner = runner ? std::move(runner) : std::make_unique<EstimatorJobRunner>(config_dir);
  c.render_factory = make_snapshot_render_factory(params.render);
  c.write_exports = [r = params.render](const odometry::OdometrySnapshot& s, const std::string& d) {
    write_trajectory_exports(s, d);
    write_mesh_exports(s, d, r);
  };
  c.default_config_dir = config_dir;
  c.default_web_dir = std::string(EMVLIO_SOURCE_DIR) + "/web";
  auto app = std::make_unique<ServerApp>(params, std::move(c));
  app->start_background();
  return app;
}

}  // namespace emvlio::server::testing
