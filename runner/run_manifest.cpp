#include "runner/run_manifest.hpp"

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "estimator/io/atomic_file.hpp"
#include "runner/sha256.hpp"

namespace emvlio::runner {

namespace fs = std::filesystem;

std::string manifest_json(const std::string& out_dir, const RunOutcome& outcome, const std::string& manifest_path) {
  std::vector<fs::path> files;
  std::error_code ec;
  const fs::path skip = manifest_path.empty() ? fs::path() : fs::weakly_canonical(manifest_path, ec);
  for (const auto& entry : fs::directory_iterator(out_dir)) {
    if (!entry.is_regular_file() || entry.is_symlink()) continue;
    if (!skip.empty() && fs::weakly_canonical(entry.path(), ec) == skip) continue;
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  nlohmann::ordered_json j;
  j["format"] = "emvlio-run-manifest";
  j["version"] = 1;
  j["status"] = outcome.completed ? "completed" : "failed";
  j["exit_code"] = outcome.exit_code;
  j["failure"] = outcome.failure;
  j["out"] = out_dir;
  j["files"] = nlohmann::ordered_json::array();
  for (const auto& f : files)
    j["files"].push_back({{"name", f.filename().string()},
                          {"bytes", fs::file_size(f)},
                          {"sha256", sha256_file_hex(f.string())}});
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void write_manifest(const std::string& manifest_path, const std::string& out_dir, const RunOutcome& outcome) {
  io::write_file_atomically(manifest_path, manifest_json(out_dir, outcome, manifest_path));
}

}  // namespace emvlio::runner
