// End-to-end: `conetrack export` writes BVH, CSV and JSON that agree with the
// motion they came from.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "conetrack/io/ground_truth.h"
#include "conetrack/io/results.h"
#include "conetrack/mocap/animation_file.h"
#include "conetrack/mocap/bvh.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::RunCommand;
using testing::TempDir;

// Each of the 15 joints is one of the BVH's points (a part's origin or end)
// to 0.1 mm, in every frame.
void ExpectBvhHoldsTheJoints(const std::filesystem::path& bvh, const std::vector<body::Joints3d>& joints) {
  const mocap::JointTrajectories points = mocap::ToJointTrajectories(mocap::ReadBvh(bvh));
  ASSERT_EQ(points.NumFrames(), static_cast<int>(joints.size()));
  for (int f = 0; f < points.NumFrames(); ++f) {
    for (int j = 0; j < body::kNumJoints; ++j) {
      double nearest = 1e300;
      for (int k = 0; k < points.NumJoints(); ++k)
        nearest = std::min(nearest, (points.frames[f].col(k) - joints[f].col(j)).norm());
      EXPECT_LT(nearest, 0.1) << "frame " << f << " joint " << body::kJointNames[j];
    }
  }
}

class ExportCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto r = RunCommand(testing::ConetrackCommand(
        "synth --out " + testing::Quoted(dir_->path()) + " --frames 5 --supersampling 1"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
};
TempDir* ExportCommand::dir_ = nullptr;

TEST_F(ExportCommand, BvhReproducesTheGroundTruthJoints) {
  const auto bvh = dir_->path() / "walk.bvh";
  const auto r = RunCommand(testing::ConetrackCommand(
      "export " + testing::Quoted(dir_->path() / "groundtruth.h5") + " --bvh " + testing::Quoted(bvh)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const io::GroundTruth gt = io::ReadGroundTruth(dir_->path() / "groundtruth.h5");
  ASSERT_EQ(gt.NumFrames(), 5);
  ExpectBvhHoldsTheJoints(bvh, gt.joints3d);
}

TEST_F(ExportCommand, CsvAndJsonHoldEveryFrameDofAndJoint) {
  const auto csv = dir_->path() / "walk.csv", json = dir_->path() / "walk.json";
  const auto r = RunCommand(testing::ConetrackCommand("export " +
                                                      testing::Quoted(dir_->path() / "groundtruth.h5") +
                                                      " --csv " + testing::Quoted(csv) + " --json " +
                                                      testing::Quoted(json)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const io::GroundTruth gt = io::ReadGroundTruth(dir_->path() / "groundtruth.h5");
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(std::count(header.begin(), header.end(), ',') + 1, 2 + 25 + 15 * 5);
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 5);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(json));
  ASSERT_EQ(j["frames"].size(), 5u);
  EXPECT_EQ(j["dof_names"].size(), 25u);
  EXPECT_NEAR(j["frames"][3]["joints3d"][10][2].get<double>(), gt.joints3d[3](2, 10), 1e-9);
  EXPECT_NEAR(j["frames"][2]["pose"][1].get<double>(), gt.poses(2, 1), 1e-9);
}

// A tracking run's mean estimates export as well; the BVH joints are the
// results' joints.
TEST_F(ExportCommand, ResultsOfATrackingRunExportToBvh) {
  const auto results = dir_->path() / "results.h5", bvh = dir_->path() / "tracked.bvh";
  auto r = RunCommand(testing::ConetrackCommand(
      "track " + testing::Quoted(dir_->path() / "video.avi") + " --camera " +
      testing::Quoted(dir_->path() / "camera.yaml") + " --init " +
      testing::Quoted(dir_->path() / "groundtruth.h5") + " --particles 20 --frames 3 --out " +
      testing::Quoted(results)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunCommand(testing::ConetrackCommand("export " + testing::Quoted(results) + " --bvh " +
                                           testing::Quoted(bvh)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const io::Results tracked = io::ReadResults(results);
  ASSERT_EQ(tracked.NumFrames(), 3);
  ExpectBvhHoldsTheJoints(bvh, tracked.joints3d);
}

TEST_F(ExportCommand, NoOutputOrAMissingFileIsAOneLineError) {
  auto r = RunCommand(testing::ConetrackCommand("export " + testing::Quoted(dir_->path() / "groundtruth.h5")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("nothing to write"), std::string::npos) << r.output;
  r = RunCommand(testing::ConetrackCommand("export /nonexistent.h5 --bvh " +
                                           testing::Quoted(dir_->path() / "x.bvh")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent.h5: file does not exist"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace conetrack
