// End-to-end: `conetrack evaluate-prior` with the constant-velocity prior on
// a real CMU walk (subject 35, 30 Hz): the JSON layout, the ordering of the
// errors (longer horizon worse, best of N <= mean, the prior beats the pose
// held still over one frame), determinism and one-line errors.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "conetrack/body/kinematics.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/mocap/motion_file.h"
#include "conetrack/mocap/retarget.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::Quoted;
using testing::RunCommand;
using testing::TempDir;

// stdout only (progress and log lines go to stderr).
testing::CommandResult Stdout(const std::string& args, const std::string& env = "") {
  return RunCommand("{ " + env + testing::ConetrackCommand(args) + " 2>/dev/null; }");
}
// stdout and stderr.
testing::CommandResult All(const std::string& args) {
  return RunCommand(testing::ConetrackCommand(args) + " 2>&1");
}

std::string WalkArgs(const std::filesystem::path& walk) {
  return "evaluate-prior --prior constant-velocity --mocap " + Quoted(walk) + " --amc-fps 30";
}

const nlohmann::json& Horizon(const nlohmann::json& horizons, int h) {
  for (const nlohmann::json& entry : horizons)
    if (entry["horizon"] == h) return entry;
  ADD_FAILURE() << "no horizon " << h << " in " << horizons.dump();
  return horizons;
}

TEST(EvaluatePriorCommand, ConstantVelocityOnARealWalkOrdersTheErrors) {
  CONETRACK_REQUIRE_DATA(walk, "mocap/cmu_amc/35/walk30_00.amc");  // 90 frames at 30 Hz
  const auto r =
      Stdout(WalkArgs(walk) + " --samples 50 --stride 5 --horizons 10,1 --seed 3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["prior"], "constant-velocity");
  EXPECT_EQ(j["prior_model"], "");
  EXPECT_EQ(j["samples"], 50);
  EXPECT_EQ(j["stride"], 5);
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["fps"], 30.0);
  EXPECT_EQ(j["horizons"], nlohmann::json({1, 10}));  // sorted
  ASSERT_EQ(j["trials"].size(), 1u);
  const nlohmann::json& trial = j["trials"][0];
  EXPECT_EQ(trial["type"], "walking");
  EXPECT_EQ(trial["frames"], 90);
  // Starts t = 1, 6, ..., 76: the largest with t + 10 < 90.
  EXPECT_EQ(trial["starts"], 16);
  EXPECT_EQ(j["overall"]["starts"], 16);
  EXPECT_EQ(j["overall"]["trials"], 1);
  // One trial: overall is that trial.
  EXPECT_EQ(j["overall"]["horizons"], trial["horizons"]);

  for (const char* suffix : {"_mm", "_root_relative_mm"}) {
    SCOPED_TRACE(suffix);
    const auto value = [&](int h, const std::string& what) {
      return Horizon(trial["horizons"], h)[what + suffix].get<double>();
    };
    for (int h : {1, 10}) {
      EXPECT_GT(value(h, "best_of_n"), 0.0) << h;
      EXPECT_LE(value(h, "best_of_n"), value(h, "mean")) << h;
    }
    // Errors grow with the horizon, for the prior and for standing still:
    // over 10 frames (1/3 s) the walk moves far more than in one.
    EXPECT_GT(value(10, "mean"), 1.5 * value(1, "mean"));
    EXPECT_GT(value(10, "best_of_n"), 1.5 * value(1, "best_of_n"));
    EXPECT_GT(value(10, "held_still"), 5.0 * value(1, "held_still"));
    // At its best (of 50 samples) the constant-velocity prediction beats
    // standing still over one frame, also for the articulation alone.
    EXPECT_LT(value(1, "best_of_n"), value(1, "held_still"));
  }
  // Absolute, over one frame: the velocity carries the body's ~40 mm of
  // travel, so the prediction beats standing still on average over its
  // samples too (measured: 20 mm vs 43 mm) and at its best by far (13 mm).
  // (Root-relative, the tracker's joint noise, wider than a frame's joint
  // motion, makes the mean worse than still: 17 mm vs 12 mm; not asserted.)
  const nlohmann::json& one = Horizon(trial["horizons"], 1);
  EXPECT_LT(one["mean_mm"].get<double>(), 0.7 * one["held_still_mm"].get<double>());
  EXPECT_LT(one["best_of_n_mm"].get<double>(), 0.4 * one["held_still_mm"].get<double>());
  // A walk at about 1.3 m/s moves the body some 40 mm per frame at 30 Hz:
  // standing still costs tens of mm over one frame (absolute).
  const double still1 = Horizon(trial["horizons"], 1)["held_still_mm"].get<double>();
  EXPECT_GT(still1, 20.0);
  EXPECT_LT(still1, 80.0);
  // Root-relative errors leave out the global translation, so are smaller.
  EXPECT_LT(Horizon(trial["horizons"], 10)["held_still_root_relative_mm"].get<double>(),
            Horizon(trial["horizons"], 10)["held_still_mm"].get<double>());
}

// The held-still reference, recomputed here from the retargeted walk: the
// command's start frames, horizons and MPJPE (mean joint distance over the 15
// joints, each skeleton's pelvis subtracted for root-relative) must agree.
TEST(EvaluatePriorCommand, HeldStillReferenceMatchesAnIndependentComputation) {
  CONETRACK_REQUIRE_DATA(walk, "mocap/cmu_amc/35/walk30_00.amc");
  const auto r = Stdout(WalkArgs(walk) + " --samples 2 --stride 7 --horizons 3,8 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);

  auto model = std::make_shared<const body::BodyModel>(
      io::ReadBodyModel(testing::SourceDir() / "models" / "body" / "sidenbladh.yaml"));
  mocap::MotionFileOptions read;
  read.amc_fps = 30.0;
  mocap::RetargetOptions retarget;
  retarget.output_fps = 30.0;
  const mocap::RetargetResult fit =
      mocap::Retarget(mocap::ReadMotionFile(walk, read), *model, retarget);
  ASSERT_EQ(fit.poses.size(), 90u);
  std::vector<body::Joints3d> joints;
  for (const body::BodyPose& pose : fit.poses)
    joints.push_back(body::JointPositions(body::BodyPose(model, pose.values())));
  for (int h : {3, 8}) {
    double abs_sum = 0, rr_sum = 0;
    int starts = 0;
    for (int t = 1; t + 8 < 90; t += 7, ++starts) {
      for (int k = 0; k < body::kNumJoints; ++k) {
        abs_sum += (joints[t].col(k) - joints[t + h].col(k)).norm() / body::kNumJoints;
        rr_sum +=
            ((joints[t].col(k) - joints[t].col(0)) - (joints[t + h].col(k) - joints[t + h].col(0)))
                .norm() /
            body::kNumJoints;
      }
    }
    EXPECT_EQ(starts, 12);  // t = 1, 8, ..., 78
    EXPECT_EQ(j["trials"][0]["starts"], starts);
    const nlohmann::json& entry = Horizon(j["trials"][0]["horizons"], h);
    EXPECT_NEAR(entry["held_still_mm"].get<double>(), abs_sum / starts, 1e-6) << h;
    EXPECT_NEAR(entry["held_still_root_relative_mm"].get<double>(), rr_sum / starts, 1e-6) << h;
  }
}

TEST(EvaluatePriorCommand, SameSeedSameNumbersAnyThreadCountAnotherSeedOthers) {
  CONETRACK_REQUIRE_DATA(walk, "mocap/cmu_amc/35/walk30_00.amc");
  const std::string args = WalkArgs(walk) + " --samples 20 --stride 20 --json";
  const auto a = Stdout(args + " --seed 7", "OMP_NUM_THREADS=1 ");
  const auto b = Stdout(args + " --seed 7", "OMP_NUM_THREADS=2 ");
  const auto c = Stdout(args + " --seed 8", "OMP_NUM_THREADS=2 ");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_EQ(a.output, b.output);
  const nlohmann::json ja = nlohmann::json::parse(a.output);
  const nlohmann::json jc = nlohmann::json::parse(c.output);
  EXPECT_NE(ja["trials"][0]["horizons"][1]["mean_mm"], jc["trials"][0]["horizons"][1]["mean_mm"]);
  // The held-still reference does not depend on the seed.
  EXPECT_EQ(ja["trials"][0]["horizons"][1]["held_still_mm"],
            jc["trials"][0]["horizons"][1]["held_still_mm"]);
}

TEST(EvaluatePriorCommand, TrialListEvaluatesItsHeldOutTrialsAndTheTableAndFileAgree) {
  CONETRACK_REQUIRE_DATA(walk, "mocap/cmu_amc/35/walk30_00.amc");
  TempDir dir;
  testing::WriteTextFile(dir / "trials.yaml",
                         "fps: 30\n"
                         "train:\n"
                         "  - {file: cmu_amc/35/walk30_01.amc, type: walking, amc_fps: 30}\n"
                         "held_out:\n"
                         "  - {file: " +
                             walk.string() + ", type: walking, amc_fps: 30}\n");
  const auto table =
      Stdout("evaluate-prior --mocap " + Quoted(dir / "trials.yaml") +
             " --samples 10 --stride 30 --seed 2 --out " + Quoted(dir / "out" / "e.json"));
  ASSERT_EQ(table.exit_code, 0) << table.output;
  for (const std::string& expected :
       {std::string("constant-velocity"), walk.string(), std::string("N = 10"),
        std::string("seed 2"), std::string("best_rr"), std::string("still")})
    EXPECT_NE(table.output.find(expected), std::string::npos) << expected << "\n" << table.output;
  EXPECT_EQ(table.output.find("walk30_01"), std::string::npos) << table.output;  // trained on
  std::ifstream file(dir / "out" / "e.json");
  ASSERT_TRUE(file) << "no --out file";
  const nlohmann::json j = nlohmann::json::parse(file);
  ASSERT_EQ(j["trials"].size(), 1u);
  EXPECT_EQ(j["trials"][0]["name"], walk.string());
  EXPECT_EQ(j["trials"][0]["starts"], 3);  // t = 1, 31, 61 (t + 10 < 90)
}

// --config sets the priors' noise levels: with every constant-velocity sigma
// at 0 the samples are one deterministic prediction, so the best of them is
// their mean; the defaults spread them (best < mean).
TEST(EvaluatePriorCommand, ConfigSetsTheNoiseLevels) {
  CONETRACK_REQUIRE_DATA(walk, "mocap/cmu_amc/35/walk30_00.amc");
  TempDir dir;
  std::string still = "constant_velocity:\n";
  for (const char* group : {"global_translation", "global_rotation", "neck", "right_arm",
                            "left_arm", "right_leg", "left_leg", "other"})
    still += std::string("  ") + group + ": {position: 0, velocity: 0}\n";
  testing::WriteTextFile(dir / "still.yaml", still);
  const std::string args = WalkArgs(walk) + " --samples 8 --stride 20 --horizons 1,10 --json";
  const auto quiet = Stdout(args + " --config " + Quoted(dir / "still.yaml"));
  const auto noisy = Stdout(args);
  ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
  ASSERT_EQ(noisy.exit_code, 0) << noisy.output;
  const nlohmann::json q = nlohmann::json::parse(quiet.output);
  const nlohmann::json n = nlohmann::json::parse(noisy.output);
  EXPECT_EQ(q["config"], (dir / "still.yaml").string());
  for (int h : {1, 10}) {
    const nlohmann::json& a = Horizon(q["overall"]["horizons"], h);
    const nlohmann::json& b = Horizon(n["overall"]["horizons"], h);
    EXPECT_DOUBLE_EQ(a["best_of_n_mm"].get<double>(), a["mean_mm"].get<double>()) << h;
    EXPECT_LT(b["best_of_n_mm"].get<double>(), b["mean_mm"].get<double>()) << h;
  }
  // A bad key is reported at its line.
  testing::WriteTextFile(dir / "bad.yaml", "constant_velocity:\n  neck: {sigma: 1}\n");
  const auto bad = All(args + " --config " + Quoted(dir / "bad.yaml"));
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("bad.yaml:2: constant_velocity.neck: unknown key 'sigma'"),
            std::string::npos)
      << bad.output;
}

TEST(EvaluatePriorCommand, BadInputGivesAOneLineErrorNamingTheOption) {
  CONETRACK_REQUIRE_DATA(walk, "mocap/cmu_amc/35/walk30_00.amc");
  const auto expect_error = [&](const std::string& args, const std::string& expected) {
    SCOPED_TRACE(args);
    const auto r = All(args);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("conetrack evaluate-prior: error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
  };
  expect_error(WalkArgs(walk) + " --horizons 0", "--horizons");
  expect_error(WalkArgs(walk) + " --horizons 1,-3", "--horizons");
  expect_error(WalkArgs(walk) + " --horizons 5,5", "--horizons");
  expect_error(WalkArgs(walk) + " --samples 0", "--samples");
  expect_error(WalkArgs(walk) + " --stride 0", "--stride");
  // 90 frames cannot hold a start t >= 1 with t + 89 < 90.
  expect_error(WalkArgs(walk) + " --horizons 89", "too short");
  expect_error(WalkArgs(walk) + " --prior-model some.h5", "--prior-model");
  expect_error("evaluate-prior --prior standing --mocap " + Quoted(walk), "standing");
  expect_error("evaluate-prior --mocap /nonexistent/walk.amc", "/nonexistent/walk.amc");
  expect_error(WalkArgs(walk) + " --out e.csv", "--out");
}

}  // namespace
}  // namespace conetrack
