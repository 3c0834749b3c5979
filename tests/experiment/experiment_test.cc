// The experiment module's jobs at the library level: their options tables,
// the settings they resolve and their refusals of bad input. The jobs' whole
// runs are exercised end to end through the binary in tests/tools.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "conetrack/core/error.h"
#include "conetrack/experiment/bench.h"
#include "conetrack/experiment/demo_job.h"
#include "conetrack/experiment/evaluation_job.h"
#include "conetrack/experiment/run_settings.h"
#include "conetrack/experiment/track_job.h"
#include "testing/options_contract.h"
#include "testing/testing.h"

namespace conetrack::experiment {
namespace {

namespace fs = std::filesystem;

// The message of the InputError that `f` throws ("" if it throws none).
template <class F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ExperimentOptions, TablesKeepTheContract) {
  testing::ExpectOptionsContract(BenchOptions{}, "BenchOptions");
  testing::ExpectOptionsContract(DemoOptions{}, "DemoOptions");
}

TEST(ExperimentOptions, BenchParticleCountsAreWholeAndInRange) {
  BenchOptions o;
  SetField(FieldsOf(o), "particles_list", "250,4000");
  EXPECT_EQ(o.particles_list, (std::vector<int>{250, 4000}));
  EXPECT_NE(InputErrorOf([&] { SetField(FieldsOf(o), "particles_list", "500,1.5"); }),
            "");
  EXPECT_NE(InputErrorOf([&] { SetField(FieldsOf(o), "particles_list", "500,x"); }), "");
  SetField(FieldsOf(o), "particles_list", "500,0");
  EXPECT_NE(InputErrorOf([&] { o.Check(); }).find("[1, 1000000] (got 0)"), std::string::npos);
  o.particles_list.clear();
  EXPECT_NE(InputErrorOf([&] { o.Check(); }).find("empty"), std::string::npos);
}

TEST(ExperimentOptions, DemoNeedsTwoFrames) {
  DemoOptions o;
  o.frames = 1;
  EXPECT_EQ(InputErrorOf([&] { o.Check(); }), "frames must be >= 2 (got 1)");
}

TEST(RunSettings, PriorChoiceReadsTheTrainedModel) {
  const prior::MotionPriorOptions walking =
      MakePriorOptions({"walking", "default"}, prior::MotionPriorOptions{});
  EXPECT_EQ(walking.type, "walking");
  EXPECT_TRUE(walking.walking_model);
  EXPECT_EQ(fs::path(walking.model_path).filename(), "walking_pca.h5");
  const prior::MotionPriorOptions cv =
      MakePriorOptions({"constant-velocity", "default"}, walking);
  EXPECT_FALSE(cv.walking_model);
  EXPECT_TRUE(cv.model_path.empty());
}

TEST(RunSettings, PriorChoiceRefusesWhatCannotBeRead) {
  EXPECT_NE(InputErrorOf([] {
              MakePriorOptions({"constant-velocity", "m.h5"}, prior::MotionPriorOptions{});
            }).find("--prior-model: the constant-velocity prior has no trained model"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([] {
              MakePriorOptions({"walking", "/nonexistent/w.h5"}, prior::MotionPriorOptions{});
            }).find("/nonexistent/w.h5 does not exist"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([] {
              MakePriorOptions({"running", "default"}, prior::MotionPriorOptions{});
            }),
            "");
}

TEST(RunSettings, LikelihoodModelIsReadOnlyWhenACueNeedsIt) {
  likelihood::LikelihoodOptions o;  // placeholder model
  LoadLikelihoodModel(&o);
  EXPECT_FALSE(o.model);
  o.model_path = "default";
  LoadLikelihoodModel(&o);
  EXPECT_TRUE(o.model);
  o.model_path = "/nonexistent/l.h5";
  EXPECT_NE(InputErrorOf([&] { LoadLikelihoodModel(&o); }).find("--likelihood-model"),
            std::string::npos);
}

TEST(RunSettings, ConfigurationSetsSettingsButNotInputs) {
  testing::TempDir dir;
  const fs::path good = dir.path() / "good.yaml";
  std::ofstream(good) << "particles: 7\nseed: 3\n";
  const tracker::TrackingSettings s = ReadConfigSettings(good);
  EXPECT_EQ(s.tracker.num_particles, 7);
  EXPECT_EQ(s.tracker.seed, 3u);
  EXPECT_EQ(ReadConfigSettings("").tracker.num_particles, tracker::TrackingSettings{}.tracker.num_particles);
  const fs::path input = dir.path() / "input.yaml";
  std::ofstream(input) << "particles: 7\nvideo: walk.avi\n";
  const std::string error = InputErrorOf([&] { ReadConfigSettings(input); });
  EXPECT_NE(error.find("input.yaml:2"), std::string::npos) << error;
  EXPECT_NE(error.find("video"), std::string::npos) << error;
}

TEST(TrackJob, CheckNamesTheFlag) {
  TrackJob job;
  job.frames = -1;
  EXPECT_EQ(InputErrorOf([&] { job.Check(); }), "--frames must be >= 0 (got -1)");
  job.frames = 0;
  job.init_frame = -2;
  EXPECT_NE(InputErrorOf([&] { job.Check(); }).find("--init-frame"), std::string::npos);
}

TEST(EvaluationJob, LeavesNoCsvWhenAFileCannotBeRead) {
  testing::TempDir dir;
  EvaluationJob job;
  job.results = dir.path() / "missing_results.h5";
  job.ground_truth = dir.path() / "missing_truth.h5";
  EXPECT_NE(InputErrorOf([&] { RunEvaluationJob(job); }).find("missing_results.h5"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "missing_results_errors.csv"));
}

}  // namespace
}  // namespace conetrack::experiment
