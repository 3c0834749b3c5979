// End-to-end: `conetrack evaluate-likelihood` on a fixed fixture (trained on
// LSPET images 1-300, evaluated on 2501-2600): the learned edge model tells
// true limb placements from perturbed ones better than the placeholder.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::Quoted;
using testing::RunCommand;
using testing::TempDir;

testing::CommandResult Stdout(const std::string& args) {
  return RunCommand("{ " + testing::ConetrackCommand(args) + " 2>/dev/null; }");
}

TEST(EvaluateLikelihoodCommand, SharedDataLearnedEdgeBeatsThePlaceholder) {
  CONETRACK_REQUIRE_DATA(labels, "images/lspet/joints.csv");
  TempDir dir;
  const auto train = Stdout("train-likelihood --labels " + Quoted(labels) +
                            " --first 1 --count 300 --seed 1 --out " + Quoted(dir / "m.h5"));
  ASSERT_EQ(train.exit_code, 0) << train.output;
  const auto r = Stdout("evaluate-likelihood --model " + Quoted(dir / "m.h5") + " --labels " +
                        Quoted(labels) + " --first 2501 --count 100 --seed 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["num_images"], 100);
  EXPECT_EQ(j["perturbations"], 4);
  const int limbs = j["num_limbs"].get<int>();
  EXPECT_GT(limbs, 300);
  for (const char* cue : {"placeholder_edge", "edge", "ridge", "edge+ridge"}) {
    const nlohmann::json& c = j["images"][cue];
    ASSERT_TRUE(c["auc"].is_number()) << cue;
    EXPECT_GE(c["auc"].get<double>(), 0.0) << cue;
    EXPECT_LE(c["auc"].get<double>(), 1.0) << cue;
    EXPECT_EQ(c["pairs"].get<int>(), 4 * limbs) << cue;
  }
  const double learned = j["images"]["edge"]["auc"].get<double>();
  const double placeholder = j["images"]["placeholder_edge"]["auc"].get<double>();
  EXPECT_GT(learned, placeholder);
  EXPECT_GT(learned, 0.6);  // well above chance
  EXPECT_FALSE(j.contains("sequences"));

  // The table names every cue; a model without the file is a one-line error.
  const auto table = Stdout("evaluate-likelihood --model " + Quoted(dir / "m.h5") + " --labels " +
                            Quoted(labels) + " --first 2501 --count 5");
  ASSERT_EQ(table.exit_code, 0) << table.output;
  for (const char* cue : {"placeholder_edge", "edge+ridge"})
    EXPECT_NE(table.output.find(cue), std::string::npos) << table.output;
  const auto missing = RunCommand(testing::ConetrackCommand("evaluate-likelihood --model " +
                                                            Quoted(dir / "none.h5") + " --labels " +
                                                            Quoted(labels)) +
                                  " 2>&1");
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_EQ(missing.output.rfind("conetrack evaluate-likelihood: error: ", 0), 0u)
      << missing.output;
  EXPECT_NE(missing.output.find("none.h5"), std::string::npos) << missing.output;
}

// The 3D cues on a synthetic walk: every cue, the placeholder included,
// scored on the same pairs; placements within half a pixel and a degree of the
// truth are harder to tell from it than the default 5-20 px and 10-30
// degrees, so the AUCs fall; a range with MIN > MAX is refused.
TEST(EvaluateLikelihoodCommand, SharedDataSequenceCuesAndFinerPerturbations) {
  CONETRACK_REQUIRE_DATA(labels, "images/lspet/joints.csv");
  TempDir dir;
  const auto synth = Stdout("synth --frames 8 --out " + Quoted(dir / "seq"));
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  const std::string model = Quoted(testing::SourceDir() / "models" / "likelihood" / "default.h5");
  const std::string common = "evaluate-likelihood --model " + model + " --labels " +
                             Quoted(labels) + " --count 1 --perturbations 6 --sequences " +
                             Quoted(dir / "seq") + " --json";
  const auto coarse = Stdout(common);
  ASSERT_EQ(coarse.exit_code, 0) << coarse.output;
  const auto fine = Stdout(common + " --shift-px 0.2,0.5 --rotate-deg 0.5,1");
  ASSERT_EQ(fine.exit_code, 0) << fine.output;
  const nlohmann::json c = nlohmann::json::parse(coarse.output);
  const nlohmann::json f = nlohmann::json::parse(fine.output);
  EXPECT_EQ(c["shift_px"], nlohmann::json({5.0, 20.0}));
  EXPECT_EQ(f["shift_px"], nlohmann::json({0.2, 0.5}));
  EXPECT_EQ(f["rotate_deg"], nlohmann::json({0.5, 1.0}));
  EXPECT_EQ(f["num_frames"], 7);  // frames 1..7 of 0..7
  double coarse_sum = 0, fine_sum = 0;
  for (const char* cue :
       {"placeholder_edge", "edge", "ridge", "flow", "edge+ridge", "edge+ridge+flow"}) {
    ASSERT_TRUE(f["sequences"][cue]["auc"].is_number()) << cue;
    EXPECT_EQ(f["sequences"][cue]["pairs"], 6 * 7) << cue;
    coarse_sum += c["sequences"][cue]["auc"].get<double>();
    fine_sum += f["sequences"][cue]["auc"].get<double>();
  }
  for (const char* cue : {"placeholder_edge", "edge", "edge+ridge+flow"})
    EXPECT_GE(c["sequences"][cue]["auc"].get<double>(), 0.95) << cue;
  EXPECT_LT(fine_sum, coarse_sum - 0.2);
  EXPECT_GT(f["sequences"]["placeholder_edge"]["auc"].get<double>(), 0.6);

  const auto bad =
      RunCommand(testing::ConetrackCommand("evaluate-likelihood --model " + model + " --labels " +
                                           Quoted(labels) + " --count 1 --shift-px 3,1") +
                 " 2>&1");
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("--shift-px takes MIN,MAX"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace conetrack
