#include "conetrack/likelihood/throughput.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "conetrack/body/kinematics.h"
#include "testing/walking_scene.h"

namespace conetrack::likelihood {
namespace {

// With no minimum time each measurement is one pass over the poses: its
// counts and its checksum are those of evaluating every pose directly.
TEST(Throughput, OnePassCountsEverySampleOfEveryPose) {
  const testing::WalkingScene scene = testing::MakeWalkingScene(3);
  const Likelihood likelihood(LikelihoodOptions{});
  image::FeatureOptions options;
  likelihood.AddFeatureNeeds(&options);
  cv::Mat grey;
  cv::cvtColor(scene.frames[1], grey, cv::COLOR_BGR2GRAY);
  const image::FrameFeatures features = image::ComputeFrameFeatures(grey, options);
  Eigen::MatrixXd poses(scene.model->NumDofs(), 3);
  for (int i = 0; i < 3; ++i) poses.col(i) = scene.poses[i].values();
  const ThroughputResult r =
      MeasureThroughput(likelihood, scene.camera, *scene.model, poses, features, nullptr, 0.0);
  int64_t samples = 0;
  double checksum = 0;
  for (int i = 0; i < 3; ++i) {
    const camera::ProjectedBody body =
        camera::ProjectBody(scene.camera, *scene.model, body::ForwardKinematics(scene.poses[i]));
    const CueScore s = likelihood.Evaluate(CueContext{scene.camera, body, nullptr, features});
    samples += s.num_samples;
    checksum += s.log_ratio;
  }
  ASSERT_GT(samples, 0);
  for (const Throughput& t : {r.full, r.likelihood_only}) {
    EXPECT_EQ(t.evaluations, 3);
    EXPECT_EQ(t.samples, samples);
    EXPECT_EQ(t.checksum, checksum);
    EXPECT_GE(t.seconds, 0.0);
  }
}

}  // namespace
}  // namespace conetrack::likelihood
