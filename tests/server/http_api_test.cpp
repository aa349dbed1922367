// The jobs API over real HTTP on 127.0.0.1 (ephemeral port) with a fake runner: submission
// to completion, artifacts, SSE order and resume, cancel, queue limit, restart.
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/server/test_support.hpp"

namespace emvlio::server::testing {
namespace {

const char* kJob = R"({"input": {"scenario": "ci_fake"}, "name": "t", "cameras": ["front"]})";

struct Sse {
  std::vector<std::uint64_t> ids;
  std::vector<std::string> types;
  std::vector<std::string> data;
};

// Reads an event stream to its end (the server closes it when the job is terminal).
Sse read_events(httplib::Client& cli, const std::string& path, std::uint64_t last_id = 0) {
  httplib::Headers headers;
  if (last_id) headers.emplace("Last-Event-ID", std::to_string(last_id));
  std::string text;
  auto r = cli.Get(path.c_str(), headers, [&](const char* d, std::size_t n) {
    text.append(d, n);
    return true;
  });
  Sse out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("id: ", 0) == 0) out.ids.push_back(std::stoull(line.substr(4)));
    if (line.rfind("event: ", 0) == 0) out.types.push_back(line.substr(7));
    if (line.rfind("data: ", 0) == 0) out.data.push_back(line.substr(6));
  }
  return out;
}

std::string submit(httplib::Client& cli, const std::string& body = kJob) {
  auto r = cli.Post("/api/jobs", body, "application/json");
  EXPECT_TRUE(r);
  if (!r) return "";
  EXPECT_EQ(r->status, 202) << r->body;
  const std::string id = id_of(r->body);
  EXPECT_EQ(r->get_header_value("Location"), "/api/jobs/" + id);
  return id;
}

bool wait_state(httplib::Client& cli, const std::string& id, const std::string& state) {
  return wait_for(cli, "/api/jobs/" + id, [&](const std::string& b) { return state_of(b) == state; });
}

TEST(ServerHttp, JobRunsToCompletionAndServesArtifacts) {
  const std::string dir = test_dir("complete");
  auto app = start_server(test_params(dir), std::make_unique<FakeRunner>());
  httplib::Client cli(app->base_url());
  const std::string id = submit(cli);
  ASSERT_TRUE(wait_state(cli, id, "completed"));
  auto job = cli.Get(("/api/jobs/" + id).c_str());
  EXPECT_NE(job->body.find("\"fraction\":1.0"), std::string::npos) << job->body;
  EXPECT_NE(job->body.find("\"scans_processed\":12"), std::string::npos);
  EXPECT_NE(job->body.find("\"name\":\"trajectory.tum\""), std::string::npos);

  auto tum = cli.Get(("/api/jobs/" + id + "/trajectory.tum").c_str());
  ASSERT_EQ(tum->status, 200);
  EXPECT_EQ(tum->get_header_value("Content-Type"), "text/plain; charset=utf-8");
  EXPECT_EQ(tum->get_header_value("Content-Disposition"),
            "attachment; filename=\"" + id + "-trajectory.tum\"");
  int lines = 0;
  std::istringstream in(tum->body);
  for (std::string l; std::getline(in, l);)
    if (!l.empty() && l[0] != '#') ++lines;
  EXPECT_EQ(lines, 12);

  auto png = cli.Get(("/api/jobs/" + id + "/snapshot.png?view=orbit&width=320&height=200").c_str());
  ASSERT_EQ(png->status, 200);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(png->body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n"));
  EXPECT_EQ(static_cast<unsigned char>(png->body[18]) * 256 + static_cast<unsigned char>(png->body[19]), 320);
  // Same key: served from the cache, and conditional requests get 304.
  httplib::Headers h{{"If-None-Match", png->get_header_value("ETag")}};
  auto again = cli.Get(("/api/jobs/" + id + "/snapshot.png?view=orbit&width=320&height=200").c_str(), h);
  EXPECT_EQ(again->status, 304);

  auto stats = cli.Get(("/api/jobs/" + id + "/stats.json").c_str());
  EXPECT_EQ(stats->status, 200);
  EXPECT_EQ(stats->get_header_value("Content-Type"), "application/json");
  auto traj = cli.Get(("/api/jobs/" + id + "/trajectory.json").c_str());
  EXPECT_NE(traj->body.find("\"aligned\":\"none\",\"estimate\":[[5.0000,0.0000]"), std::string::npos) << traj->body;
  auto missing = cli.Get(("/api/jobs/" + id + "/map.glb").c_str());
  EXPECT_EQ(missing->status, 404);  // the fake setup has no mesh exporter

  auto metrics = cli.Get("/metrics");
  EXPECT_NE(metrics->body.find("emvlio_jobs{state=\"completed\"} 1"), std::string::npos);
  EXPECT_NE(metrics->body.find("emvlio_scans_processed_total 12"), std::string::npos);
  EXPECT_NE(metrics->body.find("emvlio_stage_seconds_count{stage=\"scan_to_map\"} 12"), std::string::npos);
  EXPECT_NE(metrics->body.find("route=\"/api/jobs/{id}\",code=\"200\""), std::string::npos);
  EXPECT_EQ(metrics->body.find(id), std::string::npos) << "job ids must not be metric labels";
  app->stop();
}

TEST(ServerHttp, EventsArriveInOrderAndResume) {
  const std::string dir = test_dir("events");
  auto runner = std::make_unique<FakeRunner>();
  auto app = start_server(test_params(dir), std::move(runner));
  httplib::Client cli(app->base_url());
  const std::string id = submit(cli);
  const Sse all = read_events(cli, "/api/jobs/" + id + "/events");
  ASSERT_GE(all.ids.size(), 12u * 2 + 3);
  for (std::size_t i = 1; i < all.ids.size(); ++i) EXPECT_EQ(all.ids[i], all.ids[i - 1] + 1);
  EXPECT_EQ(all.ids.front(), 1u);
  EXPECT_EQ(all.types.front(), "state");
  EXPECT_EQ(all.types.back(), "state");
  EXPECT_NE(all.data.back().find("completed"), std::string::npos);
  int progress = 0;
  double last_fraction = -1;
  for (std::size_t i = 0; i < all.types.size(); ++i) {
    if (all.types[i] != "progress") continue;
    ++progress;
    const auto pos = all.data[i].find("\"fraction\":");
    const double f = std::stod(all.data[i].substr(pos + 11));
    EXPECT_GT(f, last_fraction);
    last_fraction = f;
  }
  EXPECT_EQ(progress, 12);
  // Resume after event 5: exactly the rest.
  const Sse rest = read_events(cli, "/api/jobs/" + id + "/events", 5);
  ASSERT_EQ(rest.ids.size(), all.ids.size() - 5);
  EXPECT_EQ(rest.ids.front(), 6u);
  app->stop();
}

TEST(ServerHttp, HeartbeatsOnIdleStream) {
  const std::string dir = test_dir("heartbeat");
  auto runner = std::make_unique<FakeRunner>();
  runner->hold = true;
  FakeRunner* fake = runner.get();
  auto app = start_server(test_params(dir), std::move(runner));
  httplib::Client cli(app->base_url());
  const std::string id = submit(cli);
  ASSERT_TRUE(wait_state(cli, id, "running"));
  std::string text;
  cli.Get(("/api/jobs/" + id + "/events").c_str(), [&](const char* d, std::size_t n) {
    text.append(d, n);
    return text.find(": heartbeat") == std::string::npos;  // stop reading at the first one
  });
  EXPECT_NE(text.find(": heartbeat"), std::string::npos);
  fake->hold = false;
  ASSERT_TRUE(wait_state(cli, id, "completed"));
  app->stop();
}

TEST(ServerHttp, CancelRunningAndQueuedJobs) {
  const std::string dir = test_dir("cancel");
  auto runner = std::make_unique<FakeRunner>();
  runner->hold = true;
  auto app = start_server(test_params(dir), std::move(runner));
  httplib::Client cli(app->base_url());
  const std::string running = submit(cli);
  ASSERT_TRUE(wait_state(cli, running, "running"));
  const std::string queued = submit(cli);
  auto del_q = cli.Delete(("/api/jobs/" + queued).c_str());
  EXPECT_EQ(del_q->status, 200);
  EXPECT_EQ(state_of(del_q->body), "canceled");
  auto del_r = cli.Delete(("/api/jobs/" + running).c_str());
  EXPECT_EQ(del_r->status, 202);
  ASSERT_TRUE(wait_state(cli, running, "canceled"));
  // A terminal job: DELETE removes it and its directory.
  auto remove = cli.Delete(("/api/jobs/" + running).c_str());
  EXPECT_EQ(remove->status, 204);
  EXPECT_EQ(cli.Get(("/api/jobs/" + running).c_str())->status, 404);
  EXPECT_FALSE(std::filesystem::exists(dir + "/data/jobs/" + running));
  app->stop();
}

// GET /api/jobs pages newest first: ?limit= and ?before=<id>, "next" until the oldest.
TEST(ServerHttp, JobListPagesNewestFirst) {
  const std::string dir = test_dir("job_pages");
  ServerParams params = test_params(dir);
  params.max_queued_jobs = 20;
  auto app = start_server(params, std::make_unique<FakeRunner>());
  httplib::Client cli(app->base_url());
  std::vector<std::string> ids;
  for (int i = 0; i < 7; ++i) ids.push_back(submit(cli));
  std::vector<std::string> seen;
  std::string before;
  for (int page = 0; page < 10; ++page) {
    const auto r = cli.Get(("/api/jobs?limit=3" + (before.empty() ? "" : "&before=" + before)).c_str());
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const auto j = nlohmann::json::parse(r->body);
    EXPECT_LE(j["jobs"].size(), 3u);
    for (const auto& job : j["jobs"]) seen.push_back(job["id"].get<std::string>());
    if (j["next"].is_null()) break;
    before = j["next"].get<std::string>();
  }
  EXPECT_EQ(seen, std::vector<std::string>(ids.rbegin(), ids.rend()));
  EXPECT_EQ(cli.Get("/api/jobs?limit=0")->status, 400);
  EXPECT_EQ(cli.Get("/api/jobs?limit=abc")->status, 400);
  EXPECT_EQ(cli.Get("/api/jobs?before=../x")->status, 400);
  EXPECT_EQ(nlohmann::json::parse(cli.Get("/api/jobs")->body)["jobs"].size(), 7u);  // default 100
  app->stop();
}

TEST(ServerHttp, FullQueueGives429AndFailureKeepsServing) {
  const std::string dir = test_dir("queue");
  ServerParams params = test_params(dir);
  params.max_queued_jobs = 2;
  auto runner = std::make_unique<FakeRunner>();
  runner->hold = true;
  FakeRunner* fake = runner.get();
  auto app = start_server(params, std::move(runner));
  httplib::Client cli(app->base_url());
  const std::string first = submit(cli);
  ASSERT_TRUE(wait_state(cli, first, "running"));
  const std::string second = submit(cli);
  const std::string third = submit(cli);
  auto full = cli.Post("/api/jobs", kJob, "application/json");
  EXPECT_EQ(full->status, 429);
  EXPECT_NE(full->body.find("queue is full"), std::string::npos);
  EXPECT_EQ(full->get_header_value("Retry-After"), "5");
  fake->hold = false;
  ASSERT_TRUE(wait_state(cli, third, "completed"));
  const std::string boom = submit(cli, R"({"input": {"scenario": "ci_explode"}})");
  ASSERT_TRUE(wait_state(cli, boom, "failed"));
  auto job = cli.Get(("/api/jobs/" + boom).c_str());
  EXPECT_NE(job->body.find("estimator exploded"), std::string::npos);
  EXPECT_EQ(cli.Get("/livez")->status, 200);
  app->stop();
}

TEST(ServerHttp, RestartKeepsCompletedAndQueuedJobsAndInterruptsRunning) {
  const std::string dir = test_dir("restart");
  const ServerParams params = test_params(dir);
  std::string done, cut, waiting;
  std::string png_before;
  {
    auto runner = std::make_unique<FakeRunner>();
    FakeRunner* fake = runner.get();
    auto app = start_server(params, std::move(runner));
    httplib::Client cli(app->base_url());
    done = submit(cli);
    ASSERT_TRUE(wait_state(cli, done, "completed"));
    png_before = cli.Get(("/api/jobs/" + done + "/snapshot.png").c_str())->body;
    fake->hold = true;
    cut = submit(cli);
    ASSERT_TRUE(wait_state(cli, cut, "running"));
    waiting = submit(cli);  // queued behind the held one (one job at a time)
    EXPECT_EQ(state_of(cli.Get(("/api/jobs/" + waiting).c_str())->body), "queued");
    app->stop();
  }
  auto app = start_server(params, std::make_unique<FakeRunner>());
  httplib::Client cli(app->base_url());
  auto job = cli.Get(("/api/jobs/" + done).c_str());
  ASSERT_EQ(job->status, 200);
  EXPECT_EQ(state_of(job->body), "completed");
  auto tum = cli.Get(("/api/jobs/" + done + "/trajectory.tum").c_str());
  EXPECT_EQ(tum->status, 200);
  EXPECT_EQ(cli.Get(("/api/jobs/" + done + "/snapshot.png").c_str())->body, png_before);
  EXPECT_EQ(state_of(cli.Get(("/api/jobs/" + cut).c_str())->body), "interrupted");
  EXPECT_TRUE(wait_state(cli, waiting, "completed"));  // a queued job survives a restart as queued
  auto again = cli.Post(("/api/jobs/" + cut + "/resubmit").c_str(), "", "application/json");
  ASSERT_EQ(again->status, 202);
  const std::string id = id_of(again->body);
  EXPECT_NE(id, cut);
  EXPECT_TRUE(wait_state(cli, id, "completed"));
  app->stop();
}

TEST(ServerHttp, StatusPageAndStaticFiles) {
  const std::string dir = test_dir("static");
  auto app = start_server(test_params(dir), std::make_unique<FakeRunner>());
  httplib::Client cli(app->base_url());
  auto index = cli.Get("/");
  ASSERT_EQ(index->status, 200);
  EXPECT_EQ(index->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(index->body.find("/static/app.js"), std::string::npos);
  EXPECT_EQ(cli.Get("/static/app.js")->status, 200);
  EXPECT_EQ(cli.Get("/static/nope.js")->status, 404);
  auto scen = cli.Get("/api/scenarios");
  EXPECT_NE(scen->body.find("ci_fake"), std::string::npos);
  EXPECT_NE(scen->body.find("sim_default"), std::string::npos);
  app->stop();
}

}  // namespace
}  // namespace emvlio::server::testing
