#pragma once
// A growing list that copies in constant time, independent of its length: elements live in
// chunks of kChunkSize; a full chunk is never written again, and the list of full chunks is
// itself immutable and shared (a chunk that fills replaces it by a longer one). A copy takes
// one reference to that list and clones the open, partly filled chunk (at most kChunkSize
// elements), so neither side ever writes what the other reads (safe to hand a copy to another
// thread). The snapshot's map sample and trajectory use it, so that a snapshot of a long run
// costs the same as one of a short run (issue #12's soak).
#include <cstddef>
#include <memory>
#include <vector>

#include "estimator/common/nav_state.hpp"
#include "estimator/common/point.hpp"

namespace emvlio::common {

template <class T, std::size_t ChunkSize, class Alloc = std::allocator<T>>
class SharedChunks {
 public:
  using Chunk = std::vector<T, Alloc>;
  static constexpr std::size_t kChunkSize = ChunkSize;

  SharedChunks() = default;
  explicit SharedChunks(const Chunk& items) {
    for (const auto& p : items) push_back(p);
  }

  void push_back(const T& p) {
    if (open_.empty()) open_.reserve(kChunkSize);
    open_.push_back(p);
    if (open_.size() == kChunkSize) seal_open_chunk();
  }
  void clear() {
    full_.reset();
    open_.clear();
  }
  std::size_t size() const { return full_count() * kChunkSize + open_.size(); }
  bool empty() const { return size() == 0; }
  std::size_t chunk_count() const { return full_count() + (open_.empty() ? 0 : 1); }
  // Where chunk i's elements are stored (copies share full chunks: the same address).
  const T* chunk_data(std::size_t i) const { return i < full_count() ? (*full_)[i]->data() : open_.data(); }
  const T& back() const { return open_.empty() ? full_->back()->back() : open_.back(); }  // not when empty

  template <class F>
  void for_each(F&& f) const {
    if (full_)
      for (const auto& c : *full_)
        for (const auto& p : *c) f(p);
    for (const auto& p : open_) f(p);
  }
  Chunk to_vector() const {
    Chunk out;
    out.reserve(size());
    for_each([&](const T& p) { out.push_back(p); });
    return out;
  }

 private:
  using ChunkList = std::vector<std::shared_ptr<const Chunk>>;

  std::size_t full_count() const { return full_ ? full_->size() : 0; }
  // Copies the list of pointers once per kChunkSize elements: amortized O(size / kChunkSize^2).
  void seal_open_chunk() {
    auto longer = std::make_shared<ChunkList>();
    longer->reserve(full_count() + 1);
    if (full_) *longer = *full_;
    longer->push_back(std::make_shared<const Chunk>(std::move(open_)));
    full_ = std::move(longer);
    open_ = Chunk();
  }

  std::shared_ptr<const ChunkList> full_;  // shared by copies, never modified
  Chunk open_;                             // owned: a copy clones it
};

// Small chunks: a copy clones at most one (3 KB of points, 8.7 KB of poses) and shares the rest.
using PointChunks = SharedChunks<Point, 256, Eigen::aligned_allocator<Point>>;
using PoseChunks = SharedChunks<StampedPose, 64>;

}  // namespace emvlio::common
