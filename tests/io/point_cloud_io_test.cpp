#include "estimator/io/point_cloud_io.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/point_fields.hpp"
#include "sequence_fixtures.hpp"

namespace emvlio::io {
namespace {

using testing::expect_error;

const std::string kReal = EMVLIO_SHARED_DATA_DIR;

bool exists(const std::string& p) { return std::filesystem::exists(p); }

template <class T>
T raw_at(const std::string& bytes, std::size_t off) {
  T v;
  std::memcpy(&v, bytes.data() + off, sizeof(T));
  return v;
}

// Finds the byte offset just past the line starting with `key` (the end of a text header).
std::size_t after_line(const std::string& bytes, const std::string& key) {
  const auto at = bytes.find("\n" + key);
  return bytes.find('\n', at + 1) + 1;
}

TEST(PointCloudIo, RealOusterFrameLoadsWithTimeAndRing) {
  const std::string path = kReal + "/ouster_os0_128/frame_0000.pcd";
  if (!exists(path)) GTEST_SKIP() << "real data absent: " << path;
  const PointCloudData c = read_pcd(path);
  ASSERT_EQ(c.points.size(), 97299u);
  EXPECT_TRUE(c.has_time);
  EXPECT_TRUE(c.has_ring);
  EXPECT_TRUE(c.has_intensity);
  // Oracle: the file's records read by hand (x y z intensity F4, t U4, ring U2, range U4).
  const std::string bytes = read_file(path);
  const std::size_t data = after_line(bytes, "DATA");
  constexpr std::size_t kStep = 26;
  ASSERT_EQ(bytes.size() - data, 97299 * kStep);
  std::vector<bool> ring_seen(128, false);
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const std::size_t r = data + i * kStep;
    const auto& p = c.points[i];
    ASSERT_EQ(p.x, raw_at<float>(bytes, r));
    ASSERT_EQ(p.z, raw_at<float>(bytes, r + 8));
    ASSERT_EQ(p.intensity, raw_at<float>(bytes, r + 12));
    ASSERT_EQ(static_cast<std::uint32_t>(p.time_offset_ns), raw_at<std::uint32_t>(bytes, r + 16));
    ASSERT_EQ(p.ring, raw_at<std::uint16_t>(bytes, r + 20));
    ASSERT_LT(p.ring, 128);
    ring_seen[p.ring] = true;
  }
  for (int ring = 0; ring < 128; ++ring) EXPECT_TRUE(ring_seen[ring]) << "ring " << ring;
  common::LidarScan scan;
  scan.points = c.points;
  // One 10 Hz sweep: the latest point is a little under 100 ms after the first.
  EXPECT_GT(scan.end_offset_ns(), 90'000'000);
  EXPECT_LT(scan.end_offset_ns(), 100'000'000);
}

TEST(PointCloudIo, RealAsciiPcdLoads) {
  const std::string path = kReal + "/lidar_camera/0.pcd";
  if (!exists(path)) GTEST_SKIP() << "real data absent: " << path;
  const PointCloudData c = read_point_cloud(path);
  ASSERT_EQ(c.points.size(), 78238u);
  EXPECT_TRUE(c.has_intensity);
  EXPECT_FALSE(c.has_time);
  EXPECT_EQ(c.points[0].x, 21.647913f);
  EXPECT_EQ(c.points[0].y, 0.19822195f);
  EXPECT_EQ(c.points[0].z, -1.8524752f);
  EXPECT_EQ(c.points[0].intensity, 11.f);
}

TEST(PointCloudIo, RealPlyScansLoad) {
  for (const auto& [name, n] : {std::pair<std::string, std::size_t>{"source", 69792},
                                {"target", 69088}}) {
    const std::string path = kReal + "/scan_pair/" + name + ".ply";
    if (!exists(path)) GTEST_SKIP() << "real data absent: " << path;
    const PointCloudData c = read_point_cloud(path);
    ASSERT_EQ(c.points.size(), n);
    EXPECT_TRUE(c.has_intensity) << "scalar_intensity is read as intensity";
    const std::string bytes = read_file(path);
    const std::size_t data = after_line(bytes, "end_header");
    ASSERT_EQ(bytes.size() - data, n * 16);
    for (std::size_t i = 0; i < n; i += 997) {
      EXPECT_EQ(c.points[i].x, raw_at<float>(bytes, data + i * 16));
      EXPECT_EQ(c.points[i].y, raw_at<float>(bytes, data + i * 16 + 4));
      EXPECT_EQ(c.points[i].intensity, raw_at<float>(bytes, data + i * 16 + 12));
    }
  }
}

PointCloudData random_cloud(std::size_t n, bool colours, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-80.f, 80.f);
  PointCloudData c;
  c.has_intensity = c.has_time = c.has_ring = true;
  for (std::size_t i = 0; i < n; ++i) {
    common::LidarPoint p;
    p.x = u(rng);
    p.y = u(rng) * 1e-3f;
    p.z = u(rng) * 1e3f;
    p.intensity = std::abs(u(rng));
    p.time_offset_ns = static_cast<std::int32_t>(rng() % 200'000'000) - 1'000'000;
    p.ring = static_cast<std::uint16_t>(rng() % 128);
    c.points.push_back(p);
    if (colours)
      c.colors.push_back({static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng()),
                          static_cast<std::uint8_t>(rng())});
  }
  // Repeated points give LZF something to back-reference.
  for (std::size_t i = 0; i < n / 4; ++i) {
    c.points.push_back(c.points[i]);
    if (colours) c.colors.push_back(c.colors[i]);
  }
  return c;
}

void expect_same(const PointCloudData& a, const PointCloudData& b, const std::string& what) {
  ASSERT_EQ(a.points.size(), b.points.size()) << what;
  ASSERT_EQ(a.colors, b.colors) << what;
  EXPECT_EQ(a.has_intensity, b.has_intensity) << what;
  EXPECT_EQ(a.has_time, b.has_time) << what;
  EXPECT_EQ(a.has_ring, b.has_ring) << what;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const auto &p = a.points[i], &q = b.points[i];
    ASSERT_TRUE(p.x == q.x && p.y == q.y && p.z == q.z && p.intensity == q.intensity &&
                p.time_offset_ns == q.time_offset_ns && p.ring == q.ring)
        << what << " point " << i;
  }
}

TEST(PointCloudIo, EveryFormatRoundTripsExactly) {
  for (bool colours : {false, true}) {
    const PointCloudData c = random_cloud(3000, colours, colours ? 7 : 8);
    const std::string tag = colours ? " (colours)" : "";
    for (auto f : {PcdFormat::kAscii, PcdFormat::kBinary, PcdFormat::kBinaryCompressed})
      expect_same(c, parse_pcd(pcd_bytes(c, f), "mem.pcd"), "pcd " + std::to_string(int(f)) + tag);
    for (auto f : {PlyFormat::kAscii, PlyFormat::kBinaryLittleEndian})
      expect_same(c, parse_ply(ply_bytes(c, f), "mem.ply"), "ply " + std::to_string(int(f)) + tag);
  }
}

TEST(PointCloudIo, FilesRoundTripThroughDisk) {
  const std::string dir = std::string(EMVLIO_TEST_OUTPUT_DIR) + "/point_cloud_io";
  std::filesystem::create_directories(dir);
  const PointCloudData c = random_cloud(500, false, 3);
  write_pcd(dir + "/a.pcd", c, PcdFormat::kBinaryCompressed);
  write_ply(dir + "/a.PLY", c);
  expect_same(c, read_point_cloud(dir + "/a.pcd"), "pcd file");
  expect_same(c, read_point_cloud(dir + "/a.PLY"), "ply file");
}

TEST(PointCloudIo, CompressedPcdIsSmallerOnRepetitiveData) {
  PointCloudData c;
  c.points.assign(5000, common::LidarPoint{1.f, 2.f, 3.f, 0.f, 0, 0});
  EXPECT_LT(pcd_bytes(c, PcdFormat::kBinaryCompressed).size() * 20,
            pcd_bytes(c, PcdFormat::kBinary).size());
}

TEST(Lzf, HandBuiltStreamDecodes) {
  // "abc" as a 3-literal run (control 2), then a back-reference of length 1 + 2 = 3 at
  // distance 2 + 1 = 3: "abcabc". Then length 7 + 1 + 2 = 10 at distance 1 (overlapping): "c"x10.
  const std::uint8_t in[] = {2, 'a', 'b', 'c', (1 << 5) | 0, 2, (7 << 5) | 0, 1, 0};
  const auto out = detail::lzf_decompress(in, sizeof(in), 16);
  EXPECT_EQ(std::string(out.begin(), out.end()), "abcabccccccccccc");
  EXPECT_THROW(detail::lzf_decompress(in, sizeof(in), 15), std::runtime_error);
  const std::uint8_t bad_ref[] = {0, 'a', (1 << 5) | 0, 5};
  EXPECT_THROW(detail::lzf_decompress(bad_ref, sizeof(bad_ref), 4), std::runtime_error);
  const std::uint8_t short_run[] = {5, 'a'};
  EXPECT_THROW(detail::lzf_decompress(short_run, sizeof(short_run), 6), std::runtime_error);
}

TEST(Lzf, CompressThenDecompressIsIdentity) {
  std::mt19937 rng(5);
  for (std::size_t n : {0u, 1u, 2u, 3u, 31u, 32u, 33u, 300u, 70000u}) {
    std::vector<std::uint8_t> data(n);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng() % 4);  // low entropy: many refs
    const auto packed = detail::lzf_compress(data.data(), data.size());
    EXPECT_EQ(detail::lzf_decompress(packed.data(), packed.size(), n), data) << n;
  }
}

std::string header(const std::string& fields, const std::string& size, const std::string& type,
                   const std::string& count, int w, int h, const std::string& data) {
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type + "\nCOUNT " +
         count + "\nWIDTH " + std::to_string(w) + "\nHEIGHT " + std::to_string(h) +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(w * h) + "\nDATA " + data + "\n";
}

TEST(PointCloudIo, PcdCountsPaddingOrganizedNanAndTimeScale) {
  // Padding field "_" of 3 floats, a float-seconds time field, an organized 2x2 with one NaN.
  PointCloudReadOptions o;
  o.field_time = "time";
  o.time_scale_to_ns = 1e9;
  const std::string text = header("x y z _ time ring", "4 4 4 4 8 1", "F F F F F U", "1 1 1 3 1 1", 2,
                                  2, "ascii") +
                           "1 2 3 9 9 9 0.05 7\n"
                           "nan nan nan 0 0 0 0 0\n"
                           "4 5 6 0 0 0 -0.001 1\n"
                           "0 0 1 0 0 0 0 2\n";
  const auto c = parse_pcd(text, "org.pcd", o);
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.dropped_non_finite, 1);
  EXPECT_EQ(c.width, 2u);
  EXPECT_EQ(c.height, 2u);
  EXPECT_EQ(c.points[0].time_offset_ns, 50'000'000);
  EXPECT_EQ(c.points[1].time_offset_ns, -1'000'000);
  EXPECT_EQ(c.points[1].ring, 1);
  EXPECT_EQ(c.points[1].x, 4.f);
  EXPECT_FALSE(c.has_intensity);
}

TEST(PointCloudIo, PlyBigEndianAndSkippedFaceElement) {
  std::string text =
      "ply\nformat binary_big_endian 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element vertex 1\nproperty double x\nproperty double y\nproperty double z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  const std::uint8_t face[] = {2, 0, 0, 0, 1, 0, 0, 0, 2};  // 2 indices, big-endian int32
  text.append(reinterpret_cast<const char*>(face), sizeof(face));
  for (double v : {1.5, -2.25, 1e3}) {
    std::uint8_t b[8];
    std::memcpy(b, &v, 8);
    for (int k = 7; k >= 0; --k) text.push_back(static_cast<char>(b[k]));
  }
  text += "\x0a\x14\x1e";
  const auto c = parse_ply(text, "be.ply");
  ASSERT_EQ(c.points.size(), 1u);
  EXPECT_EQ(c.points[0].x, 1.5f);
  EXPECT_EQ(c.points[0].y, -2.25f);
  EXPECT_EQ(c.points[0].z, 1000.f);
  ASSERT_EQ(c.colors.size(), 1u);
  EXPECT_EQ(c.colors[0], (std::array<std::uint8_t, 3>{10, 20, 30}));
}


// Values beyond what the target type holds are rejected, not converted: each of these was
// undefined behaviour (UBSan, scripts/fuzz) before the checks.
TEST(PointCloudIo, OutOfRangeValuesAreRejectedNotConverted) {
  std::string huge = header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "ascii") + "1 2 3\n";
  huge.replace(huge.find("HEIGHT 1"), 8, "HEIGHT 22222222222222222222222220");
  expect_error([&] { parse_pcd(huge, "huge.pcd"); }, {"huge.pcd", "is not a count"});
  const std::string nan_count = header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "ascii");
  std::string n = nan_count;
  n.replace(n.find("WIDTH 1"), 7, "WIDTH nan");
  expect_error([&] { parse_pcd(n + "1 2 3\n", "nan.pcd"); }, {"nan.pcd", "is not a count"});
  const std::string beyond_float = header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "ascii") + "1 1e300 3\n";
  expect_error([&] { parse_pcd(beyond_float, "f.pcd"); }, {"f.pcd:11", "'1e300'"});
  const std::string two_pow_63 = header("x y z label", "4 4 4 8", "F F F I", "1 1 1 1", 1, 1, "ascii") +
                                 "1 2 3 9223372036854775808\n";
  expect_error([&] { parse_pcd(two_pow_63, "t.pcd"); }, {"t.pcd:11", "'9223372036854775808'"});
  const std::string max_int = header("x y z label", "4 4 4 8", "F F F I", "1 1 1 1", 1, 1, "ascii") +
                              "1 2 3 9223372036854774784\n";  // the largest double below 2^63 still reads
  EXPECT_EQ(parse_pcd(max_int, "t.pcd").points.size(), 1u);
}

TEST(PointCloudIo, BadInputNamesFileAndLine) {
  const std::string no_x = header("a y z", "4 4 4", "F F F", "1 1 1", 1, 1, "ascii") + "1 2 3\n";
  expect_error([&] { parse_pcd(no_x, "nox.pcd"); }, {"nox.pcd", "no field 'x'"});
  const std::string bad_row = header("x y z", "4 4 4", "F F F", "1 1 1", 2, 1, "ascii") +
                              "1 2 3\n1 2\n";
  expect_error([&] { parse_pcd(bad_row, "row.pcd"); }, {"row.pcd:12", "expected 3 values"});
  const std::string bad_num = header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "ascii") + "1 zz 3\n";
  expect_error([&] { parse_pcd(bad_num, "num.pcd"); }, {"num.pcd:11", "'zz'"});
  const std::string trunc = header("x y z", "4 4 4", "F F F", "1 1 1", 10, 1, "binary") + "abc";
  expect_error([&] { parse_pcd(trunc, "t.pcd"); }, {"t.pcd", "truncated"});
  const std::string type = header("x y z", "4 4 3", "F F F", "1 1 1", 1, 1, "binary");
  expect_error([&] { parse_pcd(type, "ty.pcd"); }, {"ty.pcd:4", "SIZE 3"});
  expect_error([&] { parse_pcd("VERSION 0.7\n", "e.pcd"); }, {"e.pcd", "no DATA"});
  const PointCloudData ok = random_cloud(20, false, 1);
  std::string comp = pcd_bytes(ok, PcdFormat::kBinaryCompressed);
  comp.resize(comp.size() - 5);
  expect_error([&] { parse_pcd(comp, "c.pcd"); }, {"c.pcd", "truncated"});
  expect_error([&] { parse_ply("ply\nformat ascii 1.0\nelement vertex 1\n", "h.ply"); },
               {"h.ply", "end_header"});
  expect_error([&] { parse_ply("plx\n", "n.ply"); }, {"n.ply:1", "not a PLY"});
  std::string ply = ply_bytes(ok);
  ply.resize(ply.size() - 1);
  expect_error([&] { parse_ply(ply, "tr.ply"); }, {"tr.ply", "truncated"});
  expect_error([&] { read_point_cloud("/nonexistent/x.pcd"); }, {"/nonexistent/x.pcd"});
  expect_error([&] { read_point_cloud("x.xyz"); }, {"x.xyz", "extension"});
}

TEST(PointCloudIo, TimeOutsideInt32IsAnError) {
  PointCloudReadOptions o;
  o.time_scale_to_ns = 1e9;  // t given in seconds, but 5 s after the stamp
  const std::string text = header("x y z t", "4 4 4 4", "F F F F", "1 1 1 1", 1, 1, "ascii") +
                           "1 2 3 5\n";
  expect_error([&] { parse_pcd(text, "time.pcd", o); }, {"time.pcd", "per-point time"});
}

}  // namespace
}  // namespace emvlio::io
