#include "conetrack/tracker/ground_contact.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conetrack/body/body_model.h"
#include "conetrack/core/error.h"
#include "conetrack/io/options_yaml.h"

namespace conetrack::tracker {
namespace {

body::Joints3d AnklesAt(double left_z, double right_z) {
  body::Joints3d joints = body::Joints3d::Constant(500.0);
  joints(2, body::JointIndex("left_ankle")) = left_z;
  joints(2, body::JointIndex("right_ankle")) = right_z;
  return joints;
}

TEST(GroundContact, FactorIsAGaussianOfTheLowerAnklesHeightWithTwoSpreads) {
  GroundContactOptions options;
  options.enabled = true;
  options.sigma_above_mm = 50;
  options.sigma_below_mm = 10;
  EXPECT_EQ(LowestAnkleZ(AnklesAt(80, 300)), 80);
  EXPECT_EQ(LowestAnkleZ(AnklesAt(300, 70)), 70);
  EXPECT_DOUBLE_EQ(GroundLogFactor(AnklesAt(300, 70), 70, options), 0.0);
  // 100 mm above: -(100/50)^2 / 2 = -2; the other ankle's height plays no part.
  EXPECT_DOUBLE_EQ(GroundLogFactor(AnklesAt(170, 900), 70, options), -2.0);
  // 20 mm below: -(20/10)^2 / 2 = -2, with the tighter spread.
  EXPECT_DOUBLE_EQ(GroundLogFactor(AnklesAt(50, 900), 70, options), -2.0);
  options.enabled = false;
  EXPECT_EQ(GroundLogFactor(AnklesAt(170, 900), 70, options), 0.0);
}

TEST(GroundContact, FloorIsStartOrAFiniteNumber) {
  GroundContactOptions options;
  EXPECT_TRUE(std::isnan(options.floor_mm));  // the default: from the start pose
  io::ReadOptionsYaml("floor_mm: 65.5\nenabled: true\n", "ground.yaml", &options);
  EXPECT_EQ(options.floor_mm, 65.5);
  EXPECT_TRUE(options.enabled);
  io::ReadOptionsYaml("floor_mm: start\n", "ground.yaml", &options);
  EXPECT_TRUE(std::isnan(options.floor_mm));
  EXPECT_THROW(io::ReadOptionsYaml("floor_mm: the ground\n", "ground.yaml", &options), InputError);
  EXPECT_THROW(io::ReadOptionsYaml("floor_mm: inf\n", "ground.yaml", &options), InputError);
  options.sigma_below_mm = 0;
  EXPECT_THROW(options.Check(), InputError);
}

}  // namespace
}  // namespace conetrack::tracker
