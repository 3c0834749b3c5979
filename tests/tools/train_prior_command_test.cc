// End-to-end: `conetrack train-prior` on a trial list of real CMU walks
// (subject 35 at 30 Hz, walk30_00 held out), the trained priors read back by
// `evaluate-prior` and `track`, and the commands' one-line errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "conetrack/io/motion_prior_io.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::Quoted;
using testing::RunCommand;
using testing::TempDir;

testing::CommandResult Stdout(const std::string& args) {
  return RunCommand("{ CONETRACK_DATA=" + Quoted(testing::DataDir()) + " " +
                    testing::ConetrackCommand(args) + " 2>/dev/null; }");
}
testing::CommandResult All(const std::string& args) {
  return RunCommand("CONETRACK_DATA=" + Quoted(testing::DataDir()) + " " +
                    testing::ConetrackCommand(args) + " 2>&1");
}

// Five walks of subject 35 to train on, walk30_00 (CMU 35_01) held out.
std::filesystem::path WriteList(const TempDir& dir) {
  std::string text = "fps: 30\ntrain:\n";
  for (int i = 1; i <= 5; ++i)
    text += "  - {file: cmu_amc/35/walk30_0" + std::to_string(i) +
            ".amc, type: walking, amc_fps: 30}\n";
  text += "held_out:\n  - {file: cmu_amc/35/walk30_00.amc, type: walking, amc_fps: 30}\n";
  testing::WriteTextFile(dir / "walks.yaml", text);
  return dir / "walks.yaml";
}

// Root-relative MPJPE at horizon 10 of evaluate-prior on the list's held-out walk.
nlohmann::json Evaluate(const std::string& prior, const std::string& model,
                        const std::filesystem::path& list) {
  const auto r = Stdout("evaluate-prior --prior " + prior +
                        (model.empty() ? "" : " --prior-model " + Quoted(model)) + " --mocap " +
                        Quoted(list) + " --samples 30 --stride 8 --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  for (const nlohmann::json& h : j["overall"]["horizons"])
    if (h["horizon"] == 10) return h;
  ADD_FAILURE() << "no horizon 10";
  return {};
}

TEST(TrainPriorCommand, WalkingPriorFromAListPredictsTheHeldOutWalkBetterThanConstantVelocity) {
  CONETRACK_REQUIRE_DATA(walk, "mocap/cmu_amc/35/walk30_00.amc");
  TempDir dir;
  const auto list = WriteList(dir);
  const auto r = Stdout("train-prior --type walking --mocap " + Quoted(list) + " --out " +
                        Quoted(dir / "walking.h5") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["type"], "walking");
  EXPECT_EQ(j["train"].size(), 5u);
  ASSERT_EQ(j["held_out"].size(), 1u);
  EXPECT_EQ(j["held_out"][0]["file"], "cmu_amc/35/walk30_00.amc");
  EXPECT_EQ(io::ReadPriorType(dir / "walking.h5"), "walking");
  // Each 90-114 frame walk at ~1.1 s a cycle holds two whole cycles.
  int cycles = 0;
  for (const nlohmann::json& t : j["trials"]) cycles += t["cycles"].get<int>();
  EXPECT_GE(cycles, 8) << j.dump(1);

  const nlohmann::json walking = Evaluate("walking", (dir / "walking.h5").string(), list);
  const nlohmann::json cv = Evaluate("constant-velocity", "", list);
  std::printf("10-step root-relative MPJPE on walk30_00: walking %.1f mm (best %.1f), "
              "constant velocity %.1f mm (best %.1f)\n",
              walking["mean_root_relative_mm"].get<double>(),
              walking["best_of_n_root_relative_mm"].get<double>(),
              cv["mean_root_relative_mm"].get<double>(),
              cv["best_of_n_root_relative_mm"].get<double>());
  EXPECT_LT(walking["mean_root_relative_mm"].get<double>(),
            0.8 * cv["mean_root_relative_mm"].get<double>());
}

TEST(TrainPriorCommand, ExamplePriorFromAListBeatsConstantVelocityAtBestOfN) {
  CONETRACK_REQUIRE_DATA(walk, "mocap/cmu_amc/35/walk30_00.amc");
  TempDir dir;
  const auto list = WriteList(dir);
  const auto r = Stdout("train-prior --type example --mocap " + Quoted(list) + " --out " +
                        Quoted(dir / "example.h5") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["type"], "example");
  EXPECT_GT(j["num_snippets"].get<int>(), 400);  // 5 walks of 90-114 frames, w = 4
  EXPECT_EQ(io::ReadPriorType(dir / "example.h5"), "example");

  const nlohmann::json example = Evaluate("example", (dir / "example.h5").string(), list);
  const nlohmann::json cv = Evaluate("constant-velocity", "", list);
  std::printf("10-step root-relative MPJPE on walk30_00, best of 30: example %.1f mm, constant "
              "velocity %.1f mm\n",
              example["best_of_n_root_relative_mm"].get<double>(),
              cv["best_of_n_root_relative_mm"].get<double>());
  EXPECT_LT(example["best_of_n_root_relative_mm"].get<double>(),
            0.8 * cv["best_of_n_root_relative_mm"].get<double>());

  // A prior file of one type is refused for the other, by evaluate-prior and track.
  const auto wrong = All("evaluate-prior --prior walking --prior-model " +
                         Quoted(dir / "example.h5") + " --mocap " + Quoted(list));
  EXPECT_EQ(wrong.exit_code, 1) << wrong.output;
  EXPECT_NE(wrong.output.find("a 'example' prior, not a 'walking' prior"), std::string::npos)
      << wrong.output;
}

// --mirror: every trial twice, the second time as its mirror image (twice the
// snippets, named "(mirrored)"), recorded in the manifest.
TEST(TrainPriorCommand, MirrorTrainsOnEachTrialsMirrorImageToo) {
  CONETRACK_REQUIRE_DATA(walk, "mocap/cmu_amc/35/walk30_00.amc");
  TempDir dir;
  const auto list = WriteList(dir);
  const auto train = [&](const std::string& name, const std::string& flags) {
    const auto r = Stdout("train-prior --type example --mocap " + Quoted(list) + " --out " +
                          Quoted(dir / name) + " --json" + flags);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output);
  };
  const nlohmann::json plain = train("plain.h5", "");
  const nlohmann::json mirrored = train("mirrored.h5", " --mirror");
  EXPECT_EQ(plain["mirror"], false);
  EXPECT_EQ(mirrored["mirror"], true);
  EXPECT_EQ(mirrored["num_snippets"].get<int>(), 2 * plain["num_snippets"].get<int>());
  ASSERT_EQ(mirrored["trials"].size(), 10u);
  EXPECT_EQ(mirrored["trials"][5]["name"], "cmu_amc/35/walk30_01.amc (mirrored)");
  EXPECT_EQ(mirrored["trials"][5]["snippets"], mirrored["trials"][0]["snippets"]);
}

TEST(TrainPriorCommand, BadInputGivesAOneLineError) {
  CONETRACK_REQUIRE_DATA(walk, "mocap/cmu_amc/35/walk30_00.amc");
  TempDir dir;
  const auto list = WriteList(dir);
  const auto expect_error = [&](const std::string& args, const std::string& message) {
    const auto r = All(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.h5")) << args;
  };
  const std::string out = " --out " + Quoted(dir / "out.h5");
  expect_error("train-prior --type pca --mocap " + Quoted(list) + out,
               "--type must be walking or example (got 'pca')");
  expect_error("train-prior --type walking --mocap " + Quoted(dir / "none.yaml") + out,
               "none.yaml");
  testing::WriteTextFile(dir / "both.yaml",
                         "train:\n  - {file: cmu_amc/35/walk30_00.amc, amc_fps: 30}\n"
                         "held_out:\n  - {file: cmu_amc/35/walk30_00.amc, amc_fps: 30}\n");
  expect_error("train-prior --type walking --mocap " + Quoted(dir / "both.yaml") + out,
               "is both trained on and held out");
  // One walk of 90 frames holds 2 cycles: too few for a PCA of cycles.
  expect_error("train-prior --type walking --mocap " + Quoted(walk) + " --amc-fps 30" + out,
               "gait cycles");
  expect_error("track x.avi --camera c.yaml --init g.h5 --out r.h5 --prior constant-velocity "
               "--prior-model " + Quoted(dir / "example.h5"),
               "the constant-velocity prior has no trained model");
  expect_error("track x.avi --camera c.yaml --init g.h5 --out r.h5 --prior walking "
               "--prior-model " + Quoted(dir / "missing.h5"),
               "missing.h5 does not exist");
}

}  // namespace
}  // namespace conetrack
