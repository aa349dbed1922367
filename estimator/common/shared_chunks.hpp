#pragma once
// A growing list that copies in time independent of its length: elements live in chunks of
// kChunkSize; a full chunk is never written again, so copies share it. A copy clones only the
// last, partly filled chunk, so neither side ever writes what the other reads (safe to hand a
// copy to another thread). The snapshot's map sample and trajectory use it, so that a
// snapshot of a long run costs the same as one of a short run.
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
  SharedChunks(const SharedChunks& other) { *this = other; }
  SharedChunks& operator=(const SharedChunks& other) {
    if (this == &other) return *this;
    chunks_ = other.chunks_;
    size_ = other.size_;
    if (!chunks_.empty() && chunks_.back()->size() < kChunkSize)
      chunks_.back() = std::make_shared<Chunk>(*chunks_.back());  // the one still written
    return *this;
  }
  SharedChunks(SharedChunks&&) noexcept = default;
  SharedChunks& operator=(SharedChunks&&) noexcept = default;
  explicit SharedChunks(const Chunk& items) {
    for (const auto& p : items) push_back(p);
  }

  void push_back(const T& p) {
    if (chunks_.empty() || chunks_.back()->size() == kChunkSize) {
      chunks_.push_back(std::make_shared<Chunk>());
      chunks_.back()->reserve(kChunkSize);
    }
    chunks_.back()->push_back(p);
    ++size_;
  }
  void clear() {
    chunks_.clear();
    size_ = 0;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t chunk_count() const { return chunks_.size(); }
  // Where chunk i's elements are stored (copies share full chunks: the same address).
  const T* chunk_data(std::size_t i) const { return chunks_.at(i)->data(); }
  const T& back() const { return chunks_.back()->back(); }  // not on an empty list

  template <class F>
  void for_each(F&& f) const {
    for (const auto& c : chunks_)
      for (const auto& p : *c) f(p);
  }
  Chunk to_vector() const {
    Chunk out;
    out.reserve(size_);
    for (const auto& c : chunks_) out.insert(out.end(), c->begin(), c->end());
    return out;
  }

 private:
  std::vector<std::shared_ptr<Chunk>> chunks_;
  std::size_t size_ = 0;
};

// Small chunks: a copy clones at most one (12 KB of points, 8.7 KB of poses) and shares the rest.
using PointChunks = SharedChunks<Point, 1024, Eigen::aligned_allocator<Point>>;
using PoseChunks = SharedChunks<StampedPose, 64>;

}  // namespace emvlio::common
