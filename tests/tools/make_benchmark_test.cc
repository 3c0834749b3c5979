// scripts/make_benchmark.sh on one short sequence: it renders the motion
// capture through the retargeted body and describes it in the manifest.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "conetrack/io/ground_truth.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

TEST(MakeBenchmark, BuildsASequenceAndItsManifest) {
  CONETRACK_REQUIRE_DATA(jog, "mocap/cmu_amc/35/jog30_16.amc");
  CONETRACK_REQUIRE_DATA(lspet, "images/lspet/joints.csv");
  testing::TempDir out;
  const std::string command = "CONETRACK_BIN=" + testing::Quoted(testing::ConetrackBinary()) +
                              " CONETRACK_DATA=" + testing::Quoted(testing::DataDir()) +
                              " BENCHMARK_ONLY=jog_s35_az0 bash " +
                              testing::Quoted(testing::SourceDir() / "scripts/make_benchmark.sh") + " " +
                              testing::Quoted(out.path());
  const auto r = testing::RunCommand(command);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(out.path() / "manifest.json"));
  EXPECT_EQ(manifest["format"], "conetrack.benchmark");
  ASSERT_EQ(manifest["sequences"].size(), 1u);
  const auto& seq = manifest["sequences"][0];
  EXPECT_EQ(seq["name"], "jog_s35_az0");
  EXPECT_EQ(seq["motion_type"], "jogging");
  EXPECT_DOUBLE_EQ(seq["fps"].get<double>(), 30.0);
  // jog30_16 has 42 frames at 30 Hz (shared/data/README.md), all rendered.
  EXPECT_EQ(seq["frames"], 42);
  EXPECT_LT(seq["retarget_residual_mm"]["mean"].get<double>(), 10.0);
  // A jogger's root turns little; a glitch would turn it at thousands of degrees/s.
  EXPECT_GT(seq["largest_root_turn"]["degrees_per_s"].get<double>(), 10.0);
  EXPECT_LT(seq["largest_root_turn"]["degrees_per_s"].get<double>(), 720.0);
  const io::GroundTruth gt = io::ReadGroundTruth(out.path() / seq["groundtruth"].get<std::string>());
  EXPECT_TRUE(gt.complete());
  EXPECT_EQ(gt.NumFrames(), 42);
  EXPECT_TRUE(std::filesystem::exists(out.path() / seq["video"].get<std::string>()));
  // A jog moves: the pelvis travels about 3 m/s x 1.4 s.
  const double travelled = (gt.joints3d.back().col(0) - gt.joints3d.front().col(0)).norm();
  EXPECT_GT(travelled, 3000.0);
  EXPECT_LT(travelled, 5500.0);
}

TEST(MakeBenchmark, AFilterMatchingNothingIsAnError) {
  testing::TempDir out;
  const auto r = testing::RunCommand("CONETRACK_BIN=" + testing::Quoted(testing::ConetrackBinary()) +
                                     " BENCHMARK_ONLY=no_such_sequence bash " +
                                     testing::Quoted(testing::SourceDir() / "scripts/make_benchmark.sh") +
                                     " " + testing::Quoted(out.path()));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("no sequence matches"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace conetrack
