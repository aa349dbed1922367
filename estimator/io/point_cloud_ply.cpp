// PLY (Turk's polygon format): "ply", a format line, elements with typed properties,
// "end_header", then the elements in order. We read the "vertex" element; elements before it
// (also ones with list properties) are skipped.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "estimator/io/point_cloud_io.hpp"
#include "estimator/io/point_cloud_decode.hpp"
#include "estimator/io/point_fields.hpp"

namespace emvlio::io {

namespace {

using detail::FieldAccess;
using detail::ScalarKind;
using detail::ScalarType;

enum class Encoding { kAscii, kLittle, kBig };

struct PlyProperty {
  std::string name;
  ScalarType type;
  bool is_list = false;
  ScalarType count_type;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
  int line = 0;
};

struct PlyHeader {
  Encoding encoding = Encoding::kAscii;
  std::vector<PlyElement> elements;
  std::size_t data_start = 0;
  int end_line = 0;
};

[[noreturn]] void fail(const std::string& src, int line, const std::string& what) {
  throw std::runtime_error(src + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                           what);
}

bool scalar_type(std::string_view name, ScalarType& t) {
  struct Entry {
    std::string_view a, b;
    ScalarType t;
  };
  static const Entry kTypes[] = {
      {"char", "int8", {ScalarKind::kInt, 1}},      {"uchar", "uint8", {ScalarKind::kUint, 1}},
      {"short", "int16", {ScalarKind::kInt, 2}},    {"ushort", "uint16", {ScalarKind::kUint, 2}},
      {"int", "int32", {ScalarKind::kInt, 4}},      {"uint", "uint32", {ScalarKind::kUint, 4}},
      {"float", "float32", {ScalarKind::kFloat, 4}}, {"double", "float64", {ScalarKind::kFloat, 8}}};
  for (const auto& e : kTypes)
    if (name == e.a || name == e.b) {
      t = e.t;
      return true;
    }
  return false;
}

void parse_property(const std::vector<std::string_view>& w, PlyElement& el,
                    const std::string& src, int line) {
  PlyProperty p;
  const bool list = w.size() == 5 && w[1] == "list";
  if (!(w.size() == 3 || list)) fail(src, line, "malformed property line");
  if (list) {
    p.is_list = true;
    if (!scalar_type(w[2], p.count_type) || !scalar_type(w[3], p.type) ||
        p.count_type.kind == ScalarKind::kFloat)
      fail(src, line, "unknown list property types");
  } else if (!scalar_type(w[1], p.type)) {
    fail(src, line, "unknown property type '" + std::string(w[1]) + "'");
  }
  p.name = std::string(w.back());
  el.props.push_back(p);
}

PlyHeader parse_header(std::string_view bytes, const std::string& src) {
  PlyHeader h;
  std::size_t pos = 0;
  std::string_view line;
  int n = 0;
  if (!detail::next_line(bytes, pos, line) || line != "ply") fail(src, 1, "not a PLY file");
  ++n;
  bool have_format = false;
  while (detail::next_line(bytes, pos, line)) {
    ++n;
    const auto w = detail::split_words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      h.data_start = pos;
      h.end_line = n;
      if (!have_format) fail(src, n, "no format line");
      return h;
    }
    if (w[0] == "format" && w.size() == 3) {
      if (w[1] == "ascii") h.encoding = Encoding::kAscii;
      else if (w[1] == "binary_little_endian") h.encoding = Encoding::kLittle;
      else if (w[1] == "binary_big_endian") h.encoding = Encoding::kBig;
      else fail(src, n, "unknown format '" + std::string(w[1]) + "'");
      have_format = true;
    } else if (w[0] == "element" && w.size() == 3) {
      PlyElement el;
      el.name = std::string(w[1]);
      double c = 0;
      if (!detail::parse_number(w[2], c) || !(c >= 0 && c <= 4.0e9) || c != std::floor(c))  // NaN fails too
        fail(src, n, "element count '" + std::string(w[2]) + "'");
      el.count = static_cast<std::uint64_t>(c);
      el.line = n;
      h.elements.push_back(el);
    } else if (w[0] == "property" && !h.elements.empty()) {
      parse_property(w, h.elements.back(), src, n);
    } else {
      fail(src, n, "unexpected header line '" + std::string(line.substr(0, 60)) + "'");
    }
  }
  fail(src, n, "no end_header: truncated header");
}

// Before any allocation: the vertex count within the cap, and every element count within
// the bytes after the header at the fewest bytes an element can take (binary: its scalars and
// list counts; ascii: a value and a line end).
void check_counts(const PlyHeader& h, std::size_t left, const PointCloudReadOptions& o,
                  const std::string& src) {
  for (const auto& el : h.elements) {
    if (el.name == "vertex" && el.count > o.max_points)
      fail(src, el.line, "element vertex " + std::to_string(el.count) + " exceeds the cap of " +
                             std::to_string(o.max_points) + " points");
    if (el.props.empty()) continue;
    std::size_t min_bytes = 2;
    if (h.encoding != Encoding::kAscii) {
      min_bytes = 0;
      for (const auto& p : el.props)
        min_bytes += static_cast<std::size_t>(p.is_list ? p.count_type.size : p.type.size);
    }
    // + 1: the last ascii line may lack its line end
    if (el.count > (left + (h.encoding == Encoding::kAscii ? 1 : 0)) / min_bytes)
      fail(src, el.line, "truncated: element " + el.name + " " + std::to_string(el.count) +
                             " cannot fit in the " + std::to_string(left) +
                             " bytes after the header");
  }
}

// Skips one binary element (records with list properties have variable length).
std::size_t skip_binary(std::string_view bytes, std::size_t pos, const PlyElement& el,
                        bool big, const std::string& src) {
  if (el.props.empty()) return pos;
  for (std::uint64_t i = 0; i < el.count; ++i)
    for (const auto& p : el.props) {
      std::size_t len = static_cast<std::size_t>(p.type.size);
      if (p.is_list) {
        if (pos + p.count_type.size > bytes.size()) fail(src, 0, "truncated element " + el.name);
        const double c = detail::load_scalar(
            reinterpret_cast<const std::uint8_t*>(bytes.data() + pos), p.count_type, big);
        pos += static_cast<std::size_t>(p.count_type.size);
        if (c < 0) fail(src, 0, "negative list length in element " + el.name);
        len *= static_cast<std::size_t>(c);
      }
      if (pos + len > bytes.size()) fail(src, 0, "truncated element " + el.name);
      pos += len;
    }
  return pos;
}

detail::FieldNames ply_names(const PointCloudReadOptions& o) {
  detail::FieldNames n;
  n.intensity = {o.field_intensity, "scalar_" + o.field_intensity};
  n.time = o.field_time;
  n.ring = o.field_ring;
  n.rgb = {"red", "green", "blue"};
  return n;
}

PointCloudData decode(const std::uint8_t* data, const PlyElement& v,
                      const std::vector<detail::NamedField>& fields, bool big,
                      const PointCloudReadOptions& o, const std::string& src) {
  try {
    return detail::decode_cloud(data, v.count, fields, ply_names(o), big, o);
  } catch (const std::runtime_error& e) {
    fail(src, v.line, e.what());
  }
}

std::vector<detail::NamedField> record_fields(const PlyElement& v, std::size_t& record) {
  record = 0;
  std::vector<detail::NamedField> fields;
  for (const auto& p : v.props) {
    fields.push_back({p.name, FieldAccess{true, p.type, record, 0}});
    record += static_cast<std::size_t>(p.type.size);
  }
  for (auto& f : fields) f.access.stride = record;
  return fields;
}

// Ascii rows are stored as the binary records they describe (each value in its declared
// type), so that colours and integers decode exactly as in binary files.
PointCloudData read_ascii_vertices(std::string_view bytes, std::size_t pos, int line_no,
                                   const PlyElement& v, const PointCloudReadOptions& o,
                                   const std::string& src) {
  std::size_t record = 0;
  const auto fields = record_fields(v, record);
  std::vector<std::uint8_t> raw;
  raw.reserve(std::min<std::size_t>(v.count * record, bytes.size() * 4));
  std::string_view line;
  std::uint64_t n = 0;
  while (n < v.count && detail::next_line(bytes, pos, line)) {
    ++line_no;
    const auto words = detail::split_words(line);
    if (words.empty()) continue;
    if (words.size() != v.props.size())
      fail(src, line_no, "expected " + std::to_string(v.props.size()) + " values, found " +
                             std::to_string(words.size()));
    for (std::size_t k = 0; k < words.size(); ++k) {
      double x = 0;
      const ScalarType t = v.props[k].type;
      raw.resize(raw.size() + static_cast<std::size_t>(t.size));
      if (!detail::parse_number(words[k], x) ||
          !detail::store_scalar(x, t, raw.data() + raw.size() - t.size))
        fail(src, line_no, "property " + v.props[k].name + ": '" + std::string(words[k]) +
                               "' is not a value of its type");
    }
    ++n;
  }
  if (n != v.count)
    fail(src, line_no, "vertex data ends after " + std::to_string(n) + " of " +
                           std::to_string(v.count) + " vertices");
  return decode(raw.data(), v, fields, false, o, src);
}

}  // namespace

PointCloudData parse_ply(std::string_view bytes, const std::string& src,
                         const PointCloudReadOptions& o) {
  const PlyHeader h = parse_header(bytes, src);
  check_counts(h, bytes.size() - h.data_start, o, src);
  const auto vit = std::find_if(h.elements.begin(), h.elements.end(),
                                [](const PlyElement& e) { return e.name == "vertex"; });
  if (vit == h.elements.end()) fail(src, 0, "no 'vertex' element");
  const PlyElement& v = *vit;
  for (const auto& p : v.props)
    if (p.is_list) fail(src, v.line, "list property '" + p.name + "' in vertex is not supported");
  std::size_t pos = h.data_start;
  int line_no = h.end_line;
  const bool big = h.encoding == Encoding::kBig;
  for (auto it = h.elements.begin(); it != vit; ++it) {
    if (h.encoding != Encoding::kAscii) {
      pos = skip_binary(bytes, pos, *it, big, src);
      continue;
    }
    std::string_view line;
    for (std::uint64_t i = 0; i < it->count; ++i) {
      if (!detail::next_line(bytes, pos, line)) fail(src, line_no, "truncated element " + it->name);
      ++line_no;
    }
  }
  if (h.encoding == Encoding::kAscii) return read_ascii_vertices(bytes, pos, line_no, v, o, src);
  std::size_t record = 0;
  const auto fields = record_fields(v, record);
  if (v.count > (bytes.size() - pos) / std::max<std::size_t>(record, 1))
    fail(src, 0, "truncated: vertex data has " + std::to_string(bytes.size() - pos) + " bytes, " +
                     std::to_string(v.count) + " vertices need " + std::to_string(v.count * record));
  return decode(reinterpret_cast<const std::uint8_t*>(bytes.data() + pos), v, fields, big, o, src);
}

}  // namespace emvlio::io
