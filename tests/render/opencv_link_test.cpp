// An executable that links OpenCV (Debian's libopencv_core pulls libGLX.so.0 and
// libGLdispatch.so.0 in) next to OSMesa, as the server binary does: the context must still be
// core profile llvmpipe and render the golden images. (OpenCV as the camera models' oracle:
// tests/vision.)
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>

#include "render/demo_scene.hpp"
#include "render/snapshot_renderer.hpp"
#include "tests/render/test_util.hpp"

namespace emvlio::render {
namespace {

std::string mapped_libraries() {
  std::ifstream maps("/proc/self/maps");
  std::stringstream s;
  s << maps.rdbuf();
  return s.str();
}

TEST(OpenCvAndOsmesa, CoreProfileContextRendersTheGoldenImages) {
  const cv::Mat m = cv::Mat::eye(3, 3, CV_64F);  // really use opencv_core
  EXPECT_EQ(cv::countNonZero(m), 3);
  const std::string maps = mapped_libraries();
  RecordProperty("libGLdispatch_loaded", maps.find("libGLdispatch.so") != std::string::npos ? "yes" : "no");
  RecordProperty("libGLX_loaded", maps.find("libGLX.so") != std::string::npos ? "yes" : "no");
  EXPECT_EQ(maps.find("libGL.so"), std::string::npos) << "libGL must not be linked next to OSMesa";
  EXPECT_EQ(maps.find("libOpenGL.so"), std::string::npos);
  OffscreenContext ctx;
  EXPECT_TRUE(ctx.info().core_profile);
  EXPECT_NE(ctx.info().renderer.find("llvmpipe"), std::string::npos);
  SnapshotRenderer renderer(ctx);
  const Scene scene = make_demo_scene();
  for (const GoldenCase& c : golden_cases()) {
    const std::string failure = testing::check_golden(c.name, renderer.render(scene, c.view).image);
    EXPECT_TRUE(failure.empty()) << failure;
  }
}

}  // namespace
}  // namespace emvlio::render
