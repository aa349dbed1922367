#pragma once
// The shared libraries this test process has mapped (/proc/self/maps): what a target really
// links, transitive dependencies included, whatever its CMake says.
#include <fstream>
#include <set>
#include <string>

namespace emvlio::testing {

inline std::set<std::string> loaded_libraries() {
  std::set<std::string> out;
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    const auto slash = line.rfind('/');
    if (slash != std::string::npos && line.find(".so", slash) != std::string::npos)
      out.insert(line.substr(slash + 1));
  }
  return out;
}

// The first loaded library whose name starts with one of `prefixes`, or "".
inline std::string first_loaded(const std::set<std::string>& libs, std::initializer_list<const char*> prefixes) {
  for (const auto& lib : libs)
    for (const char* p : prefixes)
      if (lib.rfind(p, 0) == 0) return lib;
  return "";
}

}  // namespace emvlio::testing
