#pragma once
// Opening a recorded sequence: a ROS1 bag (path ending in ".bag") or a sequence folder.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "estimator/common/rig.hpp"
#include "estimator/io/sequence_source.hpp"

namespace emvlio::io {

struct BagReadOptions {
  // Bags store messages by receive time; header stamps (what we order by) can lag it (an
  // Ouster scan is published ~0.1 s after its start stamp). Measurements are held back until
  // the newest stamp read is this far ahead of them, then released in stamp order; a message
  // older than what was released already is an error.
  common::Duration reorder_window_ns = 500'000'000;
  // Upper bound on measurements held at once (the read-ahead is bounded by both).
  int max_buffered = 4096;
  // Caps on sizes stated in the file, checked before anything of that size is allocated
  // (issue #22): a bag chunk (uncompressed) and a compressed image's width x height.
  std::uint64_t max_chunk_bytes = std::uint64_t{512} << 20;
  std::uint64_t max_image_pixels = std::uint64_t{1} << 26;
};

// The rig's topics (bag) or its streams (folder) are read; a missing one is an error naming
// it. Throws std::runtime_error naming the path on unreadable or corrupt input.
std::unique_ptr<SequenceSource> open_sequence(const std::string& path,
                                              const common::RigParams& rig,
                                              const BagReadOptions& bag_options = {});

std::unique_ptr<SequenceSource> open_bag(const std::string& path, const common::RigParams& rig,
                                         const BagReadOptions& options = {});
std::unique_ptr<SequenceSource> open_folder(const std::string& dir, const common::RigParams& rig);

// The rig a sequence folder was written with (its rig.yaml); nullopt for a bag.
std::optional<common::RigParams> recorded_rig(const std::string& path);

// The ground truth stored with a sequence (groundtruth.tum in a folder, <name>.groundtruth.tum
// next to <name>.bag), or "" when there is none.
std::string groundtruth_path(const std::string& path);

}  // namespace emvlio::io
