#include "conetrack/likelihood/edge_cue.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "testing/cue_contract.h"
#include "testing/walking_scene.h"

namespace conetrack::likelihood {
namespace {

const testing::WalkingScene& Scene() {
  static const testing::WalkingScene scene = testing::MakeWalkingScene(12);
  return scene;
}

image::FrameFeatures FeaturesOf(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  image::FeatureOptions options;
  options.second_order = false;
  return image::ComputeFrameFeatures(grey, options);
}

camera::ProjectedBody ProjectTruth(int frame) {
  const auto& scene = Scene();
  return camera::ProjectBody(scene.camera, *scene.model,
                             body::ForwardKinematics(scene.poses[frame]));
}

TEST(EdgeCue, MeetsTheCueContract) {
  const EdgeCue cue{EdgeCueOptions{}};
  testing::ExpectCueContract(cue, Scene(), 5);
}

TEST(EdgeCue, SampleLogRatioIsTheHalfLaplacianRatio) {
  EdgeCueOptions options;
  options.model.background_scale = 4;
  options.model.boundary_scale = 20;
  options.model.max_response = 60;
  const EdgeCue cue(options);
  EXPECT_NEAR(cue.SampleLogRatio(0), std::log(4.0 / 20.0), 1e-15);
  // Zero at e* = log(b_on / b_off) / (1 / b_off - 1 / b_on).
  const double e_star = std::log(5.0) / (0.25 - 0.05);
  EXPECT_NEAR(cue.SampleLogRatio(e_star), 0.0, 1e-12);
  EXPECT_NEAR(cue.SampleLogRatio(10), std::log(0.2) + 10 * 0.2, 1e-12);
  // Clipped above max_response.
  EXPECT_EQ(cue.SampleLogRatio(60), cue.SampleLogRatio(1000));
}

TEST(EdgeCue, UniformImageScoresEverySampleAsNoEdge) {
  const cv::Mat flat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  const image::FrameFeatures features = FeaturesOf(flat);
  const EdgeCue cue{EdgeCueOptions{}};
  const camera::ProjectedBody body = ProjectTruth(3);
  const CueScore score = cue.Score(CueContext{Scene().camera, body, nullptr, features});
  ASSERT_GT(score.num_samples, 0);
  EXPECT_EQ(score.num_samples % 3, 0);  // every point at the 3 scales
  EXPECT_NEAR(score.log_ratio, score.num_samples * cue.SampleLogRatio(0), 1e-3);  // float filtering of a constant
}

TEST(EdgeCue, SamplesPerBoundaryFollowTheSpacingWithinBounds) {
  const image::FrameFeatures features = FeaturesOf(Scene().frames[3]);
  const camera::ProjectedBody body = ProjectTruth(3);
  EdgeCueOptions options;
  options.occlusion = false;
  options.min_samples_per_boundary = 3;
  options.max_samples_per_boundary = 3;
  const CueScore fixed = EdgeCue(options).Score(CueContext{Scene().camera, body, nullptr, features});
  int boundaries = 0;
  for (const auto& part : body.parts) boundaries += part.in_front && part.has_boundaries ? 2 : 0;
  EXPECT_EQ(fixed.num_samples, boundaries * 3 * 3);
  options.min_samples_per_boundary = 1;
  options.max_samples_per_boundary = 256;
  options.sample_spacing_px = 2;
  const CueScore dense = EdgeCue(options).Score(CueContext{Scene().camera, body, nullptr, features});
  options.sample_spacing_px = 8;
  const CueScore sparse = EdgeCue(options).Score(CueContext{Scene().camera, body, nullptr, features});
  EXPECT_NEAR(double(dense.num_samples) / sparse.num_samples, 4.0, 0.4);
}

TEST(EdgeCue, HiddenSamplesAreLeftOut) {
  // In a side view of a walk the far arm and leg pass behind the torso and
  // the near leg: some of their boundary points must be dropped.
  const image::FrameFeatures features = FeaturesOf(Scene().frames[0]);
  int total_with = 0, total_without = 0;
  for (int frame = 0; frame < 12; ++frame) {
    const camera::ProjectedBody body = ProjectTruth(frame);
    EdgeCueOptions options;
    total_with += EdgeCue(options).Score(CueContext{Scene().camera, body, nullptr, features}).num_samples;
    options.occlusion = false;
    total_without +=
        EdgeCue(options).Score(CueContext{Scene().camera, body, nullptr, features}).num_samples;
  }
  EXPECT_LT(total_with, 0.95 * total_without);
  EXPECT_GT(total_with, 0.3 * total_without);
}

TEST(EdgeCue, TrueImagePreferredToAnotherFrame) {
  // The pose of frame 6 fits frame 6 better than frame 0 (the body moved).
  const image::FrameFeatures own = FeaturesOf(Scene().frames[6]);
  const image::FrameFeatures other = FeaturesOf(Scene().frames[0]);
  const camera::ProjectedBody body = ProjectTruth(6);
  const EdgeCue cue{EdgeCueOptions{}};
  EXPECT_GT(cue.LogRatio(CueContext{Scene().camera, body, nullptr, own}),
            cue.LogRatio(CueContext{Scene().camera, body, nullptr, other}) + 50);
}

TEST(EdgeCue, RejectsBadOptions) {
  EdgeCueOptions options;
  options.sample_spacing_px = 0;
  EXPECT_THROW(EdgeCue{options}, InputError);
  options = {};
  options.min_samples_per_boundary = 5;
  options.max_samples_per_boundary = 4;
  EXPECT_THROW(EdgeCue{options}, InputError);
  options = {};
  options.model.boundary_scale = options.model.background_scale;
  EXPECT_THROW(EdgeCue{options}, InputError);
  options = {};
  options.occlusion_tolerance_mm = -1;
  EXPECT_THROW(EdgeCue{options}, InputError);
}

}  // namespace
}  // namespace conetrack::likelihood
