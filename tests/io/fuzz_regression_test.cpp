// The inputs fuzzing found (issue #22, ../shared/data/fuzz_regressions/, read where they are,
// never copied into the repository), replayed through the fuzz targets' own bodies
// (tests/fuzz/fuzz_inputs.cpp): each must give a clean error, never a crash or a multi-GB
// allocation. fuzz_regression_cli_test.cpp runs the bags through `emvlio run`.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/wait.h>

#include <gtest/gtest.h>

#include "estimator/io/atomic_file.hpp"
#include "tests/fuzz/fuzz_inputs.hpp"

namespace emvlio {
namespace {

namespace fs = std::filesystem;

const std::string kDir = std::string(EMVLIO_SOURCE_DIR) + "/../shared/data/fuzz_regressions";

std::string out_dir(const std::string& name) {
  const std::string d = std::string(EMVLIO_TEST_OUTPUT_DIR) + "/fuzz_regression/" + name;
  fs::create_directories(d);
  return d;
}

// The reproducers whose name starts with prefix, sorted.
std::vector<fs::path> inputs(const std::string& prefix) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kDir))
    if (e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

const std::uint8_t* bytes_of(const std::string& s) {
  return reinterpret_cast<const std::uint8_t*>(s.data());
}

#define SKIP_WITHOUT_REGRESSIONS()                                                     \
  if (!fs::is_directory(kDir)) GTEST_SKIP() << "fuzz regression inputs absent: " << kDir

TEST(FuzzRegression, EveryFileBelongsToATarget) {
  SKIP_WITHOUT_REGRESSIONS();
  for (const auto& e : fs::directory_iterator(kDir)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "README.md" || name.rfind("bag_", 0) == 0 || name.rfind("pcd_", 0) == 0)
        << name << " has no test: name it after its fuzz target";
  }
}

TEST(FuzzRegression, BagInputsAreRejectedWithTheFileAndWhatIsWrong) {
  SKIP_WITHOUT_REGRESSIONS();
  const auto bags = inputs("bag_");
  ASSERT_FALSE(bags.empty());
  const std::string dir = out_dir("bag_input");
  for (const auto& p : bags) {
    SCOPED_TRACE(p.string());
    const std::string bytes = io::read_file(p.string());
    const fuzz::Result r = fuzz::bag_input(bytes_of(bytes), bytes.size(), dir);
    RecordProperty(p.filename().string(), r.error);  // in --gtest_output=xml, for the docs
    EXPECT_EQ(r.outcome, fuzz::Outcome::kRejected);
    EXPECT_NE(r.error.find(dir + "/emvlio_fuzz_"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("byte"), std::string::npos) << "no record offset: " << r.error;
  }
}

TEST(FuzzRegression, PointCloudInputsAreRejected) {
  SKIP_WITHOUT_REGRESSIONS();
  const auto clouds = inputs("pcd_");
  ASSERT_FALSE(clouds.empty());
  for (const auto& p : clouds) {
    SCOPED_TRACE(p.string());
    const std::string bytes = io::read_file(p.string());
    const fuzz::Result r = fuzz::point_cloud_input(bytes_of(bytes), bytes.size());
    RecordProperty(p.filename().string(), r.error);  // in --gtest_output=xml, for the docs
    EXPECT_EQ(r.outcome, fuzz::Outcome::kRejected);
    EXPECT_NE(r.error.find("fuzz.pcd"), std::string::npos) << r.error;
  }
}

// The fuzz targets' seed inputs parse and round-trip (the bodies throw RoundTripFailure else).
TEST(FuzzRegression, ValidInputsParseAndRoundTrip) {
  const std::string dir = out_dir("valid");
  const std::uint8_t no_edits[] = {0};  // not "#ROSBAG": the seed bag, unedited
  EXPECT_EQ(fuzz::bag_input(no_edits, 1, dir).outcome, fuzz::Outcome::kParsed);
  // A corpus file is a fuzz input already: its first byte picks the parser and options.
  // ply_binary's options byte asks for times in seconds, which puts its times out of range.
  int parsed = 0;
  for (const auto& e : fs::directory_iterator(std::string(EMVLIO_SOURCE_DIR) +
                                              "/tests/fuzz/corpus/point_cloud")) {
    const std::string input = io::read_file(e.path().string());
    const auto r = fuzz::point_cloud_input(bytes_of(input), input.size());
    if (r.outcome == fuzz::Outcome::kParsed) ++parsed;
    else EXPECT_NE(r.error.find("fuzz.p"), std::string::npos) << r.error;
  }
  EXPECT_EQ(parsed, 3);
}

}  // namespace
}  // namespace emvlio
