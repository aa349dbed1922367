// PCD v0.7 (PCL's format): a text header (FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, POINTS,
// DATA), then the points as ascii lines, as interleaved binary records, or (binary_compressed)
// as uint32 compressed size, uint32 raw size and LZF data of one array per field.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "estimator/io/point_cloud_io.hpp"
#include "estimator/io/point_cloud_decode.hpp"
#include "estimator/io/point_fields.hpp"

namespace emvlio::io {

namespace {

using detail::FieldAccess;
using detail::ScalarKind;
using detail::ScalarType;

struct PcdField {
  std::string name;
  ScalarType type;
  std::size_t count = 1;
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_points = false, have_width = false;
  std::string data;
  std::size_t data_start = 0;  // byte offset of the first data byte
  int data_line = 0;
  std::size_t point_size = 0;
  std::size_t values_per_point = 0;
};

[[noreturn]] void fail(const std::string& src, int line, const std::string& what) {
  throw std::runtime_error(src + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                           what);
}

std::uint64_t parse_count(std::string_view w, const std::string& src, int line,
                          const char* key) {
  double v = 0;
  // Range first: converting a double beyond uint64's range is undefined (UBSan found 2.2e25).
  if (!detail::parse_number(w, v) || !(v >= 0 && v <= 4.0e9) || v != std::floor(v))
    fail(src, line, std::string(key) + ": '" + std::string(w) + "' is not a count");
  return static_cast<std::uint64_t>(v);
}

ScalarType parse_type(char t, std::uint64_t size, const std::string& src, int line) {
  const bool int_size = size == 1 || size == 2 || size == 4 || size == 8;
  if ((t == 'F' && (size == 4 || size == 8))) return {ScalarKind::kFloat, static_cast<int>(size)};
  if (t == 'I' && int_size) return {ScalarKind::kInt, static_cast<int>(size)};
  if (t == 'U' && int_size) return {ScalarKind::kUint, static_cast<int>(size)};
  fail(src, line, "TYPE " + std::string(1, t) + " with SIZE " + std::to_string(size) +
                      " is not supported (F 4/8, I or U 1/2/4/8)");
}

// Before any allocation: POINTS within the caps, and binary data within the bytes left (ascii
// rows take at least two bytes per point, "0\n").
void check_caps(const PcdHeader& h, std::size_t left, const PointCloudReadOptions& o,
                const std::string& src) {
  if (h.points > o.max_points)
    fail(src, h.data_line, "POINTS " + std::to_string(h.points) + " exceeds the cap of " +
                               std::to_string(o.max_points) + " points");
  if (h.points * h.point_size > o.max_data_bytes)
    fail(src, h.data_line, "POINTS " + std::to_string(h.points) + " x " +
                               std::to_string(h.point_size) + " bytes exceeds the cap of " +
                               std::to_string(o.max_data_bytes) + " bytes");
  if (h.data == "ascii" && h.points > (left + 1) / 2)  // + 1: the last line may lack its end
    fail(src, h.data_line, "truncated: POINTS " + std::to_string(h.points) + " cannot fit in the " +
                               std::to_string(left) + " bytes after the header");
}

// Reads the header lines up to DATA and checks they agree with each other.
PcdHeader parse_header(std::string_view bytes, const std::string& src,
                       const PointCloudReadOptions& o) {
  PcdHeader h;
  std::vector<std::string_view> sizes, types, counts;
  int fields_line = 0, size_line = 0, type_line = 0, count_line = 0, line_no = 0;
  std::size_t pos = 0;
  std::string_view line;
  while (detail::next_line(bytes, pos, line)) {
    ++line_no;
    const auto w = detail::split_words(line);
    if (w.empty() || w[0].front() == '#') continue;
    const std::string key(w[0]);
    const std::vector<std::string_view> args(w.begin() + 1, w.end());
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      fields_line = line_no;
      for (auto a : args) h.fields.push_back({std::string(a), {}, 1});
    } else if (key == "SIZE") {
      sizes = args;
      size_line = line_no;
    } else if (key == "TYPE") {
      types = args;
      type_line = line_no;
    } else if (key == "COUNT") {
      counts = args;
      count_line = line_no;
    } else if (key == "WIDTH" && args.size() == 1) {
      h.width = parse_count(args[0], src, line_no, "WIDTH");
      h.have_width = true;
    } else if (key == "HEIGHT" && args.size() == 1) {
      h.height = parse_count(args[0], src, line_no, "HEIGHT");
    } else if (key == "POINTS" && args.size() == 1) {
      h.points = parse_count(args[0], src, line_no, "POINTS");
      h.have_points = true;
    } else if (key == "DATA" && args.size() == 1) {
      h.data = std::string(args[0]);
      h.data_start = pos;
      h.data_line = line_no;
      break;
    } else {
      fail(src, line_no, "unexpected header line '" + std::string(line.substr(0, 60)) + "'");
    }
  }
  if (h.data.empty()) fail(src, 0, "no DATA line: not a PCD file or a truncated header");
  if (h.fields.empty()) fail(src, 0, "no FIELDS line");
  if (sizes.size() != h.fields.size() || types.size() != h.fields.size() ||
      (!counts.empty() && counts.size() != h.fields.size()))
    fail(src, fields_line, "FIELDS, SIZE, TYPE and COUNT must list the same number of entries");
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const auto size = parse_count(sizes[i], src, size_line, "SIZE");
    if (types[i].size() != 1) fail(src, type_line, "TYPE '" + std::string(types[i]) + "'");
    h.fields[i].type = parse_type(types[i][0], size, src, type_line);
    h.fields[i].count = counts.empty() ? 1 : parse_count(counts[i], src, count_line, "COUNT");
    if (h.fields[i].count == 0 || h.fields[i].count > 4096)
      fail(src, count_line, "COUNT " + std::to_string(h.fields[i].count) + " for field " +
                                h.fields[i].name);
    h.point_size += size * h.fields[i].count;
    h.values_per_point += h.fields[i].count;
  }
  if (h.point_size > (1u << 20)) fail(src, size_line, "points of more than 1 MiB");
  if (!h.have_width) fail(src, 0, "no WIDTH line");
  if (!h.have_points) h.points = h.width * h.height;
  if (h.points != h.width * h.height)
    fail(src, h.data_line, "POINTS " + std::to_string(h.points) + " != WIDTH x HEIGHT " +
                               std::to_string(h.width * h.height));
  check_caps(h, bytes.size() - h.data_start, o, src);
  return h;
}

detail::FieldNames pcd_names(const PointCloudReadOptions& o) {
  detail::FieldNames n;
  n.intensity = {o.field_intensity};
  n.time = o.field_time;
  n.ring = o.field_ring;
  n.rgb = {"r", "g", "b"};
  n.packed_rgb = {"rgb", "rgba"};
  return n;
}

// Access of every field: element 0 of each, at offset(i) with stride(i).
template <class Offset, class Stride>
std::vector<detail::NamedField> accessors(const PcdHeader& h, Offset offset, Stride stride) {
  std::vector<detail::NamedField> out;
  std::size_t byte = 0, value = 0;
  for (const auto& f : h.fields) {
    FieldAccess a;
    a.present = true;
    a.type = f.type;
    a.offset = offset(byte, value);
    a.stride = stride(f);
    out.push_back({f.name, a});
    byte += static_cast<std::size_t>(f.type.size) * f.count;
    value += f.count;
  }
  return out;
}

PointCloudData decode(const std::uint8_t* data, const PcdHeader& h,
                      const std::vector<detail::NamedField>& fields,
                      const PointCloudReadOptions& o, const std::string& src) {
  try {
    PointCloudData cloud = detail::decode_cloud(data, h.points, fields, pcd_names(o), false, o);
    cloud.width = static_cast<std::uint32_t>(h.width);
    cloud.height = static_cast<std::uint32_t>(h.height);
    return cloud;
  } catch (const std::runtime_error& e) {
    fail(src, 0, e.what());
  }
}

std::vector<detail::NamedField> interleaved_fields(const PcdHeader& h) {
  return accessors(
      h, [](std::size_t byte, std::size_t) { return byte; },
      [&](const PcdField&) { return h.point_size; });
}

// Ascii rows are stored as the binary records they describe (each value in its declared
// type), so that packed rgb and integer fields decode exactly as in binary files.
PointCloudData parse_ascii(std::string_view bytes, const PcdHeader& h,
                           const PointCloudReadOptions& o, const std::string& src) {
  std::vector<std::uint8_t> raw;
  raw.reserve(std::min<std::size_t>(h.points * h.point_size, bytes.size() * 4));
  std::size_t pos = h.data_start;
  int line_no = h.data_line;
  std::string_view line;
  std::uint64_t n = 0;
  while (n < h.points && detail::next_line(bytes, pos, line)) {
    ++line_no;
    const auto words = detail::split_words(line);
    if (words.empty()) continue;
    if (words.size() != h.values_per_point)
      fail(src, line_no, "expected " + std::to_string(h.values_per_point) + " values, found " +
                             std::to_string(words.size()));
    std::size_t w = 0;
    for (const auto& f : h.fields)
      for (std::size_t k = 0; k < f.count; ++k, ++w) {
        double v = 0;
        raw.resize(raw.size() + static_cast<std::size_t>(f.type.size));
        if (!detail::parse_number(words[w], v) ||
            !detail::store_scalar(v, f.type, raw.data() + raw.size() - f.type.size))
          fail(src, line_no, "field " + f.name + ": '" + std::string(words[w]) +
                                 "' is not a value of its TYPE/SIZE");
      }
    ++n;
  }
  if (n != h.points)
    fail(src, line_no, "ascii data ends after " + std::to_string(n) + " of " +
                           std::to_string(h.points) + " points");
  return decode(raw.data(), h, interleaved_fields(h), o, src);
}

std::uint32_t load_u32(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

}  // namespace

PointCloudData parse_pcd(std::string_view bytes, const std::string& src,
                         const PointCloudReadOptions& o) {
  const PcdHeader h = parse_header(bytes, src, o);
  if (h.data == "ascii") return parse_ascii(bytes, h, o, src);
  const std::size_t raw_size = h.points * h.point_size;
  const std::size_t avail = bytes.size() - h.data_start;
  if (h.data == "binary") {
    if (avail < raw_size)
      fail(src, 0, "truncated: binary data has " + std::to_string(avail) + " bytes, " +
                       std::to_string(h.points) + " points need " + std::to_string(raw_size));
    return decode(reinterpret_cast<const std::uint8_t*>(bytes.data() + h.data_start), h,
                  interleaved_fields(h), o, src);
  }
  if (h.data == "binary_compressed") {
    if (avail < 8) fail(src, 0, "truncated: binary_compressed data has no size header");
    const std::uint32_t packed = load_u32(bytes.data() + h.data_start);
    const std::uint32_t raw = load_u32(bytes.data() + h.data_start + 4);
    if (raw != raw_size)
      fail(src, 0, "binary_compressed raw size " + std::to_string(raw) + " != " +
                       std::to_string(raw_size) + " for " + std::to_string(h.points) + " points");
    if (avail - 8 < packed)
      fail(src, 0, "truncated: compressed data has " + std::to_string(avail - 8) +
                       " bytes, the header says " + std::to_string(packed));
    std::vector<std::uint8_t> unpacked;
    try {
      unpacked = detail::lzf_decompress(
          reinterpret_cast<const std::uint8_t*>(bytes.data() + h.data_start + 8), packed, raw);
    } catch (const std::runtime_error& e) {
      fail(src, 0, std::string("corrupt binary_compressed data: ") + e.what());
    }
    // One array per field: field k starts at points * (bytes of fields before k).
    const auto fields = accessors(
        h, [&](std::size_t byte, std::size_t) { return byte * h.points; },
        [](const PcdField& f) { return static_cast<std::size_t>(f.type.size) * f.count; });
    return decode(unpacked.data(), h, fields, o, src);
  }
  fail(src, h.data_line, "DATA '" + h.data + "' is not ascii, binary or binary_compressed");
}

}  // namespace emvlio::io
