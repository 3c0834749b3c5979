// scripts/cue_table.sh on one benchmark walk: the learned likelihood issue's
// claim that the learned models track better than the placeholder edge
// model, checked on a sequence made like the benchmark's (CMU 35_01 walk,
// clothing cut from LSPET photographs, 60 degrees from the side; the shipped
// model never saw it), 500 particles, seeds 1-3.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "testing/testing.h"

namespace conetrack {
namespace {

TEST(CueTable, SharedDataLearnedCuesTrackTheWalkBetterThanThePlaceholderEdge) {
  CONETRACK_REQUIRE_DATA(walk, "mocap/cmu_amc/35/35_01.amc");
  CONETRACK_REQUIRE_DATA(lspet, "images/lspet/joints.csv");
  testing::TempDir out;
  const std::string command =
      "CONETRACK_BIN=" + testing::Quoted(testing::ConetrackBinary()) +
      " CONETRACK_DATA=" + testing::Quoted(testing::DataDir()) +
      " CUE_TABLE_SEQUENCES=walk_s35 CUE_TABLE_PARTICLES=500 CUE_TABLE_SEEDS='1 2 3'"
      " CUE_TABLE_CONFIGS='placeholder_edge learned_edge edge_ridge_flow' bash " +
      testing::Quoted(testing::SourceDir() / "scripts/cue_table.sh") + " " +
      testing::Quoted(out.path());
  const auto r = testing::RunCommand(command);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json runs = nlohmann::json::parse(std::ifstream(out.path() / "results.json"));
  ASSERT_EQ(runs.size(), 9u);
  std::map<std::string, double> mpjpe, error_2d;
  for (const nlohmann::json& run : runs) {
    mpjpe[run["config"]] += run["mpjpe_rr_mm"].get<double>() / 3;
    error_2d[run["config"]] += run["error_2d_px"].get<double>() / 3;
    // The arms' and the other joints' means split the root-relative MPJPE:
    // the 15 joints' mean, over the frames, is the mean of their means.
    const double arms = run["arms_rr_mm"].get<double>();
    const double others = run["other_joints_rr_mm"].get<double>();
    EXPECT_NEAR((4 * arms + 11 * others) / 15, run["mpjpe_rr_mm"].get<double>(), 1e-6);
    EXPECT_GT(arms, 0.0);
  }
  for (const char* learned : {"learned_edge", "edge_ridge_flow"}) {
    EXPECT_LT(mpjpe[learned], mpjpe["placeholder_edge"]) << learned;
    EXPECT_LT(error_2d[learned], error_2d["placeholder_edge"]) << learned;
  }
  std::ifstream table_file(out.path() / "table.md");
  const std::string table(std::istreambuf_iterator<char>(table_file), {});
  EXPECT_NE(table.find("of the arms (elbows and wrists)"), std::string::npos) << table;
  EXPECT_TRUE(std::filesystem::exists(out.path() / "cue_table.png"));
}

}  // namespace
}  // namespace conetrack
