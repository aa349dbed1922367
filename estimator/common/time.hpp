#pragma once
// Time in emvlio: int64 nanoseconds since an arbitrary epoch (ROS time for bags, the scenario
// start for the simulator). Seconds as double appear only inside math.
#include <cstdint>
#include <string>

namespace emvlio::common {

using Timestamp = std::int64_t;  // nanoseconds
using Duration = std::int64_t;   // nanoseconds

constexpr Duration kNanosPerSecond = 1'000'000'000;

constexpr double to_seconds(Duration ns) { return static_cast<double>(ns) * 1e-9; }

// Rounds to the nearest nanosecond so that from_seconds(to_seconds(t)) == t for |t| < 2^53 ns.
constexpr Duration from_seconds(double s) {
  const double ns = s * 1e9;
  return static_cast<Duration>(ns < 0 ? ns - 0.5 : ns + 0.5);
}

// Text of a stamp in seconds, exact: "-12.000000500" for -12000000500 ns.
std::string format_seconds(Timestamp stamp);

}  // namespace emvlio::common
