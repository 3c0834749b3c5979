// Seeded, counter-based random streams (ARCHITECTURE.md, convention 10).
//
// Every draw in conetrack comes from an Rng identified by (seed, stream ids),
// for example (seed, frame, particle). The generator is Philox4x32-10
// (Salmon, Moraes, Dror & Shaw, "Parallel random numbers: as easy as 1, 2, 3",
// SC 2011): a bijection of a 128-bit counter under a 64-bit key, so a stream's
// numbers depend only on its ids and position, never on which thread asks or
// in which order. That is what makes results bit-identical for a seed
// whatever the thread count.
//
// Distributions come from Boost.Random, whose algorithms are fixed across
// standard libraries (libstdc++ and libc++ differ on std::normal_distribution).
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <limits>

namespace conetrack {

// Philox4x32 with 10 rounds: 4 x 32-bit outputs per 128-bit counter value.
std::array<uint32_t, 4> Philox4x32(std::array<uint32_t, 4> counter, std::array<uint32_t, 2> key);

// The SplitMix64 finaliser (Steele, Lea & Flood, "Fast splittable
// pseudorandom number generators", OOPSLA 2014): a bijective 64-bit mix, for
// hashing ids into keys (not a generator on its own).
// Inline: every particle's Rng hashes its ids on every layer.
inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Mixes stream ids into one 64-bit stream id (SplitMix64 per id).
uint64_t StreamId(std::initializer_list<uint64_t> ids);

// A UniformRandomBitGenerator over one (seed, stream) pair. Cheap to create:
// make one per particle and frame rather than sharing one between threads.
class Rng {
 public:
  using result_type = uint32_t;

  Rng(uint64_t seed, std::initializer_list<uint64_t> stream_ids);
  Rng(uint64_t seed, uint64_t stream) : Rng(seed, {stream}) {}
  explicit Rng(uint64_t seed) : Rng(seed, {}) {}

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<uint32_t>::max(); }
  // Inline (Boost's normal draws call it once or twice per sample); the
  // Philox block is computed out of line every fourth call.
  result_type operator()() {
    if (next_ == 4) Refill();
    return buffer_[next_++];
  }

  double Uniform();                        // U[0, 1)
  double Uniform(double lo, double hi);    // U[lo, hi)
  double Normal();                         // N(0, 1)
  double Normal(double mean, double sd);   // N(mean, sd^2)
  int UniformInt(int lo, int hi);          // uniform on {lo, ..., hi}

  // A child stream: independent of this one and of other children.
  Rng Derive(std::initializer_list<uint64_t> more_ids) const;

 private:
  void Refill();

  uint64_t seed_;
  uint64_t stream_;
  uint64_t block_ = 0;  // counter of the next 128-bit block
  std::array<uint32_t, 4> buffer_{};
  int next_ = 4;        // index into buffer_; 4 = empty
};

}  // namespace conetrack
