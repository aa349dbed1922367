#pragma once
// A checker of the ROS bag 2.0 format (wiki.ros.org/Bags/Format/2.0), run on a bag before
// librosbag-storage opens it. rosbag trusts every length and offset in the file (fuzzing found
// heap over-reads, wild reads and multi-GB allocations from single corrupted fields, issue
// #22), so every length, offset and count it will follow is checked here first, against the
// file's size and caps, before anything of that size is allocated. ROS-free; internal to
// estimator/io. See docs/FORMATS.md "Bag validation".
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace emvlio::io::bag {

struct Limits {
  // An uncompressed chunk is held in memory whole (by rosbag and by the check); rosbag writes
  // 768 KiB chunks, larger only for single larger messages.
  std::uint64_t max_chunk_bytes = std::uint64_t{512} << 20;
  // Record headers hold a few short fields (op, conn, topic, times).
  std::uint32_t max_header_bytes = 1u << 20;
};

// Serialized layouts the check walks (every array length within the message's bytes).
enum class Layout { kImu, kPointCloud2, kImage, kCompressedImage };

// A connection whose type and md5sum both match is checked with this layout; others (types we
// do not read, or another definition under the same name, which rosbag refuses to
// instantiate) are only checked for their record structure.
struct CheckedType {
  std::string datatype;
  std::string md5sum;
  Layout layout;
};

struct Summary {
  std::uint32_t connections = 0;
  std::uint32_t chunks = 0;
  std::uint64_t messages = 0;
};

// Throws std::runtime_error "<path>: record at byte <offset>: <what is wrong>" (inside a
// chunk: "chunk at byte <c>, record at chunk byte <r>: ...") on anything rosbag would read out
// of bounds, allocate unboundedly or misinterpret.
Summary validate_bag(const std::string& path, const std::vector<CheckedType>& types,
                     const Limits& limits = {});

// Throws std::runtime_error saying what is wrong unless [data, data + size) is exactly one
// serialized message of this layout.
void check_layout(Layout layout, const std::uint8_t* data, std::size_t size);

// --- record primitives (bag_records.cpp) ---

// Anything a bag is read from: the file, or a chunk's uncompressed bytes.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  // Reads exactly n bytes at offset (the caller has checked offset + n <= size()).
  virtual void read(std::uint64_t offset, void* dst, std::size_t n) = 0;
};

// A format fault at a byte offset of its ByteSource; validate_bag adds the file and chunk.
struct FormatError {
  std::uint64_t offset;
  std::string what;
};

using Fields = std::map<std::string, std::string>;

struct Record {
  std::uint64_t offset = 0;  // of its header_len
  Fields fields;
  std::uint8_t op = 0;
  std::uint64_t data_offset = 0;
  std::uint32_t data_len = 0;
  std::uint64_t end() const { return data_offset + data_len; }
};

// The record at offset: header_len, header fields (each within the header, with an '='),
// data_len within the source. Throws FormatError.
Record read_record(ByteSource& src, std::uint64_t offset, const Limits& limits);
// name=value fields of a header (a record's, or a connection record's data). Throws
// FormatError at base + the field's position.
Fields parse_fields(const std::uint8_t* p, std::size_t n, std::uint64_t base);
// A little-endian integer field of exactly sizeof(T) bytes; throws FormatError at offset.
std::uint32_t u32_field(const Record& r, const char* name);
std::uint64_t u64_field(const Record& r, const char* name);
std::string text_field(const Record& r, const char* name);

}  // namespace emvlio::io::bag
