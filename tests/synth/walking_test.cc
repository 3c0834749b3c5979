#include "conetrack/synth/walking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "synth/synth_fixtures.h"

namespace conetrack::synth {
namespace {

Eigen::Vector3d Pelvis(const body::BodyPose& pose) {
  return Eigen::Vector3d(pose.Get("global_tx"), pose.Get("global_ty"), pose.Get("global_tz"));
}

double Lowest(const body::BodyPose& pose) { return LowestPoint(pose.model(), body::ForwardKinematics(pose)); }

TEST(Walking, PosesStayWithinJointLimitsOverThreeCycles) {
  const auto model = testing::FullBody();
  for (const double amplitude : {1.0, 1.5}) {
    WalkingOptions options;
    options.amplitude_scale = amplitude;
    const WalkingGait gait(model, options);
    for (int i = 0; i <= 3 * 500; ++i) {
      const double t = 3.0 * options.period_s * i / 1500.0;
      const body::BodyPose pose = gait.Pose(t);
      const std::vector<std::string> violations = pose.LimitViolations(0.0);
      ASSERT_TRUE(violations.empty()) << "t = " << t << ": " << violations.front();
    }
  }
}

TEST(Walking, IsPeriodicWithTheConfiguredPeriod) {
  const auto model = testing::FullBody();
  WalkingOptions options;
  options.period_s = 0.93;
  options.speed_mm_per_s = 1100.0;
  options.heading_rad = 0.7;
  options.start_xy_mm = {250.0, -400.0};
  options.phase = 0.3;
  const WalkingGait gait(model, options);
  const Eigen::Vector3d step(-std::sin(0.7) * 1100.0 * 0.93, std::cos(0.7) * 1100.0 * 0.93, 0.0);
  const std::vector<int>& translation = model->global_translation_dofs();
  for (const double t : {0.0, 0.11, 0.5, 1.7, 3.14}) {
    const body::BodyPose a = gait.Pose(t), b = gait.Pose(t + options.period_s);
    for (int i = 0; i < model->NumDofs(); ++i) {
      if (std::find(translation.begin(), translation.end(), i) != translation.end()) continue;
      EXPECT_NEAR(a.values()[i], b.values()[i], 1e-9) << model->dof(i).name << " at t = " << t;
    }
    EXPECT_LT((Pelvis(b) - Pelvis(a) - step).norm(), 1e-6) << "t = " << t;
    // Half a period later the pose differs (the cycle is not shorter).
    const body::BodyPose c = gait.Pose(t + 0.5 * options.period_s);
    EXPECT_GT(std::abs(c.Get("right_knee") - a.Get("right_knee")) +
                  std::abs(c.Get("right_hip_flexion") - a.Get("right_hip_flexion")),
              0.05);
  }
}

TEST(Walking, MovesForwardAtTheConfiguredSpeedAlongTheHeading) {
  const auto model = testing::FullBody();
  for (const double heading : {0.0, 1.2, -2.5}) {
    WalkingOptions options;
    options.speed_mm_per_s = 1400.0;
    options.period_s = 1.05;
    options.heading_rad = heading;
    const WalkingGait gait(model, options);
    const Eigen::Vector3d forward(-std::sin(heading), std::cos(heading), 0.0);
    // Over whole cycles sway and bob cancel: the displacement is speed * time.
    const double duration = 2.0 * options.period_s;
    const Eigen::Vector3d displacement = Pelvis(gait.Pose(0.2 + duration)) - Pelvis(gait.Pose(0.2));
    EXPECT_NEAR(displacement.dot(forward) / duration, 1400.0, 1e-6);
    EXPECT_NEAR((displacement - displacement.dot(forward) * forward).norm(), 0.0, 1e-6);
    EXPECT_NEAR(gait.stride_length_mm(), 1400.0 * 1.05, 1e-9);
    // The walker faces where it goes (up to the +-3 degree trunk yaw).
    const Eigen::Vector3d facing = gait.Pose(0.37).GlobalRotation().col(1);
    EXPECT_GT(facing.dot(forward), std::cos(DegToRad(3.01)));
  }
}

TEST(Walking, LowestPointOfTheBodyStaysOnTheFloor) {
  const auto model = testing::FullBody();
  WalkingOptions options;
  const WalkingGait gait(model, options);
  double lowest = std::numeric_limits<double>::infinity(), highest_lowest = -lowest;
  for (int i = 0; i < 3000; ++i) {
    const double z = Lowest(gait.Pose(3.0 * options.period_s * i / 3000.0));
    lowest = std::min(lowest, z);
    highest_lowest = std::max(highest_lowest, z);
  }
  EXPECT_NEAR(lowest, 0.0, 0.5);
  // Some foot is always near the floor: the body never floats.
  EXPECT_LT(highest_lowest, 15.0);
  // The pelvis height comes from the leg: thigh + shin + foot drop, less the
  // flexion of a walking leg.
  EXPECT_GT(gait.mean_pelvis_height_mm(), 0.95 * (430 + 420));
  EXPECT_LT(gait.mean_pelvis_height_mm(), 430 + 420 + 190 + 40);
}

TEST(Walking, PelvisHeightScalesWithTheModel) {
  const auto model = testing::FullBody();
  const auto tall = std::make_shared<const body::BodyModel>(model->Scaled(1.15));
  WalkingOptions rigid;
  rigid.amplitude_scale = 0.0;  // no bob, so the height is pure geometry
  EXPECT_NEAR(WalkingGait(tall, rigid).mean_pelvis_height_mm(),
              1.15 * WalkingGait(model, rigid).mean_pelvis_height_mm(), 1e-6);
  // Without feet the ankles carry the body: lowest at the floor, never
  // floating, and the pelvis highest at mid-stance (phase 1/4) as in real gait.
  const auto no_feet = std::make_shared<const body::BodyModel>(model->WithoutOptionalParts());
  const WalkingGait gait(no_feet, WalkingOptions{});
  double lowest = std::numeric_limits<double>::infinity(), highest_lowest = -lowest;
  for (int i = 0; i < 1000; ++i) {
    const double z = Lowest(gait.Pose(1.1 * i / 1000.0));
    lowest = std::min(lowest, z);
    highest_lowest = std::max(highest_lowest, z);
  }
  EXPECT_NEAR(lowest, 0.0, 0.5);
  EXPECT_LT(highest_lowest, 15.0);
  EXPECT_GT(gait.PelvisHeight(0.25), gait.PelvisHeight(0.05) + 5.0);
  EXPECT_GT(gait.PelvisHeight(0.25), gait.PelvisHeight(0.45) + 5.0);
  EXPECT_LT(gait.mean_pelvis_height_mm(), 430 + 420 + 40);
}

TEST(Walking, GaitHasTheDocumentedShape) {
  const auto model = testing::FullBody();
  const WalkingGait gait(model, WalkingOptions{});
  const double period = gait.options().period_s;
  auto deg = [&](const char* dof, double phase) { return RadToDeg(gait.Pose(phase * period).Get(dof)); };
  // Knee: a double bump, small at loading response, large in swing.
  EXPECT_GT(deg("right_knee", 0.15), deg("right_knee", 0.02) + 8.0);
  EXPECT_GT(deg("right_knee", 0.15), deg("right_knee", 0.38) + 8.0);
  EXPECT_NEAR(deg("right_knee", 0.72), 60.0, 1.5);
  EXPECT_GT(deg("right_knee", 0.72), deg("right_knee", 0.5) + 30.0);
  // Hip: -10 .. +30 degrees.
  double hip_min = 1e9, hip_max = -1e9, correlation = 0.0, norm_hip = 0.0, norm_arm = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double phase = i / 200.0;
    const double hip = deg("right_hip_flexion", phase), arm = deg("right_shoulder_flexion", phase);
    hip_min = std::min(hip_min, hip);
    hip_max = std::max(hip_max, hip);
    correlation += (hip - 10.0) * (arm + 5.0);
    norm_hip += (hip - 10.0) * (hip - 10.0);
    norm_arm += (arm + 5.0) * (arm + 5.0);
    // The left leg runs half a cycle behind the right.
    EXPECT_NEAR(deg("left_knee", phase), deg("right_knee", std::fmod(phase + 0.5, 1.0)), 1e-9);
  }
  EXPECT_NEAR(hip_min, -10.0, 0.1);
  EXPECT_NEAR(hip_max, 30.0, 0.1);
  // The right arm swings against the right leg.
  EXPECT_LT(correlation / std::sqrt(norm_hip * norm_arm), -0.99);
  // Pelvis: vertical bob twice per cycle (the body is left-right symmetric),
  // lateral sway once, +-22 mm.
  double z_min = 1e9, z_max = -1e9;
  for (int i = 0; i < 100; ++i) {
    const double phase = i / 100.0;
    const double z = gait.Pose(phase * period).Get("global_tz");
    z_min = std::min(z_min, z);
    z_max = std::max(z_max, z);
    EXPECT_NEAR(z, gait.Pose((phase + 0.5) * period).Get("global_tz"), 1e-6);
  }
  EXPECT_GT(z_max - z_min, 10.0);
  EXPECT_LT(z_max - z_min, 60.0);
  EXPECT_NEAR(gait.Pose(0.25 * period).Get("global_tx"), 22.0, 1e-9);
  EXPECT_NEAR(gait.Pose(0.75 * period).Get("global_tx"), -22.0, 1e-9);
}

TEST(Walking, FreeFunctionEqualsTheGait) {
  const auto model = testing::FullBody();
  WalkingOptions options;
  options.phase = 0.4;
  const WalkingGait gait(model, options);
  EXPECT_EQ(WalkingPose(model, options, 0.77).values(), gait.Pose(0.77).values());
  const std::vector<body::BodyPose> sequence = gait.Sequence(30.0, 4, 0.5);
  ASSERT_EQ(sequence.size(), 4u);
  EXPECT_EQ(sequence[3].values(), gait.Pose(0.5 + 3.0 / 30.0).values());
  EXPECT_NEAR(gait.Phase(0.0), 0.4, 1e-15);
}

TEST(WalkingOptions, CheckRejectsValuesOutOfRange) {
  EXPECT_NO_THROW(WalkingOptions{}.Check());
  auto expect_throw = [](auto modify) {
    WalkingOptions o;
    modify(o);
    EXPECT_THROW(o.Check(), InputError);
  };
  expect_throw([](WalkingOptions& o) { o.period_s = 0.0; });
  expect_throw([](WalkingOptions& o) { o.speed_mm_per_s = -1.0; });
  expect_throw([](WalkingOptions& o) { o.phase = 1.0; });
  expect_throw([](WalkingOptions& o) { o.amplitude_scale = 2.0; });
  expect_throw([](WalkingOptions& o) { o.heading_rad = std::nan(""); });
  expect_throw([](WalkingOptions& o) { o.start_xy_mm.x() = std::numeric_limits<double>::infinity(); });
}

}  // namespace
}  // namespace conetrack::synth
