#pragma once
// A file descriptor closed when it goes out of scope (the worker's pipe and log, the sandbox's
// ruleset and paths).
#include <unistd.h>

namespace emvlio::server {

class UniqueFd {
 public:
  explicit UniqueFd(int fd = -1) : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

}  // namespace emvlio::server
