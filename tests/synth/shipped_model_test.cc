// The synth module on the shipped default model, read from
// models/body/sidenbladh.yaml (a separate binary: only tests may use io).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "conetrack/body/kinematics.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/synth/renderer.h"
#include "conetrack/synth/scene.h"
#include "conetrack/synth/walking.h"
#include "synth/synth_fixtures.h"
#include "testing/testing.h"

namespace conetrack::synth {
namespace {

std::shared_ptr<const body::BodyModel> Shipped() {
  return std::make_shared<const body::BodyModel>(
      io::ReadBodyModel(conetrack::testing::SourceDir() / "models/body/sidenbladh.yaml"));
}

TEST(ShippedModel, HandBuiltFixtureHasItsGeometry) {
  const auto shipped = Shipped();
  const auto fixture = testing::FullBody();
  ASSERT_EQ(shipped->NumParts(), fixture->NumParts());
  ASSERT_EQ(shipped->NumDofs(), fixture->NumDofs());
  for (int i = 0; i < shipped->NumParts(); ++i) {
    const body::Part& a = shipped->part(i);
    const int j = fixture->RequirePart(a.name);
    const body::Part& b = fixture->part(j);
    EXPECT_EQ(shipped->part(a.parent < 0 ? 0 : a.parent).name, fixture->part(b.parent < 0 ? 0 : b.parent).name);
    EXPECT_TRUE(a.offset.isApprox(b.offset) || (a.offset.norm() == 0 && b.offset.norm() == 0)) << a.name;
    EXPECT_TRUE(a.direction.isApprox(b.direction, 1e-9)) << a.name;
    EXPECT_EQ(a.length, b.length) << a.name;
    EXPECT_EQ(a.radius_proximal, b.radius_proximal) << a.name;
    EXPECT_EQ(a.radius_distal, b.radius_distal) << a.name;
  }
  for (const body::Dof& d : shipped->dofs()) {
    const body::Dof& e = fixture->dof(fixture->RequireDof(d.name));
    EXPECT_TRUE(d.axis.isApprox(e.axis)) << d.name;
    EXPECT_EQ(d.min, e.min) << d.name;
    EXPECT_EQ(d.max, e.max) << d.name;
  }
}

TEST(ShippedModel, WalksWithinItsLimitsOnTheFloor) {
  const auto model = Shipped();
  const WalkingGait gait(model, WalkingOptions{});
  double lowest = std::numeric_limits<double>::infinity(), highest_lowest = -lowest;
  for (int i = 0; i <= 1500; ++i) {
    const body::BodyPose pose = gait.Pose(3.3 * i / 1500.0);
    ASSERT_TRUE(pose.LimitViolations(0.0).empty()) << pose.LimitViolations(0.0).front();
    const double z = LowestPoint(*model, body::ForwardKinematics(pose));
    lowest = std::min(lowest, z);
    highest_lowest = std::max(highest_lowest, z);
  }
  EXPECT_NEAR(lowest, 0.0, 0.5);
  EXPECT_LT(highest_lowest, 15.0);
}

TEST(ShippedModel, RenderedJointsLieInsideTheSilhouette) {
  const auto model = Shipped();
  const std::vector<body::BodyPose> walk = WalkingGait(model, WalkingOptions{}).Sequence(10.0, 11);
  const camera::Camera camera = CameraForSequence(walk, SequenceCameraOptions{});
  RenderOptions options;
  options.supersampling = 1;
  for (const body::BodyPose& pose : walk) {
    const Rendering r = Render(camera, *model, body::ForwardKinematics(pose), cv::Mat(),
                               Appearance::Default(*model), options, 0);
    const body::Joints3d joints = body::JointPositions(pose);
    for (int j = 0; j < body::kNumJoints; ++j) {
      Eigen::Vector2d x;
      ASSERT_TRUE(camera.Project(joints.col(j), &x));
      bool inside = false;
      for (const double du : {-1.0, 0.0, 1.0}) {
        for (const double dv : {-1.0, 0.0, 1.0}) {
          const int u = static_cast<int>(std::lround(x.x() + du)), v = static_cast<int>(std::lround(x.y() + dv));
          if (std::abs(u - x.x()) > 1.0 || std::abs(v - x.y()) > 1.0) continue;
          inside = inside || r.labels.at<uint8_t>(v, u) > 0;
        }
      }
      EXPECT_TRUE(inside) << body::kJointNames[j];
    }
  }
}

}  // namespace
}  // namespace conetrack::synth
