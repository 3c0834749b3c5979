#include "conetrack/likelihood/likelihood.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "testing/testing.h"
#include "testing/walking_scene.h"

namespace conetrack::likelihood {
namespace {

TEST(Likelihood, IsTheWeightedSumOfItsCues) {
  const testing::WalkingScene scene = testing::MakeWalkingScene(2);
  cv::Mat grey;
  cv::cvtColor(scene.frames[1], grey, cv::COLOR_BGR2GRAY);
  image::FeatureOptions feature_options;
  feature_options.second_order = false;
  const image::FrameFeatures features = image::ComputeFrameFeatures(grey, feature_options);
  const camera::ProjectedBody body =
      camera::ProjectBody(scene.camera, *scene.model, body::ForwardKinematics(scene.poses[1]));
  const CueContext context{scene.camera, body, nullptr, features};

  LikelihoodOptions options;
  const double edge = EdgeCue(options.edge).LogRatio(context);
  options.cues = {{"edge", 0.25}};
  const Likelihood weighted(options);
  EXPECT_NEAR(weighted.LogLikelihood(context), 0.25 * edge, 1e-9 * std::abs(edge));
  EXPECT_EQ(weighted.CueNames(), std::vector<std::string>{"edge"});
  EXPECT_FALSE(weighted.NeedsSecondOrder());

  options.cues.clear();
  const Likelihood none(options);
  EXPECT_EQ(none.num_cues(), 0);
  EXPECT_EQ(none.LogLikelihood(context), 0.0);
  EXPECT_EQ(none.Evaluate(context).num_samples, 0);
}

TEST(Likelihood, RejectsUnknownRepeatedAndBadlyWeightedCues) {
  LikelihoodOptions options;
  options.cues = {{"colour", 1.0}};
  EXPECT_STREQ(testing::ErrorOf([&] { Likelihood{options}; }).what(),
               "unknown cue 'colour' (known: edge, ridge, flow)");
  for (const char* learned_only : {"ridge", "flow"}) {
    options.cues = {{learned_only, 1.0}};
    EXPECT_NE(std::string(testing::ErrorOf([&] { Likelihood{options}; }).what())
                  .find("needs a learned likelihood model"),
              std::string::npos)
        << learned_only;
  }
  // A model without the cue's histograms.
  options.model = std::make_shared<LikelihoodModel>();
  options.cues = {{"ridge", 1.0}};
  EXPECT_THROW(Likelihood{options}, InputError);
  options.model = nullptr;
  options.cues = {{"edge", 1.0}, {"edge", 2.0}};
  EXPECT_THROW(Likelihood{options}, InputError);
  options.cues = {{"edge", -1.0}};
  EXPECT_THROW(Likelihood{options}, InputError);
  options.cues = {{"edge", std::nan("")}};
  EXPECT_THROW(Likelihood{options}, InputError);
}

}  // namespace
}  // namespace conetrack::likelihood
