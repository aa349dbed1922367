#include "estimator/io/point_fields.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace emvlio::io::detail {

namespace {

template <class T>
T load_as(const std::uint8_t* p, bool big_endian) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (big_endian) std::reverse(bytes, bytes + sizeof(T));  // the host is little-endian
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  return v;
}

double load_field(const std::uint8_t* data, const FieldAccess& f, std::size_t i, bool be) {
  return load_scalar(data + f.offset + i * f.stride, f.type, be);
}

std::uint8_t to_colour_byte(double v, ScalarKind kind) {
  if (kind == ScalarKind::kFloat) v *= 255.0;  // float colours are 0..1
  if (!(v > 0.0)) return 0;
  return v >= 255.0 ? 255 : static_cast<std::uint8_t>(std::lround(v));
}

std::int32_t to_time_offset(double value, double scale) {
  const double ns = value * scale;
  if (!std::isfinite(ns) || ns < std::numeric_limits<std::int32_t>::min() ||
      ns > std::numeric_limits<std::int32_t>::max())
    throw std::runtime_error("per-point time " + std::to_string(value) +
                             " (x scale " + std::to_string(scale) +
                             " to ns) is outside +-2.1 s of the scan stamp");
  return static_cast<std::int32_t>(std::llround(ns));
}

std::uint16_t to_ring(double value) {
  if (!(value >= 0.0) || value > 65535.0 || value != std::floor(value))
    throw std::runtime_error("ring value " + std::to_string(value) +
                             " is not an integer in [0, 65535]");
  return static_cast<std::uint16_t>(value);
}

}  // namespace

double load_scalar(const std::uint8_t* p, ScalarType t, bool be) {
  switch (t.kind) {
    case ScalarKind::kFloat:
      return t.size == 8 ? load_as<double>(p, be) : static_cast<double>(load_as<float>(p, be));
    case ScalarKind::kInt:
      switch (t.size) {
        case 1: return load_as<std::int8_t>(p, be);
        case 2: return load_as<std::int16_t>(p, be);
        case 4: return load_as<std::int32_t>(p, be);
        default: return static_cast<double>(load_as<std::int64_t>(p, be));
      }
    case ScalarKind::kUint:
      switch (t.size) {
        case 1: return load_as<std::uint8_t>(p, be);
        case 2: return load_as<std::uint16_t>(p, be);
        case 4: return load_as<std::uint32_t>(p, be);
        default: return static_cast<double>(load_as<std::uint64_t>(p, be));
      }
  }
  return 0.0;
}

namespace {

template <class T>
bool store_int(double v, std::uint8_t* dst) {
  // Below 2^digits, not <= max: max of a 64-bit type rounds up to 2^digits as a double, and
  // converting that is undefined (UBSan).
  if (!(v >= static_cast<double>(std::numeric_limits<T>::min()) &&
        v < std::ldexp(1.0, std::numeric_limits<T>::digits)) ||
      v != std::floor(v))
    return false;
  const T x = static_cast<T>(v);
  std::memcpy(dst, &x, sizeof(T));
  return true;
}

}  // namespace

bool store_scalar(double v, ScalarType t, std::uint8_t* dst) {
  if (t.kind == ScalarKind::kFloat) {
    if (t.size == 8) {
      std::memcpy(dst, &v, 8);
    } else {
      // A finite double beyond float's range has no float (the conversion is undefined).
      if (std::isfinite(v) && std::abs(v) > static_cast<double>(std::numeric_limits<float>::max())) return false;
      const float f = static_cast<float>(v);
      std::memcpy(dst, &f, 4);
    }
    return true;
  }
  const bool s = t.kind == ScalarKind::kInt;
  switch (t.size) {
    case 1: return s ? store_int<std::int8_t>(v, dst) : store_int<std::uint8_t>(v, dst);
    case 2: return s ? store_int<std::int16_t>(v, dst) : store_int<std::uint16_t>(v, dst);
    case 4: return s ? store_int<std::int32_t>(v, dst) : store_int<std::uint32_t>(v, dst);
    default: return s ? store_int<std::int64_t>(v, dst) : store_int<std::uint64_t>(v, dst);
  }
}

std::size_t required_bytes(const PointLayout& layout, std::size_t n) {
  if (n == 0) return 0;
  std::size_t need = 0;
  auto reach = [&](const FieldAccess& f) {
    if (f.present) need = std::max(need, f.offset + (n - 1) * f.stride + f.type.size);
  };
  for (const auto* f : {&layout.x, &layout.y, &layout.z, &layout.intensity, &layout.time,
                        &layout.ring, &layout.rgb[0], &layout.rgb[1], &layout.rgb[2]})
    reach(*f);
  return need;
}

void decode_points(const std::uint8_t* data, std::size_t n, const PointLayout& L,
                   const DecodeOptions& opt, std::vector<common::LidarPoint>& out,
                   std::vector<std::array<std::uint8_t, 3>>* colors, DecodeCounts& counts) {
  const bool be = L.big_endian;
  const bool with_rgb = colors != nullptr && L.rgb[0].present && L.rgb[1].present &&
                        L.rgb[2].present;
  out.reserve(out.size() + n);
  for (std::size_t i = 0; i < n; ++i) {
    common::LidarPoint p;
    p.x = static_cast<float>(load_field(data, L.x, i, be));
    p.y = static_cast<float>(load_field(data, L.y, i, be));
    p.z = static_cast<float>(load_field(data, L.z, i, be));
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      if (opt.drop_non_finite) {
        ++counts.non_finite;
        continue;
      }
    } else if (opt.drop_zero_range && p.x == 0.f && p.y == 0.f && p.z == 0.f) {
      ++counts.zero_range;
      continue;
    }
    if (L.intensity.present) p.intensity = static_cast<float>(load_field(data, L.intensity, i, be));
    if (L.time.present) p.time_offset_ns = to_time_offset(load_field(data, L.time, i, be),
                                                          opt.time_scale_to_ns);
    if (L.ring.present) p.ring = to_ring(load_field(data, L.ring, i, be));
    out.push_back(p);
    if (with_rgb) {
      std::array<std::uint8_t, 3> c{};
      for (int k = 0; k < 3; ++k)
        c[k] = to_colour_byte(load_field(data, L.rgb[k], i, be), L.rgb[k].type.kind);
      colors->push_back(c);
    }
  }
}

PointLayout pick_fields(const std::vector<NamedField>& fields, const FieldNames& names) {
  auto find = [&](const std::string& name) -> const FieldAccess* {
    if (name.empty()) return nullptr;
    for (const auto& f : fields)
      if (f.name == name) return &f.access;
    return nullptr;
  };
  PointLayout L;
  const char* axes[3] = {"x", "y", "z"};
  FieldAccess* dst[3] = {&L.x, &L.y, &L.z};
  for (int k = 0; k < 3; ++k) {
    const FieldAccess* f = find(axes[k]);
    if (!f) throw std::runtime_error(std::string("no field '") + axes[k] + "' (x, y and z are required)");
    *dst[k] = *f;
  }
  for (const auto& n : names.intensity)
    if (const FieldAccess* f = find(n)) {
      L.intensity = *f;
      break;
    }
  if (const FieldAccess* f = find(names.time)) L.time = *f;
  if (const FieldAccess* f = find(names.ring)) L.ring = *f;
  if (find(names.rgb[0]) && find(names.rgb[1]) && find(names.rgb[2])) {
    for (int k = 0; k < 3; ++k) L.rgb[k] = *find(names.rgb[k]);
  } else {
    for (const auto& n : names.packed_rgb) {
      const FieldAccess* f = find(n);
      if (!f || f->type.size != 4) continue;
      // Packed as the bytes b, g, r, a of a little-endian 32-bit word.
      for (int k = 0; k < 3; ++k) {
        L.rgb[k] = *f;
        L.rgb[k].type = ScalarType{ScalarKind::kUint, 1};
        L.rgb[k].offset = f->offset + static_cast<std::size_t>(2 - k);
      }
      break;
    }
  }
  return L;
}

bool next_line(std::string_view bytes, std::size_t& pos, std::string_view& line) {
  if (pos >= bytes.size()) return false;
  const std::size_t end = bytes.find('\n', pos);
  const std::size_t stop = end == std::string_view::npos ? bytes.size() : end;
  line = bytes.substr(pos, stop - pos);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos = end == std::string_view::npos ? bytes.size() : end + 1;
  return true;
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

bool parse_number(std::string_view w, double& value) {
  if (!w.empty() && w.front() == '+') w.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), value);
  return ec == std::errc() && ptr == w.data() + w.size();
}

// LZF: a control byte c < 32 starts a run of c + 1 literals; otherwise len = c >> 5 (7 means
// "add the next byte"), the back-reference distance is ((c & 31) << 8 | next byte) + 1 and
// len + 2 bytes are copied from there (possibly overlapping the bytes being written).
std::vector<std::uint8_t> lzf_decompress(const std::uint8_t* in, std::size_t in_size,
                                         std::size_t expected_size) {
  // The densest LZF is a 3-byte back-reference expanding to 264 bytes: a stated size beyond
  // 88 x the input cannot be right, and is refused before it is reserved.
  if (expected_size / 88 > in_size)
    throw std::runtime_error("a raw size of " + std::to_string(expected_size) +
                             " bytes cannot come from " + std::to_string(in_size) +
                             " LZF bytes");
  std::vector<std::uint8_t> out;
  out.reserve(expected_size);
  std::size_t ip = 0;
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t run = ctrl + 1;
      if (ip + run > in_size) throw std::runtime_error("LZF literal run past the input end");
      if (out.size() + run > expected_size) throw std::runtime_error("LZF output too long");
      out.insert(out.end(), in + ip, in + ip + run);
      ip += run;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= in_size) throw std::runtime_error("LZF length past the input end");
      len += in[ip++];
    }
    len += 2;
    if (ip >= in_size) throw std::runtime_error("LZF reference past the input end");
    const std::size_t dist = ((ctrl & 31u) << 8 | in[ip++]) + 1;
    if (dist > out.size()) throw std::runtime_error("LZF reference before the output start");
    if (out.size() + len > expected_size) throw std::runtime_error("LZF output too long");
    std::size_t ref = out.size() - dist;
    for (std::size_t k = 0; k < len; ++k) out.push_back(out[ref + k]);
  }
  if (out.size() != expected_size)
    throw std::runtime_error("LZF output has " + std::to_string(out.size()) +
                             " bytes, the header says " + std::to_string(expected_size));
  return out;
}

std::vector<std::uint8_t> lzf_compress(const std::uint8_t* in, std::size_t n) {
  constexpr std::size_t kMaxDist = 8192, kMaxLen = 264, kHashBits = 14;
  std::vector<std::int64_t> table(std::size_t{1} << kHashBits, -1);
  std::vector<std::uint8_t> out;
  out.reserve(n + n / 32 + 1);
  std::size_t lit_start = 0;
  auto flush = [&](std::size_t end) {
    while (lit_start < end) {
      const std::size_t run = std::min<std::size_t>(32, end - lit_start);
      out.push_back(static_cast<std::uint8_t>(run - 1));
      out.insert(out.end(), in + lit_start, in + lit_start + run);
      lit_start += run;
    }
  };
  std::size_t i = 0;
  while (i + 2 < n) {
    const std::uint32_t key = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
    const std::size_t h = (key * 2654435761u) >> (32 - kHashBits);
    const std::int64_t ref = table[h];
    table[h] = static_cast<std::int64_t>(i);
    if (ref >= 0 && i - static_cast<std::size_t>(ref) <= kMaxDist &&
        std::memcmp(in + ref, in + i, 3) == 0) {
      const std::size_t r = static_cast<std::size_t>(ref);
      const std::size_t max_len = std::min(kMaxLen, n - i);
      std::size_t len = 3;
      while (len < max_len && in[r + len] == in[i + len]) ++len;
      flush(i);
      const std::size_t dist = i - r - 1, l = len - 2;
      if (l < 7) {
        out.push_back(static_cast<std::uint8_t>((l << 5) | (dist >> 8)));
      } else {
        out.push_back(static_cast<std::uint8_t>((7u << 5) | (dist >> 8)));
        out.push_back(static_cast<std::uint8_t>(l - 7));
      }
      out.push_back(static_cast<std::uint8_t>(dist & 0xff));
      i += len;
      lit_start = i;
      continue;
    }
    ++i;
  }
  flush(n);
  return out;
}

}  // namespace emvlio::io::detail
