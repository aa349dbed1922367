// The structure rosbag follows when it opens and reads a 2.0 bag, checked in the order it
// follows it: the bag header (index_pos, conn_count, chunk_count) -> at index_pos exactly
// conn_count connection records then chunk_count chunk infos -> each chunk (compression, size)
// followed by one index record per connection in its chunk info -> every index offset at a
// message record inside its uncompressed chunk. Every record inside a chunk is walked too, and
// messages of the types we decode have their serialized lengths checked (ros_message_layout).
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include "estimator/io/bag_format.hpp"

namespace emvlio::io::bag {

namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::uint64_t kMagicSize = sizeof(kMagic) - 1;
enum Op : std::uint8_t {
  kMessageData = 0x02, kBagHeader = 0x03, kIndexData = 0x04, kChunk = 0x05, kChunkInfo = 0x06,
  kConnection = 0x07
};

[[noreturn]] void fail(std::uint64_t offset, std::string what) {
  throw FormatError{offset, std::move(what)};
}

class FileSource : public ByteSource {
 public:
  explicit FileSource(const std::string& path) : f_(std::fopen(path.c_str(), "rb"), &std::fclose) {
    if (!f_ || std::fseek(f_.get(), 0, SEEK_END) != 0)
      throw std::runtime_error(path + ": cannot open the bag: " + std::strerror(errno));
    size_ = static_cast<std::uint64_t>(ftello(f_.get()));
  }
  std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, void* dst, std::size_t n) override {
    if (fseeko(f_.get(), static_cast<off_t>(offset), SEEK_SET) != 0 ||
        std::fread(dst, 1, n, f_.get()) != n)
      fail(offset, "read error (" + std::to_string(n) + " bytes)");
  }

 private:
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f_;
  std::uint64_t size_ = 0;
};

class BufferSource : public ByteSource {
 public:
  explicit BufferSource(const std::vector<std::uint8_t>& b) : b_(b) {}
  std::uint64_t size() const override { return b_.size(); }
  void read(std::uint64_t offset, void* dst, std::size_t n) override {
    std::memcpy(dst, b_.data() + offset, n);
  }

 private:
  const std::vector<std::uint8_t>& b_;
};

// A fault inside a chunk, reported with the chunk's file offset.
struct ChunkError {
  std::uint64_t chunk;
  FormatError error;
};

struct Connection {
  std::string topic;
  const CheckedType* checked = nullptr;
};

struct ChunkInfo {
  std::uint64_t offset = 0;  // of the chunk info record
  std::uint64_t pos = 0;     // of the chunk record
  std::map<std::uint32_t, std::uint32_t> counts;  // connection -> messages
};

std::vector<std::uint8_t> read_data(ByteSource& src, const Record& r) {
  std::vector<std::uint8_t> d(r.data_len);  // read_record bounded data_len by the source
  src.read(r.data_offset, d.data(), d.size());
  return d;
}

// The data of a record that is a table of n entries of `each` bytes (chunk info, index).
std::vector<std::uint8_t> table(ByteSource& src, const Record& r, std::uint32_t n,
                                std::uint32_t each, const char* what) {
  if (r.data_len != std::uint64_t{n} * each)
    fail(r.offset, std::string(what) + ": " + std::to_string(n) + " entries of " +
                       std::to_string(each) + " bytes, but " + std::to_string(r.data_len) +
                       " data bytes");
  return read_data(src, r);
}

void expect_op(const Record& r, std::uint8_t op, const char* what) {
  if (r.op != op)
    fail(r.offset, std::string("expected ") + what + " (op " + std::to_string(op) +
                       "), found op " + std::to_string(r.op));
}

class Validator {
 public:
  Validator(const std::string& path, const std::vector<CheckedType>& types, const Limits& l)
      : file_(path), types_(types), limits_(l) {}

  Summary run() {
    check_magic();
    const Record h = read_record(file_, kMagicSize, limits_);
    expect_op(h, kBagHeader, "the bag header");
    if (h.fields.count("encryptor")) fail(h.offset, "encrypted bags are not supported");
    const std::uint64_t index_pos = u64_field(h, "index_pos");
    if (index_pos == 0)
      fail(h.offset, "the bag has no index: truncated or not closed (`rosbag reindex` can "
                     "repair it)");
    if (index_pos < h.end() || index_pos >= file_.size())
      fail(h.offset, "index_pos " + std::to_string(index_pos) + " is outside the file's " +
                         std::to_string(file_.size()) + " bytes: truncated or corrupt "
                         "(`rosbag reindex` can repair a truncated bag)");
    index_pos_ = index_pos;
    const std::uint32_t conn_count = u32_field(h, "conn_count");
    const std::uint32_t chunk_count = u32_field(h, "chunk_count");
    const std::uint64_t end = read_index(conn_count, chunk_count, h.end());
    if (end != file_.size())
      fail(end, std::to_string(file_.size() - end) + " bytes after the last of the " +
                    std::to_string(chunk_count) + " chunk infos the bag header states");
    for (const ChunkInfo& c : chunks_) check_chunk(c);
    summary_.connections = conn_count;
    summary_.chunks = chunk_count;
    return summary_;
  }

 private:
  void check_magic() {
    char head[kMagicSize] = {};
    if (file_.size() >= kMagicSize) file_.read(0, head, kMagicSize);
    if (file_.size() < kMagicSize || std::memcmp(head, kMagic, kMagicSize) != 0)
      fail(0, "not a ROS bag 2.0 (the file does not start with '#ROSBAG V2.0')");
  }

  // The connection and chunk info records at index_pos; returns where they end.
  std::uint64_t read_index(std::uint32_t conn_count, std::uint32_t chunk_count,
                           std::uint64_t chunks_start) {
    std::uint64_t at = index_pos_;
    for (std::uint32_t i = 0; i < conn_count; ++i) {
      const Record r = next_index_record(at, i, conn_count, "connection", kConnection);
      const std::uint32_t id = u32_field(r, "conn");
      if (connections_.count(id)) fail(r.offset, "connection " + std::to_string(id) + " twice");
      connections_[id] = connection(r, file_);
      at = r.end();
    }
    for (std::uint32_t i = 0; i < chunk_count; ++i) {
      const Record r = next_index_record(at, i, chunk_count, "chunk info", kChunkInfo);
      chunks_.push_back(chunk_info(r, chunks_start));
      at = r.end();
    }
    return at;
  }

  // Record i of the n the bag header states; a fault names which one was expected (a count
  // larger than the records makes the index read run into whatever follows).
  Record next_index_record(std::uint64_t at, std::uint32_t i, std::uint32_t n, const char* what,
                           std::uint8_t op) {
    const std::string which = std::string(what) + " record " + std::to_string(i + 1) + " of the " +
                              std::to_string(n) + " the bag header states: ";
    if (at >= file_.size()) fail(at, which + "the file ends before it");
    try {
      const Record r = read_record(file_, at, limits_);
      expect_op(r, op, what);
      return r;
    } catch (const FormatError& e) {
      fail(e.offset, which + e.what);
    }
  }

  Connection connection(const Record& r, ByteSource& src) {
    const std::vector<std::uint8_t> data = read_data(src, r);
    Record ch;  // the connection header (topic, type, md5sum, message_definition)
    ch.offset = r.data_offset;
    ch.fields = parse_fields(data.data(), data.size(), r.data_offset);
    Connection c;
    c.topic = text_field(r, "topic");
    const std::string type = text_field(ch, "type"), md5 = text_field(ch, "md5sum");
    for (const CheckedType& t : types_)
      if (t.datatype == type && t.md5sum == md5) c.checked = &t;
    return c;
  }

  ChunkInfo chunk_info(const Record& r, std::uint64_t chunks_start) {
    if (u32_field(r, "ver") != 1) fail(r.offset, "chunk info version is not 1");
    ChunkInfo c;
    c.offset = r.offset;
    c.pos = u64_field(r, "chunk_pos");
    (void)u64_field(r, "start_time");
    (void)u64_field(r, "end_time");
    const std::uint32_t n = u32_field(r, "count");
    if (c.pos < chunks_start || c.pos >= index_pos_)
      fail(r.offset, "chunk_pos " + std::to_string(c.pos) + " is not between the bag header "
                         "and the index (bytes " + std::to_string(chunks_start) + " to " +
                         std::to_string(index_pos_) + ")");
    const std::vector<std::uint8_t> d = table(file_, r, n, 8, "chunk info of connections");
    for (std::uint32_t k = 0; k < n; ++k) {
      std::uint32_t conn = 0, count = 0;
      std::memcpy(&conn, d.data() + 8 * k, 4);
      std::memcpy(&count, d.data() + 8 * k + 4, 4);
      if (!connections_.count(conn))
        fail(r.offset, "chunk info names connection " + std::to_string(conn) +
                           ", which the index does not have");
      c.counts[conn] = count;
    }
    if (c.counts.size() != n) fail(r.offset, "chunk info names a connection twice");
    return c;
  }

  void check_chunk(const ChunkInfo& info) {
    const Record r = read_record(file_, info.pos, limits_);
    expect_op(r, kChunk, "a chunk record (at the chunk info's chunk_pos)");
    const std::vector<std::uint8_t> raw = uncompressed(r);
    std::map<std::uint64_t, std::pair<std::uint8_t, std::uint32_t>> records;  // op, conn
    try {
      records = walk_chunk(raw);
    } catch (const FormatError& e) {
      throw ChunkError{info.pos, e};
    }
    std::uint64_t at = r.end();
    for (std::size_t i = 0; i < info.counts.size(); ++i) {
      if (at >= index_pos_)
        fail(at, "chunk at byte " + std::to_string(info.pos) + " has " + std::to_string(i) +
                     " index records, its chunk info states " +
                     std::to_string(info.counts.size()));
      const Record ix = read_record(file_, at, limits_);
      check_index(ix, info, records);
      at = ix.end();
    }
  }

  std::vector<std::uint8_t> uncompressed(const Record& r) {
    const std::string compression = text_field(r, "compression");
    const std::uint32_t size = u32_field(r, "size");
    if (size > limits_.max_chunk_bytes || r.data_len > limits_.max_chunk_bytes)
      fail(r.offset, "chunk of " + std::to_string(std::max(size, r.data_len)) +
                         " bytes exceeds the cap of " + std::to_string(limits_.max_chunk_bytes));
    std::vector<std::uint8_t> in = read_data(file_, r);
    if (compression == "none") {
      if (size != r.data_len)
        fail(r.offset, "uncompressed chunk states size " + std::to_string(size) + " but holds " +
                           std::to_string(r.data_len) + " bytes");
      return in;
    }
    std::vector<std::uint8_t> out(size);
    unsigned int got = size;
    bool ok = false;
    if (compression == "bz2")
      ok = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &got,
                                      reinterpret_cast<char*>(in.data()), r.data_len, 0, 0) == BZ_OK;
    else if (compression == "lz4")
      ok = roslz4_buffToBuffDecompress(reinterpret_cast<char*>(in.data()), r.data_len,
                                       reinterpret_cast<char*>(out.data()), &got) == ROSLZ4_OK;
    else
      fail(r.offset, "chunk compression '" + compression + "' is not none, bz2 or lz4");
    if (!ok || got != size)
      fail(r.offset, compression + " chunk does not decompress to its stated " +
                         std::to_string(size) + " bytes");
    return out;
  }

  // Every record of a chunk, by offset: message data and connection records only.
  std::map<std::uint64_t, std::pair<std::uint8_t, std::uint32_t>> walk_chunk(
      const std::vector<std::uint8_t>& raw) {
    BufferSource src(raw);
    std::map<std::uint64_t, std::pair<std::uint8_t, std::uint32_t>> out;
    for (std::uint64_t at = 0; at < raw.size();) {
      const Record r = read_record(src, at, limits_);
      if (r.op != kConnection && r.op != kMessageData)
        fail(at, "op " + std::to_string(r.op) + " inside a chunk (only message data and "
                                                 "connection records belong there)");
      const std::uint32_t conn = u32_field(r, "conn");
      if (r.op == kConnection) {
        (void)connection(r, src);
      } else {
        (void)u64_field(r, "time");
        check_message(r, raw, conn);
      }
      out[at] = {r.op, conn};
      at = r.end();
    }
    return out;
  }

  void check_message(const Record& r, const std::vector<std::uint8_t>& raw, std::uint32_t conn) {
    const auto c = connections_.find(conn);
    if (c == connections_.end())
      fail(r.offset, "message of connection " + std::to_string(conn) + ", which the index does "
                                                                       "not have");
    ++summary_.messages;
    if (!c->second.checked) return;
    try {
      check_layout(c->second.checked->layout, raw.data() + r.data_offset, r.data_len);
    } catch (const std::runtime_error& e) {
      fail(r.offset, c->second.checked->datatype + " message on " + c->second.topic + ": " +
                         e.what());
    }
  }

  void check_index(const Record& ix, const ChunkInfo& info,
                   const std::map<std::uint64_t, std::pair<std::uint8_t, std::uint32_t>>& records) {
    expect_op(ix, kIndexData, "an index data record after the chunk");
    if (u32_field(ix, "ver") != 1) fail(ix.offset, "index data version is not 1");
    const std::uint32_t conn = u32_field(ix, "conn"), count = u32_field(ix, "count");
    const auto stated = info.counts.find(conn);
    if (stated == info.counts.end() || stated->second != count)
      fail(ix.offset, "index of connection " + std::to_string(conn) + " with " +
                          std::to_string(count) + " messages does not match the chunk info");
    const std::vector<std::uint8_t> d = table(file_, ix, count, 12, "index of messages");
    for (std::uint32_t k = 0; k < count; ++k) {
      std::uint32_t offset = 0;
      std::memcpy(&offset, d.data() + 12 * k + 8, 4);
      // rosbag reads from the offset on, skipping connection records, to a message record.
      auto it = records.find(offset);
      while (it != records.end() && it->second.first == kConnection) ++it;
      if (it == records.end() || it->second.second != conn)
        fail(ix.offset, "index entry " + std::to_string(k) + ": chunk offset " +
                            std::to_string(offset) + " is not a message of connection " +
                            std::to_string(conn) + " in the chunk at byte " +
                            std::to_string(info.pos));
    }
  }

  FileSource file_;
  const std::vector<CheckedType>& types_;
  Limits limits_;
  std::uint64_t index_pos_ = 0;
  std::map<std::uint32_t, Connection> connections_;
  std::vector<ChunkInfo> chunks_;
  Summary summary_;
};

}  // namespace

Summary validate_bag(const std::string& path, const std::vector<CheckedType>& types,
                     const Limits& limits) {
  try {
    return Validator(path, types, limits).run();
  } catch (const FormatError& e) {
    throw std::runtime_error(path + ": record at byte " + std::to_string(e.offset) + ": " +
                             e.what);
  } catch (const ChunkError& e) {
    throw std::runtime_error(path + ": chunk at byte " + std::to_string(e.chunk) +
                             ", record at chunk byte " + std::to_string(e.error.offset) + ": " +
                             e.error.what);
  }
}

}  // namespace emvlio::io::bag
