// libFuzzer target: the PCD and PLY parsers (the sequence folder's scan files are PCD). The
// body is fuzz::point_cloud_input (fuzz_inputs.cpp), shared with the regression test of
// tests/io: whatever parses must read back equal from binary_compressed PCD, or the
// RoundTripFailure escapes and libFuzzer reports it. See docs/FORMATS.md.
#include "tests/fuzz/fuzz_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)emvlio::fuzz::point_cloud_input(data, size);
  return 0;
}
