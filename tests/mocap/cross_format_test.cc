// The two readers agree on the one capture the shared data holds in both
// formats: walking_4.bvh is CMU 07_01.amc frame for frame, and each BVH
// joint's rotation is the AMC rotation of the ASF bone that starts there,
// conjugated by the bone's axis (shared/data/README.md Sec. 2). A wrong Euler
// order in either reader breaks this.
#include <gtest/gtest.h>

#include <numbers>

#include "conetrack/mocap/asf_amc.h"
#include "conetrack/mocap/bvh.h"
#include "mocap_fixtures.h"
#include "testing/testing.h"

namespace conetrack::mocap {
namespace {

using testing::kX;
using testing::kY;
using testing::kZ;
using testing::Rot;

class CrossFormat : public ::testing::Test {
 protected:
  void SetUp() override {
    CONETRACK_REQUIRE_DATA(asf, "mocap/cmu_amc/07/07-walk.asf");
    CONETRACK_REQUIRE_DATA(amc, "mocap/cmu_amc/07/07_01.amc");
    CONETRACK_REQUIRE_DATA(bvh, "mocap/cmu_bvh/walking_4.bvh");
    amc_ = ReadAmc(amc, ReadAsf(asf));
    bvh_ = ReadBvh(bvh);
  }
  Animation amc_;
  Animation bvh_;
};

// README Sec. 2 table: BVH joint -> the ASF bone whose rotation it holds.
constexpr std::pair<const char*, const char*> kBones[] = {
    {"LeftUpLeg", "lfemur"},
    {"LeftLeg", "ltibia"},
    {"LeftFoot", "lfoot"},
    {"LeftToeBase", "ltoes"},
    {"RightUpLeg", "rfemur"},
    {"RightLeg", "rtibia"},
    {"RightFoot", "rfoot"},
    {"LowerBack", "lowerback"},
    {"Spine", "upperback"},
    {"Spine1", "thorax"},
    {"Neck", "lowerneck"},
    {"Neck1", "upperneck"},
    {"Head", "head"},
    {"LeftArm", "lhumerus"},
    {"LeftForeArm", "lradius"},
    {"LeftHand", "lwrist"},
    {"LThumb", "lthumb"},
    {"RightArm", "rhumerus"},
    {"RightForeArm", "rradius"},
    {"RightHand", "rwrist"},
};

TEST_F(CrossFormat, SameFramesAndRootTrack) {
  ASSERT_EQ(amc_.NumFrames(), 316);
  ASSERT_EQ(bvh_.NumFrames(), 316);
  // Root translation: the BVH has it in cm to 1e-4 cm (0.001 mm).
  for (int f = 0; f < amc_.NumFrames(); ++f)
    ASSERT_LT((bvh_.values.col(f).head<3>() - amc_.values.col(f).head<3>()).norm(), 0.01)
        << "frame " << f + 1;
}

TEST_F(CrossFormat, JointRotationIsTheConjugatedAmcBoneRotation) {
  const Skeleton& sa = amc_.skeleton;
  const Skeleton& sb = bvh_.skeleton;
  double worst = 0.0;
  int compared = 0;
  for (int f : {0, 57, 99, 180, 250, 315}) {
    for (const auto& [bvh_name, asf_name] : kBones) {
      const int jb = sb.Index(bvh_name);
      const int ja = sa.Index(asf_name);
      ASSERT_GE(jb, 0) << bvh_name;
      ASSERT_GE(ja, 0) << asf_name;
      const Joint& bone = sa.joints[ja];
      const Eigen::Matrix3d bvh_local = LocalRotation(sb.joints[jb], bvh_.values.col(f));
      const Eigen::Matrix3d c = bone.axis;
      const Eigen::Matrix3d m = ChannelRotation(bone, amc_.values.col(f));
      const double error = (bvh_local - c * m * c.transpose()).cwiseAbs().maxCoeff();
      EXPECT_LT(error, 1e-5) << bvh_name << " / " << asf_name << " frame " << f + 1;
      worst = std::max(worst, error);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 6 * 20);
  RecordProperty("worst_matrix_entry_error", ::testing::PrintToString(worst));
}

TEST_F(CrossFormat, LeftFemurByHandInBothFormats) {
  // Frame 100, written out: BVH ZXY in listed order; ASF axis 0 0 20 XYZ and
  // dof rx ry rz applied in listed order.
  const Skeleton& sa = amc_.skeleton;
  const Skeleton& sb = bvh_.skeleton;
  const Joint& femur = sa.joints[sa.Index("lfemur")];
  const Joint& leg = sb.joints[sb.Index("LeftUpLeg")];
  const Eigen::VectorXd a = amc_.values.col(99);
  const Eigen::VectorXd b = bvh_.values.col(99);
  const double rx = a[femur.first_channel], ry = a[femur.first_channel + 1],
               rz = a[femur.first_channel + 2];
  const double z = b[leg.first_channel], x = b[leg.first_channel + 1], y = b[leg.first_channel + 2];
  const Eigen::Matrix3d c = Rot(kZ, 20);
  const Eigen::Matrix3d from_amc = c * Rot(kZ, rz) * Rot(kY, ry) * Rot(kX, rx) * c.transpose();
  const Eigen::Matrix3d from_bvh = Rot(kZ, z) * Rot(kX, x) * Rot(kY, y);
  EXPECT_LT((from_amc - from_bvh).cwiseAbs().maxCoeff(), 1e-5);
  // The other composition order of the AMC dofs is far off: the check has teeth.
  const Eigen::Matrix3d wrong = c * Rot(kX, rx) * Rot(kY, ry) * Rot(kZ, rz) * c.transpose();
  EXPECT_GT((wrong - from_bvh).cwiseAbs().maxCoeff(), 1e-3);
}

TEST_F(CrossFormat, RootAnglesAreTheAmcAnglesComposedZxy) {
  // README Sec. 2 caveat: the BVH composes the AMC root angles in Z X Y
  // order, so its root channels (Zrotation Xrotation Yrotation) hold the AMC's
  // (RZ, RX, RY) values, and the rotations differ from the ASF reading
  // (RX applied first) by up to about 1 degree.
  double worst_angle = 0.0;
  for (int f = 0; f < amc_.NumFrames(); ++f) {
    const Eigen::VectorXd a = amc_.values.col(f);
    const Eigen::VectorXd b = bvh_.values.col(f);
    ASSERT_NEAR(b[3], a[5], 1e-4);  // Z
    ASSERT_NEAR(b[4], a[3], 1e-4);  // X
    ASSERT_NEAR(b[5], a[4], 1e-4);  // Y
    const Eigen::Matrix3d ra = LocalRotation(amc_.skeleton.joints[0], a);
    const Eigen::Matrix3d rb = LocalRotation(bvh_.skeleton.joints[0], b);
    worst_angle = std::max(worst_angle, Eigen::AngleAxisd(ra.transpose() * rb).angle());
  }
  EXPECT_GT(worst_angle * 180 / std::numbers::pi, 0.1);
  EXPECT_LT(worst_angle * 180 / std::numbers::pi, 2.0);
}

}  // namespace
}  // namespace conetrack::mocap
