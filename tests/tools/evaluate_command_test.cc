// End-to-end: `conetrack evaluate` on a `conetrack synth` ground truth and
// results written from it, exactly and with known errors.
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

constexpr int kFrames = 4;

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

class EvaluateCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto r = RunCommand(testing::ConetrackCommand(
        "synth --out " + Quoted(dir_->path() / "walk") +
        " --frames 4 --width 160 --height 120 --supersampling 1 --noise 0"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    gt_ = new io::GroundTruth(io::ReadGroundTruth(GtPath()));
    ASSERT_EQ(gt_->NumFrames(), kFrames);
  }
  static void TearDownTestSuite() {
    delete gt_;
    delete dir_;
  }
  static std::filesystem::path GtPath() { return dir_->path() / "walk" / "groundtruth.h5"; }

  // Results of the ground truth's own frames [0, frames), joints shifted by
  // shift3d (mm) and shift2d (px); closed unless `complete` is false.
  static std::filesystem::path WriteResults(const std::string& name, int frames,
                                            const Eigen::Vector3d& shift3d,
                                            const Eigen::Vector2d& shift2d, bool complete = true) {
    const std::filesystem::path path = dir_->path() / name;
    io::ResultsMetadata m;
    m.fps = gt_->fps;
    m.config_yaml = "test: true\n";
    m.video = (dir_->path() / "walk" / "video.avi").string();
    m.num_particles = 10;
    m.prior = "constant_velocity";
    m.cues = {"edge"};
    io::ResultsWriter w(path, gt_->camera, *gt_->body_model, m);
    for (int i = 0; i < frames; ++i) {
      io::ResultsFrame f;
      f.frame_index = gt_->frame_indices[i];
      f.mean_pose = gt_->poses.row(i).transpose();
      f.map_pose = f.mean_pose;
      f.joints3d = gt_->joints3d[i].colwise() + shift3d;
      f.joints2d = gt_->joints2d[i].colwise() + shift2d;
      f.ess = 5;
      w.AppendFrame(f);
    }
    if (complete) w.Close();
    return path;
  }

  static testing::CommandResult Evaluate(const std::string& args) {
    return RunCommand(testing::ConetrackCommand("evaluate " + args));
  }
  // stdout only (stderr discarded).
  static testing::CommandResult EvaluateStdout(const std::string& args) {
    return RunCommand("{ " + testing::ConetrackCommand("evaluate " + args) + " 2>/dev/null; }");
  }

  static TempDir* dir_;
  static io::GroundTruth* gt_;
};
TempDir* EvaluateCommand::dir_ = nullptr;
io::GroundTruth* EvaluateCommand::gt_ = nullptr;

TEST_F(EvaluateCommand, ExactResultsHaveZeroErrorAndFullPck) {
  const auto results =
      WriteResults("exact.h5", kFrames, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero());
  const auto table = Evaluate(Quoted(results) + " " + Quoted(GtPath()));
  ASSERT_EQ(table.exit_code, 0) << table.output;
  EXPECT_NE(table.output.find("evaluated 4 frames"), std::string::npos) << table.output;
  EXPECT_NE(table.output.find("results file: complete"), std::string::npos) << table.output;
  EXPECT_NE(table.output.find("MPJPE (mm)"), std::string::npos) << table.output;
  EXPECT_NE(table.output.find("along the rays (mm)"), std::string::npos) << table.output;
  EXPECT_NE(table.output.find("rr mean mm"), std::string::npos) << table.output;
  EXPECT_NE(table.output.find("right_wrist"), std::string::npos) << table.output;
  const std::filesystem::path csv = dir_->path() / "exact_errors.csv";
  EXPECT_NE(table.output.find(csv.string()), std::string::npos) << table.output;
  const std::string text = ReadFile(csv);
  EXPECT_EQ(Lines(text), 1 + kFrames) << text;
  EXPECT_EQ(text.rfind("frame_index,mpjpe_mm,mpjpe_root_relative_mm,error_2d_px,pck3d,pck2d,"
                       "rr_along_ray_mm,rr_across_ray_mm,root_depth_mm\n"
                       "0,0,0,0,1,1,0,0,0\n",
                       0),
            0u)
      << text;

  const auto json = EvaluateStdout("--json " + Quoted(results) + " " + Quoted(GtPath()));
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const nlohmann::json j = nlohmann::json::parse(json.output);
  EXPECT_EQ(j["num_frames"], kFrames);
  EXPECT_EQ(j["results_complete"], true);
  for (const char* metric : {"mpjpe_mm", "mpjpe_root_relative_mm", "error_2d_px", "rr_along_ray_mm",
                             "rr_across_ray_mm", "root_depth_abs_mm"}) {
    EXPECT_EQ(j["metrics"][metric]["mean"].get<double>(), 0.0) << metric;
    EXPECT_EQ(j["metrics"][metric]["max"].get<double>(), 0.0) << metric;
  }
  EXPECT_EQ(j["metrics"]["pck3d"]["mean"].get<double>(), 1.0);
  EXPECT_EQ(j["metrics"]["pck2d"]["median"].get<double>(), 1.0);
}

TEST_F(EvaluateCommand, ShiftedJointsGiveTheKnownErrors) {
  const auto results =
      WriteResults("shifted.h5", kFrames, Eigen::Vector3d(30, 40, 0), Eigen::Vector2d(6, 8));
  const std::filesystem::path csv = dir_->path() / "custom" / "e.csv";
  std::filesystem::create_directories(csv.parent_path());
  const auto r = EvaluateStdout(Quoted(results) + " " + Quoted(GtPath()) +
                                " --json --pck-mm 40 --pck-px 12 --csv " + Quoted(csv));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  const auto& m = j["metrics"];
  EXPECT_NEAR(m["mpjpe_mm"]["mean"].get<double>(), 50.0, 1e-9);
  EXPECT_NEAR(m["mpjpe_mm"]["median"].get<double>(), 50.0, 1e-9);
  EXPECT_NEAR(m["mpjpe_root_relative_mm"]["max"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(m["error_2d_px"]["mean"].get<double>(), 10.0, 1e-9);
  EXPECT_EQ(m["pck3d"]["mean"].get<double>(), 0.0);  // 50 mm > 40 mm
  EXPECT_EQ(m["pck2d"]["mean"].get<double>(), 1.0);  // 10 px <= 12 px
  EXPECT_EQ(j["options"]["pck_threshold_mm"].get<double>(), 40.0);
  for (const char* joint : {"pelvis", "left_elbow", "right_wrist", "right_ankle"}) {
    EXPECT_NEAR(j["per_joint"][joint]["error_2d_px"]["mean"].get<double>(), 10.0, 1e-9) << joint;
    EXPECT_NEAR(j["per_joint"][joint]["root_relative_mm"]["max"].get<double>(), 0.0, 1e-9) << joint;
  }
  EXPECT_EQ(Lines(ReadFile(csv)), 1 + kFrames);
  EXPECT_FALSE(std::filesystem::exists(dir_->path() / "shifted_errors.csv"));
}

TEST_F(EvaluateCommand, IncompleteResultsAreEvaluatedAndSaidSo) {
  const auto results = WriteResults("killed.h5", 2, Eigen::Vector3d::Zero(),
                                    Eigen::Vector2d::Zero(), /*complete=*/false);
  const auto r = Evaluate(Quoted(results) + " " + Quoted(GtPath()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("evaluated 2 frames"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("results file: INCOMPLETE"), std::string::npos) << r.output;
}

TEST_F(EvaluateCommand, PlotsThePerFrameErrors) {
  const auto results =
      WriteResults("plotted.h5", kFrames, Eigen::Vector3d(0, 0, 20), Eigen::Vector2d(1, 0));
  const std::filesystem::path png = dir_->path() / "errors.png";
  const auto r = Evaluate(Quoted(results) + " " + Quoted(GtPath()) + " --plot " + Quoted(png));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(png)) << r.output;
  const std::string bytes = ReadFile(png);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");

  // A python that fails: one line naming the plot, nothing left behind.
  const std::filesystem::path png2 = dir_->path() / "errors2.png";
  const std::filesystem::path csv2 = dir_->path() / "errors2.csv";
  const auto bad =
      RunCommand("CONETRACK_PYTHON=/bin/false " +
                 testing::ConetrackCommand("evaluate " + Quoted(results) + " " + Quoted(GtPath()) +
                                           " --csv " + Quoted(csv2) + " --plot " + Quoted(png2)));
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_EQ(Lines(bad.output), 1) << bad.output;
  EXPECT_EQ(bad.output.rfind("conetrack evaluate: error: " + png2.string(), 0), 0u) << bad.output;
  EXPECT_NE(bad.output.find("plotting"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(png2));
  EXPECT_FALSE(std::filesystem::exists(csv2));
}

TEST_F(EvaluateCommand, DifferentFrameCountsFailWithBothCounts) {
  const auto results =
      WriteResults("short.h5", 3, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero());
  const auto r = Evaluate(Quoted(results) + " " + Quoted(GtPath()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(Lines(r.output), 1) << r.output;
  EXPECT_EQ(
      r.output.rfind("conetrack evaluate: error: " + results.string() +
                         ": 3 frames, but the ground truth " + GtPath().string() + " has 4 frames",
                     0),
      0u)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_->path() / "short_errors.csv"));
}

TEST_F(EvaluateCommand, MissingOrWrongFilesFailInOneLine) {
  const std::filesystem::path missing = dir_->path() / "nope.h5";
  auto r = Evaluate(Quoted(missing) + " " + Quoted(GtPath()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(Lines(r.output), 1) << r.output;
  EXPECT_EQ(r.output.rfind("conetrack evaluate: error: " + missing.string(), 0), 0u) << r.output;
  // The two files swapped: the ground truth is not a results file.
  const auto results =
      WriteResults("swapped.h5", kFrames, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero());
  r = Evaluate(Quoted(GtPath()) + " " + Quoted(results));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(Lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("not a conetrack results file"), std::string::npos) << r.output;
  r = Evaluate(Quoted(results) + " " + Quoted(GtPath()) + " --pck-mm 0");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--pck-mm must be > 0"), std::string::npos) << r.output;
}

TEST_F(EvaluateCommand, HelpDescribesTheMetricsAndTheCsv) {
  const auto r = RunCommand(testing::ConetrackCommand("evaluate --help"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* s : {"mpjpe_root_relative_mm", "frame_index,mpjpe_mm", "(mm)", "(px)",
                        "--pck-mm", "--json", "--plot", "incomplete"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
}

}  // namespace
}  // namespace conetrack
