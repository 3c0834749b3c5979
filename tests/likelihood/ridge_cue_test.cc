#include "conetrack/likelihood/ridge_cue.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/random.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "testing/cue_contract.h"
#include "testing/walking_scene.h"

namespace conetrack::likelihood {
namespace {

constexpr int kFrames = 12;
constexpr int kContractFrame = 5;
const std::vector<double> kScales = {2, 4, 8};

const testing::WalkingScene& Scene() {
  static const testing::WalkingScene scene = testing::MakeWalkingScene(kFrames);
  return scene;
}

image::FrameFeatures FeaturesOf(const cv::Mat& bgr, cv::Rect roi = cv::Rect()) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  image::FeatureOptions options;
  options.second_order = false;
  options.ridge_sigmas = kScales;
  options.roi = roi;
  return image::ComputeFrameFeatures(grey, options);
}

const image::FrameFeatures& Features(int frame) {
  static const std::vector<image::FrameFeatures> features = [] {
    std::vector<image::FrameFeatures> out;
    for (int i = 0; i < kFrames; ++i) out.push_back(FeaturesOf(Scene().frames[i]));
    return out;
  }();
  return features.at(frame);
}

camera::ProjectedBody ProjectPose(const body::BodyPose& pose) {
  return camera::ProjectBody(Scene().camera, *Scene().model, body::ForwardKinematics(pose));
}

body::BodyPose Moved(const body::BodyPose& pose, const Eigen::Vector3d& offset_in_world) {
  body::BodyPose out = pose;
  const auto& t = pose.model().global_translation_dofs();
  for (int k = 0; k < 3; ++k) out.mutable_values()[t[k]] += offset_in_world[k];
  return out;
}

std::vector<double> Edges() {
  BinOptions bins;
  bins.min_response = -150;
  bins.max_response = 150;
  bins.linear_scale = 2;
  bins.num_bins = 64;
  return MakeBinEdges(bins);
}

// A model of "ridge" histograms at `scales` with any ratios: Responses do
// not depend on them.
std::shared_ptr<const LikelihoodModel> BootstrapModel(const std::vector<double>& scales = kScales) {
  auto model = std::make_shared<LikelihoodModel>();
  for (double s : scales)
    model->histograms.push_back(LearnHistogram("ridge", s, Edges(), {1.0f}, {-1.0f}, {}));
  return model;
}

// `features` restricted to its ridge scale `index`.
image::FrameFeatures OneRidgeScale(const image::FrameFeatures& features, int index) {
  image::FrameFeatures out = features;  // the mats are shared, not copied
  out.ridge_sigmas = {features.ridge_sigmas[index]};
  out.hessians = {features.hessians[index]};
  return out;
}

// The model learned from the scene, on every frame but the contract's: on =
// the responses at the axis points of the true poses, off = at those of the
// true poses displaced by 150-300 mm across the view. Every limb of this
// scene is 15 px wide or more, so the cue would read scale 8 only; each
// scale is therefore learned from every axis point read at that scale, by a
// cue whose model has that scale alone.
std::shared_ptr<const LikelihoodModel> LearnedModel() {
  static const std::shared_ptr<const LikelihoodModel> learned = [] {
    const Eigen::Matrix3d cam_from_world = Scene().camera.cam_from_world().linear();
    auto model = std::make_shared<LikelihoodModel>();
    SmoothingOptions smoothing;
    smoothing.kernel_bins = 1.5;
    for (std::size_t s = 0; s < kScales.size(); ++s) {
      const RidgeCue bootstrap(RidgeCueOptions{}, BootstrapModel({kScales[s]}));
      std::vector<float> on, off;
      auto append = [](std::vector<float>* to, const std::vector<std::vector<float>>& r) {
        to->insert(to->end(), r.at(0).begin(), r.at(0).end());
      };
      for (int frame = 0; frame < kFrames; ++frame) {
        if (frame == kContractFrame) continue;
        const image::FrameFeatures features = OneRidgeScale(Features(frame), static_cast<int>(s));
        const body::BodyPose& truth = Scene().poses[frame];
        const camera::ProjectedBody body = ProjectPose(truth);
        append(&on, bootstrap.Responses(CueContext{Scene().camera, body, nullptr, features}));
        for (int j = 0; j < 6; ++j) {
          Rng rng(31, {static_cast<uint64_t>(frame), static_cast<uint64_t>(j)});
          const double angle = 2 * std::numbers::pi * rng.Uniform();
          const double distance = rng.Uniform(150, 300);
          const Eigen::Vector3d offset =
              distance * (std::cos(angle) * cam_from_world.row(0).transpose() +
                          std::sin(angle) * cam_from_world.row(1).transpose());
          const camera::ProjectedBody moved = ProjectPose(Moved(truth, offset));
          append(&off, bootstrap.Responses(CueContext{Scene().camera, moved, nullptr, features}));
        }
      }
      model->histograms.push_back(LearnHistogram("ridge", kScales[s], Edges(), on, off, smoothing));
    }
    return std::shared_ptr<const LikelihoodModel>(std::move(model));
  }();
  return learned;
}

TEST(RidgeCue, AddsItsScalesToTheFeatureNeeds) {
  const RidgeCue cue(RidgeCueOptions{}, BootstrapModel());
  EXPECT_EQ(cue.Name(), "ridge");
  EXPECT_EQ(cue.Scales(), kScales);
  image::FeatureOptions options;
  cue.AddFeatureNeeds(&options);
  EXPECT_EQ(options.ridge_sigmas, kScales);
  EXPECT_EQ(options.sigmas, image::FeatureOptions{}.sigmas);
}

// The cue contract is run with the shipped model, learned from LSPET
// (tests/likelihood/shipped_model_test.cc, RidgeMeetsTheCueContract). This
// file's scene-learned model, whose scales are all learned from every axis
// point (the torso's flat centre included), is too crude for it over the
// real background: a body 60 mm lower scores slightly higher, since shifting
// a vertical limb along its own axis changes its ridge response little.

// The learned ratios at the scale the cue reads in this scene (8: every limb
// is 15 px wide or more) prefer ridges: a strong bright or dark bar at the
// limb's scale (f_r >> 0) is evidence of a limb, a flat neighbourhood (f_r ~
// 0) or one stronger along than across (f_r << 0) against. (At scales 2 and
// 4 the axes of these wide limbs are flat, and the background's texture
// responds more: there the ratio falls with f_r.)
TEST(RidgeCue, LearnedModelRewardsStrongRidgesAtTheMatchedScale) {
  const LikelihoodModel& model = *LearnedModel();
  for (double s : kScales) {
    const CueHistogram& h = *model.Find("ridge", s);
    EXPECT_GT(h.count_on.sum(), 1000) << "scale " << s;
    EXPECT_GT(h.count_off.sum(), 5 * h.count_on.sum()) << "scale " << s;
  }
  const CueHistogram& h = *model.Find("ridge", 8);
  EXPECT_GT(h.LogRatio(20), 0.3);
  EXPECT_GT(h.LogRatio(20), h.LogRatio(0) + 1);
  EXPECT_LT(h.LogRatio(0), 0);
  EXPECT_LT(h.LogRatio(-20), 0);
}

// A model whose log ratio is a smooth, different function at each scale, on
// fine bins, so that the histogram's bin lookup and the cue's interpolated
// table agree to a small bound per point, and a point read at the wrong scale
// changes the score.
constexpr double kFineMax = 50, kFineBinWidth = 0.01, kFineStep = 0.002;
double SmoothRatio(int scale_index, double f) { return (scale_index + 1) * std::tanh(f / 20); }
constexpr double kSmoothRatioMaxSlope = 3.0 / 20;

std::shared_ptr<const LikelihoodModel> SmoothModel() {
  auto model = std::make_shared<LikelihoodModel>();
  const int bins = static_cast<int>(std::lround(2 * kFineMax / kFineBinWidth));
  for (std::size_t s = 0; s < kScales.size(); ++s) {
    CueHistogram h;
    h.cue = "ridge";
    h.scale = kScales[s];
    for (int i = 0; i <= bins; ++i) h.bin_edges.push_back(-kFineMax + i * kFineBinWidth);
    h.count_on = h.count_off = h.p_off = Eigen::VectorXd::Ones(bins);
    h.log_ratio.resize(bins);
    for (int i = 0; i < bins; ++i)
      h.log_ratio[i] = SmoothRatio(static_cast<int>(s), -kFineMax + (i + 0.5) * kFineBinWidth);
    h.p_on = h.log_ratio.array().exp();
    model->histograms.push_back(std::move(h));
  }
  return model;
}

// The header's definition point by point, independently: camera::IsOccluded,
// image::Sample of the split hessians, image::RidgeResponse, the matched
// scale by logarithms, CueHistogram::LogRatio.
struct Reference {
  double log_ratio = 0;
  int num_points = 0;
  std::vector<std::vector<float>> responses;
};

int NearestInLog(const std::vector<double>& sigmas, double width) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(sigmas.size()); ++i)
    if (std::abs(std::log(sigmas[i]) - std::log(width / 2)) <
        std::abs(std::log(sigmas[best]) - std::log(width / 2)))
      best = i;
  return best;
}

Reference ReferenceScore(const RidgeCueOptions& options, const LikelihoodModel& model,
                         const camera::Camera& camera, const camera::ProjectedBody& body,
                         const image::FrameFeatures& frame, uint64_t parts = ~uint64_t{0}) {
  Reference ref;
  ref.responses.resize(frame.ridge_sigmas.size());
  std::vector<std::vector<cv::Mat>> channels(frame.hessians.size());
  for (std::size_t s = 0; s < frame.hessians.size(); ++s) cv::split(frame.hessians[s], channels[s]);
  for (int p = 0; p < static_cast<int>(body.parts.size()); ++p) {
    const auto& part = body.parts[p];
    if (!part.in_front || !part.has_boundaries || !((parts >> p) & 1)) continue;
    const Eigen::Vector2d axis = part.axis_end_px - part.axis_start_px;
    const int n = std::clamp(static_cast<int>(std::lround(axis.norm() / options.sample_spacing_px)),
                             options.min_samples_per_axis, options.max_samples_per_axis);
    const double theta = std::atan2(axis.y(), axis.x());
    const Eigen::Vector2d normal(std::sin(theta), -std::cos(theta));
    const auto& b0 = part.boundaries[0];
    const auto& b1 = part.boundaries[1];
    for (int k = 0; k < n; ++k) {
      const double f = (k + 0.5) / n;
      const Eigen::Vector3d x =
          body.cones[p].proximal + f * (body.cones[p].distal - body.cones[p].proximal);
      if (options.occlusion &&
          camera::IsOccluded(body, camera, p, x, options.occlusion_tolerance_mm))
        continue;
      const Eigen::Vector2d px = camera.ProjectFromCam(camera.cam_from_world() * x);
      const Eigen::Vector2d q0 = b0.start_px + f * (b0.end_px - b0.start_px);
      const Eigen::Vector2d q1 = b1.start_px + f * (b1.end_px - b1.start_px);
      const int s = NearestInLog(frame.ridge_sigmas, std::abs(normal.dot(q0 - q1)));
      double response = 0;
      const double u = px.x() - frame.roi.x, v = px.y() - frame.roi.y;
      if (const auto fxx = image::Sample(channels[s][0], u, v)) {
        response = image::RidgeResponse(*fxx, *image::Sample(channels[s][1], u, v),
                                        *image::Sample(channels[s][2], u, v), theta);
      }
      ++ref.num_points;
      ref.responses[s].push_back(static_cast<float>(response));
      ref.log_ratio += model.Find("ridge", frame.ridge_sigmas[s])->LogRatio(response);
    }
  }
  return ref;
}

TEST(RidgeCue, AgreesWithThePointByPointDefinition) {
  const std::shared_ptr<const LikelihoodModel> model = SmoothModel();
  int total_points = 0;
  for (const bool occlusion : {true, false}) {
    RidgeCueOptions options;
    options.occlusion = occlusion;
    options.sample_spacing_px = 2;  // many points, many near occluders
    options.table_step = kFineStep;
    const RidgeCue cue(options, model);
    for (int frame = 0; frame < kFrames; ++frame) {
      SCOPED_TRACE("frame " + std::to_string(frame) + (occlusion ? " with" : " without") +
                   " occlusion");
      const camera::ProjectedBody body = ProjectPose(Scene().poses[frame]);
      const CueContext context{Scene().camera, body, nullptr, Features((frame + 3) % kFrames)};
      const CueScore fast = cue.Score(context);
      const Reference ref = ReferenceScore(options, *model, Scene().camera, body, context.frame);
      EXPECT_EQ(fast.num_samples, ref.num_points);
      // Per point: the bin's value against the table's interpolation, both
      // within slope * (half a bin + half a table step + a step) of the
      // ratio at the response.
      const double per_point = kSmoothRatioMaxSlope * (kFineBinWidth / 2 + 1.5 * kFineStep);
      EXPECT_NEAR(fast.log_ratio, ref.log_ratio, ref.num_points * per_point + 1e-3);
      const std::vector<std::vector<float>> responses = cue.Responses(context);
      ASSERT_EQ(responses.size(), kScales.size());
      for (std::size_t s = 0; s < kScales.size(); ++s) {
        ASSERT_EQ(responses[s].size(), ref.responses[s].size()) << "scale " << kScales[s];
        for (std::size_t i = 0; i < responses[s].size(); ++i)
          EXPECT_NEAR(responses[s][i], ref.responses[s][i],
                      1e-3 * (1 + std::abs(ref.responses[s][i])))
              << "scale " << kScales[s] << " point " << i;
      }
      total_points += ref.num_points;
    }
  }
  EXPECT_GT(total_points, 1000);
}

TEST(RidgeCue, PointsOutsideTheFeaturesScoreAZeroResponse) {
  const std::shared_ptr<const LikelihoodModel> model = SmoothModel();
  RidgeCueOptions options;
  options.occlusion = false;
  const RidgeCue cue(options, model);
  const camera::ProjectedBody body = ProjectPose(Scene().poses[2]);
  // Features of a small region far from the body: every point is outside.
  const image::FrameFeatures corner = FeaturesOf(Scene().frames[2], cv::Rect(0, 0, 20, 20));
  const CueContext context{Scene().camera, body, nullptr, corner};
  const CueScore score = cue.Score(context);
  const std::vector<std::vector<float>> responses = cue.Responses(context);
  int points = 0;
  double expected = 0;
  for (std::size_t s = 0; s < responses.size(); ++s) {
    for (float r : responses[s]) EXPECT_EQ(r, 0.0f);
    points += static_cast<int>(responses[s].size());
    expected += static_cast<double>(responses[s].size()) * SmoothRatio(static_cast<int>(s), 0.0);
  }
  EXPECT_GT(points, 20);
  EXPECT_EQ(score.num_samples, points);
  EXPECT_NEAR(score.log_ratio, expected, 1e-4);
}

// The far (left) arm of a body seen from its right side is behind the torso.
TEST(RidgeCue, HiddenPartGetsFewerSamplesWithOcclusion) {
  const auto& scene = Scene();
  const body::BodyModel& model = *scene.model;
  body::BodyPose pose = scene.poses[0];
  for (const char* dof : {"left_shoulder_flexion", "left_shoulder_abduction", "left_shoulder_twist",
                          "left_elbow", "right_shoulder_flexion", "right_shoulder_abduction",
                          "right_shoulder_twist", "right_elbow"})
    pose.Set(dof, 0.0);
  // Turn the body about the vertical until the camera looks at its right
  // side: the body's +x (its right, body model YAML) points at the camera.
  const Eigen::Vector3d to_camera =
      scene.camera.center_in_world() - body::JointPositions(pose).col(0);
  const Eigen::Matrix3d world_from_root = pose.GlobalRotation();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d want = (to_camera - to_camera.dot(up) * up).normalized();  // body +x
  const Eigen::Vector3d have = world_from_root.col(0);
  const double yaw = std::atan2(have.cross(want).dot(up), have.dot(want));
  pose.SetGlobalRotation(Eigen::AngleAxisd(yaw, up).toRotationMatrix() * world_from_root);
  const camera::ProjectedBody body = ProjectPose(pose);
  const uint64_t left_arm = (uint64_t{1} << model.RequirePart("left_upper_arm")) |
                            (uint64_t{1} << model.RequirePart("left_forearm"));
  const uint64_t right_arm = (uint64_t{1} << model.RequirePart("right_upper_arm")) |
                             (uint64_t{1} << model.RequirePart("right_forearm"));
  const std::shared_ptr<const LikelihoodModel> learned = BootstrapModel();
  RidgeCueOptions options;
  const RidgeCue with(options, learned);
  options.occlusion = false;
  const RidgeCue without(options, learned);
  auto samples = [&](const RidgeCue& cue, uint64_t parts) {
    return cue.Score(CueContext{scene.camera, body, nullptr, Features(0), parts}).num_samples;
  };
  EXPECT_GT(samples(without, left_arm), 4);
  EXPECT_LT(samples(with, left_arm), 0.5 * samples(without, left_arm));
  // The near arm is in plain view.
  EXPECT_GT(samples(without, right_arm), 4);
  EXPECT_EQ(samples(with, right_arm), samples(without, right_arm));
}

// The mean image width (px) of part p's boundary chords along its axis normal.
double MeanWidth(const camera::ProjectedCone& part) {
  const Eigen::Vector2d axis = (part.axis_end_px - part.axis_start_px).normalized();
  const Eigen::Vector2d normal(axis.y(), -axis.x());
  const auto& b0 = part.boundaries[0];
  const auto& b1 = part.boundaries[1];
  return std::abs(normal.dot(0.5 * (b0.start_px + b0.end_px) - 0.5 * (b1.start_px + b1.end_px)));
}

TEST(RidgeCue, PointsAreReadAtTheScaleMatchedToTheLimbWidth) {
  const auto& scene = Scene();
  const int thigh = scene.model->RequirePart("right_thigh");
  const body::BodyPose& truth = scene.poses[4];
  const camera::ProjectedBody at_truth = ProjectPose(truth);
  const double width = MeanWidth(at_truth.parts[thigh]);
  const Eigen::Vector3d centre =
      0.5 * (at_truth.cones[thigh].proximal + at_truth.cones[thigh].distal);
  const Eigen::Vector3d eye = scene.camera.center_in_world();
  RidgeCueOptions options;
  options.occlusion = false;
  const RidgeCue cue(options, BootstrapModel());
  // Widths 16, 8 and 4 px: scales 8, 4 and 2 (the switch points are
  // 2 sqrt(2 * 4) = 5.7 and 2 sqrt(4 * 8) = 11.3 px).
  for (const auto& [target, scale] : {std::pair{16.0, 2}, {8.0, 1}, {4.0, 0}}) {
    SCOPED_TRACE("width " + std::to_string(target));
    // Width ~ 1 / depth: move the body along the line of sight.
    const Eigen::Vector3d offset = (centre - eye) * (width / target - 1);
    const camera::ProjectedBody body = ProjectPose(Moved(truth, offset));
    ASSERT_TRUE(body.parts[thigh].in_front && body.parts[thigh].has_boundaries);
    EXPECT_NEAR(MeanWidth(body.parts[thigh]), target, 0.15 * target);
    const std::vector<std::vector<float>> r =
        cue.Responses(CueContext{scene.camera, body, nullptr, Features(4), uint64_t{1} << thigh});
    ASSERT_EQ(r.size(), 3u);
    for (int s = 0; s < 3; ++s) {
      if (s == scale) {
        EXPECT_GE(r[s].size(), 2u);
      } else {
        EXPECT_TRUE(r[s].empty()) << "scale " << kScales[s] << " has " << r[s].size();
      }
    }
  }
}

TEST(RidgeCue, RejectsBadOptionsAndModels) {
  const std::shared_ptr<const LikelihoodModel> model = BootstrapModel();
  EXPECT_NO_THROW(RidgeCue(RidgeCueOptions{}, model));
  auto bad = [&](auto edit) {
    RidgeCueOptions options;
    edit(options);
    EXPECT_THROW(RidgeCue(options, model), InputError);
    EXPECT_THROW(options.Check(), InputError);
  };
  bad([](auto& o) { o.sample_spacing_px = 0; });
  bad([](auto& o) { o.sample_spacing_px = std::nan(""); });
  bad([](auto& o) { o.min_samples_per_axis = 0; });
  bad([](auto& o) { o.min_samples_per_axis = 5, o.max_samples_per_axis = 4; });
  bad([](auto& o) { o.max_samples_per_axis = 257; });
  bad([](auto& o) { o.occlusion_tolerance_mm = -1; });
  bad([](auto& o) { o.table_step = 0; });
  EXPECT_THROW(RidgeCue(RidgeCueOptions{}, nullptr), InputError);
  // A table step too fine for the histograms' range.
  RidgeCueOptions fine;
  fine.table_step = 1e-4;
  EXPECT_THROW(RidgeCue(fine, model), InputError);
  // A model with edge histograms only.
  auto edges_only = std::make_shared<LikelihoodModel>();
  BinOptions bins;
  edges_only->histograms.push_back(
      LearnHistogram("edge", 2.0, MakeBinEdges(bins), {5.0f}, {1.0f}, {}));
  EXPECT_THROW(RidgeCue(RidgeCueOptions{}, edges_only), InputError);
  EXPECT_THROW(RidgeCue(RidgeCueOptions{}, std::make_shared<LikelihoodModel>()), InputError);
}

TEST(RidgeCue, FeaturesWithoutTheModelsScalesAreAnInternalError) {
  const RidgeCue cue(RidgeCueOptions{}, BootstrapModel());
  const camera::ProjectedBody body = ProjectPose(Scene().poses[1]);
  cv::Mat grey;
  cv::cvtColor(Scene().frames[1], grey, cv::COLOR_BGR2GRAY);
  image::FeatureOptions options;
  const image::FrameFeatures none = image::ComputeFrameFeatures(grey, options);
  EXPECT_THROW(cue.Score(CueContext{Scene().camera, body, nullptr, none}), InternalError);
  options.ridge_sigmas = {2, 4, 7};
  const image::FrameFeatures other = image::ComputeFrameFeatures(grey, options);
  EXPECT_THROW(cue.Score(CueContext{Scene().camera, body, nullptr, other}), InternalError);
}

}  // namespace
}  // namespace conetrack::likelihood
