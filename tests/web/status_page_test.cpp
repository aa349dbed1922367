// The status page in Debian's headless Chromium, against a running test server (fake runner,
// real snapshot renderer): the DOM shows the job list and a loaded snapshot image, and the
// screenshots at 1280 px and at phone width match goldens within a tolerance.
// EMVLIO_UPDATE_GOLDEN=1 rewrites the goldens; on a mismatch the actual image is written
// next to the test output.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "render/png.hpp"
#include "server/snapshot_scene.hpp"
#include "tests/server/test_support.hpp"

namespace emvlio::server::testing {
namespace {

std::string find_chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

// Runs a command, returns its stdout.
std::string run(const std::string& cmd) {
  std::string out;
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  pclose(f);
  return out;
}

std::string chromium_cmd(const std::string& chromium, const std::string& profile, const std::string& extra) {
  // Flags from docs/design.md; the virtual-time budget lets fetches and the image finish.
  return chromium + " --headless --no-sandbox --disable-gpu --disable-background-networking"
                    " --disable-component-update --disable-sync --no-first-run --hide-scrollbars"
                    " --force-device-scale-factor=1 --user-data-dir=" + profile +
         " --virtual-time-budget=8000 " + extra + " 2>/dev/null";
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// Fraction of pixels whose largest channel difference exceeds `threshold`.
double differing_fraction(const render::Image& a, const render::Image& b, int threshold) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) return 1.0;
  std::size_t bad = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      int worst = 0;
      for (int c = 0; c < std::min(a.channels, 3); ++c)
        worst = std::max(worst, std::abs(a.at(x, y)[c] - b.at(x, y)[c]));
      if (worst > threshold) ++bad;
    }
  return static_cast<double>(bad) / (static_cast<double>(a.width) * a.height);
}

void check_screenshot(const std::string& chromium, const std::string& url, int w, int h,
                      const std::string& dir, const std::string& name) {
  const std::string shot = dir + "/" + name;
  std::filesystem::remove(shot);
  run(chromium_cmd(chromium, dir + "/profile-" + name, "--window-size=" + std::to_string(w) + "," +
                                                           std::to_string(h) + " --screenshot=" + shot +
                                                           " '" + url + "'"));
  ASSERT_TRUE(std::filesystem::exists(shot)) << "chromium wrote no screenshot";
  const render::Image actual = render::decode_png(read_bytes(shot));
  EXPECT_EQ(actual.width, w);
  const std::string golden = std::string(EMVLIO_SOURCE_DIR) + "/tests/web/golden/" + name;
  if (std::getenv("EMVLIO_UPDATE_GOLDEN") || !std::filesystem::exists(golden)) {
    std::filesystem::create_directories(std::filesystem::path(golden).parent_path());
    std::filesystem::copy_file(shot, golden, std::filesystem::copy_options::overwrite_existing);
    if (!std::getenv("EMVLIO_UPDATE_GOLDEN")) FAIL() << "no golden yet: wrote " << golden;
    return;
  }
  const render::Image expected = render::decode_png(read_bytes(golden));
  // Text antialiasing and the run-dependent numbers (real-time factor) may differ a little.
  const double diff = differing_fraction(actual, expected, 48);
  EXPECT_LT(diff, 0.02) << "screenshot differs from " << golden << " in " << diff * 100
                        << " % of pixels; actual: " << shot;
}

TEST(WebStatusPage, RendersJobListAndSnapshotInHeadlessChromium) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium not installed (scripts/install-deps --with-browser)";
  const std::string dir = test_dir("web");
  auto app = start_server(test_params(dir), std::make_unique<FakeRunner>(),
                          make_snapshot_render_factory(render::RenderParams{}));
  httplib::Client cli(app->base_url());
  auto r = cli.Post("/api/jobs", R"({"input": {"scenario": "ci_fake"}, "name": "web"})", "application/json");
  ASSERT_EQ(r->status, 202);
  const std::string id = id_of(r->body);
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, [](const std::string& b) { return state_of(b) == "completed"; }));
  const std::string url = app->base_url() + "/?once=1#job=" + id;

  const std::string dom = run(chromium_cmd(chromium, dir + "/profile-dom", "--dump-dom '" + url + "'"));
  EXPECT_NE(dom.find("data-ready=\"1\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("<tr data-id=\"" + id + "\""), std::string::npos) << "job row missing";
  EXPECT_NE(dom.find("class=\"state completed\""), std::string::npos);
  EXPECT_NE(dom.find("aria-valuenow=\"100\""), std::string::npos);
  EXPECT_NE(dom.find("data-loaded=\"1\""), std::string::npos) << "snapshot image did not load";
  EXPECT_NE(dom.find("trajectory.tum"), std::string::npos) << "download links missing";
  EXPECT_NE(dom.find("light ok"), std::string::npos) << "camera light missing";
  EXPECT_NE(dom.find("VIO tracking · 240 features · 1 start · 0 resets"), std::string::npos) << "VIO state missing";

  check_screenshot(chromium, url, 1280, 900, dir, "status_page_1280.png");
  check_screenshot(chromium, url, 390, 1600, dir, "status_page_phone.png");
  app->stop();
}

}  // namespace
}  // namespace emvlio::server::testing
