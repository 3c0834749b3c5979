// The process's heap policy for commands that allocate the same large
// buffers over and over (a frame's or an image's features: 15 or more float
// images of up to a few MB each).
//
// With glibc's defaults, a freed block above the dynamic mmap threshold goes
// back to the kernel at once, and free memory at the top of a heap once it
// exceeds the trim threshold (each thread's arena is trimmed likewise). The
// next frame's buffers then come as fresh pages, which the kernel faults in
// and zeroes one 4 kB page at a time: measured on 2026-12-20, whole-image
// features with three cues took 60 ms per 640x480 image that way and 11 ms
// with the memory kept (`conetrack bench`, part b), and `evaluate-likelihood`
// on 500 images 3.2 s against 1.9 s. The values computed are the same (they
// never depend on where a buffer lies); the resident set grows to the
// largest working set a command has had and stays there (it does not grow
// with the number of frames: the same sizes are allocated again).
#pragma once

namespace conetrack {

// Serve blocks of up to 32 MB from the heap and trim a heap only when 1 GB
// lies free at its top (glibc mallopt M_MMAP_THRESHOLD, M_TRIM_THRESHOLD).
// Does nothing where the user has set glibc's own knobs
// (MALLOC_MMAP_THRESHOLD_, MALLOC_TRIM_THRESHOLD_, GLIBC_TUNABLES), or off
// glibc. Returns true if it changed the policy. Call once, first thing in
// main(), before any thread starts.
bool KeepFreedMemoryForReuse();

}  // namespace conetrack
