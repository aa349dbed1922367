#pragma once
// CPU time of the calling thread: the work a stage costs, however loaded the machine (wall
// time on a shared machine includes waiting for a core). For timing only; it never feeds
// back into an estimate.
#include <cstdint>
#include <ctime>

namespace emvlio::common {

inline std::int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

inline double thread_cpu_ms() { return 1e-6 * static_cast<double>(thread_cpu_ns()); }

}  // namespace emvlio::common
