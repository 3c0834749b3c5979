// End-to-end: `conetrack bench --json` reports every figure, positive and
// finite, with the evaluation counts the tracker's partitioned layers imply.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "testing/testing.h"

namespace conetrack {
namespace {

using nlohmann::json;

class BenchCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // stdout only (the JSON); progress goes to stderr.
    result_ = new testing::CommandResult(testing::RunCommand(
        testing::ConetrackCommand("--log-level warn bench --json --particles-list 50 --frames 3 "
                                  "--min-time 0.05 --eval-particles 500") +
        " 2>/dev/null"));
  }
  static void TearDownTestSuite() { delete result_; }
  static json Parsed() {
    EXPECT_EQ(result_->exit_code, 0) << result_->output;
    return json::parse(result_->output, nullptr, /*allow_exceptions=*/false);
  }
  static testing::CommandResult* result_;
};
testing::CommandResult* BenchCommand::result_ = nullptr;

void ExpectPositiveFinite(const json& object, const std::string& key) {
  ASSERT_TRUE(object.contains(key)) << key << " in " << object.dump();
  ASSERT_TRUE(object[key].is_number()) << key << " in " << object.dump();
  const double value = object[key].get<double>();
  EXPECT_TRUE(std::isfinite(value) && value > 0) << key << " = " << value;
}

TEST_F(BenchCommand, PrintsOneJsonObjectWithTheMachine) {
  const json r = Parsed();
  ASSERT_FALSE(r.is_discarded()) << result_->output;
  ASSERT_TRUE(r.is_object());
  EXPECT_FALSE(r["conetrack_version"].get<std::string>().empty());
  EXPECT_EQ(r["date_utc"].get<std::string>().size(), 20u) << r["date_utc"];  // YYYY-MM-DDTHH:MM:SSZ
  for (const char* key : {"hardware_threads", "omp_max_threads", "threads_used"})
    ExpectPositiveFinite(r["machine"], key);
  EXPECT_EQ(r["scene"]["width"], 640);
  EXPECT_EQ(r["scene"]["height"], 480);
  EXPECT_EQ(r["scene"]["frames"], 3);
}

TEST_F(BenchCommand, LikelihoodRatesArePositive) {
  const json r = Parsed();
  ASSERT_FALSE(r.is_discarded()) << result_->output;
  for (const json& l : {r["likelihood"], r["likelihood"]["likelihood_only"]}) {
    for (const char* key : {"evaluations", "samples", "seconds", "evals_per_s",
                            "mean_samples_per_eval", "ns_per_sample", "ns_per_sample_per_thread"})
      ExpectPositiveFinite(l, key);
    EXPECT_GT(l["mean_samples_per_eval"].get<double>(), 100.0);
    EXPECT_GE(l["seconds"].get<double>(), 0.05);
    EXPECT_EQ(l["evaluations"].get<int64_t>() % 500, 0);
  }
  EXPECT_EQ(r["likelihood"]["particles"], 500);  // --eval-particles
}

TEST_F(BenchCommand, FeatureTimesArePositive) {
  const json r = Parsed();
  ASSERT_FALSE(r.is_discarded()) << result_->output;
  const json& f = r["features"];
  ExpectPositiveFinite(f, "roi_ms");
  ExpectPositiveFinite(f, "whole_image_ms");
  ASSERT_EQ(f["roi"].size(), 4u);
  EXPECT_GT(f["roi"][2].get<int>(), 0);
  EXPECT_GT(f["roi"][3].get<int>(), 0);
  EXPECT_LE(f["roi"][2].get<int>() * f["roi"][3].get<int>(), 640 * 480);
}

TEST_F(BenchCommand, TrackerEvaluatesParticlesTimesLayers) {
  const json r = Parsed();
  ASSERT_FALSE(r.is_discarded()) << result_->output;
  ASSERT_EQ(r["tracker"].size(), 1u);
  const json& t = r["tracker"][0];
  for (const char* key : {"step_ms_mean", "step_ms_max", "features_ms_mean", "particles_ms_mean",
                          "mean_samples_per_eval", "peak_rss_kb"})
    ExpectPositiveFinite(t, key);
  EXPECT_GT(t["mean_samples_per_eval"].get<double>(), 100.0);
  EXPECT_GE(t["step_ms_max"].get<double>(), t["step_ms_mean"].get<double>());
  EXPECT_EQ(t["particles"], 50);
  const int passes = r["scene"]["partition_passes"];
  const int layers = t["layers_per_frame"];
  EXPECT_EQ(layers, passes * 6 + 1);  // six partitions of the 25-DOF body
  // Frame 0 weighs the particles once (they sit at the initial pose); every
  // later frame once per layer.
  EXPECT_EQ(t["first_frame_evaluations"], 50);
  EXPECT_EQ(t["evaluations_per_frame"], 50 * layers);
  EXPECT_TRUE(t["evaluations_constant"].get<bool>());
  // Re-initialisation is off by default: no search, every frame an "other".
  EXPECT_EQ(t["reinit_frames"], 0);
  EXPECT_EQ(t["reinit_searches"], 0);
  EXPECT_TRUE(t["reinit_frame_ms_mean"].is_null());
  EXPECT_DOUBLE_EQ(t["other_frame_ms_mean"].get<double>(), t["step_ms_mean"].get<double>());
  EXPECT_EQ(t["timed_frames"], 2);
}

TEST_F(BenchCommand, ReportsTheTargets) {
  const json r = Parsed();
  ASSERT_FALSE(r.is_discarded()) << result_->output;
  for (const char* key : {"evals_per_s", "ns_per_sample"}) {
    ASSERT_TRUE(r["targets"].contains(key)) << key;
    ExpectPositiveFinite(r["targets"][key], "target");
    ExpectPositiveFinite(r["targets"][key], "value");
    EXPECT_TRUE(r["targets"][key]["met"].is_boolean());
  }
  EXPECT_FALSE(r["targets"].contains("frame_ms_at_1000"));  // no run at 1000 particles
  EXPECT_FALSE(r.contains("memory"));                       // --memory-frames 0
}

TEST(BenchCommandHelp, ExplainsTheFiguresAndTargets) {
  const testing::CommandResult help =
      testing::RunCommand(testing::ConetrackCommand("bench --help"));
  ASSERT_EQ(help.exit_code, 0) << help.output;
  for (const char* text : {"evals/s", "ns/sample", "250,000", "33 ms", "5 ns", "--memory-frames",
                           "VmHWM", "--min-time", "--particles-list"})
    EXPECT_NE(help.output.find(text), std::string::npos) << text << "\n" << help.output;
}

// `bench --json` of `frames` frames at 40 particles with --config `config`
// and the placeholder edge given as flags; discarded JSON (and a failure)
// when it does not run.
json BenchWithConfig(const std::filesystem::path& config, int frames) {
  const testing::CommandResult out = testing::RunCommand(
      testing::ConetrackCommand("--log-level warn bench --json --particles-list 40 --frames " +
                                std::to_string(frames) +
                                " --min-time 0.02 --eval-particles 200 --cues edge "
                                "--likelihood-model placeholder --config " +
                                testing::Quoted(config)) +
      " 2>/dev/null");
  EXPECT_EQ(out.exit_code, 0) << out.output;
  json r = json::parse(out.output, nullptr, /*allow_exceptions=*/false);
  EXPECT_FALSE(r.is_discarded()) << out.output;
  return r;
}

// --config sets the body, the prior and the annealing of every figure, and
// --cues / --likelihood-model given override its likelihood: the bench then
// measures the run the file describes.
TEST(BenchCommandConfig, ConfigSetsTheRunAndLikelihoodFlagsOverrideIt) {
  const testing::TempDir dir;
  testing::WriteTextFile(dir / "run.yaml",
                         "body: " + (testing::SourceDir() / "models/body/sidenbladh.yaml").string() +
                             "\nprior: example\npartition_passes: 1\ncues: edge,ridge\n"
                             "likelihood_model: default\n");
  const json r = BenchWithConfig(dir / "run.yaml", 3);
  ASSERT_FALSE(r.is_discarded());
  EXPECT_EQ(r["scene"]["parts"], 14);  // the file's body: with hands and feet
  EXPECT_EQ(r["scene"]["dofs"], 25);
  EXPECT_EQ(r["scene"]["prior"], "example");
  EXPECT_EQ(r["scene"]["partition_passes"], 1);
  EXPECT_EQ(r["scene"]["likelihood_model"], "placeholder");  // the flag's
  EXPECT_EQ(r["likelihood"]["cues"], json::array({"edge"}));  // the flag's
  ASSERT_EQ(r["tracker"].size(), 1u);
  EXPECT_EQ(r["tracker"][0]["layers_per_frame"], 7);  // 1 pass x 6 partitions + 1
  EXPECT_EQ(r["tracker"][0]["evaluations_per_frame"], 40 * 7);
}

// `body: ground-truth` is the walk's own body, hands and feet included; the
// default leaves them out.
TEST(BenchCommandConfig, GroundTruthBodyIsTheWalksWholeBody) {
  const testing::TempDir dir;
  for (const auto& [body, parts] : {std::pair<std::string, int>{"ground-truth", 14}, {"", 10}}) {
    testing::WriteTextFile(dir / "run.yaml", "body: \"" + body + "\"\npartition_passes: 1\n");
    const json r = BenchWithConfig(dir / "run.yaml", 2);
    ASSERT_FALSE(r.is_discarded()) << body;
    EXPECT_EQ(r["scene"]["parts"], parts) << body;
    EXPECT_EQ(r["scene"]["dofs"], 25) << body;
  }
}

// The walk is the shipped body's: a configured body with other DOFs is an
// input error naming the configuration.
TEST(BenchCommandConfig, RejectsABodyWithOtherDofs) {
  const testing::TempDir dir;
  std::ifstream shipped(testing::SourceDir() / "models/body/sidenbladh.yaml");
  std::string body, line;
  while (std::getline(shipped, line))
    if (line.find("neck_twist") == std::string::npos) body += line + "\n";
  testing::WriteTextFile(dir / "body.yaml", body);
  testing::WriteTextFile(dir / "run.yaml", "body: " + (dir / "body.yaml").string() + "\n");
  const testing::CommandResult r = testing::RunCommand(testing::ConetrackCommand(
      "bench --frames 2 --config " + testing::Quoted(dir / "run.yaml")));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("run.yaml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("other DOFs"), std::string::npos) << r.output;
}

TEST(BenchCommandErrors, RejectsTooFewFrames) {
  const testing::CommandResult r =
      testing::RunCommand(testing::ConetrackCommand("bench --frames 1"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--frames"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace conetrack
