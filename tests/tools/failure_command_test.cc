// End-to-end: `conetrack track --reinit detect` records the failure
// detector's judgements, `train-failure` fits a model to such runs and
// `evaluate-failure` judges it; bad input fails with one line.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "conetrack/io/failure_model_io.h"
#include "conetrack/io/results.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::Quoted;
using testing::RunCommand;
using testing::TempDir;

constexpr int kFrames = 12;

class FailureCommands : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const testing::CommandResult synth = RunCommand(testing::ConetrackCommand(
        "synth --out " + Quoted(Seq()) + fmt::format(" --frames {} --supersampling 1", kFrames)));
    ASSERT_EQ(synth.exit_code, 0) << synth.output;
    for (const int seed : {1, 2}) {
      const testing::CommandResult r = RunCommand(Track(Run(seed), seed, "--reinit detect"));
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::filesystem::path Seq() { return dir_->path() / "seq"; }
  static std::filesystem::path Run(int seed) {
    return dir_->path() / ("run" + std::to_string(seed) + ".h5");
  }
  static std::string Track(const std::filesystem::path& out, int seed, const std::string& args) {
    return testing::ConetrackCommand("track " + Quoted(Seq() / "video.avi") + " --camera " +
                                     Quoted(Seq() / "camera.yaml") + " --init " +
                                     Quoted(Seq() / "groundtruth.h5") + " --out " + Quoted(out) +
                                     fmt::format(" --particles 40 --seed {} ", seed) + args);
  }
  // The runs as --results/--truth arguments.
  static std::string Runs() {
    const std::string truth = Quoted(Seq() / "groundtruth.h5");
    return " --results " + Quoted(Run(1)) + " " + Quoted(Run(2)) + " --truth " + truth + " " +
           truth;
  }
  static TempDir* dir_;
};
TempDir* FailureCommands::dir_ = nullptr;

// Detect mode: the arms' features and P(lost) on every frame, the torso and
// legs (not watched) NaN, and no search.
TEST_F(FailureCommands, DetectModeRecordsTheArmsJudgementsAndSearchesNothing) {
  const io::Results r = io::ReadResults(Run(1));
  ASSERT_EQ(r.NumFrames(), kFrames);
  ASSERT_EQ(r.reinit_chains,
            (std::vector<std::string>{"torso", "right_arm", "left_arm", "right_leg", "left_leg"}));
  ASSERT_EQ(r.reinit_features.size(), 8u);
  EXPECT_NE(r.config_yaml.find("mode: detect"), std::string::npos);
  for (int i = 0; i < kFrames; ++i) {
    for (const int c : {0, 3, 4}) {  // torso and legs
      EXPECT_TRUE(r.reinit_feature_rows[i].col(c).array().isNaN().all()) << i << " " << c;
      EXPECT_TRUE(std::isnan(r.reinit_probability(i, c)));
    }
    for (const int c : {1, 2}) {
      EXPECT_TRUE(r.reinit_feature_rows[i].col(c).allFinite()) << i << " " << c;
      EXPECT_GE(r.reinit_probability(i, c), 0.0);
      EXPECT_LE(r.reinit_probability(i, c), 1.0);
    }
    EXPECT_EQ(r.flags[i] & io::kFlagReinitialised, 0);
  }
  EXPECT_TRUE(r.reinit_events.empty());
  // With the detector off there is no /reinit at all, and the run is the
  // same: detecting changes nothing of the tracking.
  ASSERT_EQ(RunCommand(Track(dir_->path() / "off.h5", 1, "--reinit off")).exit_code, 0);
  const io::Results off = io::ReadResults(dir_->path() / "off.h5");
  EXPECT_TRUE(off.reinit_chains.empty());
  EXPECT_EQ(off.mean_poses, r.mean_poses);
  EXPECT_EQ(off.joints3d, r.joints3d);
}

// A sample per watched chain and frame; the model written names its
// features; evaluate-failure on the same runs scores them as the fit did
// (the same samples, the same model: the same AUC); a model read back by
// track (reinit.detector.model) is recorded with its weights.
TEST_F(FailureCommands, TrainThenEvaluateAgreeOnTheTrainingRuns) {
  const auto model = dir_->path() / "failure.h5";
  // 30 mm: on this short clean sequence both labels occur.
  const testing::CommandResult train = RunCommand(testing::ConetrackCommand(
      "train-failure" + Runs() + " --lost-mm 30 --json --out " + Quoted(model)));
  ASSERT_EQ(train.exit_code, 0) << train.output;
  const nlohmann::json t = nlohmann::json::parse(train.output);
  EXPECT_EQ(t["samples"], 2 * 2 * kFrames);
  EXPECT_GT(t["lost"].get<int>(), 0);
  EXPECT_LT(t["lost"].get<int>(), 2 * 2 * kFrames);
  const io::FailureModelFile file = io::ReadFailureModel(model);
  EXPECT_EQ(file.features.size(), 8u);
  EXPECT_EQ(file.lost_mm, 30.0);
  EXPECT_EQ(file.model.bias, t["bias"].get<double>());

  const auto roc = dir_->path() / "roc.png";
  const testing::CommandResult eval =
      RunCommand(testing::ConetrackCommand("evaluate-failure" + Runs() + " --json --model " +
                                           Quoted(model) + " --roc-plot " + Quoted(roc)));
  ASSERT_EQ(eval.exit_code, 0) << eval.output;
  const nlohmann::json e = nlohmann::json::parse(eval.output);
  EXPECT_EQ(e["samples"], t["samples"]);
  EXPECT_EQ(e["lost"], t["lost"]);
  EXPECT_DOUBLE_EQ(e["auc"].get<double>(), t["training_auc"].get<double>());
  EXPECT_EQ(e["per_chain"]["left_arm"]["samples"], 2 * kFrames);
  EXPECT_TRUE(std::filesystem::exists(roc));
  EXPECT_FALSE(std::filesystem::exists(dir_->path() / "roc_roc.json"));

  const auto config = dir_->path() / "model.yaml";
  testing::WriteTextFile(config,
                         "reinit: {mode: detect, detector: {model: " + model.string() + "}}\n");
  ASSERT_EQ(
      RunCommand(Track(dir_->path() / "with_model.h5", 1, "--config " + Quoted(config))).exit_code,
      0);
  const std::string recorded = io::ReadResults(dir_->path() / "with_model.h5").config_yaml;
  EXPECT_NE(recorded.find(fmt::format("bias: {}", file.model.bias)), std::string::npos) << recorded;
}

// `evaluate` counts the searches of a run with re-initialisation: a detector
// that judges every frame lost (threshold ~0, 1 of 1) searches both arms on
// every frame, so it misses no loss, and every frame is either in a loss or
// a false alarm.
TEST_F(FailureCommands, EvaluateCountsTheSearchesAndTheEpisodes) {
  const auto config = dir_->path() / "eager.yaml";
  testing::WriteTextFile(config,
                         "reinit: {mode: auto, detector: {model: none, threshold: 1e-9, "
                         "lost_frames: 1, window: 1, probe_swarm: 0}, "
                         "pso: {swarm_size: 6, generations: 3}}\n");
  const auto run = dir_->path() / "eager.h5";
  const auto overlay = dir_->path() / "eager.mp4";
  ASSERT_EQ(
      RunCommand(Track(run, 1, "--config " + Quoted(config) + " --overlay " + Quoted(overlay)))
          .exit_code,
      0);
  EXPECT_TRUE(std::filesystem::exists(overlay));
  const io::Results r = io::ReadResults(run);
  ASSERT_EQ(r.NumFrames(), kFrames);
  EXPECT_EQ(r.reinit_events.size(), 2u * kFrames);
  const testing::CommandResult e =
      RunCommand("{ " +
                 testing::ConetrackCommand("evaluate " + Quoted(run) + " " +
                                           Quoted(Seq() / "groundtruth.h5") + " --json") +
                 " 2>/dev/null; }");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const nlohmann::json j = nlohmann::json::parse(e.output);
  const nlohmann::json& reinit = j["reinit"];
  EXPECT_EQ(reinit["searches"], 2 * kFrames);
  int64_t evaluations = 0, injected = 0, flagged = 0;
  for (const io::ResultsReinitEvent& ev : r.reinit_events) {
    evaluations += ev.evaluations;
    injected += ev.injected > 0;
  }
  for (const int64_t f : r.flags) flagged += (f & io::kFlagReinitialised) != 0;
  EXPECT_EQ(reinit["search_evaluations"], evaluations);
  EXPECT_EQ(reinit["searches_injected"], injected);
  EXPECT_EQ(reinit["frames_reinitialised"], flagged);
  for (const char* arm : {"left_arm", "right_arm"}) {
    const nlohmann::json& c = reinit["chains"][arm];
    EXPECT_EQ(c["frames_judged_lost"], kFrames) << arm;
    EXPECT_EQ(c["searches"], kFrames) << arm;
    const nlohmann::json& ep = c["episodes"];
    EXPECT_EQ(ep["missed"], 0) << arm;
    EXPECT_EQ(ep["detected"], ep["losses"]) << arm;
    EXPECT_EQ(ep["recovered"].get<int>() + ep["unrecovered"].get<int>(), ep["losses"]) << arm;
    EXPECT_EQ(ep["lost_frames"].get<int>() + ep["false_alarm_frames"].get<int>(), kFrames) << arm;
    EXPECT_EQ(ep["frames_to_recovery"]["count"], ep["recovered"]) << arm;
  }
  EXPECT_FALSE(reinit["chains"].contains("torso"));
  // Without the detector, evaluate says nothing of it.
  const auto off = dir_->path() / "eval_off.h5";
  ASSERT_EQ(RunCommand(Track(off, 1, "--reinit off")).exit_code, 0);
  const testing::CommandResult plain = RunCommand(testing::ConetrackCommand(
      "evaluate " + Quoted(off) + " " + Quoted(Seq() / "groundtruth.h5") + " --json"));
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_EQ(plain.output.find("\"reinit\""), std::string::npos);
}

TEST_F(FailureCommands, BadRunsFailWithOneLine) {
  const auto off = dir_->path() / "plain.h5";
  ASSERT_EQ(RunCommand(Track(off, 1, "--reinit off")).exit_code, 0);
  const testing::CommandResult r = RunCommand(testing::ConetrackCommand(
      "train-failure --results " + Quoted(off) + " --truth " + Quoted(Seq() / "groundtruth.h5") +
      " --out " + Quoted(dir_->path() / "never.h5")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("plain.h5: no /reinit group: track with --reinit detect"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_->path() / "never.h5"));
  const testing::CommandResult counts = RunCommand(
      testing::ConetrackCommand("evaluate-failure --results " + Quoted(Run(1)) + " " +
                                Quoted(Run(2)) + " --truth " + Quoted(Seq() / "groundtruth.h5")));
  EXPECT_EQ(counts.exit_code, 1);
  EXPECT_NE(counts.output.find("--results gives 2 files, --truth 1"), std::string::npos)
      << counts.output;
  const testing::CommandResult missing = RunCommand(testing::ConetrackCommand(
      "evaluate-failure" + Runs() + " --model " + Quoted(dir_->path() / "nope.h5")));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("nope.h5 does not exist"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace conetrack
