#pragma once
// An index from voxel to the map point in it, beside the ikd-Tree: answers "is this voxel
// taken, and by which point" with one hash probe instead of a box search down the tree
// (the search is memory-bound: one cache miss per level). Open addressing with linear
// probing and backward-shift deletion; 24-byte slots, no allocation per entry.
#include <cstdint>
#include <optional>
#include <vector>

#include "estimator/map/voxel.hpp"

namespace emvlio::map::detail {

class VoxelIndex {
 public:
  // 21 bits per axis (|key| < 2^20 voxels, 419 km at 0.4 m); nullopt outside.
  static std::optional<std::uint64_t> pack(const VoxelKey& k);

  const Point* find(std::uint64_t key) const;
  void set(std::uint64_t key, const Point& p);  // insert or overwrite
  // Asks the cache for the key's home slot ahead of find() (the probes are memory-bound).
  void prefetch(std::uint64_t key) const {
    if (!slots_.empty()) __builtin_prefetch(&slots_[home(key)]);
  }
  void erase(std::uint64_t key);
  // Drops every entry whose point lies in the box (box deletes; O(entries)).
  void erase_in_box(const Box& box);
  void clear();
  std::size_t size() const { return count_; }
  std::size_t memory_bytes() const { return slots_.capacity() * sizeof(Slot); }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  struct Slot {
    std::uint64_t key = kEmpty;
    Point point = Point::Zero();
  };
  std::size_t home(std::uint64_t key) const;
  std::size_t locate(std::uint64_t key) const;  // the key's slot, or the empty slot ending its run
  void grow();

  std::vector<Slot> slots_;
  std::size_t count_ = 0;
};

}  // namespace emvlio::map::detail
