#pragma once
// Confinement of a dataset to the server's dataset roots (issue #15, finding 4): checking the
// top-level path is not enough when a file inside a submitted folder is a symlink to
// /etc/passwd (its content would be read and echoed in the job's error) or a FIFO (the job
// would block forever). Every entry of the dataset, at any depth, must be a regular file or a
// directory, and every symlink must resolve inside one of the roots; a linked directory is
// checked in turn. (The server checks at submission and again when the job starts; a file
// swapped in between the check and the read is the window left, and the readers refuse
// non-regular files on their own: atomic_file.hpp.)
#include <stdexcept>
#include <string>
#include <vector>

namespace emvlio::io {

class DatasetConfinementError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ConfinementLimits {
  std::size_t max_entries = 2'000'000;  // a walk that never ends is an error, not a hang
  int max_depth = 32;
};

// `dataset`: a sequence folder or a bag (with its "<name>.groundtruth.tum" when present).
// Throws DatasetConfinementError naming the entry (relative to the dataset) and what is wrong;
// never anything of a file's contents.
void check_dataset_confined(const std::string& dataset, const std::vector<std::string>& roots,
                            const ConfinementLimits& limits = {});

// True when `path` is `root` or below it (both canonical, compared by path components).
bool path_is_inside(const std::string& path, const std::string& root);

}  // namespace emvlio::io
