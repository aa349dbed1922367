#include "estimator/io/dataset_confinement.hpp"

#include <algorithm>
#include <filesystem>
#include <set>
#include <system_error>

namespace emvlio::io {

namespace fs = std::filesystem;

bool path_is_inside(const std::string& path, const std::string& root) {
  const fs::path p(path), r(root);
  auto pi = p.begin();
  for (auto ri = r.begin(); ri != r.end(); ++ri, ++pi) {
    if (ri->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *ri) return false;
  }
  return true;
}

namespace {

const char* kind_name(fs::file_type t) {
  switch (t) {
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::socket: return "a socket";
    case fs::file_type::block:
    case fs::file_type::character: return "a device";
    default: return "not a regular file or folder";
  }
}

class Walk {
 public:
  Walk(fs::path top, const std::vector<std::string>& roots, const ConfinementLimits& limits)
      : top_(std::move(top)), limits_(limits) {
    for (const auto& r : roots) {
      std::error_code ec;
      const fs::path c = fs::canonical(r, ec);
      if (!ec) roots_.push_back(c.string());
    }
  }

  [[noreturn]] void fail(const fs::path& entry, const std::string& why) const {
    std::string shown = entry.lexically_relative(top_.parent_path()).string();
    if (shown.empty() || shown.rfind("..", 0) == 0) shown = entry.filename().string();
    throw DatasetConfinementError(shown + ": " + why);
  }

  // One entry: follows a symlink only as far as the roots allow; recurses into folders.
  void check(const fs::path& entry, int depth) {
    if (++entries_ > limits_.max_entries) fail(entry, "more than " + std::to_string(limits_.max_entries) + " entries");
    std::error_code ec;
    const fs::file_status link = fs::symlink_status(entry, ec);
    if (ec) fail(entry, "cannot be inspected");
    fs::path target = entry;
    if (fs::is_symlink(link)) {
      target = fs::canonical(entry, ec);
      if (ec) fail(entry, "is a broken symlink");
      const auto inside = [&](const std::string& root) { return path_is_inside(target.string(), root); };
      if (std::none_of(roots_.begin(), roots_.end(), inside)) fail(entry, "is a symlink that leaves the dataset roots");
    }
    const fs::file_status st = fs::status(target, ec);
    if (ec) fail(entry, "cannot be inspected");
    if (fs::is_regular_file(st)) return;
    if (!fs::is_directory(st)) fail(entry, std::string("is ") + kind_name(st.type()));
    if (depth >= limits_.max_depth) fail(entry, "is nested more than " + std::to_string(limits_.max_depth) + " folders deep");
    const fs::path canonical = fs::canonical(target, ec);
    if (ec || !visited_.insert(canonical.string()).second) return;  // a folder linked twice: once
    // Listed through the path as given, so that errors name entries as the user sees them.
    for (fs::directory_iterator it(entry, ec), end; !ec && it != end; it.increment(ec)) check(it->path(), depth + 1);
    if (ec) fail(entry, "cannot be listed");
  }

 private:
  fs::path top_;
  ConfinementLimits limits_;
  std::vector<std::string> roots_;
  std::set<std::string> visited_;
  std::size_t entries_ = 0;
};

}  // namespace

void check_dataset_confined(const std::string& dataset, const std::vector<std::string>& roots,
                            const ConfinementLimits& limits) {
  const fs::path top = fs::path(dataset).lexically_normal();
  Walk walk(top, roots, limits);
  walk.check(top, 0);
  if (fs::is_directory(top)) return;
  // A bag's ground truth sits beside it (io::groundtruth_path).
  fs::path gt = top;
  gt.replace_extension(".groundtruth.tum");
  std::error_code ec;
  if (fs::exists(fs::symlink_status(gt, ec))) walk.check(gt, 0);
}

}  // namespace emvlio::io
