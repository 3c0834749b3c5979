#include "conetrack/likelihood/flow_cue.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/random.h"
#include "conetrack/likelihood/likelihood.h"
#include "testing/cue_contract.h"
#include "testing/testing.h"
#include "testing/walking_scene.h"

namespace conetrack::likelihood {
namespace {

constexpr int kFrames = 12;
constexpr int kContractFrame = 5;

const testing::WalkingScene& Scene() {
  static const testing::WalkingScene scene = testing::MakeWalkingScene(kFrames);
  return scene;
}

cv::Mat Grey(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

// Features of frame t with the cue's needs and the pyramid of `previous`.
image::FrameFeatures FeaturesOf(const Cue& cue, const cv::Mat& grey, const cv::Mat& previous) {
  image::FeatureOptions options;
  options.second_order = false;
  cue.AddFeatureNeeds(&options);
  image::FrameFeatures features = image::ComputeFrameFeatures(grey, options);
  features.previous_levels =
      image::GreyPyramid(previous, options.pyramid_levels, options.pyramid_sigma);
  return features;
}
image::FrameFeatures FeaturesOf(const Cue& cue, int frame) {
  return FeaturesOf(cue, Grey(Scene().frames[frame]), Grey(Scene().frames[frame - 1]));
}

camera::ProjectedBody Project(const camera::Camera& camera, const body::BodyPose& pose) {
  return camera::ProjectBody(camera, pose.model(), body::ForwardKinematics(pose));
}
camera::ProjectedBody ProjectTruth(int frame) { return Project(Scene().camera, Scene().poses[frame]); }

body::BodyPose Moved(const body::BodyPose& pose, const Eigen::Vector3d& offset_in_world) {
  body::BodyPose out = pose;
  const auto& t = pose.model().global_translation_dofs();
  for (int k = 0; k < 3; ++k) out.mutable_values()[t[k]] += offset_in_world[k];
  return out;
}

Eigen::Vector3d CameraAxisInWorld(const camera::Camera& camera, int axis) {
  return camera.cam_from_world().linear().row(axis).transpose();
}

std::vector<double> FlowBinEdges() {
  BinOptions bins;
  bins.min_response = -255;
  bins.max_response = 255;
  bins.linear_scale = 2.0;
  bins.num_bins = 64;
  return MakeBinEdges(bins);
}

// A model of `levels` levels with the given responses per level.
std::shared_ptr<const LikelihoodModel> ModelOf(const std::vector<std::vector<float>>& on,
                                               const std::vector<std::vector<float>>& off) {
  auto model = std::make_shared<LikelihoodModel>();
  for (std::size_t l = 0; l < on.size(); ++l)
    model->histograms.push_back(LearnHistogram("flow", static_cast<double>(l), FlowBinEdges(),
                                               on[l], off[l], SmoothingOptions{}));
  return model;
}

// A model that scores nothing in particular (the same samples on and off),
// for the cue's responses before a model is learned.
std::shared_ptr<const LikelihoodModel> FlatModel(int levels) {
  const std::vector<std::vector<float>> samples(levels, std::vector<float>{-1.0f, 0.0f, 1.0f});
  return ModelOf(samples, samples);
}

void Append(const std::vector<std::vector<float>>& from, std::vector<std::vector<float>>* to) {
  to->resize(from.size());
  for (std::size_t l = 0; l < from.size(); ++l)
    (*to)[l].insert((*to)[l].end(), from[l].begin(), from[l].end());
}

// The flow statistics of the walking scene at levels 0 and 1, learned from
// the frames other than the contract frame: on = the differences with the
// true previous body, off = with the true previous body displaced sideways
// by 200 mm (the previous points then fall off the limb).
std::shared_ptr<const LikelihoodModel> LearnedModel() {
  static const std::shared_ptr<const LikelihoodModel> model = [] {
    const FlowCue sampler(FlowCueOptions{}, FlatModel(2));
    std::vector<std::vector<float>> on, off;
    for (int t = 1; t < kFrames; ++t) {
      if (t == kContractFrame) continue;
      const image::FrameFeatures features = FeaturesOf(sampler, t);
      const camera::ProjectedBody body = ProjectTruth(t);
      const camera::ProjectedBody previous = ProjectTruth(t - 1);
      Append(sampler.Responses(CueContext{Scene().camera, body, &previous, features}), &on);
      for (double sign : {-1.0, 1.0}) {
        const camera::ProjectedBody wrong = Project(
            Scene().camera,
            Moved(Scene().poses[t - 1], sign * 200.0 * CameraAxisInWorld(Scene().camera, 0)));
        Append(sampler.Responses(CueContext{Scene().camera, body, &wrong, features}), &off);
      }
    }
    return ModelOf(on, off);
  }();
  return model;
}

double MeanAbs(const std::vector<float>& v) {
  double sum = 0;
  for (float d : v) sum += std::abs(d);
  return v.empty() ? 0.0 : sum / v.size();
}

TEST(FlowCue, MeetsTheCueContract) {
  const FlowCue cue(FlowCueOptions{}, LearnedModel());
  EXPECT_EQ(cue.NumLevels(), 2);
  testing::ExpectCueContract(cue, Scene(), kContractFrame);
}

TEST(FlowCue, StatesItsFeatureNeeds) {
  const FlowCue cue(FlowCueOptions{}, LearnedModel());
  EXPECT_TRUE(cue.NeedsPreviousFrame());
  EXPECT_FALSE(cue.NeedsSecondOrder());
  image::FeatureOptions options;
  options.second_order = false;
  cue.AddFeatureNeeds(&options);
  EXPECT_EQ(options.pyramid_levels, 2);
  EXPECT_FALSE(options.second_order);
  options.pyramid_levels = 4;  // another cue's needs are kept
  cue.AddFeatureNeeds(&options);
  EXPECT_EQ(options.pyramid_levels, 4);
}

// The learned ratio prefers the true previous body: the differences with it
// are small (the texture moved with the limbs), those of a displaced one are
// not.
TEST(FlowCue, LearnedRatioRewardsSmallDifferences) {
  const FlowCue cue(FlowCueOptions{}, LearnedModel());
  for (int l = 0; l < 2; ++l) {
    const CueHistogram& h = *LearnedModel()->Find("flow", l);
    EXPECT_GT(h.LogRatio(0.0), 0.5) << "level " << l;
    EXPECT_LT(h.LogRatio(80.0), -0.5) << "level " << l;
    EXPECT_LT(h.LogRatio(-80.0), -0.5) << "level " << l;
  }
  const image::FrameFeatures features = FeaturesOf(cue, kContractFrame);
  const camera::ProjectedBody body = ProjectTruth(kContractFrame);
  const camera::ProjectedBody previous = ProjectTruth(kContractFrame - 1);
  const camera::ProjectedBody other = ProjectTruth(kContractFrame - 3);
  const double truth = cue.LogRatio(CueContext{Scene().camera, body, &previous, features});
  const double wrong = cue.LogRatio(CueContext{Scene().camera, body, &other, features});
  EXPECT_GT(truth, 0);
  EXPECT_GT(truth, wrong + 50);
}

// The header's definition point by point, with camera::IsOccluded and
// image::Sample: the same points, the same differences, in the same order.
std::vector<std::vector<float>> ReferenceResponses(const FlowCueOptions& options, int levels,
                                                   const camera::Camera& camera,
                                                   const camera::ProjectedBody& body,
                                                   const camera::ProjectedBody& previous,
                                                   const image::FrameFeatures& frame) {
  std::vector<std::vector<float>> out(levels);
  const Eigen::Vector3d center = camera.center_in_world();
  for (int p = 0; p < static_cast<int>(body.parts.size()); ++p) {
    const auto& part = body.parts[p];
    if (!part.in_front || !part.has_boundaries) continue;
    const body::TruncatedCone& cone = body.cones[p];
    const int n = std::clamp(
        static_cast<int>(
            std::lround((part.axis_end_px - part.axis_start_px).norm() / options.sample_spacing_px)),
        options.min_samples_per_axis, options.max_samples_per_axis);
    const Eigen::Vector3d u = cone.Axis();
    for (int k = 0; k < n; ++k) {
      const double s = (k + 0.5) / n;
      const Eigen::Vector3d c = cone.proximal + s * (cone.distal - cone.proximal);
      const double r = cone.RadiusAt(s * cone.Length());
      Eigen::Vector3d view = center - c;
      view = (view - view.dot(u) * u).normalized();
      const Eigen::Vector3d side = u.cross(view);
      for (int j = 0; j < options.lateral; ++j) {
        const double a = (2.0 * j + 1) / options.lateral - 1;
        const Eigen::Vector3d x = c + r * (a * side + std::sqrt(1 - a * a) * view);
        if (options.occlusion &&
            camera::IsOccluded(body, camera, p, x, options.occlusion_tolerance_mm))
          continue;
        const Eigen::Vector3d x_before =
            previous.world_from_part[p] * (body.world_from_part[p].inverse() * x);
        Eigen::Vector2d px, px_before;
        if (!camera.Project(x, &px) || !camera.Project(x_before, &px_before)) continue;
        std::vector<float> d;
        for (int l = 0; l < levels; ++l) {
          const double f = std::pow(0.5, l);
          const auto now = image::Sample(frame.levels[l], px.x() * f, px.y() * f);
          const auto before =
              image::Sample(frame.previous_levels[l], px_before.x() * f, px_before.y() * f);
          if (!now || !before) break;
          d.push_back(*now - *before);
        }
        if (static_cast<int>(d.size()) < levels) continue;
        for (int l = 0; l < levels; ++l) out[l].push_back(d[l]);
      }
    }
  }
  return out;
}

TEST(FlowCue, AgreesWithThePointByPointDefinition) {
  for (const bool occlusion : {true, false}) {
    FlowCueOptions options;
    options.occlusion = occlusion;
    options.sample_spacing_px = 3;  // many points, many near occluders
    options.lateral = 4;
    const FlowCue cue(options, LearnedModel());
    for (int t = 1; t < kFrames; ++t) {
      const image::FrameFeatures features = FeaturesOf(cue, t);
      const camera::ProjectedBody body = ProjectTruth(t);
      // Previous bodies with and without the true motion, one half outside
      // the image (points whose previous pixel is outside are left out).
      std::size_t with_true_previous = 0;
      for (const double shift_mm : {0.0, 150.0, -2500.0}) {
        const camera::ProjectedBody previous = Project(
            Scene().camera,
            Moved(Scene().poses[t - 1], shift_mm * CameraAxisInWorld(Scene().camera, 0)));
        const CueContext context{Scene().camera, body, &previous, features};
        const auto fast = cue.Responses(context);
        const auto ref = ReferenceResponses(options, 2, Scene().camera, body, previous, features);
        ASSERT_EQ(fast.size(), 2u);
        ASSERT_EQ(fast[0].size(), ref[0].size()) << "frame " << t << " shift " << shift_mm;
        ASSERT_EQ(fast[1].size(), ref[1].size());
        double max_error = 0;
        for (int l = 0; l < 2; ++l)
          for (std::size_t i = 0; i < ref[l].size(); ++i)
            max_error = std::max(max_error, double(std::abs(fast[l][i] - ref[l][i])));
        EXPECT_LT(max_error, 1e-3) << "frame " << t << " shift " << shift_mm;
        // The score: every (point, level) pair's learned log ratio.
        const CueScore score = cue.Score(context);
        EXPECT_EQ(score.num_samples, static_cast<int>(2 * ref[0].size()));
        double expected = 0;
        for (int l = 0; l < 2; ++l) {
          const RatioTable table(*LearnedModel()->Find("flow", l), options.table_step);
          for (float d : fast[l]) expected += table.At(d);
        }
        EXPECT_NEAR(score.log_ratio, expected, 1e-6 * (1 + std::abs(expected)));
        if (shift_mm == 0.0) with_true_previous = ref[0].size();
        // 2.5 m to the side the previous pixels of most points are outside.
        if (shift_mm < -1000.0) {
          EXPECT_LT(ref[0].size(), with_true_previous / 2);
        }
      }
    }
  }
}

TEST(FlowCue, PartsOfMoreThanOneOcclusionRunAgreeWithThePointByPointDefinition) {
  // 64 axial x 16 lateral points per limb: runs of 16 axial positions (256
  // points, OcclusionTest::kMaxRun), four per part.
  FlowCueOptions options;
  options.sample_spacing_px = 0.5;
  options.max_samples_per_axis = 64;
  options.lateral = 16;
  const FlowCue cue(options, LearnedModel());
  for (const int t : {3, kContractFrame}) {
    const image::FrameFeatures features = FeaturesOf(cue, t);
    const camera::ProjectedBody body = ProjectTruth(t);
    const camera::ProjectedBody previous = ProjectTruth(t - 1);
    const auto fast = cue.Responses(CueContext{Scene().camera, body, &previous, features});
    const auto ref = ReferenceResponses(options, 2, Scene().camera, body, previous, features);
    ASSERT_EQ(fast.size(), 2u);
    for (int l = 0; l < 2; ++l) {
      ASSERT_EQ(fast[l].size(), ref[l].size()) << "frame " << t << " level " << l;
      for (std::size_t i = 0; i < ref[l].size(); ++i)
        ASSERT_NEAR(fast[l][i], ref[l][i], 1e-3) << "frame " << t << " point " << i;
    }
  }
}

TEST(FlowCue, AxialPositionsInGroupsOfFourAgreeWithThePointByPointDefinition) {
  // With AVX2 the cue sets up four axial positions at a time: numbers of
  // positions that are not multiples of four (the last group partly
  // empty), odd numbers of lateral points, a camera with lens distortion
  // (its points projected one by one) and a previous body half outside.
  const camera::Camera& pinhole = Scene().camera;
  Eigen::VectorXd k(5);
  k << -0.12, 0.03, 0.001, -0.0005, 0.0;
  const camera::Camera distorted(pinhole.width(), pinhole.height(), pinhole.camera_matrix(), k,
                                 pinhole.cam_from_world());
  for (const camera::Camera* camera : {&pinhole, &distorted}) {
    for (const int positions : {1, 3, 5, 7}) {
      FlowCueOptions options;
      options.min_samples_per_axis = positions;
      options.max_samples_per_axis = positions;
      options.lateral = 2 * positions - 1;
      const FlowCue cue(options, LearnedModel());
      const int t = kContractFrame;
      const image::FrameFeatures features = FeaturesOf(cue, t);
      const camera::ProjectedBody body = Project(*camera, Scene().poses[t]);
      for (const double shift_mm : {0.0, -1200.0}) {
        const camera::ProjectedBody previous = Project(
            *camera, Moved(Scene().poses[t - 1], shift_mm * CameraAxisInWorld(*camera, 0)));
        const auto fast = cue.Responses(CueContext{*camera, body, &previous, features});
        const auto ref = ReferenceResponses(options, 2, *camera, body, previous, features);
        ASSERT_EQ(fast.size(), 2u);
        for (int l = 0; l < 2; ++l) {
          ASSERT_EQ(fast[l].size(), ref[l].size())
              << positions << " positions, distortion " << camera->has_distortion() << ", shift "
              << shift_mm << ", level " << l;
          for (std::size_t i = 0; i < ref[l].size(); ++i)
            ASSERT_NEAR(fast[l][i], ref[l][i], 1e-3) << positions << " positions, point " << i;
        }
      }
    }
  }
}

TEST(FlowCue, SamplesAGridOfAxialAndLateralPoints) {
  // Without occlusion and with the body inside the image, every part has
  // n_axial x lateral points.
  FlowCueOptions options;
  options.occlusion = false;
  const camera::ProjectedBody body = ProjectTruth(kContractFrame);
  int axial = 0;
  for (const auto& part : body.parts) {
    ASSERT_TRUE(part.in_front && part.has_boundaries);
    axial += std::clamp(static_cast<int>(std::lround((part.axis_end_px - part.axis_start_px).norm() /
                                                     options.sample_spacing_px)),
                        options.min_samples_per_axis, options.max_samples_per_axis);
  }
  for (const int lateral : {1, 3, 5}) {
    options.lateral = lateral;
    const FlowCue cue(options, LearnedModel());
    const image::FrameFeatures features = FeaturesOf(cue, kContractFrame);
    const camera::ProjectedBody previous = ProjectTruth(kContractFrame - 1);
    const CueScore score = cue.Score(CueContext{Scene().camera, body, &previous, features});
    EXPECT_EQ(score.num_samples, axial * lateral * 2) << "lateral " << lateral;
  }
}

TEST(FlowCue, CompensatesTheMotionOfTheLimbs) {
  // The texture moves with the limbs: carried to the previous pose, a point
  // sees (nearly) the same intensity at t - 1; at the same pixel (the
  // previous body = the current one: no motion compensation) it does not.
  const FlowCue cue(FlowCueOptions{}, LearnedModel());
  for (int l = 0; l < 2; ++l) {
    double with = 0, without = 0;
    for (int t = 1; t < kFrames; ++t) {
      const image::FrameFeatures features = FeaturesOf(cue, t);
      const camera::ProjectedBody body = ProjectTruth(t);
      const camera::ProjectedBody previous = ProjectTruth(t - 1);
      with += MeanAbs(cue.Responses(CueContext{Scene().camera, body, &previous, features})[l]);
      without += MeanAbs(cue.Responses(CueContext{Scene().camera, body, &body, features})[l]);
    }
    std::printf("level %d: mean |d| %.2f compensated, %.2f not\n", l, with / (kFrames - 1),
                without / (kFrames - 1));
    EXPECT_LT(with, 0.5 * without) << "level " << l;
  }
}

// A pure translation of the body by T parallel to the image plane of a
// near-orthographic camera (1 km away, so that every point of the body
// moves by fx |T| / z = 4 px within 0.003 px) over an image shifted by
// exactly 4 px: every point carried back by -T sees the very same texture,
// d = 0 but for float rounding and the 0.003 px; an x' carried the wrong way
// (+T) or not at all sees the texture 4 or 8 px away.
TEST(FlowCue, TranslationIsCompensatedExactly) {
  const body::BodyPose& pose = Scene().poses[0];
  const Eigen::Vector3d root = body::JointPositions(pose).col(0);
  constexpr double kDistance = 1e6;  // mm
  constexpr double kFocal = 1.5e5;   // px: a 1.8 m body is 270 px tall
  Eigen::Matrix3d k;
  k << kFocal, 0, 319.5, 0, kFocal, 239.5, 0, 0, 1;
  const camera::Camera camera(
      640, 480, k, Eigen::VectorXd(),
      camera::LookAt(root + Eigen::Vector3d(kDistance, 0, 0), root, Eigen::Vector3d::UnitZ()));
  constexpr int kShiftPx = 4;
  const Eigen::Vector3d translation =
      (kShiftPx * kDistance / kFocal) * CameraAxisInWorld(camera, 0);

  // A smooth random texture and the same shifted right by 4 px.
  cv::Mat noise(480, 640 + kShiftPx, CV_8UC1);
  Rng rng(3, {0});
  for (int r = 0; r < noise.rows; ++r)
    for (int c = 0; c < noise.cols; ++c)
      noise.at<uint8_t>(r, c) = static_cast<uint8_t>(std::floor(256 * rng.Uniform()));
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
  cv::Mat contrast;
  cv::normalize(noise, contrast, 0, 255, cv::NORM_MINMAX);
  const cv::Mat before = contrast(cv::Rect(kShiftPx, 0, 640, 480)).clone();
  const cv::Mat now = contrast(cv::Rect(0, 0, 640, 480)).clone();  // now(u) = before(u - 4)

  // Dense sampling (6 px along, 3 across), for many points to compare.
  FlowCueOptions dense;
  dense.sample_spacing_px = 6;
  dense.lateral = 3;
  const FlowCue cue(dense, LearnedModel());
  const image::FrameFeatures features = FeaturesOf(cue, now, before);
  const camera::ProjectedBody previous = Project(camera, pose);
  const camera::ProjectedBody body = Project(camera, Moved(pose, translation));
  ASSERT_NEAR(body.joints_px(0, 0) - previous.joints_px(0, 0), kShiftPx, 1e-2);
  const auto compensated = cue.Responses(CueContext{camera, body, &previous, features});
  const camera::ProjectedBody wrong_way = Project(camera, Moved(pose, 2 * translation));
  const auto reversed = cue.Responses(CueContext{camera, body, &wrong_way, features});
  const auto uncompensated = cue.Responses(CueContext{camera, body, &body, features});
  for (int l = 0; l < 2; ++l) {
    ASSERT_GT(compensated[l].size(), 200u);
    float max_abs = 0;
    for (float d : compensated[l]) max_abs = std::max(max_abs, std::abs(d));
    std::printf("level %d: max |d| %.4f compensated; mean |d| %.2f reversed, %.2f none\n", l,
                max_abs, MeanAbs(reversed[l]), MeanAbs(uncompensated[l]));
    EXPECT_LT(max_abs, 0.05) << "level " << l;
    EXPECT_GT(MeanAbs(reversed[l]), 2.0) << "level " << l;
    EXPECT_GT(MeanAbs(uncompensated[l]), 2.0) << "level " << l;
  }
}

TEST(FlowCue, HiddenPointsAreLeftOut) {
  // In the side view the far limbs pass behind the torso and the near leg.
  int with = 0, without = 0;
  for (int t = 1; t < kFrames; ++t) {
    FlowCueOptions options;
    const FlowCue on(options, LearnedModel());
    options.occlusion = false;
    const FlowCue off(options, LearnedModel());
    const image::FrameFeatures features = FeaturesOf(on, t);
    const camera::ProjectedBody body = ProjectTruth(t);
    const camera::ProjectedBody previous = ProjectTruth(t - 1);
    const CueContext context{Scene().camera, body, &previous, features};
    with += on.Score(context).num_samples;
    without += off.Score(context).num_samples;
  }
  EXPECT_LT(with, 0.95 * without);
  EXPECT_GT(with, 0.3 * without);
}

TEST(FlowCue, ScoresOnlyThePartsAsked) {
  const FlowCue cue(FlowCueOptions{}, LearnedModel());
  const image::FrameFeatures features = FeaturesOf(cue, kContractFrame);
  const camera::ProjectedBody body = ProjectTruth(kContractFrame);
  const camera::ProjectedBody previous = ProjectTruth(kContractFrame - 1);
  const CueScore all = cue.Score(CueContext{Scene().camera, body, &previous, features});
  CueScore sum;
  for (int p = 0; p < static_cast<int>(body.parts.size()); ++p) {
    const CueScore one =
        cue.Score(CueContext{Scene().camera, body, &previous, features, uint64_t{1} << p});
    sum.log_ratio += one.log_ratio;
    sum.num_samples += one.num_samples;
  }
  EXPECT_EQ(sum.num_samples, all.num_samples);
  EXPECT_NEAR(sum.log_ratio, all.log_ratio, 1e-9 * std::abs(all.log_ratio));
  EXPECT_EQ(cue.Score(CueContext{Scene().camera, body, &previous, features, 0}).num_samples, 0);
}

TEST(FlowCue, WithoutAPreviousFrameScoresNothing) {
  const FlowCue cue(FlowCueOptions{}, LearnedModel());
  const camera::ProjectedBody body = ProjectTruth(kContractFrame);
  const camera::ProjectedBody previous = ProjectTruth(kContractFrame - 1);
  image::FrameFeatures features = FeaturesOf(cue, kContractFrame);
  const CueScore none = cue.Score(CueContext{Scene().camera, body, nullptr, features});
  EXPECT_EQ(none.num_samples, 0);
  EXPECT_EQ(none.log_ratio, 0.0);
  EXPECT_TRUE(cue.Responses(CueContext{Scene().camera, body, nullptr, features})[0].empty());
  // One level of the previous frame where the model has two.
  features.previous_levels.resize(1);
  const CueScore short_pyramid = cue.Score(CueContext{Scene().camera, body, &previous, features});
  EXPECT_EQ(short_pyramid.num_samples, 0);
  EXPECT_EQ(short_pyramid.log_ratio, 0.0);
  features.previous_levels.clear();  // the first frame
  EXPECT_EQ(cue.Score(CueContext{Scene().camera, body, &previous, features}).num_samples, 0);
  features = FeaturesOf(cue, kContractFrame);
  features.levels.resize(1);
  EXPECT_EQ(cue.Score(CueContext{Scene().camera, body, &previous, features}).num_samples, 0);
}

TEST(FlowCue, RejectsBadOptionsAndModels) {
  const auto model = LearnedModel();
  FlowCueOptions options;
  options.sample_spacing_px = 0;
  EXPECT_THROW(FlowCue(options, model), InputError);
  options = {};
  options.min_samples_per_axis = 5;
  options.max_samples_per_axis = 4;
  EXPECT_THROW(FlowCue(options, model), InputError);
  options = {};
  options.max_samples_per_axis = 65;
  EXPECT_THROW(FlowCue(options, model), InputError);
  options = {};
  options.min_samples_per_axis = 0;
  EXPECT_THROW(FlowCue(options, model), InputError);
  options = {};
  options.lateral = 0;
  EXPECT_THROW(FlowCue(options, model), InputError);
  options.lateral = 17;
  EXPECT_THROW(FlowCue(options, model), InputError);
  options = {};
  options.occlusion_tolerance_mm = -1;
  EXPECT_THROW(FlowCue(options, model), InputError);
  options = {};
  options.table_step = 0;
  EXPECT_THROW(FlowCue(options, model), InputError);
  options.table_step = 1e-4;  // 5e6 entries over [-255, 255]
  EXPECT_THROW(FlowCue(options, model), InputError);

  EXPECT_STREQ(testing::ErrorOf([] { FlowCue(FlowCueOptions{}, nullptr); }).what(),
               "flow cue: needs a learned likelihood model (--likelihood-model)");
  auto edge_only = std::make_shared<LikelihoodModel>(*model);
  for (CueHistogram& h : edge_only->histograms) h.cue = "edge";
  EXPECT_STREQ(testing::ErrorOf([&] { FlowCue(FlowCueOptions{}, edge_only); }).what(),
               "flow cue: the likelihood model has no flow histograms");
  for (const std::vector<double>& scales :
       std::vector<std::vector<double>>{{1.0}, {0.0, 2.0}, {0.0, 0.5}, {0.0, 1.0, 3.0}}) {
    auto gap = std::make_shared<LikelihoodModel>();
    for (double s : scales) {
      CueHistogram h = model->histograms.front();
      h.scale = s;
      gap->histograms.push_back(h);
    }
    EXPECT_THROW(FlowCue(FlowCueOptions{}, gap), InputError) << "scales " << scales.size();
  }
  auto three = std::make_shared<LikelihoodModel>(*model);
  three->histograms.push_back(model->histograms.front());
  three->histograms.back().scale = 2.0;
  EXPECT_EQ(FlowCue(FlowCueOptions{}, three).NumLevels(), 3);
}

TEST(FlowCue, TheLikelihoodFactoryBuildsItWithAModel) {
  LikelihoodOptions options;
  options.cues = {{"flow", 1.0}};
  EXPECT_STREQ(testing::ErrorOf([&] { Likelihood{options}; }).what(),
               "cue 'flow' needs a learned likelihood model (--likelihood-model; only the edge "
               "cue has a placeholder)");
  options.model = LearnedModel();
  const Likelihood likelihood(options);
  EXPECT_EQ(likelihood.CueNames(), std::vector<std::string>{"flow"});
  EXPECT_TRUE(likelihood.NeedsPreviousFrame());
  options.flow.lateral = 0;
  EXPECT_THROW(Likelihood{options}, InputError);
  options.cues = {{"edge", 1.0}};
  options.model = nullptr;  // the placeholder edge model (this model has no edge histograms)
  EXPECT_FALSE(Likelihood(options).NeedsPreviousFrame());  // the flow options are not checked
}

}  // namespace
}  // namespace conetrack::likelihood
