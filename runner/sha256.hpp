#pragma once
// SHA-256 (FIPS 180-4) for the run manifest's checksums (issue #18): a streaming hasher and
// the hex digest of a file. No I/O beyond reading the file it is given.
#include <array>
#include <cstdint>
#include <string>

namespace emvlio::runner {

class Sha256 {
 public:
  Sha256();
  void update(const void* data, std::size_t size);
  // The digest of everything given so far; the hasher must not be updated afterwards.
  std::array<std::uint8_t, 32> finish();

 private:
  void compress(const std::uint8_t* block);
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

std::string to_hex(const std::array<std::uint8_t, 32>& digest);
std::string sha256_hex(const std::string& bytes);
// Reads the file in blocks; throws std::runtime_error naming it when it cannot be read.
std::string sha256_file_hex(const std::string& path);

}  // namespace emvlio::runner
