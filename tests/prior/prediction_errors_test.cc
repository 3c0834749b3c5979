#include "conetrack/prior/prediction_errors.h"

#include <gtest/gtest.h>

#include "conetrack/core/error.h"
#include "conetrack/prior/constant_velocity.h"
#include "testing/body_fixtures.h"

namespace conetrack::prior {
namespace {

ConstantVelocityOptions Noiseless() {
  ConstantVelocityOptions o;
  for (GroupSigmas* s : {&o.global_translation, &o.global_rotation, &o.neck, &o.right_arm,
                         &o.left_arm, &o.right_leg, &o.left_leg, &o.other})
    *s = GroupSigmas{0.0, 0.0};
  return o;
}

// `frames` poses moving `step_mm` along +x per frame.
MotionTrial Glide(const std::shared_ptr<const body::BodyModel>& model, int frames,
                  double step_mm) {
  MotionTrial trial{"glide", "walking", 30.0, {}};
  for (int f = 0; f < frames; ++f) {
    body::BodyPose pose(model);
    pose.Set("global_tx", step_mm * f);
    pose.Set("global_tz", 950.0);
    trial.poses.push_back(pose.values());
  }
  return trial;
}

TEST(EvaluatePrediction, ConstantVelocityPredictsAGlideExactlyAndStillLagsByTheSteps) {
  const auto model = testing::TestBody();
  const ConstantVelocity prior(model, Noiseless());
  // T = 30, H = 5, S = 4: starts t = 1, 5, ..., 21 (t + 5 < 30): 6 of them.
  const PredictionEvaluation e =
      EvaluatePrediction(prior, model, {Glide(model, 30, 10.0)}, {3, {1, 5}, 4, 1});
  ASSERT_EQ(e.trials.size(), 1u);
  EXPECT_EQ(e.trials[0].starts, 6);
  EXPECT_EQ(e.trials[0].frames, 30);
  EXPECT_EQ(e.trials[0].type, "walking");
  for (int i = 0; i < 2; ++i) {
    const PredictionSums& s = e.trials[0].sums[i];
    EXPECT_NEAR(s.mean, 0.0, 1e-6);
    EXPECT_NEAR(s.best, 0.0, 1e-6);
    EXPECT_NEAR(s.mean_rr, 0.0, 1e-6);
    EXPECT_NEAR(s.still_rr, 0.0, 1e-6);  // a glide does not change the pose's shape
  }
  EXPECT_NEAR(e.trials[0].sums[0].still, 6 * 10.0, 1e-6);  // 10 mm behind per start at h = 1
  EXPECT_NEAR(e.trials[0].sums[1].still, 6 * 50.0, 1e-6);  // 50 mm at h = 5
  EXPECT_EQ(e.overall_starts, 6);
  EXPECT_NEAR(e.overall[1].still, 300.0, 1e-6);
}

TEST(EvaluatePrediction, OverallAddsTheTrialsAndBestOfNIsAtMostTheMean) {
  const auto model = testing::TestBody();
  const ConstantVelocity prior(model, ConstantVelocityOptions{});
  const PredictionOptions options{20, {1, 10}, 5, 7};
  const PredictionEvaluation e = EvaluatePrediction(
      prior, model, {Glide(model, 40, 10.0), Glide(model, 25, -5.0)}, options);
  ASSERT_EQ(e.trials.size(), 2u);
  EXPECT_EQ(e.overall_starts, e.trials[0].starts + e.trials[1].starts);
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(e.overall[i].mean, e.trials[0].sums[i].mean + e.trials[1].sums[i].mean);
    for (const TrialPrediction& t : e.trials) {
      EXPECT_GT(t.sums[i].mean, 0.0);  // the prior's noise spreads the samples
      EXPECT_LE(t.sums[i].best, t.sums[i].mean);
      EXPECT_LE(t.sums[i].best_rr, t.sums[i].mean_rr);
    }
  }
  // The spread grows with the horizon.
  EXPECT_GT(e.trials[0].sums[1].mean, e.trials[0].sums[0].mean);
  // Deterministic for a seed, another seed draws other samples.
  EXPECT_EQ(EvaluatePrediction(prior, model, {Glide(model, 40, 10.0)}, options).trials[0].sums[1].mean,
            e.trials[0].sums[1].mean);
  PredictionOptions other = options;
  other.seed = 8;
  EXPECT_NE(EvaluatePrediction(prior, model, {Glide(model, 40, 10.0)}, other).trials[0].sums[1].mean,
            e.trials[0].sums[1].mean);
}

TEST(EvaluatePrediction, ShortTrialsAndBadOptionsAreInputErrors) {
  const auto model = testing::TestBody();
  const ConstantVelocity prior(model, Noiseless());
  // H = 10 needs 12 frames.
  EXPECT_THROW(EvaluatePrediction(prior, model, {Glide(model, 11, 1.0)}, {3, {10}, 1, 1}),
               InputError);
  EXPECT_NO_THROW(EvaluatePrediction(prior, model, {Glide(model, 12, 1.0)}, {3, {10}, 1, 1}));
  EXPECT_THROW((PredictionOptions{0, {1}, 1, 1}.Check()), InputError);
  EXPECT_THROW((PredictionOptions{1, {1}, 0, 1}.Check()), InputError);
  EXPECT_THROW((PredictionOptions{1, {}, 1, 1}.Check()), InputError);
  EXPECT_THROW((PredictionOptions{1, {5, 1}, 1, 1}.Check()), InputError);
  EXPECT_THROW((PredictionOptions{1, {1, 1}, 1, 1}.Check()), InputError);
  EXPECT_THROW((PredictionOptions{1, {0, 1}, 1, 1}.Check()), InputError);
}

}  // namespace
}  // namespace conetrack::prior
