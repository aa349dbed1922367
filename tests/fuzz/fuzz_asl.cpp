// libFuzzer target: fuzz::asl_input (fuzz_asl_inputs.cpp), see docs/FORMATS.md "Fuzzing".
#include <string>

#include <unistd.h>

#include "tests/fuzz/fuzz_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  (void)emvlio::fuzz::asl_input(data, size, dir);
  return 0;
}
