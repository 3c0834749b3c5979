#include "conetrack/core/rotation.h"

#include <gtest/gtest.h>

#include <vector>

#include "conetrack/core/math.h"
#include "conetrack/core/random.h"

namespace conetrack {
namespace {

Eigen::Vector3d RandomRotationVector(Rng& rng, double max_angle) {
  Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
  return axis.normalized() * rng.Uniform(0, max_angle);
}

TEST(SO3, ExpMatchesEigenAngleAxis) {
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d w = RandomRotationVector(rng, kPi);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    EXPECT_LT((SO3Exp(w) - expected).norm(), 1e-12);
  }
}

TEST(SO3, LogInvertsExpIncludingNearIdentityAndPi) {
  Rng rng(2);
  std::vector<double> angles = {0.0, 1e-9, 1e-5, 0.3, 2.0, kPi - 1e-3, kPi - 1e-7};
  for (double angle : angles) {
    for (int i = 0; i < 20; ++i) {
      Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
      const Eigen::Vector3d w = axis.normalized() * angle;
      const Eigen::Vector3d back = SO3Log(SO3Exp(w));
      EXPECT_LT((back - w).norm(), 1e-7) << "angle " << angle;
    }
  }
}

TEST(SO3, HatIsCrossProduct) {
  const Eigen::Vector3d a(1, -2, 3), b(0.5, 4, -1);
  EXPECT_LT((Hat(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(Euler, EveryTaitBryanOrderRoundTrips) {
  Rng rng(3);
  for (const char* order : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) {
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector3d a(rng.Uniform(-3, 3), rng.Uniform(-1.5, 1.5), rng.Uniform(-3, 3));
      const Eigen::Matrix3d R = EulerToMatrix(a, order);
      const Eigen::Vector3d back = MatrixToEuler(R, order);
      EXPECT_LT((EulerToMatrix(back, order) - R).norm(), 1e-9) << order;
      EXPECT_LT((back - a).norm(), 1e-8) << order;
    }
  }
}

TEST(Euler, OrderMeansTheProductOfAxisRotations) {
  const Eigen::Vector3d a(0.1, 0.2, 0.3);
  const Eigen::Matrix3d expected = AxisAngle(Eigen::Vector3d::UnitZ(), 0.1) *
                                   AxisAngle(Eigen::Vector3d::UnitX(), 0.2) *
                                   AxisAngle(Eigen::Vector3d::UnitY(), 0.3);
  EXPECT_LT((EulerToMatrix(a, "ZXY") - expected).norm(), 1e-15);
}

TEST(Euler, GimbalLockStillReproducesTheMatrix) {
  const Eigen::Vector3d a(0.4, kPi / 2, -0.2);
  const Eigen::Matrix3d R = EulerToMatrix(a, "XYZ");
  EXPECT_LT((EulerToMatrix(MatrixToEuler(R, "XYZ"), "XYZ") - R).norm(), 1e-9);
}

TEST(ChordalMean, OfTwoRotationsAboutOneAxisIsTheMidpoint) {
  const Eigen::Matrix3d r[2] = {AxisAngle(Eigen::Vector3d::UnitZ(), 0.2),
                                AxisAngle(Eigen::Vector3d::UnitZ(), 0.8)};
  const double w[2] = {1.0, 1.0};
  EXPECT_LT((ChordalMean(r, w, 2) - AxisAngle(Eigen::Vector3d::UnitZ(), 0.5)).norm(), 1e-12);
}

TEST(ChordalMean, WeightsPullTowardsTheHeavierRotation) {
  const Eigen::Matrix3d r[2] = {Eigen::Matrix3d::Identity(), AxisAngle(Eigen::Vector3d::UnitX(), 1.0)};
  const double w[2] = {1.0, 3.0};
  const double angle = SO3Log(ChordalMean(r, w, 2)).norm();
  EXPECT_GT(angle, 0.6);
  EXPECT_LT(angle, 1.0);
}

}  // namespace
}  // namespace conetrack
