#include "server/worker_sandbox.hpp"

#include <fcntl.h>
#include <linux/landlock.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "server/unique_fd.hpp"

namespace emvlio::server {

namespace {

// Landlock ABI 1 rights (kernel 5.13); REFER (moving files between folders) from ABI 2.
constexpr __u64 kReadRights = LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_READ_DIR;
constexpr __u64 kExecRights = LANDLOCK_ACCESS_FS_EXECUTE;
constexpr __u64 kWriteRights = LANDLOCK_ACCESS_FS_WRITE_FILE | LANDLOCK_ACCESS_FS_REMOVE_DIR |
                               LANDLOCK_ACCESS_FS_REMOVE_FILE | LANDLOCK_ACCESS_FS_MAKE_DIR |
                               LANDLOCK_ACCESS_FS_MAKE_REG;
constexpr __u64 kAbi1Rights = kReadRights | kExecRights | kWriteRights | LANDLOCK_ACCESS_FS_MAKE_CHAR |
                              LANDLOCK_ACCESS_FS_MAKE_SOCK | LANDLOCK_ACCESS_FS_MAKE_FIFO |
                              LANDLOCK_ACCESS_FS_MAKE_BLOCK | LANDLOCK_ACCESS_FS_MAKE_SYM;

std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

// Allows `rights` beneath `path`; false (with errno) on a real failure, true when added or when
// the path does not exist.
bool allow(int ruleset, const std::string& path, __u64 rights) {
  UniqueFd dir(open(path.c_str(), O_PATH | O_CLOEXEC));
  if (dir.get() < 0) return errno == ENOENT || errno == ENOTDIR;
  landlock_path_beneath_attr rule{};
  rule.allowed_access = rights;
  rule.parent_fd = dir.get();
  if (syscall(SYS_landlock_add_rule, ruleset, LANDLOCK_RULE_PATH_BENEATH, &rule, 0) == 0) return true;
  // A plain file (e.g. /dev/null) takes only file rights.
  if (errno != EINVAL) return false;
  rule.allowed_access = rights & (LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_WRITE_FILE | kExecRights);
  return syscall(SYS_landlock_add_rule, ruleset, LANDLOCK_RULE_PATH_BENEATH, &rule, 0) == 0;
}

}  // namespace

SandboxResult confine_worker(const std::vector<std::string>& read_only, const std::vector<std::string>& read_write) {
  SandboxResult out;
  const long abi = syscall(SYS_landlock_create_ruleset, nullptr, 0, LANDLOCK_CREATE_RULESET_VERSION);
  if (abi < 1) {
    out.note = errno_text("Landlock unavailable (the dataset walk alone confines this job)");
    return out;
  }
  out.abi = static_cast<int>(abi);
  const __u64 handled = kAbi1Rights | (abi >= 2 ? LANDLOCK_ACCESS_FS_REFER : 0);
  landlock_ruleset_attr attr{};
  attr.handled_access_fs = handled;
  UniqueFd ruleset(static_cast<int>(syscall(SYS_landlock_create_ruleset, &attr, sizeof attr, 0)));
  if (ruleset.get() < 0) {
    out.note = errno_text("landlock_create_ruleset");
    return out;
  }
  for (const auto& path : read_only)
    if (!allow(ruleset.get(), path, kReadRights | kExecRights)) {
      out.note = errno_text(("landlock_add_rule " + path).c_str());
      return out;
    }
  for (const auto& path : read_write)
    if (!allow(ruleset.get(), path, kReadRights | kWriteRights)) {
      out.note = errno_text(("landlock_add_rule " + path).c_str());
      return out;
    }
  // Required to restrict oneself without privileges; also: no setuid gains from here on.
  if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0 || syscall(SYS_landlock_restrict_self, ruleset.get(), 0) != 0) {
    out.note = errno_text("landlock_restrict_self");
    return out;
  }
  out.confined = true;
  out.note = "Landlock ABI " + std::to_string(abi) + ": reads beneath " + std::to_string(read_only.size()) +
             " paths, writes beneath " + std::to_string(read_write.size());
  return out;
}

}  // namespace emvlio::server
