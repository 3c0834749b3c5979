#include "conetrack/likelihood/training.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "conetrack/io/body_model_io.h"
#include "testing/testing.h"
#include "testing/walking_scene.h"

namespace conetrack::likelihood {
namespace {

body::BodyModel DefaultModel() {
  return io::ReadBodyModel(testing::SourceDir() / "models/body/sidenbladh.yaml");
}

// A grey image of `size` filled with `background`, the limb drawn in
// `foreground` as the quadrilateral of its two boundaries, blurred by 1 px.
cv::Mat DrawLimb(const Limb2d& limb, cv::Size size, double background, double foreground) {
  cv::Mat image(size, CV_32F, cv::Scalar(background));
  const double t = limb.Theta();
  const Eigen::Vector2d n(std::sin(t), -std::cos(t));
  const Eigen::Vector2d corners[4] = {
      limb.proximal + 0.5 * limb.width_proximal * n, limb.distal + 0.5 * limb.width_distal * n,
      limb.distal - 0.5 * limb.width_distal * n, limb.proximal - 0.5 * limb.width_proximal * n};
  // fillConvexPoly with 8 fractional bits (pixel centres at integers).
  std::vector<cv::Point> points;
  for (const Eigen::Vector2d& c : corners)
    points.emplace_back(static_cast<int>(std::lround(c.x() * 256)),
                        static_cast<int>(std::lround(c.y() * 256)));
  cv::fillConvexPoly(image, points, cv::Scalar(foreground), cv::LINE_AA, 8);
  cv::GaussianBlur(image, image, cv::Size(), 1.0);
  return image;
}

image::FrameFeatures Features(const cv::Mat& image, cv::Rect roi = {}) {
  image::FeatureOptions options;
  options.sigmas = {1, 2, 4};
  options.ridge_sigmas = {2, 4, 8};
  options.second_order = false;
  options.roi = roi;
  return image::ComputeFrameFeatures(image, options);
}

Limb2d MakeLimb(Eigen::Vector2d p, Eigen::Vector2d d, double w0, double w1) {
  Limb2d l;
  l.proximal = p;
  l.distal = d;
  l.width_proximal = w0;
  l.width_distal = w1;
  return l;
}

TEST(LspLimbs, WidthsFromTheModelScaledToTheImageLength) {
  const body::BodyModel model = DefaultModel();
  JointPositions2d joints = {
      {"right_shoulder", {100, 50}}, {"right_elbow", {100, 108}}, {"right_wrist", {130, 148}},
      {"left_hip", {80, 150}},       {"left_knee", {80, 236}},    {"left_ankle", {90, 320}},
      {"right_hip", {120, 150}},     {"neck", {100, 40}},         {"head_top", {100, 0}}};
  const std::vector<NamedLimb> limbs = LspLimbs(joints, model, {});
  std::vector<std::string> names;
  for (const NamedLimb& l : limbs) names.push_back(l.name);
  // Only the pairs with both joints: no left arm, no right knee/ankle.
  EXPECT_EQ(names, (std::vector<std::string>{"right_upper_arm", "right_forearm", "left_thigh",
                                             "left_shin"}));
  for (const NamedLimb& l : limbs) {
    const body::Part& part = model.part(model.RequirePart(l.name));
    const double px_per_mm = l.limb.Length() / part.length;
    EXPECT_NEAR(l.limb.width_proximal, 2 * part.radius_proximal * px_per_mm, 1e-9) << l.name;
    EXPECT_NEAR(l.limb.width_distal, 2 * part.radius_distal * px_per_mm, 1e-9) << l.name;
  }
  // The upper arm: 58 px for 290 mm -> 0.2 px/mm, widths 20 and 16 px.
  EXPECT_NEAR(limbs[0].limb.width_proximal, 20.0, 1e-9);
  EXPECT_NEAR(limbs[0].limb.width_distal, 16.0, 1e-9);
  EXPECT_EQ(limbs[0].limb.proximal, Eigen::Vector2d(100, 50));
  EXPECT_EQ(limbs[0].limb.distal, Eigen::Vector2d(100, 108));

  LimbOptions with_torso;
  with_torso.torso_and_head = true;
  const std::vector<NamedLimb> more = LspLimbs(joints, model, with_torso);
  ASSERT_EQ(more.size(), 6u);
  EXPECT_EQ(more[4].name, "torso");
  EXPECT_EQ(more[4].limb.proximal, Eigen::Vector2d(100, 150));  // the hip midpoint
  EXPECT_EQ(more[4].limb.distal, Eigen::Vector2d(100, 40));
  EXPECT_EQ(more[5].name, "head");

  joints.erase("right_elbow");
  EXPECT_EQ(LspLimbs(joints, model, {}).size(), 2u);
}

TEST(RefineWidth, RecoversABarsWidthFromAWrongStart) {
  for (const double angle : {0.3, 1.9}) {
    const Eigen::Vector2d mid(80, 80), dir(std::cos(angle), std::sin(angle));
    const Limb2d truth = MakeLimb(mid - 40 * dir, mid + 40 * dir, 20, 20);
    const cv::Mat image = DrawLimb(truth, cv::Size(160, 160), 40, 180);
    const image::FrameFeatures frame = Features(image);
    for (const double start : {0.7, 1.3}) {
      Limb2d wrong = truth;
      wrong.width_proximal *= start;
      wrong.width_distal *= start;
      const Limb2d refined = RefineWidth(frame, wrong, LimbSampling(), WidthRefinement());
      EXPECT_NEAR(refined.width_proximal, 20.0, 2.0) << "angle " << angle << " start " << start;
      EXPECT_NEAR(refined.width_distal, 20.0, 2.0);
      EXPECT_EQ(refined.proximal, wrong.proximal);
    }
  }
}

TEST(CollectImageSamples, DeterministicForASeedAndOffSamplesInTheRegion) {
  const Limb2d limb = MakeLimb({30, 20}, {90, 100}, 16, 12);
  cv::Mat image = DrawLimb(limb, cv::Size(140, 120), 60, 200);
  cv::Mat noise(image.size(), CV_32F);
  cv::randn(noise, 0, 20);  // OpenCV's fixed default state: the same image every run
  image += noise;
  SampleOptions options;
  options.off_per_on = 2.0;
  for (const cv::Rect roi : {cv::Rect(), cv::Rect(20, 10, 90, 100)}) {
    const image::FrameFeatures frame = Features(image, roi);
    Rng a(7, {3}), b(7, {3}), c(8, {3});
    const TrainingSamples s1 = CollectImageSamples(frame, {limb}, options, a);
    const TrainingSamples s2 = CollectImageSamples(frame, {limb}, options, b);
    const TrainingSamples s3 = CollectImageSamples(frame, {limb}, options, c);
    ASSERT_EQ(s1.edge_on.size(), 3u);
    ASSERT_EQ(s1.ridge_on.size(), 3u);
    EXPECT_EQ(s1.num_limbs, 1);
    EXPECT_EQ(s1.edge_on, s2.edge_on);
    EXPECT_EQ(s1.edge_off, s2.edge_off);
    EXPECT_EQ(s1.ridge_off, s2.ridge_off);
    EXPECT_EQ(s1.edge_on, s3.edge_on);    // on samples do not depend on the seed
    EXPECT_NE(s1.edge_off, s3.edge_off);  // off samples do
    size_t ridge_on = 0, ridge_off = 0;
    for (size_t s = 0; s < 3; ++s) {
      // Every off point drawn was inside the features' region (a point
      // outside would have been dropped): exactly off_per_on per on point.
      EXPECT_EQ(s1.edge_off[s].size(), 2 * s1.edge_on[s].size()) << "scale " << s;
      EXPECT_GT(s1.edge_on[s].size(), 20u);
      for (float f : s1.edge_off[s]) EXPECT_GE(f, 0.0f);
      ridge_on += s1.ridge_on[s].size();
      ridge_off += s1.ridge_off[s].size();
    }
    EXPECT_EQ(ridge_off, 2 * ridge_on);
    // The limb is 14 px wide on average: its matched ridge scale is sigma 8
    // (width / 2 = 7, nearer 8 than 4 in log scale) for most samples, never 2.
    EXPECT_TRUE(s1.ridge_on[0].empty());
    EXPECT_TRUE(s1.ridge_off[0].empty());
  }
}

// The sign convention (training.h): the outward derivative across the
// boundary of a limb brighter than its background is negative (grey falls
// from the limb to the background), of a darker limb positive. Both
// boundaries count, so a wrong sign on either gives a fraction near 0.5.
TEST(CollectImageSamples, OutwardSignedEdgesOfABrightLimbAreNegative) {
  for (const double angle : {0.4, 2.2, -1.1}) {
    const Eigen::Vector2d mid(70, 70), dir(std::cos(angle), std::sin(angle));
    const Limb2d limb = MakeLimb(mid - 35 * dir, mid + 35 * dir, 18, 14);
    for (const bool bright : {true, false}) {
      const cv::Mat image =
          DrawLimb(limb, cv::Size(140, 140), bright ? 50 : 200, bright ? 200 : 50);
      Rng rng(1, {0});
      const TrainingSamples s = CollectImageSamples(Features(image), {limb}, SampleOptions(), rng);
      for (size_t scale = 0; scale < s.edge_on_signed.size(); ++scale) {
        const SignedStatistics st = ComputeSignedStatistics(s.edge_on_signed[scale]);
        if (bright) {
          EXPECT_LT(st.fraction_positive, 0.1) << "angle " << angle << " scale " << scale;
          EXPECT_LT(st.mean, -10.0);
        } else {
          EXPECT_GT(st.fraction_positive, 0.9) << "angle " << angle << " scale " << scale;
        }
        ASSERT_EQ(s.edge_on[scale].size(), s.edge_on_signed[scale].size());
        for (size_t i = 0; i < s.edge_on[scale].size(); ++i)
          EXPECT_EQ(s.edge_on[scale][i], std::abs(s.edge_on_signed[scale][i]));
      }
    }
  }
}

TEST(ComputeSignedStatistics, FractionMeanAndSkewness) {
  const SignedStatistics s = ComputeSignedStatistics({-1, -1, -1, 3});
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.fraction_positive, 0.25);
  EXPECT_DOUBLE_EQ(s.mean, 0.0);
  // m2 = (1 + 1 + 1 + 9) / 4 = 3, m3 = (-1 - 1 - 1 + 27) / 4 = 6.
  EXPECT_NEAR(s.skewness, 6.0 / std::pow(3.0, 1.5), 1e-12);
  EXPECT_NEAR(ComputeSignedStatistics({-3, 1, 1, 1}).skewness, -6.0 / std::pow(3.0, 1.5), 1e-12);
  EXPECT_EQ(ComputeSignedStatistics({}).count, 0);
}

TEST(LearnModel, OneHistogramPerCueAndScaleFavouringStrongEdges) {
  TrainingSamples samples;
  Rng rng(3);
  samples.edge_on.assign(2, {});
  samples.edge_off.assign(2, {});
  samples.ridge_on.assign(1, {});
  samples.ridge_off.assign(1, {});
  for (int i = 0; i < 5000; ++i) {
    for (int s = 0; s < 2; ++s) {
      samples.edge_on[s].push_back(static_cast<float>(std::abs(rng.Normal(0, 30))));
      samples.edge_off[s].push_back(static_cast<float>(std::abs(rng.Normal(0, 4))));
    }
    samples.ridge_on[0].push_back(static_cast<float>(rng.Normal(10, 10)));
    samples.ridge_off[0].push_back(static_cast<float>(rng.Normal(0, 5)));
  }
  const LikelihoodModel model = LearnModel(samples, {1, 2}, {4}, LearnOptions());
  ASSERT_EQ(model.histograms.size(), 3u);
  EXPECT_EQ(model.Scales("edge"), (std::vector<double>{1, 2}));
  EXPECT_EQ(model.Scales("ridge"), (std::vector<double>{4}));
  EXPECT_TRUE(model.Scales("flow").empty());
  const CueHistogram* edge = model.Find("edge", 2);
  ASSERT_NE(edge, nullptr);
  EXPECT_EQ(edge->num_bins(), 64);
  EXPECT_DOUBLE_EQ(edge->bin_edges.back(), 150.0);
  EXPECT_DOUBLE_EQ(edge->count_on.sum(), 5000);
  EXPECT_GT(edge->LogRatio(40), 1.0);
  EXPECT_LT(edge->LogRatio(1), -0.5);
  const CueHistogram* ridge = model.Find("ridge", 4);
  ASSERT_NE(ridge, nullptr);
  EXPECT_DOUBLE_EQ(ridge->bin_edges.front(), -150.0);
  EXPECT_GT(ridge->LogRatio(20), ridge->LogRatio(-10));
  // A scale without samples cannot be learned.
  EXPECT_THROW(LearnModel(samples, {1, 2, 4}, {4}, LearnOptions()), InputError);
}

TEST(CollectStaticDifferences, SamePointInBothFramesAtEveryLevel) {
  cv::Mat a(64, 80, CV_8U), b;
  cv::randu(a, 0, 255);
  a.copyTo(b);
  b += cv::Scalar(10);  // brighter everywhere (saturating at 255)
  const std::vector<cv::Mat> pa = image::GreyPyramid(a, 2, 1.0);
  TrainingSamples same, shifted;
  Rng r1(5), r2(5);
  CollectStaticDifferences(pa, pa, 300, r1, &same);
  ASSERT_EQ(same.flow_off_static.size(), 2u);
  EXPECT_EQ(same.flow_off_static[0].size(), 300u);
  EXPECT_EQ(same.flow_off_static[1].size(), 300u);
  for (const auto& level : same.flow_off_static)
    for (float d : level) EXPECT_EQ(d, 0.0f);
  cv::Mat constant_a(64, 80, CV_8U, cv::Scalar(100)), constant_b(64, 80, CV_8U, cv::Scalar(110));
  CollectStaticDifferences(image::GreyPyramid(constant_b, 2, 1.0),
                           image::GreyPyramid(constant_a, 2, 1.0), 50, r2, &shifted);
  for (const auto& level : shifted.flow_off_static)
    for (float d : level) EXPECT_NEAR(d, 10.0f, 1e-3);
}

// With a shift the previous frame's point moves (a wrong motion over a static
// scene): the same textured frame twice no longer gives zeros, a uniform
// brightness change still gives exactly that change, and points carried out
// of a level are dropped there.
TEST(CollectStaticDifferences, AShiftCarriesThePreviousFramesPoint) {
  cv::Mat a(64, 80, CV_8U);
  cv::randu(a, 0, 255);
  const std::vector<cv::Mat> pa = image::GreyPyramid(a, 2, 1.0);
  TrainingSamples textured, constant;
  Rng r1(5), r2(5);
  CollectStaticDifferences(pa, pa, 400, r1, &textured, 6.0);
  ASSERT_EQ(textured.flow_off_static.size(), 2u);
  for (const auto& level : textured.flow_off_static) {
    EXPECT_LE(level.size(), 400u);
    EXPECT_GT(level.size(), 300u);
    int non_zero = 0;
    double sum_abs = 0;
    for (float d : level) {
      non_zero += d != 0.0f;
      sum_abs += std::abs(d);
    }
    EXPECT_GT(non_zero, 0.9 * static_cast<double>(level.size()));
    EXPECT_GT(sum_abs / static_cast<double>(level.size()), 5.0);
  }
  cv::Mat constant_a(64, 80, CV_8U, cv::Scalar(100)), constant_b(64, 80, CV_8U, cv::Scalar(110));
  CollectStaticDifferences(image::GreyPyramid(constant_b, 2, 1.0),
                           image::GreyPyramid(constant_a, 2, 1.0), 50, r2, &constant, 6.0);
  for (const auto& level : constant.flow_off_static) {
    EXPECT_GT(level.size(), 30u);
    for (float d : level) EXPECT_NEAR(d, 10.0f, 1e-3);
  }
  Rng r3(5);
  EXPECT_THROW(CollectStaticDifferences(pa, pa, 10, r3, &constant, -1.0), Error);
}

// Flow on a synthetic walk (testing/walking_scene.h): with the true previous
// pose the motion-compensated differences are small (brightness constancy
// on the moving limbs), with a wrong previous pose large.
TEST(CollectFlowSamples, TrueMotionGivesSmallerDifferencesThanAWrongOne) {
  const testing::WalkingScene scene = testing::MakeWalkingScene(3);
  const auto grey = [&](int t) {
    cv::Mat g;
    cv::cvtColor(scene.frames[t], g, cv::COLOR_BGR2GRAY);
    return g;
  };
  image::FrameFeatures frame;
  frame.image_size = scene.frames[2].size();
  frame.levels = image::GreyPyramid(grey(2), 2, 1.0);
  frame.previous_levels = image::GreyPyramid(grey(1), 2, 1.0);
  TrainingSamples a, b;
  Rng r1(4, {1}), r2(4, {1});
  for (TrainingSamples* s : {&a, &b})
    CollectFlowSamples(scene.camera, scene.model, scene.poses[2].values(), scene.poses[1].values(),
                       frame, FlowCueOptions(), FlowSampleOptions(), s == &a ? r1 : r2, s);
  EXPECT_EQ(a.flow_on, b.flow_on);
  EXPECT_EQ(a.flow_off_wrong_motion, b.flow_off_wrong_motion);  // deterministic for a seed
  EXPECT_EQ(a.num_flow_frames, 1);
  ASSERT_EQ(a.flow_on.size(), 2u);
  ASSERT_EQ(a.flow_off_wrong_motion.size(), 2u);
  for (int l = 0; l < 2; ++l) {
    ASSERT_GT(a.flow_on[l].size(), 50u) << "level " << l;
    ASSERT_GT(a.flow_off_wrong_motion[l].size(), 20u) << "level " << l;
    const auto mean_abs = [](const std::vector<float>& v) {
      double s = 0;
      for (float f : v) s += std::abs(f);
      return s / static_cast<double>(v.size());
    };
    EXPECT_LT(mean_abs(a.flow_on[l]), 0.6 * mean_abs(a.flow_off_wrong_motion[l])) << "level " << l;
  }
}

// The flow's sequence-background samples (off (c)) on the synthetic walk:
// the mask covers the body, and the differences outside it are the sensor
// noise alone, while the same number of unmasked points meets the moving
// body.
struct BackgroundFixture {
  testing::WalkingScene scene = testing::MakeWalkingScene(3);
  image::FrameFeatures frame;
  camera::ProjectedBody body_t, body_before;
  BackgroundFixture() {
    const auto grey = [&](int t) {
      cv::Mat g;
      cv::cvtColor(scene.frames[t], g, cv::COLOR_BGR2GRAY);
      return g;
    };
    frame.image_size = scene.frames[2].size();
    frame.levels = image::GreyPyramid(grey(2), 2, 1.0);
    frame.previous_levels = image::GreyPyramid(grey(1), 2, 1.0);
    // The rendered body has hands and feet: project the pose on that model.
    const auto project = [&](int t) {
      const body::BodyPose pose(scene.render_model, scene.poses[t].values());
      return camera::ProjectBody(scene.camera, *scene.render_model, body::ForwardKinematics(pose));
    };
    body_t = project(2);
    body_before = project(1);
  }
};

TEST(BodyMask, CoversEveryJointAndGrowsWithTheMargin) {
  const BackgroundFixture f;
  const cv::Mat tight = BodyMask(f.scene.camera, {&f.body_t}, f.frame.image_size, 0.0);
  const cv::Mat wide = BodyMask(f.scene.camera, {&f.body_t}, f.frame.image_size, 6.0);
  const cv::Mat both =
      BodyMask(f.scene.camera, {&f.body_t, &f.body_before}, f.frame.image_size, 0.0);
  ASSERT_EQ(tight.type(), CV_8U);
  ASSERT_EQ(tight.size(), f.frame.image_size);
  for (int j = 0; j < body::kNumJoints; ++j) {
    ASSERT_TRUE(f.body_t.joint_in_front[j]);
    const Eigen::Vector2d px = f.body_t.joints_px.col(j);
    EXPECT_EQ(tight.at<uint8_t>(static_cast<int>(std::lround(px.y())),
                                static_cast<int>(std::lround(px.x()))),
              255)
        << "joint " << j;
  }
  const int area = cv::countNonZero(tight);
  EXPECT_GT(area, 2000);                           // a person, not a few pixels
  EXPECT_LT(area, tight.total() / 4);              // nor the frame
  EXPECT_GT(cv::countNonZero(wide), area + 1000);  // a 6 px band around it
  EXPECT_GT(cv::countNonZero(both), area);         // the walk moved the body
  EXPECT_EQ(cv::countNonZero(wide & tight), area);
}

TEST(CollectBackgroundDifferences, OutsideTheBodyOnlyTheSensorNoiseRemains) {
  const BackgroundFixture f;
  const cv::Mat mask =
      BodyMask(f.scene.camera, {&f.body_t, &f.body_before}, f.frame.image_size, 6.0);
  TrainingSamples background, unmasked;
  Rng r1(8), r2(8);
  CollectBackgroundDifferences(f.frame.levels, f.frame.previous_levels, mask, 3000, r1,
                               &background);
  CollectStaticDifferences(f.frame.levels, f.frame.previous_levels, 3000, r2, &unmasked);
  ASSERT_EQ(background.flow_off_background.size(), 2u);
  EXPECT_TRUE(background.flow_off_static.empty());
  const auto max_abs = [](const std::vector<float>& v) {
    float m = 0;
    for (float d : v) m = std::max(m, std::abs(d));
    return m;
  };
  for (int l = 0; l < 2; ++l) {
    const std::vector<float>& d = background.flow_off_background[l];
    EXPECT_EQ(d.size(), 3000u) << "level " << l;
    // Sensor noise sd 2 per frame: a difference of sd at most 2.8 (less after
    // the pyramid's smoothing); 20 is 7 sd.
    EXPECT_LT(max_abs(d), 20.0f) << "level " << l;
    EXPECT_GT(max_abs(unmasked.flow_off_static[l]), 40.0f) << "level " << l;
  }
  // The noise is there: unlike a compressed static video's (about 40% exact
  // zeros), a render's background does not repeat exactly.
  int zeros = 0;
  double sum_abs = 0;
  for (float d : background.flow_off_background[0]) {
    zeros += d == 0.0f;
    sum_abs += std::abs(d);
  }
  EXPECT_LT(zeros, 150);
  EXPECT_GT(sum_abs / 3000, 0.2);
  EXPECT_LT(sum_abs / 3000, 2.0);
  // A mask that covers the whole image gives no points, after its draws.
  TrainingSamples none;
  const cv::Mat full(f.frame.image_size, CV_8U, cv::Scalar(255));
  CollectBackgroundDifferences(f.frame.levels, f.frame.previous_levels, full, 10, r1, &none);
  ASSERT_EQ(none.flow_off_background.size(), 2u);
  EXPECT_TRUE(none.flow_off_background[0].empty());
}

// background_per_on adds off (c) after the other draws: the on and
// wrong-motion samples are those without it, and there is one background
// sample per on sample of level 0.
TEST(CollectFlowSamples, BackgroundSamplesFollowTheOtherDraws) {
  const BackgroundFixture f;
  FlowSampleOptions with;
  with.background_per_on = 1.0;
  TrainingSamples a, b;
  Rng r1(4, {1}), r2(4, {1});
  CollectFlowSamples(f.scene.camera, f.scene.render_model, f.scene.poses[2].values(),
                     f.scene.poses[1].values(), f.frame, FlowCueOptions(), FlowSampleOptions(), r1,
                     &a);
  CollectFlowSamples(f.scene.camera, f.scene.render_model, f.scene.poses[2].values(),
                     f.scene.poses[1].values(), f.frame, FlowCueOptions(), with, r2, &b);
  EXPECT_EQ(a.flow_on, b.flow_on);
  EXPECT_EQ(a.flow_off_wrong_motion, b.flow_off_wrong_motion);
  EXPECT_TRUE(a.flow_off_background.empty());
  ASSERT_EQ(b.flow_off_background.size(), 2u);
  ASSERT_GT(b.flow_on[0].size(), 50u);
  EXPECT_EQ(b.flow_off_background[0].size(), b.flow_on[0].size());
  // LearnModel counts them among the off samples.
  b.flow_off_static = b.flow_off_wrong_motion;
  const LikelihoodModel model = LearnModel(b, {}, {}, LearnOptions());
  const CueHistogram* level0 = model.Find("flow", 0);
  ASSERT_NE(level0, nullptr);
  EXPECT_DOUBLE_EQ(
      level0->count_off.sum(),
      static_cast<double>(2 * b.flow_off_wrong_motion[0].size() + b.flow_off_background[0].size()));
  with.background_margin_px = -1;
  EXPECT_THROW(with.Check(), InputError);
}

// LearnOptions::flow_on_outliers mixes wrong-motion samples into the flow's
// on distribution: the on counts grow by e / (1 - e), a large difference
// (the wrong motion's) is penalised much less, and a small one still wins.
TEST(LearnModel, FlowOnOutliersBoundTheWrongMotionsPenalty) {
  TrainingSamples samples;
  Rng rng(12);
  samples.flow_on.assign(1, {});
  samples.flow_off_wrong_motion.assign(1, {});
  for (int i = 0; i < 6000; ++i) {
    samples.flow_on[0].push_back(static_cast<float>(rng.Normal(0, 3)));
    samples.flow_off_wrong_motion[0].push_back(static_cast<float>(rng.Normal(0, 40)));
  }
  LearnOptions robust;
  robust.flow_on_outliers = 0.25;
  const LikelihoodModel plain_model = LearnModel(samples, {}, {}, LearnOptions());
  const LikelihoodModel robust_model = LearnModel(samples, {}, {}, robust);
  const CueHistogram* plain = plain_model.Find("flow", 0);
  const CueHistogram* mixed = robust_model.Find("flow", 0);
  ASSERT_NE(plain, nullptr);
  ASSERT_NE(mixed, nullptr);
  EXPECT_DOUBLE_EQ(plain->count_on.sum(), 6000);
  EXPECT_DOUBLE_EQ(mixed->count_on.sum(), 8000);  // + 6000 x 0.25 / 0.75
  EXPECT_DOUBLE_EQ(mixed->count_off.sum(), plain->count_off.sum());
  EXPECT_LT(plain->LogRatio(80), -3.0);
  // p_on / p_off -> 0.25 where only the wrong motion has samples: log 0.25.
  EXPECT_NEAR(mixed->LogRatio(80), std::log(0.25), 0.3);
  EXPECT_GT(mixed->LogRatio(1), 1.5);
  EXPECT_LT(mixed->LogRatio(1), plain->LogRatio(1));
  robust.flow_on_outliers = 1.0;
  EXPECT_THROW(LearnModel(samples, {}, {}, robust), InputError);
}

TEST(PerturbLimb, ShiftAndRotationWithinTheirRanges) {
  const Limb2d limb = MakeLimb({10, 20}, {70, 100}, 12, 10);
  const Eigen::Vector2d mid = 0.5 * (limb.proximal + limb.distal);
  Rng rng(11);
  int negative = 0;
  for (int i = 0; i < 200; ++i) {
    const Limb2d p = PerturbLimb(limb, PerturbOptions(), rng);
    const double shift = (0.5 * (p.proximal + p.distal) - mid).norm();
    EXPECT_GE(shift, 5.0 - 1e-9);
    EXPECT_LE(shift, 20.0 + 1e-9);
    double d = std::remainder(p.Theta() - limb.Theta(), 2 * std::numbers::pi);
    negative += d < 0;
    d = std::abs(d) * 180 / std::numbers::pi;
    EXPECT_GE(d, 10.0 - 1e-6);
    EXPECT_LE(d, 30.0 + 1e-6);
    EXPECT_NEAR(p.Length(), limb.Length(), 1e-9);
    EXPECT_EQ(p.width_proximal, limb.width_proximal);
  }
  EXPECT_GT(negative, 60);
  EXPECT_LT(negative, 140);
}

TEST(PairedAuc, MannWhitneyWithTies) {
  PairedAuc auc;
  EXPECT_TRUE(std::isnan(auc.Auc()));
  auc.Add(1.0, {0.0, 2.0, 1.0});  // win, loss, tie
  auc.Add(5.0, {4.0});            // win
  EXPECT_EQ(auc.num_pairs(), 4);
  EXPECT_DOUBLE_EQ(auc.Auc(), 2.5 / 4.0);
}

}  // namespace
}  // namespace conetrack::likelihood
