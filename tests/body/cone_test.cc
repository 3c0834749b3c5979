#include "conetrack/body/cone.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conetrack/core/random.h"

namespace conetrack::body {
namespace {

TruncatedCone MakeCone() {
  TruncatedCone c;
  c.proximal = {0, 0, 0};
  c.distal = {0, 0, 100};
  c.radius_proximal = 20;
  c.radius_distal = 10;
  return c;
}

TEST(TruncatedCone, RadiusAndContainment) {
  const TruncatedCone c = MakeCone();
  EXPECT_DOUBLE_EQ(c.Length(), 100);
  EXPECT_DOUBLE_EQ(c.RadiusAt(50), 15);
  EXPECT_TRUE(c.Contains({14.9, 0, 50}));
  EXPECT_FALSE(c.Contains({15.1, 0, 50}));
  EXPECT_FALSE(c.Contains({0, 0, 100.1}));
  EXPECT_FALSE(c.Contains({0, 0, -0.1}));
}

TEST(IntersectRay, HitsTheSideAtTheHandComputedPoint) {
  const TruncatedCone c = MakeCone();
  // Along -x at height 50 the side is at x = 15 (radius 15).
  const auto hit = IntersectRay(c, {100, 0, 50}, {-1, 0, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 85.0, 1e-9);
  EXPECT_FALSE(hit->on_cap);
  EXPECT_NEAR(hit->s, 50.0, 1e-9);
  // Outward normal of a cone with slope k = -0.1: (1, 0, 0.1) normalised.
  EXPECT_NEAR(hit->normal.x(), 1 / std::sqrt(1.01), 1e-9);
  EXPECT_NEAR(hit->normal.z(), 0.1 / std::sqrt(1.01), 1e-9);
}

TEST(IntersectRay, HitsTheCapsAndMissesOutside) {
  const TruncatedCone c = MakeCone();
  const auto top = IntersectRay(c, {5, 0, 300}, {0, 0, -1});
  ASSERT_TRUE(top);
  EXPECT_TRUE(top->on_cap);
  EXPECT_NEAR(top->t, 200.0, 1e-9);
  EXPECT_NEAR(top->normal.z(), 1.0, 1e-12);
  const auto bottom = IntersectRay(c, {18, 0, -300}, {0, 0, 1});
  ASSERT_TRUE(bottom);
  EXPECT_NEAR(bottom->t, 300.0, 1e-9);
  EXPECT_NEAR(bottom->normal.z(), -1.0, 1e-12);
  // Beside the narrow top (radius 10 there) but within the wide bottom radius: hits the side.
  const auto side = IntersectRay(c, {12, 0, 300}, {0, 0, -1});
  ASSERT_TRUE(side);
  EXPECT_FALSE(side->on_cap);
  EXPECT_NEAR(side->s, 80.0, 1e-9);  // radius 12 at s = 80
  EXPECT_FALSE(IntersectRay(c, {25, 0, 300}, {0, 0, -1}));
  EXPECT_FALSE(IntersectRay(c, {100, 0, 50}, {1, 0, 0}));  // pointing away
}

// Every hit lies on the surface, and no point of the ray before it is inside.
TEST(IntersectRay, RandomRaysAgreeWithContainment) {
  Rng rng(7);
  const TruncatedCone c{{10, -20, 5}, {60, 40, 90}, 25, 12};
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d o(rng.Uniform(-200, 200), rng.Uniform(-200, 200), rng.Uniform(-200, 200));
    const Eigen::Vector3d target = c.proximal + rng.Uniform(0, 1) * (c.distal - c.proximal) +
                                   Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 20;
    const Eigen::Vector3d d = (target - o).normalized();
    if (c.Contains(o)) continue;
    const auto hit = IntersectRay(c, o, d);
    // Brute force: march along the ray.
    double first_inside = -1;
    for (double t = 0; t < 600; t += 0.05) {
      if (c.Contains(o + t * d)) {
        first_inside = t;
        break;
      }
    }
    if (first_inside < 0) {
      EXPECT_FALSE(hit) << i;
      continue;
    }
    ASSERT_TRUE(hit) << i;
    ++hits;
    EXPECT_NEAR(hit->t, first_inside, 0.06) << i;
    EXPECT_TRUE(c.Contains(o + hit->t * d, 1e-6));
  }
  EXPECT_GT(hits, 500);
}

}  // namespace
}  // namespace conetrack::body
