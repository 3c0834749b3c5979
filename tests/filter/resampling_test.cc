#include "conetrack/filter/resampling.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "conetrack/core/error.h"
#include "conetrack/filter/weights.h"

namespace conetrack::filter {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr ResamplingScheme kAll[] = {ResamplingScheme::kSystematic, ResamplingScheme::kStratified,
                                     ResamplingScheme::kMultinomial, ResamplingScheme::kResidual};

// A skewed weight vector: one dominant particle, a geometric tail, a zero,
// and expected copy counts N w_i that are not integers.
Eigen::VectorXd SkewedLogWeights() {
  Eigen::VectorXd l(10);
  l << 3.0, 1.7, 1.1, 0.4, -kInf, 0.0, -0.6, -1.3, -2.5, -5.0;
  return l;
}

class ResamplingTest : public ::testing::TestWithParam<ResamplingScheme> {};

// E[N_i] = M w_i: the mean copy count over R fixed-seed repetitions is within
// 4 standard errors of M w_i, for M = N and for M != N.
TEST_P(ResamplingTest, Unbiased) {
  const Eigen::VectorXd log_w = SkewedLogWeights();
  const Eigen::VectorXd w = NormalizedLinearWeights(log_w);
  const int n = static_cast<int>(w.size());
  constexpr int kReps = 20000;
  for (const int m : {n, 2 * n + 3, 7}) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(n), sum_sq = Eigen::VectorXd::Zero(n);
    for (int rep = 0; rep < kReps; ++rep) {
      Rng rng(1234, {static_cast<uint64_t>(GetParam()), static_cast<uint64_t>(m),
                     static_cast<uint64_t>(rep)});
      const std::vector<int> idx = Resample(GetParam(), log_w, m, rng);
      ASSERT_EQ(static_cast<int>(idx.size()), m);
      ASSERT_TRUE(std::is_sorted(idx.begin(), idx.end()));
      const std::vector<int> c = CopyCounts(idx, n);
      for (int i = 0; i < n; ++i) {
        sum[i] += c[i];
        sum_sq[i] += static_cast<double>(c[i]) * c[i];
      }
    }
    for (int i = 0; i < n; ++i) {
      const double mean = sum[i] / kReps;
      const double var = std::max(0.0, sum_sq[i] / kReps - mean * mean);
      const double se = std::sqrt(var / kReps);
      EXPECT_NEAR(mean, m * w[i], 4 * se + 1e-12)
          << ResamplingSchemeName(GetParam()) << " M=" << m << " i=" << i << " se=" << se;
    }
    EXPECT_EQ(sum[4], 0.0) << "a particle of zero weight was copied";
    if (GetParam() == ResamplingScheme::kMultinomial) {
      // Multinomial variance M w (1 - w) (a systematic walk would have far less).
      for (int i : {0, 1, 3}) {
        const double mean = sum[i] / kReps;
        const double var = sum_sq[i] / kReps - mean * mean;
        EXPECT_NEAR(var, m * w[i] * (1 - w[i]), 0.06 * m * w[i] * (1 - w[i])) << i;
      }
    }
  }
}

TEST_P(ResamplingTest, DeterministicForAnRng) {
  const Eigen::VectorXd log_w = SkewedLogWeights();
  Rng a(7, {1, 2}), b(7, {1, 2});
  const auto first = Resample(GetParam(), log_w, 50, a);
  EXPECT_EQ(first, Resample(GetParam(), log_w, 50, b));
  // Another stream gives another draw (for some of 20 tries).
  bool differs = false;
  for (uint64_t s = 0; s < 20 && !differs; ++s) {
    Rng c(8, {s});
    differs = Resample(GetParam(), log_w, 50, c) != first;
  }
  EXPECT_TRUE(differs);
}

TEST_P(ResamplingTest, DegenerateAndEmptyInputs) {
  Rng rng(3);
  // Nothing finite: uniform weights, so every particle is copied once on
  // average and no index is out of range.
  for (const double bad : {-kInf, kInf, std::numeric_limits<double>::quiet_NaN()}) {
    const Eigen::VectorXd log_w = Eigen::VectorXd::Constant(8, bad);
    const auto idx = Resample(GetParam(), log_w, 8, rng);
    ASSERT_EQ(idx.size(), 8u);
    for (int i : idx) EXPECT_TRUE(i >= 0 && i < 8);
  }
  // NaN and +inf entries are never selected when a finite entry exists.
  Eigen::VectorXd mixed(4);
  mixed << std::numeric_limits<double>::quiet_NaN(), -3.0, kInf, -kInf;
  EXPECT_THAT(Resample(GetParam(), mixed, 6, rng), ::testing::Each(1));
  // One-hot: every copy is that particle.
  Eigen::VectorXd one_hot = Eigen::VectorXd::Constant(5, -kInf);
  one_hot[3] = -1e4;
  EXPECT_THAT(Resample(GetParam(), one_hot, 5, rng), ::testing::Each(3));
  EXPECT_TRUE(Resample(GetParam(), Eigen::VectorXd(), 0, rng).empty());
  EXPECT_TRUE(Resample(GetParam(), one_hot, 0, rng).empty());
  EXPECT_THROW(Resample(GetParam(), Eigen::VectorXd(), 3, rng), InternalError);
  EXPECT_THROW(Resample(GetParam(), one_hot, -1, rng), InternalError);
}

TEST_P(ResamplingTest, UniformWeightsAtLargeN) {
  // Systematic, stratified and residual keep each particle exactly once.
  const int n = 1000;
  Rng rng(5);
  const auto idx = Resample(GetParam(), Eigen::VectorXd::Constant(n, -1e4), n, rng);
  const auto c = CopyCounts(idx, n);
  if (GetParam() != ResamplingScheme::kMultinomial) {
    EXPECT_THAT(c, ::testing::Each(1));
  } else {
    // Multinomial leaves about N / e particles uncopied (sd about 9.9 for N = 1000).
    const int zeros = static_cast<int>(std::count(c.begin(), c.end(), 0));
    EXPECT_NEAR(zeros, n * std::exp(-1.0), 40);
  }
}

INSTANTIATE_TEST_SUITE_P(AllSchemes, ResamplingTest, ::testing::ValuesIn(kAll),
                         [](const auto& info) {
                           return std::string(ResamplingSchemeName(info.param));
                         });

// Systematic and residual: N_i in {floor(M w_i), ceil(M w_i)} in every draw.
// Stratified: not so; some draw gives a particle with M w_i <= 1 two copies.
TEST(Resampling, FloorCeilProperty) {
  const Eigen::VectorXd log_w = SkewedLogWeights();
  const Eigen::VectorXd w = NormalizedLinearWeights(log_w);
  const int n = static_cast<int>(w.size());
  bool stratified_outside = false;
  for (int rep = 0; rep < 2000; ++rep) {
    for (const int m : {n, 33}) {
      Rng r1(99, {1, static_cast<uint64_t>(rep)}), r2(99, {2, static_cast<uint64_t>(rep)}),
          r3(99, {3, static_cast<uint64_t>(rep)});
      const auto sys = CopyCounts(SystematicResample(log_w, m, r1), n);
      const auto res = CopyCounts(ResidualResample(log_w, m, r2), n);
      const auto str = CopyCounts(StratifiedResample(log_w, m, r3), n);
      for (int i = 0; i < n; ++i) {
        const double e = m * w[i];
        ASSERT_GE(sys[i], std::floor(e - 1e-9)) << rep << " " << i;
        ASSERT_LE(sys[i], std::ceil(e + 1e-9)) << rep << " " << i;
        ASSERT_GE(res[i], std::floor(e - 1e-9)) << rep << " " << i;
        ASSERT_LE(res[i], std::ceil(e + 1e-9)) << rep << " " << i;
        if (str[i] < std::floor(e - 1e-9) || str[i] > std::ceil(e + 1e-9))
          stratified_outside = true;
      }
    }
  }
  EXPECT_TRUE(stratified_outside);
}

TEST(Resampling, SystematicMatchesHandComputedDraw) {
  // w = (0.1, 0.5, 0.4), M = 3: positions (k + u) / 3. With the first uniform
  // of Rng(42) as u, index k is the first i with (k + u) / 3 < W_i.
  Eigen::VectorXd log_w(3);
  log_w << std::log(0.1), std::log(0.5), std::log(0.4);
  Rng probe(42);
  const double u = probe.Uniform();
  const double cdf[] = {0.1, 0.6, 1.0};
  std::vector<int> expected;
  for (int k = 0; k < 3; ++k) {
    int i = 0;
    while ((k + u) / 3 >= cdf[i]) ++i;
    expected.push_back(i);
  }
  Rng rng(42);
  EXPECT_EQ(SystematicResample(log_w, rng), expected);
}

TEST(Resampling, ParseAndName) {
  for (ResamplingScheme s : kAll) EXPECT_EQ(ParseResamplingScheme(ResamplingSchemeName(s)), s);
  EXPECT_EQ(ParseResamplingScheme("systematic"), ResamplingScheme::kSystematic);
  try {
    ParseResamplingScheme("sytematic");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("sytematic"));
    for (const char* name : {"systematic", "stratified", "multinomial", "residual"})
      EXPECT_THAT(e.what(), ::testing::HasSubstr(name));
  }
}

TEST(ResamplingPolicy, CheckAndShouldResample) {
  ResamplingPolicy p;
  EXPECT_EQ(p.scheme, ResamplingScheme::kSystematic);
  EXPECT_DOUBLE_EQ(p.ess_threshold, 0.5);
  p.Check();
  EXPECT_TRUE(ShouldResample(p, 49.9, 100));
  EXPECT_FALSE(ShouldResample(p, 50.0, 100));
  EXPECT_FALSE(ShouldResample(p, 80.0, 0));
  p.ess_threshold = 1.0;
  EXPECT_TRUE(ShouldResample(p, 100.0, 100));  // every frame, even at ESS = N
  p.ess_threshold = 0.0;
  EXPECT_FALSE(ShouldResample(p, 1.0, 100));
  for (double bad : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    p.ess_threshold = bad;
    EXPECT_THROW(p.Check(), InputError) << bad;
  }
}

}  // namespace
}  // namespace conetrack::filter
