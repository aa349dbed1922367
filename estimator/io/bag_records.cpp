// ROS bag 2.0 records: <header_len u32><header><data_len u32><data>, the header a sequence of
// <field_len u32><name>=<value> (all integers little endian). Every length is checked against
// what is left before it is used (see bag_format.hpp).
#include <algorithm>
#include <cstring>
#include <string>

#include "estimator/io/bag_format.hpp"

namespace emvlio::io::bag {

namespace {

[[noreturn]] void fail(std::uint64_t offset, std::string what) {
  throw FormatError{offset, std::move(what)};
}

std::uint32_t load_u32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);  // the bag format and every target we build for are little endian
  return v;
}

std::uint32_t u32_at(ByteSource& src, std::uint64_t offset, const char* what) {
  if (src.size() < 4 || offset > src.size() - 4)
    fail(offset, std::string("truncated: no room for the ") + what + " (" +
                     std::to_string(src.size() - std::min(offset, src.size())) + " bytes left)");
  std::uint8_t b[4];
  src.read(offset, b, 4);
  return load_u32(b);
}

template <class T>
T integer_field(const Record& r, const char* name) {
  const auto it = r.fields.find(name);
  if (it == r.fields.end()) fail(r.offset, std::string("header has no field '") + name + "'");
  if (it->second.size() != sizeof(T))
    fail(r.offset, std::string("field '") + name + "' has " + std::to_string(it->second.size()) +
                       " bytes, expected " + std::to_string(sizeof(T)));
  T v;
  std::memcpy(&v, it->second.data(), sizeof(T));
  return v;
}

}  // namespace

Fields parse_fields(const std::uint8_t* p, std::size_t n, std::uint64_t base) {
  Fields out;
  std::size_t at = 0;
  while (at < n) {
    if (n - at < 4)
      fail(base + at, "header ends inside a field length (" + std::to_string(n - at) + " bytes)");
    const std::uint32_t len = load_u32(p + at);
    if (len > n - at - 4)
      fail(base + at, "field length " + std::to_string(len) + " runs past its header (" +
                          std::to_string(n - at - 4) + " bytes left)");
    const char* f = reinterpret_cast<const char*>(p + at + 4);
    const void* eq = std::memchr(f, '=', len);
    if (eq == nullptr || eq == f) fail(base + at, "header field without a 'name='");
    const std::size_t name_len = static_cast<std::size_t>(static_cast<const char*>(eq) - f);
    out[std::string(f, name_len)] = std::string(f + name_len + 1, len - name_len - 1);
    at += 4 + static_cast<std::size_t>(len);
  }
  return out;
}

Record read_record(ByteSource& src, std::uint64_t offset, const Limits& limits) {
  Record r;
  r.offset = offset;
  const std::uint32_t header_len = u32_at(src, offset, "record header length");
  const std::uint64_t left = src.size() - offset - 4;
  if (header_len > limits.max_header_bytes)
    fail(offset, "header length " + std::to_string(header_len) + " exceeds the cap of " +
                     std::to_string(limits.max_header_bytes) + " bytes");
  if (header_len > left || left - header_len < 4)
    fail(offset, "header length " + std::to_string(header_len) + " runs past the end (" +
                     std::to_string(left) + " bytes left)");
  std::string header(header_len, '\0');
  src.read(offset + 4, header.data(), header_len);
  r.fields = parse_fields(reinterpret_cast<const std::uint8_t*>(header.data()), header_len,
                          offset + 4);
  const auto op = r.fields.find("op");
  if (op == r.fields.end() || op->second.size() != 1)
    fail(offset, "record header has no one-byte 'op' field");
  r.op = static_cast<std::uint8_t>(op->second[0]);
  r.data_len = u32_at(src, offset + 4 + header_len, "record data length");
  r.data_offset = offset + 8 + header_len;
  if (r.data_len > src.size() - r.data_offset)
    fail(offset, "data length " + std::to_string(r.data_len) + " runs past the end (" +
                     std::to_string(src.size() - r.data_offset) + " bytes left)");
  return r;
}

std::uint32_t u32_field(const Record& r, const char* name) {
  return integer_field<std::uint32_t>(r, name);
}

std::uint64_t u64_field(const Record& r, const char* name) {
  return integer_field<std::uint64_t>(r, name);
}

std::string text_field(const Record& r, const char* name) {
  const auto it = r.fields.find(name);
  if (it == r.fields.end()) fail(r.offset, std::string("header has no field '") + name + "'");
  return it->second;
}

}  // namespace emvlio::io::bag
