#include "conetrack/body/mirror.h"

#include <gtest/gtest.h>

#include <string>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/random.h"
#include "testing/body_fixtures.h"

namespace conetrack::body {
namespace {

// The joint that `name` becomes in the mirror image ("left_x" <-> "right_x").
int MirrorJoint(int j) {
  const std::string name(kJointNames[j]);
  if (name.rfind("left_", 0) == 0) return JointIndex("right_" + name.substr(5));
  if (name.rfind("right_", 0) == 0) return JointIndex("left_" + name.substr(6));
  return j;
}

// A pose drawn inside the limits (the global translation within 1 m).
Eigen::VectorXd RandomPose(const BodyModel& model, Rng* rng) {
  Eigen::VectorXd q(model.NumDofs());
  for (int i = 0; i < model.NumDofs(); ++i) {
    const Dof& d = model.dof(i);
    const double lo = std::isfinite(d.min) ? d.min : (d.type == DofType::kPrismatic ? -1000 : -1);
    const double hi = std::isfinite(d.max) ? d.max : (d.type == DofType::kPrismatic ? 1000 : 1);
    q[i] = rng->Uniform(lo, hi);
  }
  return q;
}

// The defining property: the mirrored pose puts every joint where the
// reflection x -> -x puts its mirror joint, for poses all over the limits.
TEST(PoseMirror, MirroredPoseIsTheReflectedBody) {
  const auto model = testing::TestBody();
  const PoseMirror mirror(*model);
  Rng rng(7, {1});
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = RandomPose(*model, &rng);
    const Joints3d joints = JointPositions(BodyPose(model, q));
    const Joints3d mirrored = JointPositions(BodyPose(model, mirror.Apply(q)));
    for (int j = 0; j < kNumJoints; ++j) {
      Eigen::Vector3d reflected = joints.col(j);
      reflected.x() = -reflected.x();
      EXPECT_LT((mirrored.col(MirrorJoint(j)) - reflected).norm(), 1e-9)
          << "trial " << trial << " joint " << kJointNames[j];
    }
    EXPECT_EQ(mirror.Apply(mirror.Apply(q)), q);
  }
}

TEST(PoseMirror, SwapsSidesAndNegatesTheSidewaysDofs) {
  const auto model = testing::TestBody();
  const PoseMirror mirror(*model);
  const auto expect = [&](const char* dof, const char* source, double sign) {
    const int i = model->RequireDof(dof);
    EXPECT_EQ(mirror.source(i), model->RequireDof(source)) << dof;
    EXPECT_EQ(mirror.sign(i), sign) << dof;
  };
  expect("global_tx", "global_tx", -1);
  expect("global_ty", "global_ty", 1);
  expect("global_rx", "global_rx", 1);
  expect("global_ry", "global_ry", -1);
  expect("global_rz", "global_rz", -1);
  expect("neck_flexion", "neck_flexion", 1);
  expect("neck_lateral", "neck_lateral", -1);
  expect("right_shoulder_abduction", "left_shoulder_abduction", 1);
  expect("left_shoulder_twist", "right_shoulder_twist", 1);
  expect("right_knee", "left_knee", 1);
}

// An axis reversed on one side is still a mirror (the value changes sign);
// other sizes or limits are not.
TEST(PoseMirror, ReversedAxisNegatesAndOtherLimitsAreRejected) {
  BodyModel::Spec reversed = testing::TestBodySpec();
  for (Dof& d : reversed.dofs)
    if (d.name == "left_shoulder_twist") d.axis = -d.axis;
  const BodyModel model = BodyModel::Create(reversed);
  EXPECT_EQ(PoseMirror(model).sign(model.RequireDof("left_shoulder_twist")), -1.0);
}

TEST(PoseMirror, RejectsAnAsymmetricBody) {
  BodyModel::Spec spec = testing::TestBodySpec();
  spec.parts[spec.parts.size() - 1].length += 10;  // one side's last part longer
  const BodyModel longer = BodyModel::Create(spec);
  EXPECT_THROW(PoseMirror{longer}, InputError);
  spec = testing::TestBodySpec();
  for (Dof& d : spec.dofs)
    if (d.name == "left_shoulder_twist") d.max = 1.2;  // the right's goes to 1.6
  const BodyModel narrower = BodyModel::Create(spec);
  try {
    PoseMirror{narrower};
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("left_shoulder_twist"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace conetrack::body
