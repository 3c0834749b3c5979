#include "conetrack/core/memory.h"

#include <cstdlib>
#include <initializer_list>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace conetrack {

bool KeepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  for (const char* knob : {"MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "GLIBC_TUNABLES"}) {
    if (std::getenv(knob) != nullptr) return false;
  }
  // 32 MB is the largest mmap threshold glibc accepts on 64-bit (half its
  // arena heap size); setting it also stops glibc from moving it.
  constexpr int kMmapThreshold = 32 << 20;
  constexpr int kTrimThreshold = 1 << 30;
  return mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1 &&
         mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
#else
  return false;
#endif
}

}  // namespace conetrack
