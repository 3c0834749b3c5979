#include "conetrack/synth/sequence_motion.h"

#include <gtest/gtest.h>

#include <array>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/random.h"
#include "synth/synth_fixtures.h"

namespace conetrack::synth {
namespace {

// `n` poses 10 mm apart along x.
std::vector<body::BodyPose> Glide(int n) {
  const auto model = testing::FullBody();
  std::vector<body::BodyPose> poses;
  for (int i = 0; i < n; ++i) {
    body::BodyPose pose = testing::StandingPose(model);
    pose.Set("global_tx", 10.0 * i);
    poses.push_back(pose);
  }
  return poses;
}

TEST(RecordedMotion, StartsAtTheStartTimeAndCountsTheFramesLeft) {
  // 31 samples at 30 Hz: 1 s; from 0.5 s at 60 fps: floor(0.5 x 60) + 1 = 31 frames.
  const SequenceMotion motion = RecordedMotion(Glide(31), 30.0, 0.5, 60.0, "glide.h5");
  EXPECT_EQ(motion.max_frames, 31);
  EXPECT_EQ(motion.recorded_frames, 31);
  EXPECT_EQ(motion.recorded_fps, 30.0);
  EXPECT_TRUE(motion.moving);
  EXPECT_EQ(motion.source, "glide.h5");
  EXPECT_NEAR(motion.pose_at(0.0).Get("global_tx"), 150.0, 1e-9);     // sample 15
  EXPECT_NEAR(motion.pose_at(0.25).Get("global_tx"), 225.0, 1e-9);    // between 22 and 23
  EXPECT_THROW(RecordedMotion(Glide(31), 30.0, 1.1, 60.0, "glide.h5"), InputError);
  EXPECT_THROW(RecordedMotion(Glide(31), 30.0, -0.1, 60.0, "glide.h5"), InputError);
}

TEST(SequenceFrameCount, ZeroMeansAllTheMotionHas) {
  const SequenceMotion recorded = RecordedMotion(Glide(31), 30.0, 0.0, 30.0, "glide.h5");
  EXPECT_EQ(SequenceFrameCount(recorded, 0, 30.0, 0.0), 31);
  EXPECT_EQ(SequenceFrameCount(recorded, 31, 30.0, 0.0), 31);
  EXPECT_THROW(SequenceFrameCount(recorded, 32, 30.0, 0.0), InputError);
  EXPECT_THROW(SequenceFrameCount(recorded, -1, 30.0, 0.0), InputError);
  const SequenceMotion walk = WalkingMotion(testing::FullBody(), WalkingOptions{});
  EXPECT_EQ(walk.max_frames, 0);
  EXPECT_EQ(SequenceFrameCount(walk, 500, 30.0, 0.0), 500);
  EXPECT_THROW(SequenceFrameCount(walk, 0, 30.0, 0.0), InputError);
}

TEST(HeldMotion, HoldsThePoseAndRejectsOneOutsideTheLimits) {
  body::BodyPose pose = testing::StandingPose(testing::FullBody());
  const SequenceMotion held = HeldMotion(pose, "pose.yaml");
  EXPECT_FALSE(held.moving);
  EXPECT_EQ(held.pose_at(3.0).values(), pose.values());
  // A held pose does not blur, whatever the sub-frames asked for.
  EXPECT_EQ(ShutterSamples(held, pose, 4, 30.0, 5).size(), 1u);
  pose.Set("right_elbow", 100.0);
  EXPECT_THROW(HeldMotion(pose, "pose.yaml"), InputError);
}

TEST(ShutterSamples, SpanHalfAFrameIntervalCentredOnTheFrame) {
  const SequenceMotion motion = RecordedMotion(Glide(31), 30.0, 0.0, 30.0, "glide.h5");
  const body::BodyPose at_frame = motion.pose_at(6 / 30.0);
  const auto samples = ShutterSamples(motion, at_frame, 6, 30.0, 3);
  ASSERT_EQ(samples.size(), 3u);
  // Sub-frames at frame 6 -1/4, 6 and 6 + 1/4 frame: the root at 57.5, 60, 62.5 mm.
  EXPECT_NEAR(samples[0][0].translation().x(), 57.5, 1e-9);
  EXPECT_NEAR(samples[1][0].translation().x(), 60.0, 1e-9);
  EXPECT_NEAR(samples[2][0].translation().x(), 62.5, 1e-9);
  EXPECT_EQ(ShutterSamples(motion, at_frame, 6, 30.0, 1).size(), 1u);
}

TEST(RenderSequenceFrame, TheFramesShutterAndItsOwnNoiseStream) {
  const SequenceMotion motion = RecordedMotion(Glide(31), 30.0, 0.0, 30.0, "glide.h5");
  const camera::Camera camera = testing::LookingCamera({0, -4000, 1000}, {150, 0, 900}, 160, 120);
  const Appearance appearance = Appearance::Default(*motion.model);
  SequenceRenderOptions options;
  options.motion_blur = 3;
  options.render.supersampling = 1;
  options.render.noise_sigma = 4.0;
  options.seed = 5;
  const body::BodyPose pose = motion.pose_at(6 / 30.0);
  const Rendering r = RenderSequenceFrame(camera, motion, pose, 6, cv::Mat(), appearance, options);
  const Rendering expected =
      RenderMotionBlurred(camera, *motion.model, ShutterSamples(motion, pose, 6, 30.0, 3),
                          cv::Mat(), appearance, options.render, StreamId({5, 6}));
  EXPECT_EQ(cv::norm(r.image, expected.image, cv::NORM_INF), 0.0);
  // The same pose as another frame: other noise.
  const Rendering other = RenderSequenceFrame(camera, motion, pose, 7, cv::Mat(), appearance, options);
  EXPECT_GT(cv::norm(r.image, other.image, cv::NORM_INF), 0.0);
}

TEST(SequenceRenderOptions, RateSubFramesAndRenderOptionsAreChecked) {
  EXPECT_NO_THROW(SequenceRenderOptions{}.Check());
  SequenceRenderOptions o;
  o.fps = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = {};
  o.motion_blur = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = {};
  o.render.supersampling = 0;
  EXPECT_THROW(o.Check(), InputError);
}

// The walk's joints as an ASF/AMC capture would give them.
mocap::JointTrajectories WalkCapture(const std::vector<body::BodyPose>& poses, double fps) {
  static const std::array<const char*, body::kNumJoints> kAsfNames = {
      "root",    "thorax",    "head",   "lclavicle", "lhumerus", "lradius", "rclavicle",
      "rhumerus", "rradius",  "lhipjoint", "lfemur", "ltibia",  "rhipjoint", "rfemur",
      "rtibia"};
  mocap::JointTrajectories m;
  m.source = "synthetic";
  m.family = mocap::SkeletonFamily::kCmuAsf;
  m.fps = fps;
  for (int j = 0; j < body::kNumJoints; ++j) {
    m.names.push_back(kAsfNames[j]);
    m.parents.push_back(j == 0 ? -1 : 0);
  }
  for (const body::BodyPose& pose : poses) {
    Eigen::Matrix3Xd points = body::JointPositions(pose);
    points.col(0) += pose.GlobalRotation() * Eigen::Vector3d(0, -50, 100);
    m.frames.push_back(points);
  }
  return m;
}

TEST(MocapMotion, FollowsTheCaptureFromTheStartTime) {
  const auto model = testing::FullBody();
  const std::vector<body::BodyPose> walk =
      WalkingGait(model, WalkingOptions{}).Sequence(30.0, 31);
  int frames_done = 0;
  const SequenceMotion motion = MocapMotion(WalkCapture(walk, 30.0), *model, 0.5, 30.0,
                                            "walk.amc", [&](int) { ++frames_done; });
  EXPECT_EQ(frames_done, 31);
  EXPECT_EQ(motion.recorded_frames, 31);
  EXPECT_EQ(motion.max_frames, 16);  // frames 15..30
  EXPECT_GE(motion.retarget_mean_mm, 0.0);
  EXPECT_LT(motion.retarget_mean_mm, 30.0);
  EXPECT_GE(motion.retarget_max_mm, motion.retarget_mean_mm);
  const Eigen::Vector3d pelvis = body::JointPositions(motion.pose_at(0.0)).col(0);
  EXPECT_LT((pelvis - body::JointPositions(walk[15]).col(0)).norm(), 30.0);
}

}  // namespace
}  // namespace conetrack::synth
