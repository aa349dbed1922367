// The worker's Landlock sandbox (issue #15, deliver 4) in a real child process: after
// confine_worker() it reads beneath its read-only paths only, writes beneath its read-write
// paths only, and a symlink from inside to outside is refused by the kernel at open().
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "server/worker_sandbox.hpp"

namespace emvlio::server {
namespace {

namespace fs = std::filesystem;

bool can_read(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) close(fd);
  return fd >= 0;
}

bool can_create(const std::string& path) {
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd >= 0) close(fd);
  return fd >= 0;
}

TEST(WorkerSandbox, ReadsAndWritesOnlyWhereAllowedAndSymlinksOutAreRefused) {
  const fs::path dir = fs::path(EMVLIO_TEST_OUTPUT_DIR) / "worker_sandbox";
  fs::remove_all(dir);
  for (const char* d : {"roots/seq", "job", "outside"}) fs::create_directories(dir / d);
  std::ofstream(dir / "roots/seq/imu.csv") << "# stamp\n";
  std::ofstream(dir / "outside/secret") << "SECRET\n";
  fs::create_symlink(dir / "outside/secret", dir / "roots/seq/link.csv");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const SandboxResult r = confine_worker({(dir / "roots").string()}, {(dir / "job").string()});
    if (!r.confined) _exit(100);  // no Landlock here
    int failures = 0;
    failures |= can_read((dir / "roots/seq/imu.csv").string()) ? 0 : 1;
    failures |= can_read((dir / "roots/seq/link.csv").string()) ? 2 : 0;   // resolves outside
    failures |= can_read((dir / "outside/secret").string()) ? 4 : 0;
    failures |= can_create((dir / "job/out.tum").string()) ? 0 : 8;
    failures |= can_create((dir / "roots/seq/new.csv").string()) ? 16 : 0;  // roots are read-only
    failures |= can_create((dir / "outside/new").string()) ? 32 : 0;
    _exit(failures);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 100) GTEST_SKIP() << "this kernel has no Landlock: the sandbox is off";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "bits: 1 read inside, 2 read via symlink out, 4 read outside, "
                                       "8 write job dir, 16 write roots, 32 write outside";
  EXPECT_FALSE(fs::exists(dir / "roots/seq/new.csv"));
  EXPECT_TRUE(fs::exists(dir / "job/out.tum"));
}

}  // namespace
}  // namespace emvlio::server
