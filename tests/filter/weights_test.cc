#include "conetrack/filter/weights.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace conetrack::filter {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double d : v) x[i++] = d;
  return x;
}

TEST(NormalizeLogWeights, NormalisesAndReturnsTheLogSum) {
  const auto r = NormalizeLogWeights(Vec({std::log(1.0), std::log(3.0)}));
  EXPECT_FALSE(r.degenerate);
  EXPECT_EQ(r.num_invalid, 0);
  EXPECT_NEAR(r.log_normalized[0], std::log(0.25), 1e-15);
  EXPECT_NEAR(r.log_normalized[1], std::log(0.75), 1e-15);
  EXPECT_NEAR(r.log_evidence, std::log(4.0), 1e-15);  // log sum, not log mean
}

TEST(NormalizeLogWeights, StableForLogWeightsAroundMinus1e4) {
  // exp(-1e4) underflows to 0: a naive normalisation gives 0/0 = NaN.
  const auto r = NormalizeLogWeights(Vec({-10000.0, -10001.0, -10002.0}));
  const double z = 1 + std::exp(-1.0) + std::exp(-2.0);
  EXPECT_FALSE(r.degenerate);
  EXPECT_NEAR(r.log_normalized[0], -std::log(z), 1e-12);
  EXPECT_NEAR(r.log_normalized[2], -2 - std::log(z), 1e-12);
  EXPECT_NEAR(r.log_evidence, -10000.0 + std::log(z), 1e-9);
  EXPECT_NEAR(r.log_normalized.array().exp().sum(), 1.0, 1e-15);  // no 1e4 ulps lost
  // Invariant to a common offset.
  const auto s = NormalizeLogWeights(Vec({0.0, -1.0, -2.0}));
  EXPECT_LT((r.log_normalized - s.log_normalized).cwiseAbs().maxCoeff(), 1e-12);
  // Also for +1e4 (exp overflows).
  const auto t = NormalizeLogWeights(Vec({10000.0, 9999.0, 9998.0}));
  EXPECT_LT((t.log_normalized - s.log_normalized).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(NormalizeLogWeights, NanAndPlusInfinityBecomeZeroWeight) {
  const auto r = NormalizeLogWeights(Vec({kNaN, 0.0, kInf, std::log(3.0), -kInf}));
  EXPECT_FALSE(r.degenerate);
  EXPECT_EQ(r.num_invalid, 2);
  EXPECT_EQ(r.log_normalized[0], -kInf);
  EXPECT_EQ(r.log_normalized[2], -kInf);
  EXPECT_EQ(r.log_normalized[4], -kInf);
  EXPECT_NEAR(r.log_normalized[1], std::log(0.25), 1e-15);
  EXPECT_NEAR(r.log_normalized[3], std::log(0.75), 1e-15);
  EXPECT_NEAR(r.log_evidence, std::log(4.0), 1e-15);
}

TEST(NormalizeLogWeights, NothingFiniteGivesUniformAndDegenerate) {
  for (const Eigen::VectorXd& x : {Vec({-kInf, -kInf, -kInf, -kInf}), Vec({kNaN, kNaN, kNaN, kNaN}),
                                   Vec({kInf, kInf, -kInf, kNaN})}) {
    const auto r = NormalizeLogWeights(x);
    EXPECT_TRUE(r.degenerate);
    EXPECT_EQ(r.log_evidence, -kInf);
    ASSERT_EQ(r.log_normalized.size(), 4);
    for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(r.log_normalized[i], std::log(0.25));
    EXPECT_DOUBLE_EQ(EffectiveSampleSize(x), 4.0);
    EXPECT_FALSE(NormalizedLinearWeights(x).hasNaN());
  }
  EXPECT_EQ(NormalizeLogWeights(Vec({kNaN, kNaN})).num_invalid, 2);
}

TEST(NormalizeLogWeights, Empty) {
  const auto r = NormalizeLogWeights(Eigen::VectorXd());
  EXPECT_TRUE(r.degenerate);
  EXPECT_EQ(r.log_normalized.size(), 0);
  EXPECT_EQ(r.log_evidence, -kInf);
  EXPECT_EQ(EffectiveSampleSize(Eigen::VectorXd()), 0.0);
}

TEST(EffectiveSampleSize, KnownVectors) {
  EXPECT_DOUBLE_EQ(EffectiveSampleSize(Eigen::VectorXd::Constant(100, -7.3)), 100.0);
  EXPECT_DOUBLE_EQ(EffectiveSampleSize(Vec({-kInf, 0.0, -kInf, -kInf})), 1.0);
  // w = (1, 2, 3, 4) / 10: sum w^2 = 30 / 100, ESS = 10 / 3.
  EXPECT_NEAR(EffectiveSampleSize(Vec({0.0, std::log(2.0), std::log(3.0), std::log(4.0)})),
              10.0 / 3.0, 1e-13);
  // w = (0.5, 0.25, 0.25) with a huge offset: ESS = 1 / 0.375.
  EXPECT_NEAR(EffectiveSampleSize(Vec({-1e4 + std::log(2.0), -1e4, -1e4})), 1.0 / 0.375, 1e-12);
  // One dominant particle among NaNs.
  EXPECT_DOUBLE_EQ(EffectiveSampleSize(Vec({kNaN, 3.0, kInf})), 1.0);
}

}  // namespace
}  // namespace conetrack::filter
