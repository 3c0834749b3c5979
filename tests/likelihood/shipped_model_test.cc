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
