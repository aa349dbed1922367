// libFuzzer target: decoding sensor_msgs/PointCloud2 by field name/offset/datatype. The body
// is fuzz::pointcloud2_input (fuzz_inputs.cpp), shared with the regression test of tests/io;
// a scan that decodes must round-trip through the Ouster layout. See docs/FORMATS.md.
#include "tests/fuzz/fuzz_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)emvlio::fuzz::pointcloud2_input(data, size);
  return 0;
}
