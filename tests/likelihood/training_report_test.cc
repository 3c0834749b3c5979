#include "conetrack/likelihood/training_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "conetrack/io/body_model_io.h"
#include "testing/testing.h"
#include "testing/walking_scene.h"

namespace conetrack::likelihood {
namespace {

std::vector<float> Values(size_t n, float value = 1.0f) { return std::vector<float>(n, value); }

TEST(TrainingReportJson, CountsSourcesSignedStatisticsAndOptions) {
  TrainingSamples s;
  s.edge_on = {Values(3), Values(5)};
  s.edge_off = {Values(4), Values(6)};
  s.edge_on_signed = {{1, 2, 3, -1}, {-1, -2, 1, -3}};
  s.ridge_on = {Values(7)};
  s.ridge_off = {Values(8)};
  s.flow_on = {Values(10), Values(20)};
  s.flow_off_wrong_motion = {Values(11), Values(21)};
  s.flow_off_static = {Values(12)};  // none at level 1
  s.flow_off_background = {Values(13), Values(23)};
  SampleOptions sample;
  sample.sampling.spacing_px = 3.0;
  LearnOptions learn;
  learn.flow_on_outliers = 0.2;
  learn.edge_bins.num_bins = 32;
  const nlohmann::json j =
      nlohmann::json::parse(TrainingReportJson(s, {1, 2}, {4}, sample, learn));
  EXPECT_EQ(j["samples"]["edge"][1], (nlohmann::json{{"scale", 2.0}, {"num_on", 5}, {"num_off", 6}}));
  EXPECT_EQ(j["samples"]["ridge"][0]["num_off"], 8);
  ASSERT_EQ(j["samples"]["flow"].size(), 2u);
  // The flow's counts are those LearnModel learns from: wrong motion mixed
  // into the on samples, the three off sources together.
  EXPECT_EQ(j["samples"]["flow"][1]["num_on"], FlowOnSamples(s, 1, 0.2).size());
  EXPECT_NE(j["samples"]["flow"][1]["num_on"], 20);
  EXPECT_EQ(j["samples"]["flow"][0]["num_off"], 11 + 12 + 13);
  EXPECT_EQ(j["samples"]["flow"][1]["num_off"], 21 + 23);
  EXPECT_EQ(j["flow_off_sources"][1], (nlohmann::json{{"level", 1},
                                                      {"wrong_motion", 21},
                                                      {"static_video", 0},
                                                      {"sequence_background", 23}}));
  const nlohmann::json& stats = j["signed_edge"]["statistics"];
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[0]["count"], 4);
  EXPECT_DOUBLE_EQ(stats[0]["fraction_positive"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(stats[1]["fraction_positive"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(stats[1]["mean"].get<double>(), -1.25);
  EXPECT_EQ(j["signed_edge"]["decision"], "absolute");
  const std::string reason = j["signed_edge"]["reason"];
  EXPECT_NE(reason.find("sigma 1: 0.750 positive"), std::string::npos) << reason;
  EXPECT_NE(reason.find("; sigma 2: 0.250 positive"), std::string::npos) << reason;
  EXPECT_EQ(j["options"]["limb_sampling"]["spacing_px"], 3.0);
  EXPECT_EQ(j["options"]["edge_bins"]["num_bins"], 32);
  EXPECT_EQ(j["options"]["flow_bins"]["min"], -255.0);
  EXPECT_EQ(j["options"]["smoothing"]["pseudo_count"], learn.smoothing.pseudo_count);
}

TEST(CollectLabelledImageSamples, TheLimbsOfTheJointsFromTheImagesStream) {
  const body::BodyModel model =
      io::ReadBodyModel(testing::SourceDir() / "models/body/sidenbladh.yaml");
  cv::Mat image(160, 160, CV_32F, cv::Scalar(60));
  cv::line(image, {80, 30}, {80, 130}, cv::Scalar(200), 16);
  cv::GaussianBlur(image, image, cv::Size(), 1.0);
  image::FeatureOptions options;
  options.sigmas = {1, 2, 4};
  options.ridge_sigmas = {2, 4, 8};
  options.second_order = false;
  const image::FrameFeatures frame = image::ComputeFrameFeatures(image, options);
  const JointPositions2d joints = {{"right_hip", {80, 30}}, {"right_knee", {80, 130}}};
  const TrainingSamples s =
      CollectLabelledImageSamples(frame, joints, model, {}, SampleOptions{}, 9, 12);
  EXPECT_EQ(s.num_limbs, 1);  // the right thigh
  std::vector<Limb2d> limbs;
  for (const NamedLimb& l : LspLimbs(joints, model, {})) limbs.push_back(l.limb);
  Rng rng(9, {1, 12});
  const TrainingSamples expected = CollectImageSamples(frame, limbs, SampleOptions{}, rng);
  EXPECT_EQ(s.edge_on, expected.edge_on);
  EXPECT_EQ(s.edge_off, expected.edge_off);
  EXPECT_EQ(s.ridge_off, expected.ridge_off);
  EXPECT_NE(CollectLabelledImageSamples(frame, joints, model, {}, SampleOptions{}, 9, 13).edge_off,
            s.edge_off);
}

TEST(CollectSequenceFlowSamples, FlowSamplesThenStaticDifferencesInProportion) {
  const testing::WalkingScene scene = testing::MakeWalkingScene(3);
  const auto pyramid = [&](int t) {
    cv::Mat g;
    cv::cvtColor(scene.frames[t], g, cv::COLOR_BGR2GRAY);
    return image::GreyPyramid(g, 2, 1.0);
  };
  image::FrameFeatures frame;
  frame.image_size = scene.frames[2].size();
  frame.levels = pyramid(2);
  frame.previous_levels = pyramid(1);
  const std::vector<std::vector<cv::Mat>> statics = {pyramid(0), pyramid(1)};
  FlowSampleOptions options;
  options.static_per_on = 0.5;
  TrainingSamples s;
  CollectSequenceFlowSamples(scene.camera, scene.model, scene.poses[2].values(),
                             scene.poses[1].values(), frame, statics, options, 3, 1, 2, &s);
  ASSERT_EQ(s.flow_on.size(), 2u);
  ASSERT_GT(s.flow_on[0].size(), 50u);
  ASSERT_EQ(s.flow_off_static.size(), 2u);
  EXPECT_EQ(s.flow_off_static[0].size(),
            static_cast<size_t>(std::lround(0.5 * static_cast<double>(s.flow_on[0].size()))));
  // The same draws as the library's steps on the stream {2, sequence, row}.
  TrainingSamples expected;
  Rng rng(3, {2, 1, 2});
  CollectFlowSamples(scene.camera, scene.model, scene.poses[2].values(), scene.poses[1].values(),
                     frame, FlowCueOptions{}, options, rng, &expected);
  EXPECT_EQ(s.flow_on, expected.flow_on);
  EXPECT_EQ(s.flow_off_wrong_motion, expected.flow_off_wrong_motion);
  TrainingSamples other;
  CollectSequenceFlowSamples(scene.camera, scene.model, scene.poses[2].values(),
                             scene.poses[1].values(), frame, statics, options, 3, 1, 3, &other);
  EXPECT_NE(other.flow_off_wrong_motion, s.flow_off_wrong_motion);
}

}  // namespace
}  // namespace conetrack::likelihood
