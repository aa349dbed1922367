#pragma once
// Writing results so that a reader never sees half a file: write to a temporary name in the
// same directory, flush, then rename over the target (atomic on POSIX file systems).
#include <string>
#include <string_view>

namespace emvlio::io {

// Throws std::runtime_error naming the path on failure; the target is untouched then.
void write_file_atomically(const std::string& path, std::string_view contents);

// The whole file. Throws std::runtime_error naming the path when it is missing, unreadable or
// not a regular file: a FIFO, device or socket is refused without blocking on it (a dataset
// folder is hostile input, issue #15).
std::string read_file(const std::string& path);

// Throws std::runtime_error naming the path unless it is (or links to) a regular file.
// Before opening with a stream (which would block on a FIFO without a writer).
void require_regular_file(const std::string& path);

}  // namespace emvlio::io
