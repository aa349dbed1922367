// The bag check (bag::validate_bag, issue #22) on bags from our writer with one field
// corrupted at a time: each gives an error naming the file, the byte offset and the fault,
// before rosbag reads anything. And check_layout on hand-serialized messages.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/bag_format.hpp"
#include "estimator/io/config.hpp"
#include "estimator/io/ros_bag.hpp"
#include "estimator/io/sequence_open.hpp"
#include "sequence_fixtures.hpp"

namespace emvlio::io {
namespace {

using namespace testing;

// Three IMU messages with frame_id "imu_link_frame", in one uncompressed chunk.
std::string small_bag() {
  // One file per test: CTest runs the tests of this file as parallel processes.
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string path = scratch_dir("validate_small_" + test) + ".bag";
  ros::BagWriter w(path);
  for (int i = 0; i < 3; ++i) {
    ros::Imu m;
    m.header.stamp = 1000 + i;
    m.header.frame_id = "imu_link_frame";
    w.write("/imu", 1000 + i, m);
  }
  w.close();
  return read_file(path);
}

void put_u32(std::string& bytes, std::size_t at, std::uint32_t v) { std::memcpy(&bytes[at], &v, 4); }

// The offset of the 4 bytes after the n-th (0-based) occurrence of `what`.
std::size_t after(const std::string& bytes, const std::string& what, int n = 0) {
  std::size_t at = bytes.find(what);
  for (int k = 0; k < n && at != std::string::npos; ++k) at = bytes.find(what, at + 1);
  EXPECT_NE(at, std::string::npos) << what;
  return at + what.size();
}

// Writes the bytes to a file and returns validate_bag's message ("" when it passes).
std::string check(const std::string& bytes, const std::string& name) {
  const std::string path = scratch_dir(name) + ".bag";
  write_file_atomically(path, bytes);
  try {
    bag::validate_bag(path, ros::checked_types());
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
    return what;
  }
  return "";
}

void expect_has(const std::string& msg, const std::vector<std::string>& parts) {
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

TEST(BagValidate, OurWritersBagPasses) {
  EXPECT_EQ(check(small_bag(), "v_good"), "");
  const std::string path = scratch_dir("v_summary") + ".bag";
  write_file_atomically(path, small_bag());
  const auto s = bag::validate_bag(path, {});
  EXPECT_EQ(s.connections, 1u);
  EXPECT_EQ(s.chunks, 1u);
  EXPECT_EQ(s.messages, 3u);
}

TEST(BagValidate, BagHeaderCountsMustMatchTheRecords) {
  std::string b = small_bag();
  put_u32(b, after(b, "conn_count="), 2);
  expect_has(check(b, "v_conn"), {"record at byte", "connection record 2 of the 2 the bag header states", "found op 6"});
  b = small_bag();
  put_u32(b, after(b, "chunk_count="), 0);
  expect_has(check(b, "v_chunk"), {"bytes after the last of the 0 chunk infos"});
  b = small_bag();
  std::memset(&b[after(b, "index_pos=")], 0, 8);
  expect_has(check(b, "v_unindexed"), {"has no index", "rosbag reindex"});
}

TEST(BagValidate, LengthsPastTheirContainerAreRefused) {
  std::string b = small_bag();
  put_u32(b, 13, 0x7fffffff);  // the bag header's header_len
  expect_has(check(b, "v_hlen"), {"record at byte 13:", "header length 2147483647"});
  b = small_bag();
  put_u32(b, after(b, "op=\x03") - 4 - 4, 1000);  // the op field's field_len (3 -> 1000)
  expect_has(check(b, "v_field"), {"field length 1000 runs past its header"});
  b = small_bag();
  const std::size_t size_at = after(b, "size=");  // the chunk's uncompressed size
  std::uint32_t size = 0;
  std::memcpy(&size, &b[size_at], 4);
  put_u32(b, size_at, size + 1);
  expect_has(check(b, "v_size"), {"uncompressed chunk states size"});
}

TEST(BagValidate, MessageArrayLengthsMustFitTheMessage) {
  std::string b = small_bag();
  const std::size_t len_at = b.find(std::string("\x0e\0\0\0imu_link_frame", 18));
  ASSERT_NE(len_at, std::string::npos);
  put_u32(b, len_at, 0xfffffff0u);  // frame_id of the first Imu: 4 GB
  expect_has(check(b, "v_frame"), {"chunk at byte", "record at chunk byte",
                                   "sensor_msgs/Imu message on /imu", "header.frame_id states"});
}

TEST(BagValidate, WhatRosbagReadsTooNamesTheBagThroughOpenBag) {
  std::string b = small_bag();
  put_u32(b, after(b, "conn_count="), 7);
  const std::string path = scratch_dir("v_open") + ".bag";
  write_file_atomically(path, b);
  common::RigParams rig;
  rig.imu.topic = "/imu";
  try {
    open_bag(path, rig);
    ADD_FAILURE() << "opened a bag whose header states 7 connections";
  } catch (const std::runtime_error& e) {
    expect_has(e.what(), {path + ": record at byte", "connection record 2 of the 7"});
  }
}

// The cost quoted in docs/FORMATS.md: validating against decoding the largest bag the tests
// write (SequenceRoundTrip.NewerCollegeLayoutBag's). Timing, so not in the default run:
//   tests/emvlio_io_sequence_tests && tests/emvlio_io_bag_tests
//     --gtest_also_run_disabled_tests --gtest_filter='*Cost*'
TEST(BagValidate, DISABLED_CostAgainstDecodingTheLargestTestBag) {
  const std::string bag = std::string(EMVLIO_TEST_OUTPUT_DIR) + "/io_sequence/ncd.bag";
  if (!std::filesystem::exists(bag)) GTEST_SKIP() << "run the sequence tests first: " << bag;
  const auto rig = load_params_file<common::RigParams>(std::string(EMVLIO_SOURCE_DIR) +
                                                       "/config/rigs/ncd_multi.yaml");
  auto seconds = [](auto&& f, int reps) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
  };
  const double check = seconds([&] { bag::validate_bag(bag, ros::checked_types()); }, 20);
  const double read = seconds([&] { read_all(*open_bag(bag, rig)); }, 5);  // includes a check
  std::printf("%s: %ju bytes, validate %.2f ms, open_bag + read all %.2f ms (%.1f %%)\n",
              bag.c_str(), static_cast<std::uintmax_t>(std::filesystem::file_size(bag)),
              check * 1e3, read * 1e3, 100 * check / read);
  EXPECT_LT(check, read);
}

std::vector<std::uint8_t> u32s(std::initializer_list<std::uint32_t> vs) {
  std::vector<std::uint8_t> out;
  for (auto v : vs)
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
  return out;
}

TEST(MessageLayout, CompressedImageCountsAreCheckedAgainstTheBytesLeft) {
  // header (seq, sec, nsec, frame_id ""), format "png", data of 2 bytes
  auto m = u32s({0, 1, 2, 0, 3});
  m.insert(m.end(), {'p', 'n', 'g'});
  const auto data = u32s({2});
  m.insert(m.end(), data.begin(), data.end());
  m.insert(m.end(), {7, 8});
  EXPECT_NO_THROW(bag::check_layout(bag::Layout::kCompressedImage, m.data(), m.size()));
  m.push_back(0);
  EXPECT_THROW(bag::check_layout(bag::Layout::kCompressedImage, m.data(), m.size()), std::runtime_error);
  m.pop_back();
  m[m.size() - 6] = 3;  // data count 3, two bytes left
  try {
    bag::check_layout(bag::Layout::kCompressedImage, m.data(), m.size());
    ADD_FAILURE() << "a data count past the message passed";
  } catch (const std::runtime_error& e) {
    expect_has(e.what(), {"CompressedImage data states 3", "2 left"});
  }
}

TEST(MessageLayout, PointCloud2FieldCountIsBoundedBeforeTheFieldsAreRead) {
  auto m = u32s({0, 0, 0, 0, 1, 5, 0x10000000});  // header, height 1, width 5, 2^28 fields
  try {
    bag::check_layout(bag::Layout::kPointCloud2, m.data(), m.size());
    ADD_FAILURE() << "2^28 fields in 28 bytes passed";
  } catch (const std::runtime_error& e) {
    expect_has(e.what(), {"PointCloud2 fields states 268435456"});
  }
}

}  // namespace
}  // namespace emvlio::io
