#include "estimator/map/voxel_index.hpp"

namespace emvlio::map::detail {

std::optional<std::uint64_t> VoxelIndex::pack(const VoxelKey& k) {
  constexpr std::int64_t kHalf = std::int64_t{1} << 20;
  auto in = [](std::int64_t v) { return v >= -kHalf && v < kHalf; };
  if (!in(k.x) || !in(k.y) || !in(k.z)) return std::nullopt;
  auto bits = [](std::int64_t v) { return static_cast<std::uint64_t>(v + kHalf); };
  return bits(k.x) | bits(k.y) << 21 | bits(k.z) << 42;  // never kEmpty: bit 63 stays 0
}

// Homes keep space together: the 4 x 4 x 4 voxels of a block share a 64-slot window (the
// low 2 bits of each axis pick the slot in it), and splitmix64's finalizer scatters the blocks.
// Inserts come in Z-order, which visits a block's voxels one after the other, so consecutive
// probes mostly hit cache lines already loaded.
std::size_t VoxelIndex::home(std::uint64_t key) const {
  constexpr std::uint64_t kLow = 3 | 3ULL << 21 | 3ULL << 42;
  const std::uint64_t local = (key & 3) | (key >> 21 & 3) << 2 | (key >> 42 & 3) << 4;
  std::uint64_t block = key & ~kLow;
  block ^= block >> 30;
  block *= 0xbf58476d1ce4e5b9ULL;
  block ^= block >> 27;
  block *= 0x94d049bb133111ebULL;
  block ^= block >> 31;
  return static_cast<std::size_t>(block << 6 | local) & (slots_.size() - 1);
}

std::size_t VoxelIndex::locate(std::uint64_t key) const {
  std::size_t i = home(key);
  while (slots_[i].key != kEmpty && slots_[i].key != key) i = (i + 1) & (slots_.size() - 1);
  return i;
}

const Point* VoxelIndex::find(std::uint64_t key) const {
  if (count_ == 0) return nullptr;
  const Slot& s = slots_[locate(key)];
  return s.key == key ? &s.point : nullptr;
}

void VoxelIndex::set(std::uint64_t key, const Point& p) {
  if (4 * (count_ + 1) > 3 * slots_.size()) grow();  // load <= 3/4
  Slot& s = slots_[locate(key)];
  if (s.key != key) {
    s.key = key;
    ++count_;
  }
  s.point = p;
}

void VoxelIndex::erase(std::uint64_t key) {
  if (count_ == 0) return;
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = locate(key);
  if (slots_[i].key != key) return;
  // Backward-shift deletion: pull later members of the probe run into the hole when their
  // home does not lie cyclically in (hole, their slot].
  for (std::size_t j = i;;) {
    j = (j + 1) & mask;
    if (slots_[j].key == kEmpty) break;
    const std::size_t h = home(slots_[j].key);
    const bool stays = i <= j ? (h > i && h <= j) : (h > i || h <= j);
    if (stays) continue;
    slots_[i] = slots_[j];
    i = j;
  }
  slots_[i] = Slot{};
  --count_;
}

void VoxelIndex::erase_in_box(const Box& box) {
  std::vector<Slot> old;
  old.swap(slots_);
  slots_.assign(old.size(), Slot{});
  count_ = 0;
  for (const Slot& s : old)
    if (s.key != kEmpty && !box.contains(s.point)) set(s.key, s.point);
}

void VoxelIndex::clear() {
  slots_.clear();
  slots_.shrink_to_fit();
  count_ = 0;
}

void VoxelIndex::grow() {
  std::vector<Slot> old;
  old.swap(slots_);
  slots_.assign(old.empty() ? 1024 : old.size() * 2, Slot{});
  count_ = 0;
  for (const Slot& s : old)
    if (s.key != kEmpty) set(s.key, s.point);
}

}  // namespace emvlio::map::detail
