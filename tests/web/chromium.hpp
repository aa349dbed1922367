#pragma once
// Headless Chromium for the web tests (label web): the DOM after the page settled, and
// screenshots against goldens within a tolerance. EMVLIO_UPDATE_GOLDEN=1 rewrites the goldens;
// on a mismatch the actual image is written next to the test output.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render/png.hpp"

namespace emvlio::server::testing {


inline std::string find_chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

// Runs a command, returns its stdout.
inline std::string run(const std::string& cmd) {
  std::string out;
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  pclose(f);
  return out;
}

inline std::string chromium_cmd(const std::string& chromium, const std::string& profile, const std::string& extra) {
  // Flags from docs/design.md; the virtual-time budget lets fetches and the image finish.
  return chromium + " --headless --no-sandbox --disable-gpu --disable-background-networking"
                    " --disable-component-update --disable-sync --no-first-run --hide-scrollbars"
                    " --force-device-scale-factor=1 --user-data-dir=" + profile +
         " --virtual-time-budget=8000 " + extra + " 2>/dev/null";
}

inline std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// Fraction of pixels whose largest channel difference exceeds `threshold`.
inline double differing_fraction(const render::Image& a, const render::Image& b, int threshold) {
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

// A screenshot of `url` at w x h against tests/web/golden/<name>: at most `max_fraction` of the
// pixels may differ by more than 48 in a channel (antialiasing, run-dependent numbers).
inline void check_screenshot(const std::string& chromium, const std::string& url, int w, int h,
                             const std::string& dir, const std::string& name, double max_fraction = 0.02) {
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
  const double diff = differing_fraction(actual, expected, 48);
  EXPECT_LT(diff, max_fraction) << "screenshot differs from " << golden << " in " << diff * 100
                        << " % of pixels; actual: " << shot;
}

// The page's DOM once its fetches settled (virtual time), in a window of width x height.
inline std::string dump_dom(const std::string& chromium, const std::string& profile, const std::string& url,
                            int width = 1280, int height = 1000) {
  return run(chromium_cmd(chromium, profile, "--window-size=" + std::to_string(width) + "," + std::to_string(height) +
                                                 " --dump-dom '" + url + "'"));
}

}  // namespace emvlio::server::testing
