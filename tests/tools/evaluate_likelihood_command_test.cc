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

}  // namespace
}  // namespace conetrack
