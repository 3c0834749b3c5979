#include "conetrack/core/memory.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace conetrack {
namespace {

// After the call an 8 MB block (above glibc's default mmap threshold, 128
// kB) comes from the heap, not from a fresh mmap, and once freed it stays
// in the heap for the next one instead of going back to the kernel.
TEST(KeepFreedMemoryForReuse, LargeBlocksComeFromAndStayInTheHeap) {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  // The call leaves a user's own settings alone (next test): clear them here
  // (glibc has read them already; only the call looks again).
  for (const char* knob : {"MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "GLIBC_TUNABLES"})
    ASSERT_EQ(unsetenv(knob), 0);
  ASSERT_TRUE(KeepFreedMemoryForReuse());
  constexpr std::size_t kBytes = 8u << 20;
  const std::size_t mapped_before = mallinfo2().hblkhd;
  char* block = static_cast<char*>(std::malloc(kBytes));
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kBytes);  // touch it, so that it is resident
  EXPECT_EQ(mallinfo2().hblkhd, mapped_before) << "the block was mmapped";
  std::free(block);
  EXPECT_GE(mallinfo2().fordblks, kBytes) << "the freed block went back to the kernel";
#else
  GTEST_SKIP() << "not glibc's allocator (ASan's, or another libc)";
#endif
}

TEST(KeepFreedMemoryForReuse, LeavesTheUsersOwnSettingsAlone) {
  ASSERT_EQ(setenv("MALLOC_TRIM_THRESHOLD_", "131072", 0), 0);
  EXPECT_FALSE(KeepFreedMemoryForReuse());
  ASSERT_EQ(unsetenv("MALLOC_TRIM_THRESHOLD_"), 0);
}

}  // namespace
}  // namespace conetrack
