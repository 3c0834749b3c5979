#include "conetrack/filter/weights.h"

#include "conetrack/core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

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

// The definition AnnealingBeta must reproduce bit for bit: the plain
// bisection with EffectiveSampleSize at every step.
double PlainBisectionBeta(const Eigen::VectorXd& log_prior, const Eigen::VectorXd& ll,
                          double target) {
  if (EffectiveSampleSize(log_prior + ll) >= target) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int step = 0; step < 40; ++step) {
    const double mid = 0.5 * (lo + hi);
    (EffectiveSampleSize(log_prior + mid * ll) >= target ? lo : hi) = mid;
  }
  return std::max(lo, 1e-12);
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(AnnealingBeta, SameBitsAsThePlainBisection) {
  // Sizes from 1 to 5,000; log-likelihood spreads from 1e-3 to 1e6 (a
  // tracker's are 10-1e4); uniform and random previous weights; ties,
  // outliers, -inf and NaN entries; targets from below 1 to N.
  std::mt19937_64 gen(7);
  std::normal_distribution<double> normal;
  int cases = 0, below_one = 0;
  for (const int n : {1, 2, 3, 7, 64, 500, 1000, 5000}) {
    for (const double spread : {1e-3, 1.0, 30.0, 1e3, 1e6}) {
      for (int variant = 0; variant < 6; ++variant) {
        Eigen::VectorXd log_prior = Eigen::VectorXd::Constant(n, -std::log(double(n)));
        Eigen::VectorXd ll(n);
        for (int i = 0; i < n; ++i) ll[i] = 4000.0 + spread * normal(gen);
        if (variant == 1) {
          for (int i = 0; i < n; ++i) log_prior[i] = 3.0 * normal(gen) - 1e4;
        }
        if (variant == 2) ll.head(n / 2).setConstant(ll[0]);  // ties
        if (variant == 3 && n > 2) ll[n / 3] += 50.0 * spread;  // one outlier far ahead
        if (variant == 4 && n > 2) ll[1] = -std::numeric_limits<double>::infinity();
        if (variant == 5 && n > 2) ll[2] = std::numeric_limits<double>::quiet_NaN();
        for (const double fraction : {0.1, 0.5, 0.9, 1.0}) {
          const double target = fraction * n;
          const double expected = PlainBisectionBeta(log_prior, ll, target);
          const double got = AnnealingBeta(log_prior, ll, target);
          EXPECT_TRUE(SameBits(got, expected))
              << "n " << n << " spread " << spread << " variant " << variant << " target "
              << target << ": " << got << " against " << expected;
          ++cases;
          below_one += expected < 1.0;
        }
      }
    }
  }
  // The cases exercise the bisection, not only beta = 1.
  EXPECT_GT(below_one, cases / 2);
}

TEST(AnnealingBeta, KeepsTheTargetAndIsTheLargestSuchBeta) {
  // ESS(beta ll) with ll = (0, -1, ..., -(n - 1)) falls from n at beta = 0.
  const int n = 100;
  Eigen::VectorXd ll(n);
  for (int i = 0; i < n; ++i) ll[i] = -double(i);
  const Eigen::VectorXd flat = Eigen::VectorXd::Zero(n);
  const double beta = AnnealingBeta(flat, ll, 50.0);
  EXPECT_GT(beta, 1e-12);
  EXPECT_LT(beta, 1.0);
  EXPECT_GE(EffectiveSampleSize(beta * ll), 50.0);
  EXPECT_LT(EffectiveSampleSize((beta + 1e-9) * ll), 50.0);
  // A target that beta = 1 keeps gives 1; equal likelihoods keep any target.
  EXPECT_EQ(AnnealingBeta(flat, ll, 1.0), 1.0);
  EXPECT_EQ(AnnealingBeta(flat, Eigen::VectorXd::Constant(n, -3.0), double(n)), 1.0);
  EXPECT_THROW(AnnealingBeta(flat, Eigen::VectorXd::Zero(n + 1), 50.0), InternalError);
}

}  // namespace
}  // namespace conetrack::filter
