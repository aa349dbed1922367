// Confinement of a dataset to its roots, entry by entry (issue #15, finding 4), and the
// readers' refusal of anything but regular files, without blocking on a FIFO.
#include "estimator/io/dataset_confinement.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "estimator/io/atomic_file.hpp"

namespace emvlio::io {
namespace {

namespace fs = std::filesystem;

struct Tree {
  std::string root, outside, folder;
};

// root/seq/{imu.csv, lidar/a.pcd}, and a file outside the root.
Tree make_tree(const std::string& name) {
  Tree t;
  const std::string base = std::string(EMVLIO_TEST_OUTPUT_DIR) + "/confinement/" + name;
  fs::remove_all(base);
  t.root = base + "/root";
  t.outside = base + "/outside";
  t.folder = t.root + "/seq";
  fs::create_directories(t.folder + "/lidar");
  fs::create_directories(t.outside);
  std::ofstream(t.folder + "/imu.csv") << "# header\n";
  std::ofstream(t.folder + "/lidar/a.pcd") << "x";
  std::ofstream(t.outside + "/secret") << "root:x:0:0\n";
  return t;
}

std::string refusal(const Tree& t) {
  try {
    check_dataset_confined(t.folder, {t.root});
  } catch (const DatasetConfinementError& e) {
    return e.what();
  }
  return "";
}

TEST(DatasetConfinement, AGoodFolderAndLinksThatStayInsideAreAccepted) {
  Tree t = make_tree("good");
  EXPECT_EQ(refusal(t), "");
  fs::create_directories(t.root + "/shared");
  std::ofstream(t.root + "/shared/b.pcd") << "y";
  fs::create_symlink(t.root + "/shared/b.pcd", t.folder + "/lidar/b.pcd");
  fs::create_directory_symlink(t.root + "/shared", t.folder + "/shared_dir");
  fs::create_directory_symlink(t.folder, t.folder + "/lidar/loop");  // a cycle: walked once
  EXPECT_EQ(refusal(t), "");
}

TEST(DatasetConfinement, EveryEscapeAtAnyDepthIsNamed) {
  {
    Tree t = make_tree("deep_link");
    fs::create_symlink(t.outside + "/secret", t.folder + "/lidar/a2.pcd");
    EXPECT_EQ(refusal(t), "seq/lidar/a2.pcd: is a symlink that leaves the dataset roots");
  }
  {
    Tree t = make_tree("via_linked_dir");  // a linked folder inside the roots that links out
    fs::create_directories(t.root + "/other");
    fs::create_symlink(t.outside + "/secret", t.root + "/other/x.pcd");
    fs::create_directory_symlink(t.root + "/other", t.folder + "/other");
    EXPECT_EQ(refusal(t), "seq/other/x.pcd: is a symlink that leaves the dataset roots");
  }
  {
    Tree t = make_tree("fifo");
    ASSERT_EQ(::mkfifo((t.folder + "/lidar/f.pcd").c_str(), 0600), 0);
    EXPECT_EQ(refusal(t), "seq/lidar/f.pcd: is a FIFO");
  }
  {
    Tree t = make_tree("broken");
    fs::create_symlink(t.root + "/nothing", t.folder + "/imu2.csv");
    EXPECT_EQ(refusal(t), "seq/imu2.csv: is a broken symlink");
  }
  {
    Tree t = make_tree("device");
    fs::create_symlink("/dev/null", t.folder + "/imu.csv.bak");
    EXPECT_NE(refusal(t).find("leaves the dataset roots"), std::string::npos);
  }
  {
    Tree t = make_tree("too_deep");
    std::string d = t.folder;
    for (int i = 0; i < 5; ++i) fs::create_directories(d += "/d");
    ConfinementLimits limits;
    limits.max_depth = 3;
    EXPECT_THROW(check_dataset_confined(t.folder, {t.root}, limits), DatasetConfinementError);
  }
}

TEST(DatasetConfinement, ABagAndItsGroundTruthAreCheckedToo) {
  Tree t = make_tree("bag");
  std::ofstream(t.root + "/run.bag") << "#ROSBAG V2.0\n";
  EXPECT_NO_THROW(check_dataset_confined(t.root + "/run.bag", {t.root}));
  fs::create_symlink(t.outside + "/secret", t.root + "/run.groundtruth.tum");
  EXPECT_THROW(check_dataset_confined(t.root + "/run.bag", {t.root}), DatasetConfinementError);
}

// A FIFO without a writer would block an ifstream forever; read_file refuses it at once.
TEST(ReadFile, RefusesFifosDirectoriesAndMissingFilesWithTheirPath) {
  Tree t = make_tree("read_file");
  const std::string fifo = t.folder + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    (void)read_file(fifo);
    FAIL() << "read a FIFO";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), fifo + ": is a FIFO, not a regular file");
  }
  EXPECT_THROW((void)read_file(t.folder), std::runtime_error);
  EXPECT_THROW((void)read_file(t.folder + "/none"), std::runtime_error);
  EXPECT_THROW(require_regular_file(fifo), std::runtime_error);
  EXPECT_EQ(read_file(t.folder + "/imu.csv"), "# header\n");
}

}  // namespace
}  // namespace emvlio::io
