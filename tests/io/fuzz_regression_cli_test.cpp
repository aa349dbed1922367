// The bag inputs fuzzing found (issue #22, ../shared/data/fuzz_regressions/) through the real
// `emvlio run --input <bag> --rig <a rig whose topics match>`: exit status 1 with a message
// naming the bag, never a signal (two of them segfaulted it before the bag check).
#include <cstdlib>
#include <filesystem>
#include <string>

#include <sys/wait.h>

#include <gtest/gtest.h>

#include "estimator/common/rig.hpp"
#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"
#include "tests/support/fuzz_rig.hpp"

namespace emvlio {
namespace {

namespace fs = std::filesystem;

const std::string kDir = std::string(EMVLIO_SOURCE_DIR) + "/../shared/data/fuzz_regressions";

// A rig whose topics are the fuzz bag's, as a file.
std::string fuzz_rig_yaml(const std::string& dir) {
  const common::RigParams rig = testing::fuzz_bag_rig();
  const std::string path = dir + "/fuzz_rig.yaml";
  io::write_file_atomically(path, io::params_to_yaml(rig));
  return path;
}

TEST(FuzzRegressionCli, EmvlioRunExitsOneWithAMessageOnEachBag) {
  if (!fs::is_directory(kDir)) GTEST_SKIP() << "fuzz regression inputs absent: " << kDir;
  const std::string dir = std::string(EMVLIO_TEST_OUTPUT_DIR) + "/fuzz_regression_cli";
  fs::create_directories(dir);
  const std::string rig = fuzz_rig_yaml(dir);
  int bags = 0;
  for (const auto& e : fs::directory_iterator(kDir)) {
    const fs::path p = e.path();
    if (p.filename().string().rfind("bag_", 0) != 0) continue;
    ++bags;
    SCOPED_TRACE(p.string());
    const std::string bag = dir + "/" + p.filename().string() + ".bag";  // run wants ".bag"
    fs::copy_file(p, bag, fs::copy_options::overwrite_existing);
    const std::string err = dir + "/" + p.filename().string() + ".err";
    // exec: a signal then ends the process std::system waits for, not a shell child
    const std::string cmd = "exec " + std::string(EMVLIO_BIN) + " run --input " + bag + " --rig " + rig +
                            " --out " + dir + "/out_" + p.filename().string() + " >/dev/null 2>" + err;
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal: " << cmd;
    EXPECT_EQ(WEXITSTATUS(status), 1) << io::read_file(err);
    EXPECT_NE(io::read_file(err).find(bag + ": "), std::string::npos) << io::read_file(err);
  }
  EXPECT_GE(bags, 1);
}

}  // namespace
}  // namespace emvlio
