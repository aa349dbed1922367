// The batch contract's receipt (issue #18): SHA-256 against FIPS 180-4's examples and against
// coreutils' sha256sum on random files of every length around the block boundaries, and the
// manifest listing exactly the folder's regular files.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "runner/run_manifest.hpp"
#include "runner/sha256.hpp"

namespace emvlio::runner {
namespace {

namespace fs = std::filesystem;

std::string command_output(const std::string& cmd) {
  std::string out;
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, f)) out += buf;
  pclose(f);
  return out;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(EMVLIO_TEST_OUTPUT_DIR) / "runner" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Sha256, FipsExamples) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  Sha256 h;  // a million 'a', fed in uneven pieces
  const std::string piece(997, 'a');
  std::size_t left = 1000000;
  while (left) {
    const std::size_t n = std::min(left, piece.size());
    h.update(piece.data(), n);
    left -= n;
  }
  EXPECT_EQ(to_hex(h.finish()), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, EqualsSha256sumAroundTheBlockBoundaries) {
  if (std::system("command -v sha256sum > /dev/null") != 0) GTEST_SKIP() << "no sha256sum";
  const fs::path dir = scratch("sha256");
  std::mt19937 rng(11);
  for (std::size_t n : {1ul, 55ul, 56ul, 57ul, 63ul, 64ul, 65ul, 119ul, 120ul, 128ul, 65535ul, 65536ul, 200001ul}) {
    std::string bytes(n, '\0');
    for (auto& c : bytes) c = static_cast<char>(rng());
    const fs::path file = dir / ("f" + std::to_string(n));
    std::ofstream(file, std::ios::binary) << bytes;
    const std::string oracle = command_output("sha256sum " + file.string()).substr(0, 64);
    EXPECT_EQ(sha256_file_hex(file.string()), oracle) << n;
    EXPECT_EQ(sha256_hex(bytes), oracle) << n;
  }
  EXPECT_THROW(sha256_file_hex((dir / "missing").string()), std::runtime_error);
}

TEST(RunManifest, ListsTheFolderRegularFilesButItself) {
  const fs::path dir = scratch("manifest");
  std::ofstream(dir / "b.txt") << "second";
  std::ofstream(dir / "a.txt") << "first";
  fs::create_directories(dir / "sub");
  fs::create_symlink(dir / "a.txt", dir / "link.txt");
  const std::string path = (dir / "manifest.json").string();
  write_manifest(path, dir.string(), {true, 0, ""});
  write_manifest(path, dir.string(), {true, 0, ""});  // again: it must not list itself
  const auto j = nlohmann::json::parse(std::ifstream(path));
  EXPECT_EQ(j["format"], "emvlio-run-manifest");
  EXPECT_EQ(j["status"], "completed");
  ASSERT_EQ(j["files"].size(), 2u);
  EXPECT_EQ(j["files"][0]["name"], "a.txt");
  EXPECT_EQ(j["files"][0]["bytes"], 5);
  EXPECT_EQ(j["files"][0]["sha256"], sha256_hex("first"));
  EXPECT_EQ(j["files"][1]["name"], "b.txt");
  write_manifest(path, dir.string(), {false, 1, "the estimator gave up: diverged"});
  const auto failed = nlohmann::json::parse(std::ifstream(path));
  EXPECT_EQ(failed["status"], "failed");
  EXPECT_EQ(failed["exit_code"], 1);
  EXPECT_EQ(failed["failure"], "the estimator gave up: diverged");
}

}  // namespace
}  // namespace emvlio::runner
