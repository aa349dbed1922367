#include "estimator/common/time.hpp"

#include <cstdio>
#include <cstdlib>

namespace emvlio::common {

std::string format_seconds(Timestamp stamp) {
  const bool negative = stamp < 0;
  // Work with the magnitude split into whole seconds and nanoseconds (no overflow at INT64_MIN
  // since |stamp| / 1e9 and |stamp| % 1e9 are taken before negation).
  const long long whole = static_cast<long long>(stamp / kNanosPerSecond);
  const long long frac = static_cast<long long>(stamp % kNanosPerSecond);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%lld.%09lld", negative ? "-" : "", std::llabs(whole),
                std::llabs(frac));
  return buf;
}

}  // namespace emvlio::common
