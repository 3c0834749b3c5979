#include "conetrack/core/random.h"

#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_01.hpp>
#include <boost/random/uniform_int_distribution.hpp>

namespace conetrack {
namespace {

// Philox constants (Salmon et al. 2011, Sec. 4.2 and Random123's philox.h).
constexpr uint32_t kM0 = 0xD2511F53u;
constexpr uint32_t kM1 = 0xCD9E8D57u;
constexpr uint32_t kW0 = 0x9E3779B9u;  // golden ratio
constexpr uint32_t kW1 = 0xBB67AE85u;  // sqrt(3) - 1

inline void MulHiLo(uint32_t a, uint32_t b, uint32_t& hi, uint32_t& lo) {
  const uint64_t p = static_cast<uint64_t>(a) * b;
  hi = static_cast<uint32_t>(p >> 32);
  lo = static_cast<uint32_t>(p);
}

}  // namespace

std::array<uint32_t, 4> Philox4x32(std::array<uint32_t, 4> c, std::array<uint32_t, 2> k) {
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      k[0] += kW0;
      k[1] += kW1;
    }
    uint32_t hi0, lo0, hi1, lo1;
    MulHiLo(kM0, c[0], hi0, lo0);
    MulHiLo(kM1, c[2], hi1, lo1);
    c = {hi1 ^ c[1] ^ k[0], lo1, hi0 ^ c[3] ^ k[1], lo0};
  }
  return c;
}

uint64_t StreamId(std::initializer_list<uint64_t> ids) {
  uint64_t h = 0x6A09E667F3BCC908ull;  // an arbitrary non-zero start
  for (uint64_t id : ids) h = SplitMix64(h ^ SplitMix64(id));
  return h;
}

Rng::Rng(uint64_t seed, std::initializer_list<uint64_t> stream_ids)
    : seed_(seed), stream_(StreamId(stream_ids)) {}

void Rng::Refill() {
  buffer_ = Philox4x32({static_cast<uint32_t>(block_), static_cast<uint32_t>(block_ >> 32),
                        static_cast<uint32_t>(stream_), static_cast<uint32_t>(stream_ >> 32)},
                       {static_cast<uint32_t>(seed_), static_cast<uint32_t>(seed_ >> 32)});
  ++block_;
  next_ = 0;
}

double Rng::Uniform() {
  // 53 random bits -> a double in [0, 1) (exact, no rounding up to 1).
  const uint64_t hi = (*this)();
  const uint64_t lo = (*this)();
  return static_cast<double>(((hi << 32) | lo) >> 11) * 0x1.0p-53;
}

double Rng::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

double Rng::Normal() { return boost::random::normal_distribution<double>(0.0, 1.0)(*this); }

double Rng::Normal(double mean, double sd) {
  return boost::random::normal_distribution<double>(mean, sd)(*this);
}

int Rng::UniformInt(int lo, int hi) {
  return boost::random::uniform_int_distribution<int>(lo, hi)(*this);
}

Rng Rng::Derive(std::initializer_list<uint64_t> more_ids) const {
  Rng child(seed_, more_ids);
  child.stream_ = SplitMix64(stream_ ^ child.stream_);
  return child;
}

}  // namespace conetrack
