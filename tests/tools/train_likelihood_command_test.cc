// End-to-end: `conetrack train-likelihood` on LSPET images, and its errors
// on bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "conetrack/io/likelihood_model_io.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::Quoted;
using testing::RunCommand;
using testing::TempDir;

// stdout only.
testing::CommandResult Stdout(const std::string& args) {
  return RunCommand("{ " + testing::ConetrackCommand(args) + " 2>/dev/null; }");
}

// Expects exit code 1 and exactly one line "conetrack train-likelihood:
// error: ..." containing every string of `expected`.
void ExpectError(const std::string& args, const std::vector<std::string>& expected) {
  const auto r = RunCommand(testing::ConetrackCommand("train-likelihood " + args) + " 2>&1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_EQ(r.output.rfind("conetrack train-likelihood: error: ", 0), 0u) << r.output;
  for (const auto& e : expected) EXPECT_NE(r.output.find(e), std::string::npos) << r.output;
}

TEST(TrainLikelihoodCommand, SharedDataTrainsEdgeAndRidgeOn40Images) {
  CONETRACK_REQUIRE_DATA(labels, "images/lspet/joints.csv");
  TempDir dir;
  const auto r = Stdout("train-likelihood --labels " + Quoted(labels) +
                        " --first 1 --count 40 --edge-sigmas 1,2 --ridge-sigmas 4,8 --refine-width"
                        " --seed 3 --json --out " +
                        Quoted(dir / "m.h5") + " --plots " + Quoted(dir / "plots"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["num_images"], 40);
  EXPECT_GT(j["num_limbs"].get<int>(), 100);  // most of the 8 limbs of 40 images
  EXPECT_LE(j["num_limbs"].get<int>(), 320);
  EXPECT_EQ(j["image_range"]["first"], 1);
  EXPECT_EQ(j["image_range"]["last"], 40);
  EXPECT_EQ(j["signed_edge"]["decision"], "absolute");
  ASSERT_EQ(j["signed_edge"]["statistics"].size(), 2u);

  const likelihood::LikelihoodModel model = io::ReadLikelihoodModel(dir / "m.h5");
  EXPECT_EQ(model.Scales("edge"), (std::vector<double>{1, 2}));
  EXPECT_EQ(model.Scales("ridge"), (std::vector<double>{4, 8}));
  EXPECT_TRUE(model.Scales("flow").empty());  // no --sequences
  const nlohmann::json manifest = nlohmann::json::parse(model.manifest_json);
  EXPECT_EQ(manifest["num_images"], 40);
  ASSERT_EQ(manifest["samples"]["edge"].size(), 2u);
  for (const auto& s : manifest["samples"]["edge"]) {
    const likelihood::CueHistogram* h = model.Find("edge", s["scale"].get<double>());
    ASSERT_NE(h, nullptr);
    EXPECT_GT(s["num_on"].get<int>(), 1000);
    EXPECT_EQ(s["num_off"], s["num_on"]);  // one off sample per on sample
    EXPECT_DOUBLE_EQ(h->count_on.sum(), s["num_on"].get<double>());
    // Strong gradients are likelier on a limb boundary than anywhere.
    EXPECT_GT(h->LogRatio(60), 0.5);
    EXPECT_LT(h->LogRatio(0.5), 0.0);
  }
  int ridge_on = 0;
  for (const auto& s : manifest["samples"]["ridge"]) ridge_on += s["num_on"].get<int>();
  EXPECT_GT(ridge_on, 500);
  EXPECT_NE(manifest["command_line"].get<std::string>().find("--count 40"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "plots" / "edge.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "plots" / "ridge.png"));
  EXPECT_GT(std::filesystem::file_size(dir / "plots" / "edge.png"), 10000u);
}

// Flow from a short synthetic sequence: histograms at levels 0 and 1, with
// on samples from the true motion and off samples from both sources.
TEST(TrainLikelihoodCommand, SharedDataFlowFromASyntheticSequence) {
  CONETRACK_REQUIRE_DATA(labels, "images/lspet/joints.csv");
  CONETRACK_REQUIRE_DATA(video, "video/vtest.avi");
  TempDir dir;
  const auto synth = Stdout("synth --frames 4 --out " + Quoted(dir / "seq"));
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  const auto r = Stdout("train-likelihood --labels " + Quoted(labels) + " --count 5 --sequences " +
                        Quoted(dir / "seq") + " --static-video " + Quoted(video) +
                        " --flow-levels 2 --json --out " + Quoted(dir / "m.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["num_flow_frames"], 3);  // frames 1, 2, 3 of 0..3
  ASSERT_EQ(j["sequences"].size(), 1u);
  ASSERT_EQ(j["flow_off_sources"].size(), 2u);
  for (const auto& level : j["flow_off_sources"]) {
    EXPECT_GT(level["wrong_motion"].get<int>(), 50);
    EXPECT_GT(level["static_video"].get<int>(), 50);
  }
  const likelihood::LikelihoodModel model = io::ReadLikelihoodModel(dir / "m.h5");
  EXPECT_EQ(model.Scales("flow"), (std::vector<double>{0, 1}));
  const likelihood::CueHistogram* flow = model.Find("flow", 0);
  ASSERT_NE(flow, nullptr);
  EXPECT_GT(flow->count_on.sum(), 100);
  EXPECT_DOUBLE_EQ(flow->bin_edges.front(), -255.0);
  // Large differences are the wrong motion's, not the true one's.
  EXPECT_LT(flow->LogRatio(100), -1.0);

  // A static scene's pixels repeat exactly from frame to frame, which made
  // the same-point differences pile up at 0 and an exact match score below
  // one off by the render's noise; carried by a wrong motion
  // (--flow-static-shift), they are what the cue computes off the body, and
  // an exact match is evidence for it.
  EXPECT_LT(flow->LogRatio(0.1), flow->LogRatio(2.5));
  const auto shifted =
      Stdout("train-likelihood --labels " + Quoted(labels) + " --count 5 --sequences " +
             Quoted(dir / "seq") + " --static-video " + Quoted(video) +
             " --flow-levels 2 --flow-static-shift 10 --json --out " + Quoted(dir / "shifted.h5"));
  ASSERT_EQ(shifted.exit_code, 0) << shifted.output;
  EXPECT_EQ(nlohmann::json::parse(shifted.output)["options"]["flow_static_shift_px"], 10.0);
  const likelihood::LikelihoodModel shifted_model = io::ReadLikelihoodModel(dir / "shifted.h5");
  const likelihood::CueHistogram* shifted_flow = shifted_model.Find("flow", 0);
  ASSERT_NE(shifted_flow, nullptr);
  EXPECT_GT(shifted_flow->LogRatio(0.1), shifted_flow->LogRatio(2.5));
  EXPECT_GT(shifted_flow->LogRatio(0.1), 0.5);
  // --flow-static-per-on 0: the wrong-motion off samples only.
  const auto no_static = Stdout(
      "train-likelihood --labels " + Quoted(labels) + " --count 5 --sequences " +
      Quoted(dir / "seq") + " --static-video " + Quoted(video) +
      " --flow-levels 2 --flow-static-per-on 0 --json --out " + Quoted(dir / "no_static.h5"));
  ASSERT_EQ(no_static.exit_code, 0) << no_static.output;
  // Named: a range-for over a member of a temporary would read freed memory.
  const nlohmann::json no_static_json = nlohmann::json::parse(no_static.output);
  for (const auto& level : no_static_json["flow_off_sources"]) {
    EXPECT_EQ(level["static_video"].get<int>(), 0);
    EXPECT_GT(level["wrong_motion"].get<int>(), 50);
  }
  // --flow-background-per-on 1: as many off samples again from the
  // sequence's own background, where a limb left on it in both frames gets
  // the render's noise: a small difference becomes weaker evidence of a limb.
  const auto background =
      Stdout("train-likelihood --labels " + Quoted(labels) + " --count 5 --sequences " +
             Quoted(dir / "seq") + " --static-video " + Quoted(video) +
             " --flow-levels 2 --flow-background-per-on 1 --json --out " + Quoted(dir / "bg.h5"));
  ASSERT_EQ(background.exit_code, 0) << background.output;
  const nlohmann::json background_json = nlohmann::json::parse(background.output);
  EXPECT_EQ(background_json["options"]["flow_background_per_on"], 1.0);
  for (const auto& level : background_json["flow_off_sources"]) {
    EXPECT_GT(level["sequence_background"].get<int>(), 50);
    EXPECT_GT(level["static_video"].get<int>(), 50);
  }
  const likelihood::LikelihoodModel background_model = io::ReadLikelihoodModel(dir / "bg.h5");
  const likelihood::CueHistogram* background_flow = background_model.Find("flow", 0);
  ASSERT_NE(background_flow, nullptr);
  EXPECT_DOUBLE_EQ(background_flow->count_on.sum(), flow->count_on.sum());
  EXPECT_GT(background_flow->count_off.sum(), flow->count_off.sum() + 100);
  EXPECT_LT(background_flow->LogRatio(0.5), flow->LogRatio(0.5) - 0.2);
  for (const auto& level : j["flow_off_sources"]) EXPECT_EQ(level["sequence_background"], 0);
  // A bad flow option: exit code 1 and an error naming it.
  const auto expect_error = [&](const std::string& option, const std::string& message) {
    const auto r = RunCommand(testing::ConetrackCommand("train-likelihood --labels " +
                                                        Quoted(labels) + " --count 2 " + option +
                                                        " --out " + Quoted(dir / "bad.h5")) +
                              " 2>&1");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  };
  expect_error("--flow-background-per-on -1", "--flow-background-per-on must be >= 0");
  expect_error("--flow-on-outliers 1", "--flow-on-outliers must be in [0, 1) (got 1)");
  expect_error("--flow-static-shift -1", "--flow-static-shift must be >= 0");

  const auto missing =
      RunCommand(testing::ConetrackCommand("train-likelihood --labels " + Quoted(labels) +
                                           " --count 2 --sequences " + Quoted(dir / "nope") +
                                           " --out " + Quoted(dir / "m2.h5")) +
                 " 2>&1");
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("nope/groundtruth.h5"), std::string::npos) << missing.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "m2.h5"));
}

TEST(TrainLikelihoodCommand, MissingLabelsFile) {
  TempDir dir;
  ExpectError("--labels " + Quoted(dir / "nope.csv") + " --out " + Quoted(dir / "m.h5"),
              {"nope.csv"});
  EXPECT_FALSE(std::filesystem::exists(dir / "m.h5"));
}

TEST(TrainLikelihoodCommand, SharedDataCountBeyondTheLabels) {
  CONETRACK_REQUIRE_DATA(labels, "images/lspet/joints.csv");
  TempDir dir;
  ExpectError(
      "--labels " + Quoted(labels) + " --first 2990 --count 20 --out " + Quoted(dir / "m.h5"),
      {"joints.csv", "--first 2990 --count 20", "images 2990..3009", "labels 3000 images"});
  EXPECT_FALSE(std::filesystem::exists(dir / "m.h5"));
}

TEST(TrainLikelihoodCommand, SharedDataBadSigmas) {
  CONETRACK_REQUIRE_DATA(labels, "images/lspet/joints.csv");
  TempDir dir;
  ExpectError(
      "--labels " + Quoted(labels) + " --count 2 --edge-sigmas 1,0 --out " + Quoted(dir / "m.h5"),
      {"--edge-sigmas", "(0, 256]", "got 0"});
  ExpectError(
      "--labels " + Quoted(labels) + " --count 2 --ridge-sigmas -2 --out " + Quoted(dir / "m.h5"),
      {"--ridge-sigmas", "got -2"});
}

TEST(TrainLikelihoodCommand, BadLabelsRow) {
  TempDir dir;
  testing::WriteTextFile(dir / "bad.csv", "image,joint,x,y,visible\nim1.jpg,right_ankle,1,2\n");
  ExpectError("--labels " + Quoted(dir / "bad.csv") + " --count 1 --out " + Quoted(dir / "m.h5"),
              {"bad.csv:2"});
}

}  // namespace
}  // namespace conetrack
