// Every motion file of the shared data parses, with the frame counts of
// shared/data/README.md, finite positions and a plausible human stature.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "conetrack/mocap/animation_file.h"
#include "conetrack/mocap/asf_amc.h"
#include "conetrack/mocap/bvh.h"
#include "testing/testing.h"

namespace conetrack::mocap {
namespace {

namespace fs = std::filesystem;

// The shared 30 Hz files (README Sec. 1).
bool Is30Hz(const fs::path& amc) {
  const std::string name = amc.filename().string();
  return name.rfind("walk30_", 0) == 0 || name.rfind("jog30_", 0) == 0;
}

Animation ReadShared(const fs::path& path) {
  MotionFileOptions options;
  options.amc_fps = Is30Hz(path) ? 30.0 : 120.0;
  return ReadAnimationFile(path, options);
}

// Height (mm, file Y) of the head top above the lowest foot point in frame f.
double Stature(const Animation& a, int f) {
  const Skeleton& s = a.skeleton;
  const SkeletonPose pose = ForwardKinematics(s, a.values.col(f));
  const bool asf = s.format == SkeletonFormat::kAsf;
  // ASF: distal ends of the bones; BVH: joint origins (end = origin).
  const auto y = [&](const char* name) {
    const int j = s.Index(name);
    EXPECT_GE(j, 0) << name << " in " << a.source;
    return j < 0 ? 0.0 : pose.end_mm(1, j);
  };
  const double head = asf ? y("head") : y("Head_end");
  const double foot =
      asf ? std::min({y("ltibia"), y("lfoot"), y("ltoes"), y("rtibia"), y("rfoot"), y("rtoes")})
          : std::min({y("LeftFoot"), y("LeftToeBase"), y("LeftToeBase_end"), y("RightFoot"),
                      y("RightToeBase"), y("RightToeBase_end")});
  return head - foot;
}

TEST(SharedMocap, EveryFileParsesWithFinitePositions) {
  CONETRACK_REQUIRE_DATA(root, "mocap");
  int bvh = 0, amc = 0;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".bvh" && ext != ".amc") continue;
    SCOPED_TRACE(entry.path().string());
    const Animation a = ReadShared(entry.path());
    (ext == ".bvh" ? bvh : amc) += 1;
    EXPECT_GT(a.NumFrames(), 30);
    EXPECT_EQ(a.fps, Is30Hz(entry.path()) ? 30.0 : 120.0);
    EXPECT_TRUE(a.values.allFinite());
    for (int f = 0; f < a.NumFrames(); ++f) {
      const SkeletonPose pose = ForwardKinematics(a.skeleton, a.values.col(f));
      ASSERT_TRUE(pose.end_mm.allFinite()) << "frame " << f + 1;
      // Nothing further than 10 m from the file's origin (the capture volume).
      ASSERT_LT(pose.end_mm.colwise().norm().maxCoeff(), 10000.0) << "frame " << f + 1;
    }
    const JointTrajectories t = ToJointTrajectories(a);
    EXPECT_EQ(t.NumFrames(), a.NumFrames());
    EXPECT_EQ(t.NumJoints(), a.skeleton.NumJoints());
  }
  // README: 32 BVH; 4 + 32 + 3 AMC.
  EXPECT_EQ(bvh, 32);
  EXPECT_EQ(amc, 39);
}

TEST(SharedMocap, FrameCountsOfTheReadme) {
  CONETRACK_REQUIRE_DATA(root, "mocap");
  const std::map<std::string, int> frames = {
      {"cmu_amc/07/07_01.amc", 316},
      {"cmu_amc/07/07_02.amc", 329},
      {"cmu_amc/07/07_09.amc", 306},
      {"cmu_amc/07/07_10.amc", 301},
      {"cmu_amc/35/35_01.amc", 358},
      {"cmu_amc/35/walk30_00.amc", 90},
      {"cmu_amc/49/49_18.amc", 1102},
      {"cmu_amc/49/49_19.amc", 957},
      {"cmu_amc/49/49_20.amc", 898},
      {"cmu_bvh/walking_1.bvh", 343},
      {"cmu_bvh/walking_2.bvh", 598},
      {"cmu_bvh/walking_3.bvh", 494},
      {"cmu_bvh/walking_4.bvh", 316},
      {"cmu_bvh/walking_5.bvh", 329},
      {"cmu_bvh/running_1.bvh", 167},
      {"cmu_bvh/running_5.bvh", 150},
      {"cmu_bvh/jumping_2.bvh", 1504},
      {"cmu_bvh/soccer_1.bvh", 801},
      {"cmu_bvh/basketball_1.bvh", 721},
      {"cmu_bvh/basketball_signal_3.bvh", 3231},
      {"cmu_bvh/directing_traffic_1.bvh", 3028},
      {"cmu_bvh/directing_traffic_4.bvh", 3702},
  };
  for (const auto& [name, n] : frames) {
    const Animation a = ReadShared(root / name);
    EXPECT_EQ(a.NumFrames(), n) << name;
  }
  // 07_01: 316 frames at 120 Hz is 2.6 s (README).
  EXPECT_NEAR(ReadShared(root / "cmu_amc/07/07_01.amc").DurationSeconds(), 2.63, 0.01);
}

TEST(SharedMocap, SkeletonShapes) {
  CONETRACK_REQUIRE_DATA(asf, "mocap/cmu_amc/07/07-walk.asf");
  CONETRACK_REQUIRE_DATA(bvh, "mocap/cmu_bvh/walking_1.bvh");
  const Skeleton s = ReadAsf(asf);
  EXPECT_EQ(s.NumJoints(), 31);       // root + 30 bones
  EXPECT_EQ(s.num_channels, 6 + 56);  // 62 values per AMC frame
  EXPECT_NEAR(s.mm_per_file_unit, 56.444, 1e-3);
  const Animation b = ReadBvh(bvh);
  EXPECT_EQ(b.skeleton.num_channels, 96);  // README: 96 values per frame
  EXPECT_EQ(b.skeleton.NumJoints(), 38);   // README: 38-joint layout, end sites included
  // README table: LeftLeg's OFFSET is 14.660 -40.277 0 cm.
  const int leg = b.skeleton.Index("LeftLeg");
  ASSERT_GE(leg, 0);
  EXPECT_LT((b.skeleton.joints[leg].offset_mm - Eigen::Vector3d(146.60, -402.77, 0)).norm(), 0.01);
}

TEST(SharedMocap, WalkersHaveAHumanStature) {
  CONETRACK_REQUIRE_DATA(root, "mocap");
  for (const char* name :
       {"cmu_amc/07/07_01.amc", "cmu_amc/07/07_02.amc", "cmu_amc/07/07_09.amc",
        "cmu_amc/07/07_10.amc", "cmu_amc/35/35_01.amc", "cmu_amc/35/walk30_00.amc",
        "cmu_bvh/walking_1.bvh", "cmu_bvh/walking_2.bvh", "cmu_bvh/walking_3.bvh",
        "cmu_bvh/walking_4.bvh", "cmu_bvh/walking_5.bvh"}) {
    const Animation a = ReadShared(root / name);
    const double stature = Stature(a, 0);
    EXPECT_GT(stature, 1400.0) << name;
    EXPECT_LT(stature, 2000.0) << name;
    RecordProperty(name, std::to_string(stature));
  }
}

TEST(SharedMocap, Walk30IsEveryFourthFrameOf3501) {
  // README Sec. 1: walk30_00.amc equals 35_01.amc frames 1, 5, ..., 357.
  CONETRACK_REQUIRE_DATA(fast, "mocap/cmu_amc/35/35_01.amc");
  CONETRACK_REQUIRE_DATA(slow, "mocap/cmu_amc/35/walk30_00.amc");
  const Animation a = ReadShared(fast);
  const Animation b = ReadShared(slow);
  ASSERT_EQ(b.NumFrames(), 90);
  for (int f = 0; f < b.NumFrames(); ++f)
    ASSERT_EQ(b.values.col(f), a.values.col(4 * f)) << "walk30_00 frame " << f + 1;
  EXPECT_NE(b.values.col(1), a.values.col(1));
}

}  // namespace
}  // namespace conetrack::mocap
