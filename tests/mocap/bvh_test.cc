// BVH reading (a small file checked by hand) and writing (round trips of a
// small file, of shared BVH files and of an ASF/AMC motion).
#include "conetrack/mocap/bvh.h"

#include <gtest/gtest.h>

#include <numbers>

#include "conetrack/mocap/asf_amc.h"
#include "mocap_fixtures.h"
#include "testing/testing.h"

namespace conetrack::mocap {
namespace {

using ::conetrack::testing::ErrorOf;
using ::conetrack::testing::TempDir;
using ::conetrack::testing::WriteTextFile;

using testing::kX;
using testing::kY;
using testing::kZ;
using testing::Rot;

TEST(ReadBvh, SmallFileByHand) {
  TempDir dir;
  WriteTextFile(dir / "small.bvh", testing::SmallBvh());
  const Animation a = ReadBvh(dir / "small.bvh");
  const Skeleton& s = a.skeleton;
  ASSERT_EQ(s.NumJoints(), 3);
  EXPECT_EQ(s.joints[0].name, "Hips");
  EXPECT_EQ(s.joints[1].name, "Leg");
  EXPECT_EQ(s.joints[2].name, "Leg_end");
  EXPECT_TRUE(s.joints[2].end_site);
  EXPECT_EQ(s.num_channels, 9);
  EXPECT_EQ(s.ChannelName(6), "Yrotation");
  EXPECT_EQ(a.NumFrames(), 3);
  EXPECT_EQ(a.fps, 30.0);  // the printed Frame Time snapped to the whole rate
  EXPECT_DOUBLE_EQ(a.values(1, 0), 900.0);  // cm -> mm
  EXPECT_DOUBLE_EQ(a.values(3, 1), 10.0);   // degrees as stored

  const SkeletonPose rest = ForwardKinematics(s, a.values.col(0));
  EXPECT_LT((rest.Origin(1) - Eigen::Vector3d(10, 500, 20)).norm(), 1e-9);
  EXPECT_LT((rest.Origin(2) - Eigen::Vector3d(10, 50, 70)).norm(), 1e-9);

  // Frame 2: W_hips = Rz(10) Rx(20) Ry(30), W_leg = W_hips Ry(40) Rx(50) Rz(60).
  const SkeletonPose pose = ForwardKinematics(s, a.values.col(1));
  const Eigen::Matrix3d w_hips = Rot(kZ, 10) * Rot(kX, 20) * Rot(kY, 30);
  const Eigen::Matrix3d w_leg = w_hips * Rot(kY, 40) * Rot(kX, 50) * Rot(kZ, 60);
  const Eigen::Vector3d hips(10, 900, 30);
  const Eigen::Vector3d leg = hips + w_hips * Eigen::Vector3d(0, -400, 0);
  const Eigen::Vector3d end = leg + w_leg * Eigen::Vector3d(0, -450, 50);
  EXPECT_LT((pose.Origin(1) - leg).norm(), 1e-9);
  EXPECT_LT((pose.Origin(2) - end).norm(), 1e-9);
  EXPECT_TRUE(LocalRotation(s.joints[1], a.values.col(1))
                  .isApprox(Rot(kY, 40) * Rot(kX, 50) * Rot(kZ, 60), 1e-12));
}

TEST(ReadBvh, UnitOption) {
  TempDir dir;
  WriteTextFile(dir / "small.bvh", testing::SmallBvh());
  BvhReadOptions options;
  options.mm_per_unit = 1.0;
  const Animation a = ReadBvh(dir / "small.bvh", options);
  EXPECT_DOUBLE_EQ(a.values(1, 0), 90.0);
  EXPECT_DOUBLE_EQ(a.skeleton.joints[1].offset_mm.y(), -40.0);
  options.mm_per_unit = 0;
  EXPECT_NE(std::string(ErrorOf([&] { ReadBvh(dir / "small.bvh", options); }).what())
                .find("mm_per_unit must be > 0"),
            std::string::npos);
}

// Largest distance between the joint origins of a and b over all frames (mm).
double MaxOriginDistance(const Animation& a, const Animation& b) {
  EXPECT_EQ(a.NumFrames(), b.NumFrames());
  EXPECT_EQ(a.skeleton.NumJoints(), b.skeleton.NumJoints());
  double worst = 0.0;
  for (int f = 0; f < std::min(a.NumFrames(), b.NumFrames()); ++f) {
    const SkeletonPose pa = ForwardKinematics(a.skeleton, a.values.col(f));
    const SkeletonPose pb = ForwardKinematics(b.skeleton, b.values.col(f));
    for (int j = 0; j < a.skeleton.NumJoints(); ++j)
      worst = std::max(worst, (pa.Origin(j) - pb.Origin(j)).norm());
  }
  return worst;
}

TEST(WriteBvh, SmallRoundTripIsExact) {
  TempDir dir;
  WriteTextFile(dir / "small.bvh", testing::SmallBvh());
  const Animation a = ReadBvh(dir / "small.bvh");
  WriteBvh(dir / "out.bvh", a);
  const Animation b = ReadBvh(dir / "out.bvh");
  ASSERT_EQ(b.skeleton.NumJoints(), 3);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(b.skeleton.joints[j].name, a.skeleton.joints[j].name);
    EXPECT_EQ(b.skeleton.joints[j].channels, a.skeleton.joints[j].channels);
    EXPECT_EQ(b.skeleton.joints[j].offset_mm, a.skeleton.joints[j].offset_mm);
  }
  EXPECT_EQ(b.values, a.values);
  EXPECT_NEAR(b.fps, a.fps, 1e-3);
}

class SharedBvhRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(SharedBvhRoundTrip, ForwardKinematicsAgreesToATenthOfAMillimetre) {
  CONETRACK_REQUIRE_DATA(path, std::string("mocap/cmu_bvh/") + GetParam());
  TempDir dir;
  const Animation a = ReadBvh(path);
  WriteBvh(dir / "copy.bvh", a);
  const Animation b = ReadBvh(dir / "copy.bvh");
  EXPECT_EQ(b.NumFrames(), a.NumFrames());
  EXPECT_NEAR(b.fps, a.fps, 1e-3);
  const double worst = MaxOriginDistance(a, b);
  EXPECT_LT(worst, 0.1);
  // Written with 6 decimals of cm (the source has 4 of cm and 5 of a
  // degree): nothing is lost.
  EXPECT_LT(worst, 1e-3) << worst;
}

INSTANTIATE_TEST_SUITE_P(Files, SharedBvhRoundTrip,
                         ::testing::Values("walking_1.bvh", "jumping_2.bvh", "soccer_1.bvh"));

TEST(WriteBvh, AsfAmcAsBvhKeepsEveryJointPosition) {
  CONETRACK_REQUIRE_DATA(asf, "mocap/cmu_amc/07/07-walk.asf");
  CONETRACK_REQUIRE_DATA(amc, "mocap/cmu_amc/07/07_01.amc");
  TempDir dir;
  const Animation a = ReadAmc(amc, ReadAsf(asf));
  BvhWriteOptions write;
  write.mm_per_unit = 10.0;  // cm, like the shared BVH files
  WriteBvh(dir / "07_01.bvh", a, write);
  const Animation b = ReadBvh(dir / "07_01.bvh");  // read in cm
  const Skeleton& sa = a.skeleton;
  const Skeleton& sb = b.skeleton;
  ASSERT_EQ(b.NumFrames(), a.NumFrames());
  EXPECT_NEAR(b.fps, 120.0, 1e-3);
  // One BVH joint per ASF bone (same name), plus an End Site per leaf bone.
  int end_sites = 0;
  for (const Joint& joint : sb.joints) end_sites += joint.end_site;
  EXPECT_EQ(sb.NumJoints() - end_sites, sa.NumJoints());
  double worst = 0.0;
  for (int f = 0; f < a.NumFrames(); ++f) {
    const SkeletonPose pa = ForwardKinematics(sa, a.values.col(f));
    const SkeletonPose pb = ForwardKinematics(sb, b.values.col(f));
    for (int jb = 0; jb < sb.NumJoints(); ++jb) {
      const Joint& joint = sb.joints[jb];
      // A BVH joint sits at its ASF bone's start; an End Site at its parent's end.
      const int ja = sa.Index(joint.end_site ? sb.joints[joint.parent].name : joint.name);
      ASSERT_GE(ja, 0) << joint.name;
      const Eigen::Vector3d expected =
          joint.end_site ? Eigen::Vector3d(pa.end_mm.col(ja)) : pa.Origin(ja);
      worst = std::max(worst, (pb.Origin(jb) - expected).norm());
    }
  }
  EXPECT_LT(worst, 0.1) << worst;
}

TEST(WriteBvh, RefusesAsfBoneTranslationAndMissingDirectory) {
  TempDir dir;
  std::string asf = testing::SmallAsf();
  asf.replace(asf.find("dof rx\n"), 7, "dof rx tx\n");
  asf.replace(asf.find("(-10.0 170.0)"), 13, "(-10.0 170.0) (-1 1)");
  WriteTextFile(dir / "t.asf", asf);
  std::string amc = testing::SmallAmc();
  amc.replace(amc.find("shin 20"), 7, "shin 20 0.5");
  amc.replace(amc.find("shin 30"), 7, "shin 30 0.5");
  WriteTextFile(dir / "t.amc", amc);
  const Animation a = ReadAmc(dir / "t.amc", ReadAsf(dir / "t.asf"));
  const std::string what = ErrorOf([&] { WriteBvh(dir / "t.bvh", a); }).what();
  EXPECT_NE(what.find("bone 'shin'"), std::string::npos) << what;
  EXPECT_NE(what.find("translation"), std::string::npos) << what;

  WriteTextFile(dir / "small.bvh", testing::SmallBvh());
  const Animation b = ReadBvh(dir / "small.bvh");
  const std::string missing = ErrorOf([&] { WriteBvh(dir / "no" / "x.bvh", b); }).what();
  EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
}

}  // namespace
}  // namespace conetrack::mocap
