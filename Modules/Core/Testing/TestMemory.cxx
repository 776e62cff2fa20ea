#include "lumenMemory.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

TEST(Memory, FreedLargeBlocksStayInTheHeap)
{
  const long long before = lumen::MappedHeapBytes();
  if (before < 0)
  {
    GTEST_SKIP() << "the C library does not report its mapped blocks";
  }
  ASSERT_TRUE(lumen::RetainFreedMemory());
  constexpr size_t Size = 64u << 20; // far above glibc's default mmap threshold (128 KiB..32 MiB)
  {
    std::unique_ptr<char[]> block(new char[Size]);
    std::memset(block.get(), 1, Size);
    // The block came from the heap, not from a mapping of its own.
    EXPECT_EQ(lumen::MappedHeapBytes(), before);
  }
  EXPECT_EQ(lumen::MappedHeapBytes(), before);
}
