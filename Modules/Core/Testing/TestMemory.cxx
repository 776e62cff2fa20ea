#include "lumenMemory.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>

#include <unistd.h>

TEST(Memory, FreedLargeBlocksStayInTheHeap)
{
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP()
    << "AddressSanitizer's allocator replaces the C library's, whose thresholds this sets";
#endif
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

TEST(Memory, CheckedProductRefusesWhatDoesNotFitIn64Bits)
{
  EXPECT_EQ(lumen::CheckedProduct({}), 1u);
  EXPECT_EQ(lumen::CheckedProduct({ 512, 512, 400, 2 }), 209715200u);
  EXPECT_EQ(lumen::CheckedProduct({ 0, UINT64_MAX, UINT64_MAX }), 0u);
  // 2^32 x 2^32 wraps to 0 in 64-bit arithmetic.
  EXPECT_FALSE(lumen::CheckedProduct({ 1ull << 32, 1ull << 32 }));
  EXPECT_FALSE(lumen::CheckedProduct({ 4294967295ull, 4294967295ull, 4294967295ull }));
  EXPECT_EQ(lumen::CheckedProduct({ 1ull << 31, 1ull << 32 }), 1ull << 63);
}

TEST(Memory, AvailableMemoryIsBelowThePhysicalMemory)
{
  const std::uint64_t available = lumen::AvailableMemoryBytes();
  EXPECT_GT(available, 0u);
  const std::uint64_t physical = static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) *
    static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  EXPECT_LE(available, physical);
}
