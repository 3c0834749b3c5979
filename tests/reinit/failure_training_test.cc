#include "conetrack/reinit/failure_training.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "conetrack/core/error.h"

namespace conetrack::reinit {
namespace {

// Samples of a known logistic model: x ~ N(0, diag(1, 4)) + (3, 0),
// P(y | x) = sigma(bias + 2 (x0 - 3) - 0.75 x1).
struct Data {
  Eigen::MatrixXd x;
  std::vector<char> y;
};
Data KnownModel(int n, unsigned seed, double bias = 0.5) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  Data d{Eigen::MatrixXd(n, 2), std::vector<char>(n)};
  for (int i = 0; i < n; ++i) {
    d.x(i, 0) = 3.0 + normal(rng);
    d.x(i, 1) = 2.0 * normal(rng);
    const double z = bias + 2.0 * (d.x(i, 0) - 3.0) - 0.75 * d.x(i, 1);
    d.y[i] = uniform(rng) < 1.0 / (1.0 + std::exp(-z));
  }
  return d;
}

TEST(FitLogistic, RecoversTheWeightsOfAKnownModel) {
  const Data d = KnownModel(40000, 7);
  LogisticFitOptions options;
  options.balance_classes = false;
  options.l2 = 0.0;
  const LogisticModel m = FitLogistic(d.x, d.y, options);
  // Raw-feature coefficients: the intercept carries the mean shift 2 x 3.
  EXPECT_NEAR(m.weights[0], 2.0, 0.08);
  EXPECT_NEAR(m.weights[1], -0.75, 0.04);
  EXPECT_NEAR(m.bias, 0.5 - 6.0, 0.25);
  EXPECT_LT(m.iterations, 20);  // Newton: a handful of steps
}

// Balancing the classes moves only the intercept, by the log odds of the
// class shares (a re-weighted sample has the same slope).
TEST(FitLogistic, BalancedClassesShiftTheInterceptByThePriorOdds) {
  const Data d = KnownModel(40000, 11, 2.0);  // mostly lost
  LogisticFitOptions plain;
  plain.balance_classes = false;
  LogisticFitOptions balanced;
  const LogisticModel a = FitLogistic(d.x, d.y, plain);
  const LogisticModel b = FitLogistic(d.x, d.y, balanced);
  const double positives = static_cast<double>(std::count(d.y.begin(), d.y.end(), 1));
  const double odds = positives / (d.x.rows() - positives);
  ASSERT_GT(odds, 2.0);
  EXPECT_NEAR(b.weights[0], a.weights[0], 0.1);
  EXPECT_NEAR(a.bias - b.bias, std::log(odds), 0.15);
}

TEST(FitLogistic, OneClassOrNonFiniteFeaturesAreRefused) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(10, 2);
  EXPECT_THROW(FitLogistic(x, std::vector<char>(10, 0)), InputError);
  EXPECT_THROW(FitLogistic(x, std::vector<char>(10, 1)), InputError);
  std::vector<char> y(10, 0);
  y[3] = 1;
  x(4, 1) = std::nan("");
  EXPECT_THROW(FitLogistic(x, y), InputError);
  EXPECT_THROW(FitLogistic(Eigen::MatrixXd(0, 2), {}), InputError);
}

// Separable data has no finite maximum without the penalty; with it the fit
// stays finite and ranks every sample right.
TEST(FitLogistic, SeparableDataStaysFiniteUnderThePenalty) {
  Eigen::MatrixXd x(6, 1);
  x << -3, -2, -1, 1, 2, 3;
  const LogisticModel m = FitLogistic(x, {0, 0, 0, 1, 1, 1});
  EXPECT_TRUE(m.weights.allFinite());
  EXPECT_GT(m.weights[0], 0.0);
  EXPECT_LT(m.Probability(Eigen::VectorXd::Constant(1, -1)), 0.5);
  EXPECT_GT(m.Probability(Eigen::VectorXd::Constant(1, 1)), 0.5);
}

TEST(RocAuc, RanksWithTiesAsHalf) {
  EXPECT_DOUBLE_EQ(RocAuc({0.1, 0.2, 0.8, 0.9}, {0, 0, 1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(RocAuc({0.9, 0.8, 0.2, 0.1}, {0, 0, 1, 1}), 0.0);
  EXPECT_DOUBLE_EQ(RocAuc({0.5, 0.5, 0.5, 0.5}, {0, 1, 0, 1}), 0.5);
  // Pairs (lost, good): (0.4 vs 0.1) win, (0.4 vs 0.6) loss, (0.6 vs 0.1) win,
  // (0.6 vs 0.6) tie: (2 + 0.5) / 4.
  EXPECT_DOUBLE_EQ(RocAuc({0.1, 0.4, 0.6, 0.6}, {0, 1, 1, 0}), 0.625);
  EXPECT_TRUE(std::isnan(RocAuc({0.1, 0.2}, {0, 0})));
}

TEST(AtThreshold, CountsTheConfusionMatrix) {
  const OperatingPoint o = AtThreshold({0.1, 0.6, 0.7, 0.4, 0.9}, {0, 0, 1, 1, 1}, 0.5);
  EXPECT_EQ(o.true_positives, 2);
  EXPECT_EQ(o.false_positives, 1);
  EXPECT_EQ(o.true_negatives, 1);
  EXPECT_EQ(o.false_negatives, 1);
  EXPECT_DOUBLE_EQ(o.Precision(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(o.Recall(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(o.FalsePositiveRate(), 0.5);
  EXPECT_TRUE(std::isnan(AtThreshold({0.1}, {1}, 0.5).Precision()));
}

}  // namespace
}  // namespace conetrack::reinit
