#include "conetrack/core/random.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <set>
#include <vector>

namespace conetrack {
namespace {

// Known-answer vectors of Random123's kat_vectors for philox4x32_10.
TEST(Philox4x32, MatchesKnownAnswers) {
  EXPECT_EQ(Philox4x32({0, 0, 0, 0}, {0, 0}),
            (std::array<uint32_t, 4>{0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u}));
  EXPECT_EQ(Philox4x32({0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu},
                       {0xffffffffu, 0xffffffffu}),
            (std::array<uint32_t, 4>{0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu}));
  EXPECT_EQ(Philox4x32({0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u},
                       {0xa4093822u, 0x299f31d0u}),
            (std::array<uint32_t, 4>{0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u}));
}

TEST(Rng, SameSeedAndStreamGiveSameNumbers) {
  Rng a(42, {3, 7}), b(42, {3, 7});
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.Normal(), b.Normal());
}

TEST(Rng, DifferentStreamsDiffer) {
  Rng a(42, {3, 7}), b(42, {7, 3}), c(43, {3, 7});
  int same_ab = 0, same_ac = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a(), y = b(), z = c();
    same_ab += x == y;
    same_ac += x == z;
  }
  EXPECT_LT(same_ab, 3);
  EXPECT_LT(same_ac, 3);
}

TEST(Rng, UniformAndNormalHaveTheRightMoments) {
  Rng rng(1, {0});
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    const double z = rng.Normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 4 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(su2 / n - (su / n) * (su / n), 1.0 / 12, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 4 / std::sqrt(n));
  EXPECT_NEAR(sn2 / n, 1.0, 0.02);
}

TEST(Rng, UniformIntCoversItsRange) {
  Rng rng(5);
  std::set<int> seen;
  for (int i = 0; i < 1000; ++i) {
    const int v = rng.UniformInt(-2, 3);
    ASSERT_GE(v, -2);
    ASSERT_LE(v, 3);
    seen.insert(v);
  }
  EXPECT_EQ(seen.size(), 6u);
}

// Per-particle streams make a parallel loop's draws independent of the
// thread count and of scheduling.
std::vector<double> DrawPerParticle(int threads, int particles) {
  std::vector<double> out(particles);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 7)
  for (int p = 0; p < particles; ++p) {
    Rng rng(2026, {/*frame=*/11, static_cast<uint64_t>(p)});
    double acc = 0;
    for (int k = 0; k < 25; ++k) acc += rng.Normal() * (k + 1);
    out[p] = acc;
  }
  return out;
}

TEST(Rng, ParallelDrawsAreBitIdenticalForAnyThreadCount) {
  const auto one = DrawPerParticle(1, 5000);
  const auto two = DrawPerParticle(2, 5000);
  const auto four = DrawPerParticle(4, 5000);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, four);
  EXPECT_NE(one[0], one[1]);
}

TEST(Rng, DerivedStreamsAreDistinctAndReproducible) {
  Rng parent(9, {1});
  Rng c1 = parent.Derive({1}), c2 = parent.Derive({2}), c1b = parent.Derive({1});
  EXPECT_EQ(c1(), c1b());
  Rng d1 = parent.Derive({1});
  EXPECT_NE(d1(), c2());
}

}  // namespace
}  // namespace conetrack
