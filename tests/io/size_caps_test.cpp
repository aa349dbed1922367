// Sizes a file states are checked against the bytes it has and the configured caps before
// anything of that size is allocated (issue #22): PCD POINTS and binary_compressed raw size,
// PLY element counts, the width x height of a PNG or JPEG.
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "estimator/io/image_codec.hpp"
#include "estimator/io/point_cloud_io.hpp"
#include "estimator/io/point_fields.hpp"
#include "sequence_fixtures.hpp"

namespace emvlio::io {
namespace {

using namespace testing;

std::string pcd_header(const std::string& points, const std::string& data) {
  return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + points +
         "\nHEIGHT 1\nPOINTS " + points + "\nDATA " + data + "\n";
}

void put_u32(std::string& s, std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); }

TEST(SizeCaps, PcdBinaryCompressedRawSizeMustComeFromItsLzfBytes) {
  // 300 million points x 12 bytes = 3.6 GB stated raw size, 4 LZF bytes
  std::string pcd = pcd_header("300000000", "binary_compressed");
  put_u32(pcd, 4);
  put_u32(pcd, 3600000000u);
  pcd += "abcd";
  PointCloudReadOptions o;
  o.max_points = 400'000'000;
  o.max_data_bytes = std::uint64_t{4} << 30;
  expect_error([&] { parse_pcd(pcd, "huge.pcd", o); }, {"huge.pcd", "cannot come from 4 LZF bytes"});
  expect_error([&] { parse_pcd(pcd, "huge.pcd"); }, {"huge.pcd:9", "POINTS 300000000", "cap"});
  EXPECT_THROW(detail::lzf_decompress(reinterpret_cast<const std::uint8_t*>("ab"), 2, 1000),
               std::runtime_error);
}

TEST(SizeCaps, PcdPointsBeyondTheCapsOrTheBytesLeft) {
  PointCloudReadOptions o;
  o.max_points = 10;
  expect_error([&] { parse_pcd(pcd_header("11", "binary"), "p.pcd", o); },
               {"p.pcd:9", "POINTS 11 exceeds the cap of 10"});
  o.max_points = 1000;
  o.max_data_bytes = 100;
  expect_error([&] { parse_pcd(pcd_header("9", "binary"), "b.pcd", o); },
               {"b.pcd:9", "9 x 12 bytes exceeds the cap of 100"});
  expect_error([&] { parse_pcd(pcd_header("4000000000", "ascii") + "1 2 3\n", "a.pcd"); },
               {"a.pcd"});
  EXPECT_EQ(parse_pcd(pcd_header("1", "ascii") + "1 2 3", "last_line.pcd").points.size(), 1u);
}

TEST(SizeCaps, PlyElementCountsBeyondTheBytesLeftOrTheCap) {
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex ";
  const std::string props = "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  expect_error([&] { parse_ply(head + "50000000" + props + std::string(24, '\0'), "v.ply"); },
               {"v.ply:3", "truncated: element vertex 50000000", "24 bytes"});
  expect_error([&] {
    parse_ply("ply\nformat ascii 1.0\nelement face 3000000000\nproperty list uchar int i\n"
              "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
              "end_header\n3 0 0 0\n1 2 3\n", "f.ply");
  }, {"f.ply:3", "element face 3000000000"});
  PointCloudReadOptions o;
  o.max_points = 1;
  expect_error([&] { parse_ply(head + "2" + props + std::string(24, '\0'), "c.ply", o); },
               {"c.ply:3", "exceeds the cap of 1 points"});
  EXPECT_EQ(parse_ply(head + "2" + props + std::string(24, '\0'), "ok.ply").points.size(), 2u);
}

TEST(SizeCaps, ImageSizeIsReadFromTheHeaderAndCappedBeforeDecoding) {
  const GreyImage small{7, 5, std::vector<std::uint8_t>(35, 3)};
  const auto png = encode_png(small);
  const ImageSize s = stated_image_size(png.data(), png.size());
  EXPECT_EQ(s.width, 7u);
  EXPECT_EQ(s.height, 5u);
  std::vector<std::uint8_t> jpg;
  ASSERT_TRUE(cv::imencode(".jpg", cv::Mat(5, 7, CV_8UC1, cv::Scalar(3)), jpg));
  const ImageSize j = stated_image_size(jpg.data(), jpg.size());
  EXPECT_EQ(j.width, 7u);
  EXPECT_EQ(j.height, 5u);
  EXPECT_EQ(decode_grey(png.data(), png.size(), 35).width, 7);
  expect_error([&] { decode_grey(png.data(), png.size(), 34); }, {"7x5", "cap of 34"});
  auto huge = png;  // IHDR width and height: 65535 x 65535
  for (std::size_t k : {18u, 19u, 22u, 23u}) huge[k] = 0xff;
  expect_error([&] { decode_grey(huge.data(), huge.size()); }, {"65535x65535", "cap"});
  const std::uint8_t bmp[] = {'B', 'M', 0, 0, 0, 0};
  expect_error([&] { decode_grey(bmp, sizeof bmp); }, {"not a PNG or JPEG"});
}

}  // namespace
}  // namespace emvlio::io
