// End-to-end: `conetrack retarget` on the shared CMU walks (BVH and ASF/AMC):
// the report, the ground-truth file it writes, frame-rate conversion and
// one-line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "conetrack/body/kinematics.h"
#include "conetrack/io/ground_truth.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::Quoted;
using testing::RunCommand;
using testing::TempDir;

// The bound on the mean residual of a walk (mm), justified in
// include/conetrack/mocap/retarget.h ("Expected residual").
constexpr double kWalkBoundMm = 10.0;

// stdout only (the progress and log lines go to stderr).
testing::CommandResult RetargetStdout(const std::string& args) {
  return RunCommand("{ " + testing::ConetrackCommand("retarget " + args) + " 2>/dev/null; }");
}

int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(RetargetCommand, BvhWalkWritesTheGroundTruthLayoutAndReportsTheResidual) {
  CONETRACK_REQUIRE_DATA(bvh, "mocap/cmu_bvh/walking_1.bvh");
  TempDir dir;
  const auto out = dir / "walk.h5";
  const auto r = RetargetStdout(Quoted(bvh) + " --out " + Quoted(out) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["input_frames"], 343);
  EXPECT_EQ(j["frames"], 343);
  EXPECT_NEAR(j["fps"].get<double>(), 120.0, 1e-3);
  EXPECT_EQ(j["skeleton_family"], "cmu_bvh");
  const double mean = j["residual"]["mean_mm"].get<double>();
  const double max = j["residual"]["max_mm"].get<double>();
  EXPECT_GT(mean, 0.5);  // a rigid torso cannot follow the spine: never exact
  EXPECT_LT(mean, kWalkBoundMm);
  EXPECT_LT(max, 60.0);
  ASSERT_EQ(j["residual"]["per_joint"].size(), body::kNumJoints);
  double per_joint_sum = 0;
  for (const std::string_view name : body::kJointNames) {
    const auto& joint = j["residual"]["per_joint"][std::string(name)];
    EXPECT_LE(joint["mean_mm"].get<double>(), joint["max_mm"].get<double>()) << name;
    EXPECT_LE(joint["max_mm"].get<double>(), max + 1e-9) << name;
    per_joint_sum += joint["mean_mm"].get<double>();
  }
  EXPECT_NEAR(per_joint_sum / body::kNumJoints, mean, 1e-9);
  // The shared BVH skeleton: thigh 42.9 cm (LeftLeg OFFSET 14.660 -40.277 0).
  EXPECT_NEAR(j["body_dimensions"]["left_thigh_mm"].get<double>(), 428.6, 0.5);

  const io::GroundTruth gt = io::ReadGroundTruth(out);
  EXPECT_TRUE(gt.complete());
  ASSERT_EQ(gt.NumFrames(), 343);
  EXPECT_NEAR(gt.fps, 120.0, 1e-3);
  ASSERT_EQ(gt.poses.cols(), 25);
  EXPECT_NE(gt.config_yaml.find("command: retarget"), std::string::npos) << gt.config_yaml;
  EXPECT_NE(gt.config_yaml.find("CameraForSequence"), std::string::npos) << gt.config_yaml;
  EXPECT_NEAR(gt.body_model->part(gt.body_model->PartIndex("left_thigh")).length, 428.6, 0.5);
  for (int f = 0; f < gt.NumFrames(); f += 50) {
    const body::BodyPose pose(gt.body_model, gt.poses.row(f).transpose());
    EXPECT_TRUE(pose.LimitViolations().empty()) << "frame " << f;
    EXPECT_LT((body::JointPositions(pose) - gt.joints3d[f]).cwiseAbs().maxCoeff(), 1e-6);
    for (int k = 0; k < body::kNumJoints; ++k) {
      const Eigen::Vector2d px = gt.joints2d[f].col(k);
      EXPECT_TRUE(px.allFinite());
      EXPECT_GE(px.x(), 0);
      EXPECT_LE(px.x(), gt.camera.width() - 1);
      EXPECT_GE(px.y(), 0);
      EXPECT_LE(px.y(), gt.camera.height() - 1);
    }
  }
}

TEST(RetargetCommand, AmcWalkFindsItsSkeletonAndRetargetsWithinTheBound) {
  CONETRACK_REQUIRE_DATA(amc, "mocap/cmu_amc/07/07_01.amc");
  TempDir dir;
  const auto r = RetargetStdout(Quoted(amc) + " --out " + Quoted(dir / "w.h5") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["frames"], 316);
  EXPECT_EQ(j["skeleton_family"], "cmu_asf");
  EXPECT_LT(j["residual"]["mean_mm"].get<double>(), kWalkBoundMm);
  EXPECT_LT(j["residual"]["max_mm"].get<double>(), 60.0);
  // A walker turns slowly: no glitch reported.
  EXPECT_GT(j["largest_root_turn"]["degrees_per_s"].get<double>(), 1.0);
  EXPECT_LT(j["largest_root_turn"]["degrees_per_s"].get<double>(), 720.0);
}

// directing_traffic_1 turns its root by up to 148 degrees between 30 Hz
// frames (marker glitches): retarget warns and reports the fastest turn.
TEST(RetargetCommand, WarnsOfTheCapturesGlitch) {
  CONETRACK_REQUIRE_DATA(bvh, "mocap/cmu_bvh/directing_traffic_1.bvh");
  TempDir dir;
  const auto r = RunCommand(testing::ConetrackCommand(
      "retarget " + Quoted(bvh) + " --out " + Quoted(dir / "t.h5") + " --fps 30"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("a glitch in the capture?"), std::string::npos) << r.output;
  const std::string label = "fastest turn of the root: ";
  const std::size_t at = r.output.find(label);
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_GT(std::stod(r.output.substr(at + label.size())), 2000.0) << r.output;
}

TEST(RetargetCommand, FpsResamplesTo30HzAndTheTextReportHasEveryJoint) {
  CONETRACK_REQUIRE_DATA(bvh, "mocap/cmu_bvh/walking_1.bvh");
  TempDir dir;
  const auto json =
      RetargetStdout(Quoted(bvh) + " --out " + Quoted(dir / "w30.h5") + " --fps 30 --json");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const nlohmann::json j = nlohmann::json::parse(json.output);
  EXPECT_EQ(j["input_frames"], 343);
  EXPECT_EQ(j["frames"], 86);  // input frames 0, 4, ..., 340
  EXPECT_EQ(j["fps"].get<double>(), 30.0);
  EXPECT_NEAR(j["input_fps"].get<double>(), 120.0, 1e-3);
  const io::GroundTruth gt = io::ReadGroundTruth(dir / "w30.h5");
  EXPECT_EQ(gt.NumFrames(), 86);
  EXPECT_EQ(gt.fps, 30.0);

  const auto text = RetargetStdout(Quoted(bvh) + " --out " + Quoted(dir / "w.h5"));
  ASSERT_EQ(text.exit_code, 0) << text.output;
  for (const std::string_view name : body::kJointNames)
    EXPECT_NE(text.output.find(std::string(name)), std::string::npos) << name;
  EXPECT_NE(text.output.find("left_thigh_mm"), std::string::npos) << text.output;
}

TEST(RetargetCommand, BadInputGivesOneLineAndNoOutput) {
  TempDir dir;
  const auto expect_error = [&](const std::string& args, const std::string& expected) {
    const auto r = RunCommand(
        testing::ConetrackCommand("retarget " + args + " --out " + Quoted(dir / "o.h5")));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_EQ(Lines(r.output), 1) << r.output;
    EXPECT_EQ(r.output.rfind("conetrack retarget: error: ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "o.h5"));
  };
  expect_error(Quoted(dir / "nope.bvh"), "nope.bvh");
  const auto garbage = dir / "garbage.bvh";
  testing::WriteTextFile(garbage, "this is not a BVH file\n");
  expect_error(Quoted(garbage), "garbage.bvh");
  CONETRACK_REQUIRE_DATA(bvh, "mocap/cmu_bvh/walking_1.bvh");
  expect_error(Quoted(bvh) + " --fps -5", "--fps");
}

}  // namespace
}  // namespace conetrack
