// libFuzzer target: the ROS1 bag reader (our bag check, rosbag index/chunk parsing and our
// decoding). The body is fuzz::bag_input (fuzz_inputs.cpp), shared with the regression test
// of tests/io; a bag that reads must also round-trip through our writer, or the
// RoundTripFailure it throws escapes and libFuzzer reports it. See docs/FORMATS.md.
#include <string>

#include <unistd.h>

#include "tests/fuzz/fuzz_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  (void)emvlio::fuzz::bag_input(data, size, dir);
  return 0;
}
