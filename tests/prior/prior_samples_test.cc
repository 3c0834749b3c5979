#include "conetrack/prior/prior_samples.h"

#include <gtest/gtest.h>

#include "conetrack/core/error.h"
#include "conetrack/core/random.h"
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

body::BodyPose At(const std::shared_ptr<const body::BodyModel>& model, double tx) {
  body::BodyPose pose(model);
  pose.Set("global_tx", tx);
  pose.Set("global_tz", 950.0);
  return pose;
}

TEST(DrawPriorSamples, NoiselessConstantVelocityContinuesThePreviousStep) {
  const auto model = testing::TestBody();
  const ConstantVelocity prior(model, Noiseless());
  const auto samples = DrawPriorSamples(prior, At(model, 90.0), At(model, 100.0), {5, 3, 1});
  ASSERT_EQ(samples.size(), 3u);
  for (const auto& sample : samples) {
    ASSERT_EQ(sample.size(), 6u);  // frames 0..5
    for (int f = 0; f <= 5; ++f) EXPECT_NEAR(sample[f].Get("global_tx"), 100.0 + 10.0 * f, 1e-9);
  }
}

TEST(DrawPriorSamples, WithoutAPreviousPoseTheStartIsAtRest) {
  const auto model = testing::TestBody();
  const ConstantVelocity prior(model, Noiseless());
  const auto samples = DrawPriorSamples(prior, std::nullopt, At(model, 100.0), {4, 2, 1});
  for (const auto& sample : samples)
    for (const body::BodyPose& pose : sample) EXPECT_NEAR(pose.Get("global_tx"), 100.0, 1e-9);
}

TEST(DrawPriorSamples, SampleKIsTheStreamOfK) {
  const auto model = testing::TestBody();
  const ConstantVelocity prior(model, ConstantVelocityOptions{});
  const body::BodyPose previous = At(model, 90.0), start = At(model, 100.0);
  const auto samples = DrawPriorSamples(prior, previous, start, {7, 4, 42});
  for (int k = 0; k < 4; ++k) {
    Rng rng(42, {kPriorSampleStream, static_cast<uint64_t>(k)});
    Eigen::VectorXd latent = prior.InitMoving(previous, start, rng);
    for (int f = 1; f <= 7; ++f) latent = prior.Propagate(latent, rng);
    EXPECT_EQ(samples[k][7].values(), prior.ToPose(latent).values()) << "sample " << k;
  }
  EXPECT_NE(samples[0][7].values(), samples[1][7].values());
  EXPECT_EQ(DrawPriorSamples(prior, previous, start, {7, 4, 42})[3][7].values(),
            samples[3][7].values());
  EXPECT_NE(DrawPriorSamples(prior, previous, start, {7, 4, 43})[3][7].values(),
            samples[3][7].values());
}

TEST(DrawPriorSamples, BadCountsAreInputErrors) {
  const auto model = testing::TestBody();
  const ConstantVelocity prior(model, Noiseless());
  EXPECT_THROW(DrawPriorSamples(prior, std::nullopt, At(model, 0.0), {0, 3, 1}), InputError);
  EXPECT_THROW(DrawPriorSamples(prior, std::nullopt, At(model, 0.0), {3, 0, 1}), InputError);
}

}  // namespace
}  // namespace conetrack::prior
