#pragma once
// What `emvlio run --manifest FILE` writes (issue #18, deliver 1): the batch contract's receipt.
// A run reads its input and config and writes only its --out folder; the manifest lists every
// file it left there with its size and SHA-256, the outcome and the exit code, so a scheduler
// (Slurm array task, `emvlio sweep`) can check a result without trusting the folder's state:
//   {"format": "emvlio-run-manifest", "version": 1, "status": "completed" | "failed",
//    "exit_code": 0 | 1, "failure": "...", "out": "<dir>",
//    "files": [{"name": "trajectory.tum", "bytes": 1234, "sha256": "..."}, ...]}
// Files are the folder's regular files (not the manifest itself), sorted by name.
#include <string>

namespace emvlio::runner {

struct RunOutcome {
  bool completed = false;
  int exit_code = 1;
  std::string failure;  // why not completed
};

std::string manifest_json(const std::string& out_dir, const RunOutcome& outcome,
                          const std::string& manifest_path = "");
// Written atomically; throws std::runtime_error when a file cannot be read or it cannot write.
void write_manifest(const std::string& manifest_path, const std::string& out_dir, const RunOutcome& outcome);

}  // namespace emvlio::runner
