#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "hymesh/memory.hpp"

using namespace hymesh;

// Small blocks stay on the heap: the pool's first doublings must not each cost a mapping.
TEST(Memory, SmallBlocksAreNotMapped) {
  EXPECT_EQ(map_own_pages(1024), nullptr);
  EXPECT_EQ(map_own_pages(256 * 1024 - 1), nullptr);
  int on_heap = 0;
  EXPECT_FALSE(unmap_own_pages(&on_heap, sizeof on_heap));
}

#ifdef __linux__
// A large block is a mapping of its own (page-aligned), writable over its whole length rounded
// up to 2 MiB, and returned to the system by unmap.
TEST(Memory, LargeBlocksAreHugePageAlignedMappings) {
  const std::size_t bytes = 3 * 1024 * 1024 + 17;
  void* p = map_own_pages(bytes);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % 4096u, 0u);
  std::memset(p, 0xab, 4u << 20);  // rounded up to 4 MiB
  EXPECT_EQ(static_cast<unsigned char*>(p)[(4u << 20) - 1], 0xab);
  EXPECT_TRUE(unmap_own_pages(p, bytes));
}
#endif

// The node pool's allocator behind a vector: values survive the doublings across the heap /
// mapping threshold in both directions.
TEST(Memory, NodePoolAllocatorKeepsValuesAcrossGrowthAndShrink) {
  std::vector<std::uint64_t, NodePoolAllocator<std::uint64_t>> v;
  for (std::uint64_t i = 0; i < (1u << 20); ++i) v.push_back(i * 2654435761u);
  for (std::uint64_t i = 0; i < v.size(); i += 997) ASSERT_EQ(v[i], i * 2654435761u);
  v.resize(100);
  v.shrink_to_fit();
  for (std::uint64_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], i * 2654435761u);
  std::vector<std::uint64_t, NodePoolAllocator<std::uint64_t>> w(v);
  EXPECT_TRUE(w == v);
}

// After the heap settings the heap still hands out and takes back large blocks.
TEST(Memory, HeapSettingsKeepAllocationWorking) {
  keep_freed_memory_for_reuse();
  for (int round = 0; round < 3; ++round) {
    std::vector<double> a(4u << 20, 1.0);
    EXPECT_EQ(a.back(), 1.0);
  }
}
