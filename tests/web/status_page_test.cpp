// The status page in Debian's headless Chromium, against a running test server (fake runner,
// real snapshot renderer): the DOM shows the job list, a loaded snapshot image, the aligned
// plot and the camera panel, the job table fits without sideways scrolling, and the
// screenshots at 1280 px and at phone width match goldens within a tolerance.
#include "server/snapshot_scene.hpp"
#include "tests/server/test_support.hpp"
#include "tests/web/chromium.hpp"

namespace emvlio::server::testing {
namespace {

TEST(WebStatusPage, RendersJobListAndSnapshotInHeadlessChromium) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium not installed (scripts/install-deps --with-browser)";
  const std::string dir = test_dir("web");
  auto runner = std::make_unique<FakeRunner>();
  runner->ground_truth = true;
  auto app = start_server(test_params(dir), std::move(runner), make_snapshot_render_factory(render::RenderParams{}));
  httplib::Client cli(app->base_url());
  auto r = cli.Post("/api/jobs", R"({"input": {"scenario": "ci_fake"}, "name": "web job with a name long enough to be truncated in the table"})", "application/json");
  ASSERT_EQ(r->status, 202);
  const std::string id = id_of(r->body);
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, [](const std::string& b) { return state_of(b) == "completed"; }));
  const std::string url = app->base_url() + "/?once=1#job=" + id;

  const std::string dom = dump_dom(chromium, dir + "/profile-dom", url);
  EXPECT_NE(dom.find("data-ready=\"1\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("<tr data-id=\"" + id + "\""), std::string::npos) << "job row missing";
  EXPECT_NE(dom.find("class=\"state completed\""), std::string::npos);
  EXPECT_NE(dom.find("aria-valuenow=\"100\""), std::string::npos);
  EXPECT_NE(dom.find("data-loaded=\"1\""), std::string::npos) << "snapshot image did not load";
  EXPECT_NE(dom.find("trajectory.tum"), std::string::npos) << "download links missing";
  EXPECT_NE(dom.find("data-camera=\"cam0\""), std::string::npos) << "camera panel missing";
  EXPECT_NE(dom.find("class=\"badge ok\">ok</span>"), std::string::npos) << "camera badge missing";
  EXPECT_NE(dom.find("80 features"), std::string::npos);
  EXPECT_NE(dom.find("data-aligned=\"se3\""), std::string::npos) << "x-y plot not aligned";
  EXPECT_NE(dom.find("data-fits=\"1\""), std::string::npos) << "the job table scrolls sideways at 1280 px";
  const std::string phone = dump_dom(chromium, dir + "/profile-phone", url, 390, 1600);
  EXPECT_NE(phone.find("data-fits=\"1\""), std::string::npos) << "the job table scrolls sideways on a phone";
  EXPECT_NE(dom.find("title=\"j00000001 web job with a name long enough"), std::string::npos) << "no tooltip";
  EXPECT_NE(dom.find("VIO tracking · 240 features · 1 start · 0 resets"), std::string::npos) << "VIO state missing";

  check_screenshot(chromium, url, 1280, 900, dir, "status_page_1280.png");
  check_screenshot(chromium, url, 390, 1600, dir, "status_page_phone.png");
  app->stop();
}

}  // namespace
}  // namespace emvlio::server::testing
