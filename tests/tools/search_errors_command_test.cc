// End-to-end: `conetrack search-errors` on a `conetrack synth` walk and
// results written from its ground truth: exact estimates tie with the truth
// under every cue, estimates moved off the body lose to it under the edge
// cues in every frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "conetrack/io/ground_truth.h"
#include "conetrack/io/results.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::Quoted;
using testing::RunCommand;
using testing::TempDir;

constexpr int kFrames = 5;

class SearchErrorsCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto r = RunCommand(testing::ConetrackCommand("synth --out " + Quoted(Sequence()) +
                                                        " --frames " + std::to_string(kFrames)));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    gt_ = new io::GroundTruth(io::ReadGroundTruth(Sequence() / "groundtruth.h5"));
    ASSERT_EQ(gt_->NumFrames(), kFrames);
  }
  static void TearDownTestSuite() {
    delete gt_;
    delete dir_;
  }
  static std::filesystem::path Sequence() { return dir_->path() / "walk"; }

  // Results of the ground truth's frames whose MAP pose is the true one with
  // the body moved by map_shift (mm, world x), and whose mean pose by
  // mean_shift.
  static std::filesystem::path WriteResults(const std::string& name, double map_shift,
                                            double mean_shift) {
    const std::filesystem::path path = dir_->path() / name;
    io::ResultsMetadata m;
    m.fps = gt_->fps;
    m.config_yaml = "test: true\n";
    m.video = (Sequence() / "video.avi").string();
    m.num_particles = 10;
    m.prior = "example";
    m.cues = {"edge", "ridge", "flow"};
    io::ResultsWriter w(path, gt_->camera, *gt_->body_model, m);
    const int tx = gt_->body_model->global_translation_dofs().at(0);
    for (int i = 0; i < kFrames; ++i) {
      io::ResultsFrame f;
      f.frame_index = gt_->frame_indices[i];
      f.map_pose = gt_->poses.row(i).transpose();
      f.mean_pose = f.map_pose;
      f.map_pose[tx] += map_shift;
      f.mean_pose[tx] += mean_shift;
      f.joints3d = gt_->joints3d[i];
      f.joints2d = gt_->joints2d[i];
      f.ess = 5;
      w.AppendFrame(f);
    }
    w.Close();
    return path;
  }

  static nlohmann::json Json(const std::filesystem::path& results, const std::string& flags = "") {
    const auto r = RunCommand("{ " +
                              testing::ConetrackCommand("search-errors --json " + Quoted(results) +
                                                        " " + Quoted(Sequence()) + " " + flags) +
                              " 2>/dev/null; }");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output);
  }

  static TempDir* dir_;
  static io::GroundTruth* gt_;
};
TempDir* SearchErrorsCommand::dir_ = nullptr;
io::GroundTruth* SearchErrorsCommand::gt_ = nullptr;

const char* const kCues[] = {"placeholder_edge", "edge",           "ridge", "flow",
                             "edge+ridge",       "edge+ridge+flow"};

TEST_F(SearchErrorsCommand, TheTruthItselfTiesUnderEveryCue) {
  const auto results = WriteResults("exact.h5", 0.0, 0.0);
  const nlohmann::json j = Json(results);
  EXPECT_EQ(j["num_frames"], kFrames - 1);  // frames 1..4, each with the one before
  EXPECT_EQ(j["estimate"], "map");
  EXPECT_EQ(j["run_cues"], nlohmann::json({"edge", "ridge", "flow"}));
  for (const char* cue : kCues) {
    EXPECT_EQ(j["cues"][cue]["truth_higher"], 0) << cue;
    EXPECT_EQ(j["cues"][cue]["median_delta"], 0.0) << cue;
  }
  // The per-frame CSV beside the results: a header and a row per frame.
  std::ifstream csv(dir_->path() / "exact_search_errors.csv");
  std::string text((std::istreambuf_iterator<char>(csv)), {});
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), kFrames) << text;
  EXPECT_EQ(text.rfind("frame_index,delta_placeholder_edge,delta_edge,delta_ridge,delta_flow,"
                       "delta_edge+ridge,delta_edge+ridge+flow\n1,0,0,0,0,0,0\n",
                       0),
            0u)
      << text;
}

TEST_F(SearchErrorsCommand, AnEstimateBesideTheBodyLosesToTheTruth) {
  // The MAP 150 mm to the side (several limb widths in the image), the mean exact.
  const auto results = WriteResults("beside.h5", 150.0, 0.0);
  const nlohmann::json map = Json(results);
  for (const char* cue : {"placeholder_edge", "edge", "edge+ridge", "edge+ridge+flow"}) {
    EXPECT_EQ(map["cues"][cue]["truth_higher"], kFrames - 1) << cue;
    EXPECT_EQ(map["cues"][cue]["fraction_truth_higher"], 1.0) << cue;
    EXPECT_GT(map["cues"][cue]["median_delta"].get<double>(), 10.0) << cue;
    EXPECT_GT(map["cues"][cue]["mean_delta"].get<double>(), 10.0) << cue;
  }
  // --estimate mean reads the other pose: exact, so a tie again.
  const nlohmann::json mean =
      Json(results, "--estimate mean --csv " + Quoted(dir_->path() / "m.csv"));
  EXPECT_EQ(mean["estimate"], "mean");
  for (const char* cue : kCues) EXPECT_EQ(mean["cues"][cue]["truth_higher"], 0) << cue;
  EXPECT_TRUE(std::filesystem::exists(dir_->path() / "m.csv"));
}

TEST_F(SearchErrorsCommand, BadInputIsAOneLineError) {
  const auto results = WriteResults("bad.h5", 0.0, 0.0);
  const auto estimate =
      RunCommand(testing::ConetrackCommand("search-errors " + Quoted(results) + " " +
                                           Quoted(Sequence()) + " --estimate best") +
                 " 2>&1");
  EXPECT_EQ(estimate.exit_code, 1) << estimate.output;
  EXPECT_NE(estimate.output.find("--estimate must be map or mean (got 'best')"), std::string::npos)
      << estimate.output;
  // A directory that is not a synth sequence.
  const auto not_sequence = RunCommand(
      testing::ConetrackCommand("search-errors " + Quoted(results) + " " + Quoted(dir_->path())) +
      " 2>&1");
  EXPECT_EQ(not_sequence.exit_code, 1) << not_sequence.output;
  EXPECT_NE(not_sequence.output.find("groundtruth.h5: missing"), std::string::npos)
      << not_sequence.output;
}

}  // namespace
}  // namespace conetrack
