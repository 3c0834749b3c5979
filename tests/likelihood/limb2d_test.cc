#include "conetrack/likelihood/limb2d.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "conetrack/core/error.h"

namespace conetrack::likelihood {
namespace {

// A bright anti-aliased bar (limb) of width `width` px along the segment a-b
// on a dark background: 4x supersampled, then averaged.
cv::Mat BarImage(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width) {
  const int s = 4;
  cv::Mat big(240 * s, 320 * s, CV_8UC1, cv::Scalar(40));
  cv::line(big, cv::Point2d(a.x() * s + 1.5, a.y() * s + 1.5),
           cv::Point2d(b.x() * s + 1.5, b.y() * s + 1.5), cv::Scalar(200),
           static_cast<int>(std::lround(width * s)), cv::LINE_8);
  cv::Mat small;
  cv::resize(big, small, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
  return small;
}

image::FrameFeatures Features(const cv::Mat& grey) {
  image::FeatureOptions options;
  options.second_order = false;
  options.ridge_sigmas = {2, 4, 8};
  return image::ComputeFrameFeatures(grey, options);
}

TEST(Limb2d, SamplesLieOnTheBoundariesAndTheAxis) {
  Limb2d limb{{100, 50}, {100, 150}, 20, 10};  // pointing down: theta = 90 deg
  EXPECT_NEAR(limb.Theta(), M_PI / 2, 1e-12);
  const LimbSampling sampling{10.0, 2, 24};
  const std::vector<LimbSample> boundary = BoundarySamples(limb, sampling);
  ASSERT_EQ(boundary.size(), 20u);  // 10 per side
  // Normal (sin theta, -cos theta) = (1, 0): the first boundary at x = 100 + w / 2.
  for (int k = 0; k < 10; ++k) {
    const double f = (k + 0.5) / 10, w = 20 * (1 - f) + 10 * f;
    EXPECT_NEAR(boundary[k].x_px.x(), 100 + w / 2, 1e-9);
    EXPECT_NEAR(boundary[k].x_px.y(), 50 + 100 * f, 1e-9);
    EXPECT_NEAR(boundary[10 + k].x_px.x(), 100 - w / 2, 1e-9);
    EXPECT_NEAR(boundary[k].width_px, w, 1e-9);
  }
  const std::vector<LimbSample> axis = AxisSamples(limb, sampling);
  ASSERT_EQ(axis.size(), 10u);
  for (const LimbSample& s : axis) EXPECT_NEAR(s.x_px.x(), 100, 1e-9);
  // Count bounds.
  EXPECT_EQ(AxisSamples(limb, {1.0, 2, 24}).size(), 24u);
  EXPECT_EQ(AxisSamples(limb, {1000.0, 3, 24}).size(), 3u);
  EXPECT_THROW(AxisSamples(limb, {0.0, 2, 24}), InputError);
}

TEST(Limb2d, MovedShiftsAndRotatesAboutTheMidpoint) {
  const Limb2d limb{{0, 0}, {10, 0}, 4, 4};
  const Limb2d moved = limb.Moved({1, 2}, M_PI / 2);
  EXPECT_NEAR((moved.proximal - Eigen::Vector2d(6, -3)).norm(), 0, 1e-12);
  EXPECT_NEAR((moved.distal - Eigen::Vector2d(6, 7)).norm(), 0, 1e-12);
  EXPECT_EQ(moved.width_proximal, 4);
}

TEST(Limb2d, MatchedRidgeScaleIsNearestToHalfTheWidthInLogScale) {
  const std::vector<double> sigmas = {2, 4, 8};
  EXPECT_EQ(MatchedRidgeScale(sigmas, 16), 2);
  EXPECT_EQ(MatchedRidgeScale(sigmas, 8), 1);
  EXPECT_EQ(MatchedRidgeScale(sigmas, 11), 1);   // 5.5: log distance to 4 < to 8
  EXPECT_EQ(MatchedRidgeScale(sigmas, 12), 2);   // 6: nearer 8 in log (sqrt(32) = 5.66)
  EXPECT_EQ(MatchedRidgeScale(sigmas, 1), 0);
  EXPECT_EQ(MatchedRidgeScale(sigmas, 100), 2);
  EXPECT_EQ(MatchedRidgeScale({}, 10), -1);
}

TEST(Limb2d, ResponsesAreStrongOnTheTrueLimbAndWeakOffIt) {
  const Limb2d limb{{80, 60}, {220, 170}, 14, 14};
  const image::FrameFeatures frame = Features(BarImage(limb.proximal, limb.distal, 14));
  const LimbSampling sampling;
  const auto mean_abs = [](const std::vector<float>& v) {
    double s = 0;
    for (float f : v) s += std::abs(f);
    return v.empty() ? 0.0 : s / v.size();
  };
  const auto edges = EdgeResponses(frame, BoundarySamples(limb, sampling));
  const auto edges_off = EdgeResponses(frame, BoundarySamples(limb.Moved({0, 12}, 0), sampling));
  ASSERT_EQ(edges.size(), 3u);
  for (int s = 0; s < 3; ++s) {
    EXPECT_GT(mean_abs(edges[s]), 3 * mean_abs(edges_off[s])) << "scale " << s;
    // Outward derivative of a bright limb is negative on both sides: f_e
    // along +n on the first boundary, -n on the second (convention of
    // image/gaussian_derivatives.h).
    const int n = static_cast<int>(edges[s].size()) / 2;
    EXPECT_LT(edges[s][n / 2], 0);
    EXPECT_GT(edges[s][n + n / 2], 0);
  }
  // The ridge of a 14 px bar is read at sigma 8 (7 is nearer 8 than 4 in log).
  const auto ridges = RidgeResponses(frame, AxisSamples(limb, sampling));
  ASSERT_EQ(ridges.size(), 3u);
  EXPECT_TRUE(ridges[0].empty());
  EXPECT_TRUE(ridges[1].empty());
  ASSERT_FALSE(ridges[2].empty());
  for (float r : ridges[2]) EXPECT_GT(r, 5.0f);
}

TEST(Limb2d, ScoresPreferTheTruePlacement) {
  const Limb2d limb{{60, 200}, {250, 40}, 16, 12};
  const image::FrameFeatures frame = Features(BarImage(limb.proximal, limb.distal, 14));
  // A model whose log ratio rises with the response: on ~ responses at the
  // true limb, off ~ responses at shifted ones (any monotone model would do).
  LikelihoodModel model;
  const LimbSampling sampling;
  const auto true_edges = EdgeResponses(frame, BoundarySamples(limb, sampling));
  const auto wrong_edges = EdgeResponses(frame, BoundarySamples(limb.Moved({15, 15}, 0.3), sampling));
  for (int s = 0; s < 3; ++s) {
    std::vector<float> on, off;
    for (float e : true_edges[s]) on.push_back(std::abs(e));
    for (float e : wrong_edges[s]) off.push_back(std::abs(e));
    model.histograms.push_back(LearnHistogram("edge", frame.scales[s].sigma,
                                              MakeBinEdges({0, 150, 2, 32}), on, off, {}));
    // Ridges: on at the true axis (all at the matched scale 8), off on
    // shifted axes, read at every scale.
    std::vector<float> ridge_on, ridge_off;
    for (const auto& r : RidgeResponses(frame, AxisSamples(limb, sampling)))
      ridge_on.insert(ridge_on.end(), r.begin(), r.end());
    for (double shift : {-12.0, -7.0, 7.0, 12.0}) {
      for (const auto& r : RidgeResponses(frame, AxisSamples(limb.Moved({shift, 0}, 0), sampling)))
        ridge_off.insert(ridge_off.end(), r.begin(), r.end());
    }
    model.histograms.push_back(LearnHistogram("ridge", frame.ridge_sigmas[s],
                                              MakeBinEdges({-150, 150, 2, 32}), ridge_on,
                                              ridge_off, {}));
  }
  const LimbScore truth = ScoreLimb(frame, limb, model, sampling);
  EXPECT_GT(truth.edge_samples, 0);
  EXPECT_GT(truth.ridge_samples, 0);
  for (const Limb2d& wrong : {limb.Moved({8, 0}, 0), limb.Moved({0, -10}, 0.2), limb.Moved({0, 0}, 0.4)}) {
    const LimbScore moved = ScoreLimb(frame, wrong, model, sampling);
    EXPECT_GT(truth.edge, moved.edge);
    EXPECT_GT(truth.ridge, moved.ridge);
    EXPECT_GT(PlaceholderEdgeScore(frame, limb, EdgeModelOptions{}, sampling),
              PlaceholderEdgeScore(frame, wrong, EdgeModelOptions{}, sampling));
  }
  // The placeholder score is the sum of EdgeCue::SampleLogRatio over the samples.
  double expected = 0;
  for (const auto& scale : EdgeResponses(frame, BoundarySamples(limb, sampling)))
    for (float e : scale) expected += EdgeCue(EdgeCueOptions{}).SampleLogRatio(std::abs(e));
  EXPECT_NEAR(PlaceholderEdgeScore(frame, limb, EdgeModelOptions{}, sampling), expected, 1e-9);
  // A model without the ridge scale is an input error naming it.
  LikelihoodModel edges_only = model;
  edges_only.histograms.erase(edges_only.histograms.begin() + 5);  // ridge at 8
  EXPECT_THROW(ScoreLimb(frame, limb, edges_only, sampling), InputError);
}

}  // namespace
}  // namespace conetrack::likelihood
