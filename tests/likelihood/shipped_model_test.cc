// The shipped learned model, models/likelihood/default.h5 (its recipe:
// models/likelihood/recipe.sh): what it holds, and each of its cues meets
// the cue contract on the synthetic walk, which it was not trained on (a
// separate binary: only tests may use io).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "conetrack/io/likelihood_model_io.h"
#include "conetrack/likelihood/edge_cue.h"
#include "conetrack/likelihood/flow_cue.h"
#include "conetrack/likelihood/ridge_cue.h"
#include "conetrack/likelihood/likelihood.h"
#include "conetrack/body/kinematics.h"
#include <opencv2/imgproc.hpp>
#include "testing/cue_contract.h"
#include "testing/testing.h"
#include "testing/walking_scene.h"

namespace conetrack::likelihood {
namespace {

std::shared_ptr<const LikelihoodModel> Shipped() {
  static const auto model = std::make_shared<const LikelihoodModel>(io::ReadLikelihoodModel(
      conetrack::testing::SourceDir() / "models" / "likelihood" / "default.h5"));
  return model;
}

const testing::WalkingScene& Scene() {
  static const testing::WalkingScene scene = testing::MakeWalkingScene(8);
  return scene;
}

TEST(ShippedLikelihoodModel, HoldsEveryCueAtItsScalesTrainedOnTheFirst2500Images) {
  const LikelihoodModel& model = *Shipped();
  EXPECT_EQ(model.Scales("edge"), (std::vector<double>{1, 2, 4}));
  EXPECT_EQ(model.Scales("ridge"), (std::vector<double>{2, 4, 8}));
  EXPECT_EQ(model.Scales("flow"), (std::vector<double>{0, 1}));
  for (const CueHistogram& h : model.histograms) {
    h.CheckConsistent();
    EXPECT_GT(h.count_on.sum(), 10000) << h.cue << " " << h.scale;
    EXPECT_GT(h.count_off.sum(), 10000) << h.cue << " " << h.scale;
  }
  // The last 500 shared images stay out of training (evaluate-likelihood
  // uses them).
  const nlohmann::json manifest = nlohmann::json::parse(model.manifest_json);
  EXPECT_EQ(manifest["image_range"]["first"], 1);
  EXPECT_EQ(manifest["image_range"]["last"], 2500);
  // Strong edges are evidence of a limb, weak ones against (Sidenbladh &
  // Black 2003, Fig. 5).
  for (double sigma : {1.0, 2.0, 4.0}) {
    const CueHistogram& edge = *model.Find("edge", sigma);
    EXPECT_LT(edge.InterpolatedLogRatio(0.5), -0.5) << sigma;
    EXPECT_GT(edge.InterpolatedLogRatio(40), 1.0) << sigma;
  }
  // A large motion-compensated difference is evidence against.
  EXPECT_LT(model.Find("flow", 0)->InterpolatedLogRatio(100), -1.0);
  EXPECT_GT(model.Find("flow", 0)->InterpolatedLogRatio(2), 0.0);
}

TEST(ShippedLikelihoodModel, LearnedEdgeMeetsTheCueContract) {
  testing::ExpectCueContract(EdgeCue(EdgeCueOptions{}, Shipped()), Scene(), 5);
}

TEST(ShippedLikelihoodModel, RidgeMeetsTheCueContract) {
  testing::ExpectCueContract(RidgeCue(RidgeCueOptions{}, Shipped()), Scene(), 5);
}

TEST(ShippedLikelihoodModel, FlowMeetsTheCueContract) {
  testing::ExpectCueContract(FlowCue(FlowCueOptions{}, Shipped()), Scene(), 5);
}

}  // namespace
}  // namespace conetrack::likelihood

namespace conetrack::likelihood {
namespace {

// The context of frame `f` of the walk with the previous frame's body.
struct FrameContext {
  image::FrameFeatures features;
  camera::ProjectedBody body, previous;
};

FrameContext ContextAt(const Likelihood& likelihood, int f, const body::BodyPose& pose) {
  const testing::WalkingScene& scene = Scene();
  image::FeatureOptions options;
  options.second_order = false;
  likelihood.AddFeatureNeeds(&options);
  cv::Mat grey, previous_grey;
  cv::cvtColor(scene.frames[f], grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(scene.frames[f - 1], previous_grey, cv::COLOR_BGR2GRAY);
  FrameContext c;
  c.features = image::ComputeFrameFeatures(grey, options);
  c.features.previous_levels =
      image::GreyPyramid(previous_grey, options.pyramid_levels, options.pyramid_sigma);
  c.body = camera::ProjectBody(scene.camera, *scene.model, body::ForwardKinematics(pose));
  c.previous = camera::ProjectBody(scene.camera, *scene.model,
                                   body::ForwardKinematics(scene.poses[f - 1]));
  return c;
}

Likelihood LearnedEdgeRidgeFlow() {
  LikelihoodOptions options;
  options.cues = {{"edge", 1.0}, {"ridge", 0.5}, {"flow", 0.25}};
  options.model = Shipped();
  return Likelihood(options);
}

// The part scores are Evaluate's terms: they add up to it, for all the
// parts and for a subset, and a part moved off the person loses its score
// while the others keep theirs.
TEST(PartScores, AddUpToTheLikelihoodAndFollowEachPart) {
  const Likelihood likelihood = LearnedEdgeRidgeFlow();
  const testing::WalkingScene& scene = Scene();
  const FrameContext c = ContextAt(likelihood, 4, scene.poses[4]);
  for (const uint64_t parts : {~uint64_t{0}, uint64_t{0b1011000}}) {
    CueContext context{scene.camera, c.body, &c.previous, c.features};
    context.parts = parts;
    const CueScore total = likelihood.Evaluate(context);
    const std::vector<CueScore> per_part = likelihood.PartScores(context);
    ASSERT_EQ(per_part.size(), c.body.parts.size());
    double sum = 0;
    int samples = 0;
    for (std::size_t p = 0; p < per_part.size(); ++p) {
      if (!((parts >> p) & 1)) {
        EXPECT_EQ(per_part[p].num_samples, 0) << p;
        continue;
      }
      EXPECT_GT(per_part[p].num_samples, 0) << p;
      sum += per_part[p].log_ratio;
      samples += per_part[p].num_samples;
    }
    EXPECT_EQ(samples, total.num_samples);
    EXPECT_NEAR(sum, total.log_ratio, 1e-9 * std::abs(total.log_ratio) + 1e-9);
  }
  // The right arm swung 90 degrees out: its parts score worse, the legs the same.
  body::BodyPose moved = scene.poses[4];
  const int shoulder = scene.model->RequireDof("right_shoulder_abduction");
  moved.mutable_values()[shoulder] += 1.57;
  const FrameContext m = ContextAt(likelihood, 4, moved);
  const std::vector<CueScore> before =
      likelihood.PartScores({scene.camera, c.body, &c.previous, c.features});
  const std::vector<CueScore> after =
      likelihood.PartScores({scene.camera, m.body, &m.previous, m.features});
  const int upper_arm = scene.model->RequirePart("right_upper_arm");
  const int forearm = scene.model->RequirePart("right_forearm");
  EXPECT_LT(after[upper_arm].log_ratio + after[forearm].log_ratio,
            before[upper_arm].log_ratio + before[forearm].log_ratio - 5.0);
  const int thigh = scene.model->RequirePart("left_thigh");
  EXPECT_EQ(after[thigh].num_samples, before[thigh].num_samples);
  EXPECT_NEAR(after[thigh].log_ratio, before[thigh].log_ratio, 1e-9 + 1e-3 * std::abs(before[thigh].log_ratio));
}

}  // namespace
}  // namespace conetrack::likelihood
