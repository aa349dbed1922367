#pragma once
// The filesystem a job's worker may touch (issue #15, deliver 4), enforced by the kernel with
// Landlock: after confine_worker() the process reads only beneath `read_only` (the dataset
// roots, the config dir, the system's libraries) and writes only beneath `read_write` (its job
// directory). Every later open is checked by the kernel against the resolved path, so a file
// swapped for a symlink to /etc/passwd after the dataset walk (io::check_dataset_confined)
// cannot be read: the window that check leaves is closed. Kernels without Landlock (before
// 5.13, or with it disabled) get the walk alone, and the result says so.
#include <string>
#include <vector>

namespace emvlio::server {

struct SandboxResult {
  bool confined = false;
  int abi = 0;        // the kernel's Landlock ABI version; 0: none
  std::string note;   // why not confined, or what was applied
};

// Irreversible for this process and its children. Paths that do not exist are skipped.
SandboxResult confine_worker(const std::vector<std::string>& read_only, const std::vector<std::string>& read_write);

}  // namespace emvlio::server
