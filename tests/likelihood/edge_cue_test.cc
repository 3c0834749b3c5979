#include "conetrack/likelihood/edge_cue.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/random.h"
#include "conetrack/likelihood/histogram_model.h"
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

// The definition of the header comment, point by point, with
// camera::IsOccluded and double arithmetic: the fast Score keeps exactly the
// same points and agrees on the score up to float rounding.
CueScore ReferenceScore(const EdgeCueOptions& options, const EdgeCue& cue,
                        const camera::Camera& camera, const camera::ProjectedBody& body,
                        const image::FrameFeatures& frame) {
  const cv::Mat& grad = frame.gradients;
  const int num_scales = static_cast<int>(frame.scales.size());
  int points = 0;
  double sum = 0;
  for (int p = 0; p < static_cast<int>(body.parts.size()); ++p) {
    const auto& part = body.parts[p];
    if (!part.in_front || !part.has_boundaries) continue;
    for (const auto& b : part.boundaries) {
      const int n = std::clamp(
          static_cast<int>(std::lround((b.end_px - b.start_px).norm() / options.sample_spacing_px)),
          options.min_samples_per_boundary, options.max_samples_per_boundary);
      for (int k = 0; k < n; ++k) {
        const double f = (k + 0.5) / n;
        const Eigen::Vector3d x = b.start_in_world + f * (b.end_in_world - b.start_in_world);
        if (options.occlusion &&
            camera::IsOccluded(body, camera, p, x, options.occlusion_tolerance_mm))
          continue;
        ++points;
        const Eigen::Vector2d px = camera.ProjectFromCam(camera.cam_from_world() * x);
        const double u = px.x() - frame.roi.x, v = px.y() - frame.roi.y;
        if (!(u >= 0 && v >= 0 && u <= grad.cols - 1 && v <= grad.rows - 1)) {
          for (int i = 0; i < num_scales; ++i) sum += cue.SampleLogRatio(0.0, i);  // e = 0
          continue;
        }
        const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
        const int u1 = std::min(u0 + 1, grad.cols - 1), v1 = std::min(v0 + 1, grad.rows - 1);
        const double au = u - u0, av = v - v0;
        for (int i = 0; i < num_scales; ++i) {
          double g[2];
          for (int c = 0; c < 2; ++c) {
            const int ch = 2 * i + c;
            g[c] = (1 - au) * (1 - av) * grad.ptr<float>(v0)[u0 * 2 * num_scales + ch] +
                   au * (1 - av) * grad.ptr<float>(v0)[u1 * 2 * num_scales + ch] +
                   (1 - au) * av * grad.ptr<float>(v1)[u0 * 2 * num_scales + ch] +
                   au * av * grad.ptr<float>(v1)[u1 * 2 * num_scales + ch];
          }
          sum += cue.SampleLogRatio(std::abs(b.normal_px.x() * g[0] + b.normal_px.y() * g[1]), i);
        }
      }
    }
  }
  return CueScore{sum, points * num_scales};
}

TEST(EdgeCue, AgreesWithThePointByPointDefinition) {
  const image::FrameFeatures features = FeaturesOf(Scene().frames[4]);
  for (const bool occlusion : {true, false}) {
    EdgeCueOptions options;
    options.occlusion = occlusion;
    options.sample_spacing_px = 2;  // many points, many of them near occluders
    const EdgeCue cue(options);
    for (int frame = 0; frame < 12; ++frame) {
      const camera::ProjectedBody body = ProjectTruth(frame);
      const CueScore fast = cue.Score(CueContext{Scene().camera, body, nullptr, features});
      const CueScore ref = ReferenceScore(options, cue, Scene().camera, body, features);
      EXPECT_EQ(fast.num_samples, ref.num_samples) << "frame " << frame;
      EXPECT_NEAR(fast.log_ratio, ref.log_ratio, 1e-4 * (1 + std::abs(ref.log_ratio)))
          << "frame " << frame;
    }
  }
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

// A learned model whose histograms come from the placeholder's own
// densities (exponentials of means b_on = 20 and b_off = 4, edge_cue.h), at
// the default scales: its log ratios approximate the placeholder's.
std::shared_ptr<const LikelihoodModel> PlaceholderLikeModel() {
  static const std::shared_ptr<const LikelihoodModel> model = [] {
    auto m = std::make_shared<LikelihoodModel>();
    const auto draw = [](double mean, uint64_t seed) {
      Rng rng(seed, {});
      std::vector<float> out(100000);
      for (float& f : out) f = static_cast<float>(-mean * std::log(1.0 - rng.Uniform()));
      return out;
    };
    for (double sigma : {1.0, 2.0, 4.0}) {
      m->histograms.push_back(LearnHistogram("edge", sigma, MakeBinEdges({0, 150, 2, 64}),
                                             draw(20, 1), draw(4, 2), SmoothingOptions{}));
    }
    return m;
  }();
  return model;
}

TEST(EdgeCue, LearnedModelMeetsTheCueContract) {
  const EdgeCue cue(EdgeCueOptions{}, PlaceholderLikeModel());
  EXPECT_TRUE(cue.learned());
  testing::ExpectCueContract(cue, Scene(), 5);
}

TEST(EdgeCue, LearnedModelAgreesWithThePointByPointDefinition) {
  const image::FrameFeatures features = FeaturesOf(Scene().frames[4]);
  EdgeCueOptions options;
  options.sample_spacing_px = 2;
  const EdgeCue cue(options, PlaceholderLikeModel());
  for (int frame = 0; frame < 12; frame += 3) {
    const camera::ProjectedBody body = ProjectTruth(frame);
    const CueScore fast = cue.Score(CueContext{Scene().camera, body, nullptr, features});
    const CueScore ref = ReferenceScore(options, cue, Scene().camera, body, features);
    EXPECT_EQ(fast.num_samples, ref.num_samples) << "frame " << frame;
    EXPECT_NEAR(fast.log_ratio, ref.log_ratio, 1e-4 * (1 + std::abs(ref.log_ratio)))
        << "frame " << frame;
  }
  // The table lookup is the histogram's interpolated ratio (to the table step).
  const CueHistogram& h = *PlaceholderLikeModel()->Find("edge", 2.0);
  for (double e : {0.0, 0.7, 3.0, 11.0, 40.0, 149.0})
    EXPECT_NEAR(cue.SampleLogRatio(e, 1), h.InterpolatedLogRatio(e), 0.01) << e;
}

TEST(EdgeCue, LearnedFromThePlaceholderDensitiesScoresLikeThePlaceholder) {
  // Off the body (random poses) and on it: the learned model reproduces the
  // placeholder's scores up to its estimation error (its ratio is the same
  // function where the samples are dense, and clipped at 60 only in the
  // placeholder, so compare responses below that).
  const EdgeCue placeholder{EdgeCueOptions{}};
  const EdgeCue learned(EdgeCueOptions{}, PlaceholderLikeModel());
  for (double e : {0.5, 2.0, 5.0, 10.0, 20.0})
    for (int s = 0; s < 3; ++s)
      EXPECT_NEAR(learned.SampleLogRatio(e, s), placeholder.SampleLogRatio(e), 0.25) << e;
  const image::FrameFeatures features = FeaturesOf(Scene().frames[7]);
  const camera::ProjectedBody body = ProjectTruth(7);
  const CueScore a = placeholder.Score(CueContext{Scene().camera, body, nullptr, features});
  const CueScore b = learned.Score(CueContext{Scene().camera, body, nullptr, features});
  EXPECT_EQ(a.num_samples, b.num_samples);
  EXPECT_NEAR(b.log_ratio, a.log_ratio, 0.15 * std::abs(a.log_ratio) + 0.1 * a.num_samples);
}

TEST(EdgeCue, RejectsModelsWithoutUsableEdgeHistograms) {
  auto no_edges = std::make_shared<LikelihoodModel>();
  EXPECT_THROW(EdgeCue(EdgeCueOptions{}, no_edges), InputError);
  auto signed_edges = std::make_shared<LikelihoodModel>();
  signed_edges->histograms.push_back(
      LearnHistogram("edge", 1.0, MakeBinEdges({-10, 10, 1, 8}), {1, 5}, {-1, 0}, {}));
  EXPECT_THROW(EdgeCue(EdgeCueOptions{}, signed_edges), InputError);
  // Features at other scales than the model's: an invariant the tracker
  // guarantees (Likelihood::AddFeatureNeeds), checked at Score.
  const EdgeCue cue(EdgeCueOptions{}, PlaceholderLikeModel());
  cv::Mat grey;
  cv::cvtColor(Scene().frames[2], grey, cv::COLOR_BGR2GRAY);
  image::FeatureOptions other;
  other.sigmas = {1, 2, 3};
  const image::FrameFeatures features = image::ComputeFrameFeatures(grey, other);
  const camera::ProjectedBody body = ProjectTruth(2);
  EXPECT_THROW(cue.Score(CueContext{Scene().camera, body, nullptr, features}), InternalError);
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
