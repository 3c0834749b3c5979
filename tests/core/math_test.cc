#include "conetrack/core/math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace conetrack {
namespace {

TEST(LogSumExp, MatchesDirectSumAndIsStableForLargeValues) {
  Eigen::VectorXd x(3);
  x << 1.0, 2.0, 3.0;
  EXPECT_NEAR(LogSumExp(x), std::log(std::exp(1.0) + std::exp(2.0) + std::exp(3.0)), 1e-12);
  x << 1000.0, 1000.0, -1e300;
  EXPECT_NEAR(LogSumExp(x), 1000.0 + std::log(2.0), 1e-12);
  x << -1000.0, -1001.0, -2000.0;
  EXPECT_NEAR(LogSumExp(x), -1000.0 + std::log1p(std::exp(-1.0)), 1e-12);
}

TEST(LogSumExp, DegenerateInputs) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(LogSumExp(Eigen::VectorXd()), -inf);
  EXPECT_EQ(LogSumExp(Eigen::VectorXd::Constant(4, -inf)), -inf);
  Eigen::VectorXd x(2);
  x << 0.0, std::nan("");
  EXPECT_TRUE(std::isnan(LogSumExp(x)));
}

TEST(Angles, DegreeConversion) {
  EXPECT_DOUBLE_EQ(DegToRad(180.0), kPi);
  EXPECT_DOUBLE_EQ(RadToDeg(kPi / 2), 90.0);
}

}  // namespace
}  // namespace conetrack
