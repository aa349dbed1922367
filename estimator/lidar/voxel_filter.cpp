#include "estimator/lidar/voxel_filter.hpp"

#include <algorithm>
#include <cmath>

namespace emvlio::lidar {
namespace {
// 21 bits per axis, offset so that negative voxel indices pack as unsigned.
constexpr std::int64_t kOffset = 1 << 20;
constexpr std::uint64_t kMask = (1u << 21) - 1;

std::uint64_t voxel_key(const Point& p, float inv_leaf) {
  const auto ix = static_cast<std::int64_t>(std::floor(p.x() * inv_leaf)) + kOffset;
  const auto iy = static_cast<std::int64_t>(std::floor(p.y() * inv_leaf)) + kOffset;
  const auto iz = static_cast<std::int64_t>(std::floor(p.z() * inv_leaf)) + kOffset;
  return ((static_cast<std::uint64_t>(ix) & kMask) << 42) |
         ((static_cast<std::uint64_t>(iy) & kMask) << 21) | (static_cast<std::uint64_t>(iz) & kMask);
}

std::uint64_t mix(std::uint64_t k) {  // splitmix64 finalizer
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ULL;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebULL;
  return k ^ (k >> 31);
}
}  // namespace

// The table is sized to the voxels, not to the points (a scan of 100k points fills a few
// thousand voxels): it stays in cache. It doubles when half full.
void VoxelFilter::grow(std::size_t capacity) {
  std::vector<Slot> old(capacity);
  old.swap(table_);
  const std::size_t mask = table_.size() - 1;
  for (std::uint32_t& u : used_) {
    Slot& s = old[u];
    std::size_t i = mix(s.key) & mask;
    while (table_[i].count != 0) i = (i + 1) & mask;
    table_[i] = s;
    u = static_cast<std::uint32_t>(i);
  }
}

std::size_t VoxelFilter::slot_of(std::uint64_t key) {
  if (2 * (used_.size() + 1) > table_.size()) grow(2 * table_.size());
  const std::size_t mask = table_.size() - 1;
  std::size_t i = mix(key) & mask;
  while (table_[i].count != 0 && table_[i].key != key) i = (i + 1) & mask;  // linear probing
  Slot& s = table_[i];
  if (s.count == 0) {
    s.key = key;
    s.sum.setZero();
    used_.push_back(static_cast<std::uint32_t>(i));
  }
  return i;
}

void VoxelFilter::apply(const PointVector& in, float leaf, PointVector& out) {
  out.clear();
  if (!(leaf > 0.f)) {
    out.assign(in.begin(), in.end());
    return;
  }
  if (table_.empty()) table_.resize(1024);
  const float inv_leaf = 1.f / leaf;
  used_.clear();
  // Neighbouring points of a scan mostly share a voxel: the last one is checked first.
  std::uint64_t last_key = 0;
  std::size_t last = table_.size();
  for (const auto& p : in) {
    if (!p.allFinite()) continue;
    const std::uint64_t key = voxel_key(p, inv_leaf);
    if (last == table_.size() || key != last_key) {
      last = slot_of(key);
      last_key = key;
    }
    Slot& s = table_[last];
    ++s.count;
    s.sum += p.cast<double>();
  }
  std::sort(used_.begin(), used_.end(),
            [this](std::uint32_t a, std::uint32_t b) { return table_[a].key < table_[b].key; });
  out.reserve(used_.size());
  for (std::uint32_t i : used_) {
    Slot& s = table_[i];
    out.push_back((s.sum / static_cast<double>(s.count)).cast<float>());
    s.count = 0;  // leave the table empty for the next call
  }
}

}  // namespace emvlio::lidar
