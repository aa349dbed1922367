// The status page on real jobs of the shipped estimator (issue #20), in headless Chromium:
//  - a finished ci_quad job: the x-y plot aligned onto the ground truth (the lines overlap
//    within a few pixels, measured by the page itself), APE over time, three camera panels;
//  - the compare view of two ci_quad jobs (all cameras and none): both rows with their ATE;
//  - a running quad_hard job held at 20 s, inside the front camera's saturation window: three
//    panels, the front one's badge "blind: saturated".
// DOM checks, and screenshots against goldens (tests/web/golden/, shown in the README).
#include <cstdio>
#include <regex>

#include "server/snapshot_scene.hpp"
#include "tests/server/estimator_server.hpp"
#include "tests/web/chromium.hpp"

namespace emvlio::server::testing {
namespace {

const std::string kConfig = std::string(EMVLIO_SOURCE_DIR) + "/config";

// The estimator's own runner, holding its job (running, its newest snapshot and camera frames
// published) at the first snapshot of at least hold_at_s of sensor time, until released or
// canceled. Every scan publishes (snapshot period 0), so where it holds does not depend on timing.
class HoldingRunner : public JobRunner {
 public:
  explicit HoldingRunner(double hold_at_s) : inner_(kConfig), hold_at_s_(hold_at_s) {}
  std::atomic<bool> holding{false};
  std::atomic<bool> release{false};

  JobResult run(const JobSpec& spec, const JobContext& ctx) override {
    JobContext held = ctx;
    held.publish = [this, &ctx](SnapshotPtr s, double fraction, double sensor_s) {
      ctx.publish(std::move(s), fraction, sensor_s);
      if (sensor_s < hold_at_s_ || release) return;
      holding = true;
      while (!release && !ctx.canceled()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      ctx.throw_if_canceled();
    };
    return inner_.run(spec, held);
  }
  void validate(const JobSpec& spec) const override { inner_.validate(spec); }
  std::vector<std::string> scenarios() const override { return inner_.scenarios(); }

 private:
  EstimatorJobRunner inner_;
  double hold_at_s_;
};

std::string submit(httplib::Client& cli, const std::string& body) {
  const auto r = cli.Post("/api/jobs", body, "application/json");
  EXPECT_EQ(r->status, 202) << r->body;
  return id_of(r->body);
}

bool completed(httplib::Client& cli, const std::string& id) {
  return wait_for(cli, "/api/jobs/" + id, [](const std::string& b) {
    return state_of(b) == "completed" || state_of(b) == "failed";
  }, 600.0) && state_of(cli.Get(("/api/jobs/" + id).c_str())->body) == "completed";
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

double number_attribute(const std::string& dom, const std::string& name) {
  std::smatch m;
  return std::regex_search(dom, m, std::regex(name + "=\"([0-9.]+)\"")) ? std::stod(m[1]) : -1.0;
}

TEST(WebEstimatorPages, FinishedCiQuadJobsAlignedAndCompared) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium not installed (scripts/install-deps --with-browser)";
  const std::string dir = test_dir("web_estimator");
  auto app = start_estimator_server(dir);
  httplib::Client cli(app->base_url());
  const std::string all = submit(cli, R"({"input": {"scenario": "ci_quad"}, "name": "all cameras"})");
  const std::string none = submit(cli, R"({"input": {"scenario": "ci_quad"}, "cameras": "none", "name": "LiDAR only"})");
  ASSERT_TRUE(completed(cli, all));
  ASSERT_TRUE(completed(cli, none));

  const std::string url = app->base_url() + "/?once=1#job=" + all;
  const std::string dom = dump_dom(chromium, dir + "/profile-dom", url);
  EXPECT_NE(dom.find("data-aligned=\"se3\""), std::string::npos) << dom.substr(0, 3000);
  const double gap = number_attribute(dom, "data-gap-px");
  std::printf("aligned x-y plot: largest estimate-to-ground-truth gap %.1f px\n", gap);
  EXPECT_GE(gap, 0.0) << "the page measured no gap";
  EXPECT_LT(gap, 3.0) << "aligned estimate and ground truth must overlap within a few pixels";
  EXPECT_GT(number_attribute(dom, "data-points"), 50.0) << "APE over time has too few points";
  for (const char* camera : {"front", "left", "right"})
    EXPECT_NE(dom.find("data-camera=\"" + std::string(camera) + "\""), std::string::npos) << camera;
  EXPECT_EQ(count(dom, "class=\"camera\""), 3) << "each camera panel's image must load";
  check_screenshot(chromium, url, 1280, 1500, dir, "ci_quad_finished_1280.png", 0.04);

  const std::string compare = app->base_url() + "/?once=1#compare=" + all + "," + none;
  const std::string cdom = dump_dom(chromium, dir + "/profile-compare", compare);
  EXPECT_NE(cdom.find("id=\"compare\" class=\"card wide\" data-ready=\"1\""), std::string::npos) << cdom.substr(0, 3000);
  EXPECT_NE(cdom.find("<tr data-id=\"" + all + "\"><td><span class=\"swatch\""), std::string::npos);
  EXPECT_NE(cdom.find("<tr data-id=\"" + none + "\"><td><span class=\"swatch\""), std::string::npos);
  EXPECT_EQ(count(cdom, "<td class=\"num\">0.0"), 4) << "ATE and RPE of both jobs, in metres";
  EXPECT_NE(cdom.find("format=csv"), std::string::npos);
  check_screenshot(chromium, compare, 1280, 1000, dir, "compare_1280.png", 0.04);
  app->stop();
}

TEST(WebEstimatorPages, RunningQuadHardJobWithABlindFrontCamera) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium not installed (scripts/install-deps --with-browser)";
  const std::string dir = test_dir("web_running");
  auto runner = std::make_unique<HoldingRunner>(20.0);  // front saturated 15-28 s
  HoldingRunner& held = *runner;
  auto app = start_estimator_server(dir, {}, kConfig, std::move(runner), 0.0);
  httplib::Client cli(app->base_url());
  const std::string id = submit(cli, R"({"input": {"scenario": "quad_hard"}, "name": "quad_hard"})");
  const auto end = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  while (!held.holding && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(held.holding) << "the job never reached 20 s";

  const std::string url = app->base_url() + "/?once=1#job=" + id;
  const std::string dom = dump_dom(chromium, dir + "/profile-dom", url);
  EXPECT_NE(dom.find("class=\"state running\""), std::string::npos) << dom.substr(0, 3000);
  EXPECT_EQ(count(dom, "class=\"camera\""), 3) << "three loaded camera panels expected";
  const std::regex front("data-camera=\"front\".*?class=\"badge failed\">blind: saturated<");
  EXPECT_TRUE(std::regex_search(dom, front)) << "the front camera must show blind: saturated";
  for (const char* camera : {"left", "right"})
    EXPECT_TRUE(std::regex_search(dom, std::regex("data-camera=\"" + std::string(camera) + "\".*?class=\"badge ok\">ok<")))
        << camera;
  EXPECT_NE(dom.find("data-aligned=\"se3\""), std::string::npos) << "the live plot must be aligned";
  check_screenshot(chromium, url, 1280, 1500, dir, "quad_hard_running_1280.png", 0.04);
  cli.Delete(("/api/jobs/" + id).c_str());
  app->stop();
}

}  // namespace
}  // namespace emvlio::server::testing
