#include "estimator/common/shared_chunks.hpp"

#include <gtest/gtest.h>

namespace emvlio::common {
namespace {

PointVector numbered(std::size_t n, float offset = 0.f) {
  PointVector v;
  for (std::size_t i = 0; i < n; ++i) v.emplace_back(static_cast<float>(i) + offset, 0.f, 1.f);
  return v;
}

TEST(PointChunks, KeepsOrderAcrossChunks) {
  const std::size_t n = 3 * PointChunks::kChunkSize + 17;
  const PointChunks c(numbered(n));
  EXPECT_EQ(c.size(), n);
  EXPECT_EQ(c.chunk_count(), 4u);
  EXPECT_EQ(c.to_vector(), numbered(n));
  std::size_t seen = 0;
  c.for_each([&](const Point& p) { EXPECT_EQ(p.x(), static_cast<float>(seen++)); });
  EXPECT_EQ(seen, n);
}

// A copy shares every full chunk and clones only the partly filled last one, so writing to
// the original never changes what the copy holds.
TEST(PointChunks, CopySharesFullChunksAndIsIsolatedFromLaterWrites) {
  const std::size_t n = 2 * PointChunks::kChunkSize + 5;
  PointChunks original(numbered(n));
  const PointChunks copy = original;
  EXPECT_EQ(copy.chunk_data(0), original.chunk_data(0));
  EXPECT_EQ(copy.chunk_data(1), original.chunk_data(1));
  EXPECT_NE(copy.chunk_data(2), original.chunk_data(2));
  for (const auto& p : numbered(PointChunks::kChunkSize, 0.5f)) original.push_back(p);
  EXPECT_EQ(copy.to_vector(), numbered(n));
  EXPECT_EQ(original.size(), n + PointChunks::kChunkSize);
  PointChunks assigned;
  assigned = original;
  original.clear();
  EXPECT_EQ(assigned.size(), n + PointChunks::kChunkSize);
  EXPECT_EQ(assigned.to_vector().front().x(), 0.f);
}

}  // namespace
}  // namespace emvlio::common
