// End-to-end: `conetrack synth` writes a video and ground truth that agree.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "conetrack/io/ground_truth.h"
#include "conetrack/io/video_source.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::RunCommand;
using testing::TempDir;

std::string Synth(const std::string& args) { return testing::ConetrackCommand("synth " + args); }

class SynthCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    result_ = new testing::CommandResult(RunCommand(
        Synth("--out " + testing::Quoted(dir_->path()) + " --frames 8 --supersampling 1 --save-frames")));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete dir_;
  }
  static TempDir* dir_;
  static testing::CommandResult* result_;
};
TempDir* SynthCommand::dir_ = nullptr;
testing::CommandResult* SynthCommand::result_ = nullptr;

TEST_F(SynthCommand, SucceedsAndSaysWhereTheResultsAre) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  EXPECT_NE(result_->output.find("ground truth: " + (dir_->path() / "groundtruth.h5").string()),
            std::string::npos)
      << result_->output;
  for (const char* f : {"video.avi", "groundtruth.h5", "camera.yaml", "preview.png", "synth.yaml"})
    EXPECT_TRUE(std::filesystem::exists(dir_->path() / f)) << f;
}

TEST_F(SynthCommand, VideoAndGroundTruthHaveEveryFrame) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  const io::GroundTruth gt = io::ReadGroundTruth(dir_->path() / "groundtruth.h5");
  EXPECT_TRUE(gt.complete());
  ASSERT_EQ(gt.NumFrames(), 8);
  EXPECT_EQ(gt.poses.cols(), 25);
  EXPECT_DOUBLE_EQ(gt.fps, 30.0);
  EXPECT_EQ(gt.camera.width(), 640);
  io::VideoSource video(dir_->path() / "video.avi");
  EXPECT_EQ(video.NumFrames(), 8);
  EXPECT_EQ(video.width(), 640);
  EXPECT_EQ(video.height(), 480);
  // The walker moves forward between frames (1.27 m/s at 30 fps: 42 mm/frame).
  const int ty = 1;
  EXPECT_NEAR(gt.poses(7, ty) - gt.poses(0, ty), 7 * 1270.0 / 30.0, 1.0);
}

// Induced losses (synth::InducedLosses): the same sequence with 2 of its 8
// frames dropped has 6 frames whose poses are frames 0-2 and 5-7, numbered
// 0-5; with an occluding bar, frames 2-4 differ from the plain ones only in
// the bar's flat grey columns, over the right wrist's in the middle one.
TEST_F(SynthCommand, InducedLossesDropFramesAndDrawABarOverTheJoint) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  const io::GroundTruth plain = io::ReadGroundTruth(dir_->path() / "groundtruth.h5");
  TempDir dropped, occluded;
  const std::string common = " --frames 8 --supersampling 1 --save-frames";
  ASSERT_EQ(RunCommand(Synth("--out " + testing::Quoted(dropped.path()) + common +
                             " --drop-start 3 --drop-frames 2"))
                .exit_code,
            0);
  const io::GroundTruth gt = io::ReadGroundTruth(dropped.path() / "groundtruth.h5");
  ASSERT_EQ(gt.NumFrames(), 6);
  EXPECT_EQ(io::VideoSource(dropped.path() / "video.avi").NumFrames(), 6);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(gt.frame_indices[k], k);
    EXPECT_EQ(gt.poses.row(k), plain.poses.row(k < 3 ? k : k + 2)) << "frame " << k;
  }
  const auto cmd = RunCommand(Synth("--out " + testing::Quoted(occluded.path()) + common +
                                    " --occluder-start 2 --occluder-frames 3 --occluder-width 30"
                                    " --occluder-sweep 60 --occluder-grey 7"));
  ASSERT_EQ(cmd.exit_code, 0) << cmd.output;
  const auto frame = [](const std::filesystem::path& dir, int f) {
    return cv::imread((dir / "frames" / fmt::format("{:05d}.png", f)).string());
  };
  const double wrist_u = plain.joints2d[3].col(body::JointIndex("right_wrist")).x();
  for (int f = 0; f < 8; ++f) {
    cv::Mat diff;
    cv::absdiff(frame(dir_->path(), f), frame(occluded.path(), f), diff);
    std::vector<int> columns;  // those with any change
    for (int u = 0; u < diff.cols; ++u) {
      bool changed = false;
      for (int v = 0; v < diff.rows && !changed; ++v)
        changed = diff.at<cv::Vec3b>(v, u) != cv::Vec3b(0, 0, 0);
      if (changed) columns.push_back(u);
    }
    if (f < 2 || f > 4) {
      EXPECT_TRUE(columns.empty()) << "frame " << f;
      continue;
    }
    ASSERT_EQ(columns.size(), 30u) << "frame " << f;
    const double centre = 0.5 * (columns.front() + columns.back() + 1);
    EXPECT_NEAR(centre, wrist_u + 30.0 * (f - 3), 1.0) << "frame " << f;
    EXPECT_EQ(frame(occluded.path(), f).at<cv::Vec3b>(240, columns[10]), cv::Vec3b(7, 7, 7));
  }
  EXPECT_NE(RunCommand(Synth("--out " + testing::Quoted(occluded.path() / "x") +
                             " --frames 2 --occluder-start 0 --occluder-joint wrist"))
                .output.find("unknown occluder joint 'wrist'"),
            std::string::npos);
}

// The ground truth's 2D joints agree with its camera and 3D joints, and lie
// on the rendered body (the part labels saved with --save-frames).
void ExpectJointsOnTheRenderedBody(const std::filesystem::path& dir) {
  const io::GroundTruth gt = io::ReadGroundTruth(dir / "groundtruth.h5");
  ASSERT_GT(gt.NumFrames(), 0);
  for (int f = 0; f < gt.NumFrames(); ++f) {
    const cv::Mat labels =
        cv::imread((dir / "labels" / fmt::format("{:05d}.png", f)).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(labels.empty());
    for (int j = 0; j < body::kNumJoints; ++j) {
      Eigen::Vector2d px;
      ASSERT_TRUE(gt.camera.Project(gt.joints3d[f].col(j), &px));
      EXPECT_LT((px - gt.joints2d[f].col(j)).norm(), 1e-9);
      const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
      ASSERT_TRUE(u >= 0 && v >= 0 && u < labels.cols && v < labels.rows) << body::kJointNames[j];
      bool on_body = false;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du)
          on_body |= labels.at<uint8_t>(std::clamp(v + dv, 0, labels.rows - 1),
                                        std::clamp(u + du, 0, labels.cols - 1)) > 0;
      EXPECT_TRUE(on_body) << dir << " frame " << f << " joint " << body::kJointNames[j];
    }
  }
}

TEST_F(SynthCommand, ProjectedJointsLieOnTheRenderedBody) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  ExpectJointsOnTheRenderedBody(dir_->path());
}

// Motion capture retargeted and rendered (ASF/AMC and BVH): the ground truth
// is the fitted body's, its joints lie on the rendered limbs, and the
// retarget residual is recorded with the settings.
TEST(SynthMocapCommand, RetargetedCaptureRendersWithConsistentGroundTruth) {
  CONETRACK_REQUIRE_DATA(amc, "mocap/cmu_amc/07/07_01.amc");
  CONETRACK_REQUIRE_DATA(bvh, "mocap/cmu_bvh/jumping_1.bvh");
  for (const auto& [file, frames] : {std::pair{amc, 12}, std::pair{bvh, 8}}) {
    TempDir out;
    const auto r = RunCommand(Synth("--out " + testing::Quoted(out.path()) + " --mocap " +
                                    testing::Quoted(file) + " --start-time 0.5 --frames " +
                                    std::to_string(frames) + " --supersampling 1 --save-frames"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const io::GroundTruth gt = io::ReadGroundTruth(out.path() / "groundtruth.h5");
    EXPECT_EQ(gt.NumFrames(), frames);
    EXPECT_NE(gt.body_model->part(0).length, 520.0) << "the body should be fitted to the subject";
    const YAML::Node config = YAML::Load(gt.config_yaml);
    EXPECT_LT(config["retarget_residual_mm"]["mean"].as<double>(), 10.0) << file;
    EXPECT_GT(config["retarget_residual_mm"]["mean"].as<double>(), 0.5) << file;
    ExpectJointsOnTheRenderedBody(out.path());
  }
}

// directing_traffic_1 turns its root by 69 degrees in one 30 Hz frame at
// 7.97 s (a marker glitch): synth warns and records the turn; from 0.5 s,
// the benchmark's window, the same capture turns at under 720 degrees/s.
TEST(SynthMocapCommand, WarnsOfACaptureGlitchAndRecordsTheFastestTurn) {
  CONETRACK_REQUIRE_DATA(bvh, "mocap/cmu_bvh/directing_traffic_1.bvh");
  const auto fastest_turn = [&](const std::string& start, std::string* output) {
    TempDir out;
    const auto r = RunCommand(Synth("--out " + testing::Quoted(out.path()) + " --mocap " +
                                    testing::Quoted(bvh) + " --start-time " + start +
                                    " --frames 90 --width 160 --height 120 --supersampling 1"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    *output = r.output;
    const YAML::Node turn = YAML::LoadFile((out.path() / "synth.yaml").string())["largest_root_turn"];
    return std::pair{turn["degrees_per_s"].as<double>(), turn["frame"].as<int>()};
  };
  std::string glitch_output, clean_output;
  const auto [glitch, glitch_frame] = fastest_turn("5", &glitch_output);
  EXPECT_GT(glitch, 1800.0);
  EXPECT_EQ(glitch_frame, 89);
  EXPECT_NE(glitch_output.find("a glitch in the capture?"), std::string::npos) << glitch_output;
  EXPECT_NE(glitch_output.find("between frames 88 and 89"), std::string::npos) << glitch_output;
  const auto [clean, clean_frame] = fastest_turn("0.5", &clean_output);
  EXPECT_GT(clean, 20.0) << "the signaller turns a little";
  EXPECT_LT(clean, 720.0);
  EXPECT_EQ(clean_output.find("glitch"), std::string::npos) << clean_output;
}

// --motion replays a recorded pose sequence on its own model at another rate:
// at twice the rate every other frame is a recorded one, exactly.
TEST_F(SynthCommand, RecordedMotionIsResampledToTheFrameRate) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  TempDir out;
  const auto r = RunCommand(Synth("--out " + testing::Quoted(out.path()) + " --motion " +
                                  testing::Quoted(dir_->path() / "groundtruth.h5") +
                                  " --fps 60 --frames 0 --supersampling 1"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const io::GroundTruth recorded = io::ReadGroundTruth(dir_->path() / "groundtruth.h5");
  const io::GroundTruth replayed = io::ReadGroundTruth(out.path() / "groundtruth.h5");
  ASSERT_EQ(replayed.NumFrames(), 2 * recorded.NumFrames() - 1);
  EXPECT_DOUBLE_EQ(replayed.fps, 60.0);
  for (int f = 0; f < recorded.NumFrames(); ++f)
    EXPECT_LT((replayed.poses.row(2 * f) - recorded.poses.row(f)).cwiseAbs().maxCoeff(), 1e-12) << f;
  // In between, the pelvis is half-way.
  const int ty = 1;
  EXPECT_NEAR(replayed.poses(1, ty), 0.5 * (recorded.poses(0, ty) + recorded.poses(1, ty)), 1e-9);
}

TEST_F(SynthCommand, RecordedMotionTooShortForTheFramesIsAnError) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  TempDir out;
  const auto r = RunCommand(Synth("--out " + testing::Quoted(out.path()) + " --motion " +
                                  testing::Quoted(dir_->path() / "groundtruth.h5") + " --frames 9"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("at most 8 frames"), std::string::npos) << r.output;
}

// Clothing cut from a labelled photograph changes the shirt and trousers
// (the rendered body's colours), not the geometry.
TEST_F(SynthCommand, ClothingPhotosDressTheBody) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  CONETRACK_REQUIRE_DATA(lspet, "images/lspet/joints.csv");
  TempDir out;
  const auto r = RunCommand(Synth("--out " + testing::Quoted(out.path()) + " --frames 1 --supersampling 1 "
                                  "--save-frames --noise 0 --clothing-photos " +
                                  testing::Quoted(lspet.parent_path())));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto plain = RunCommand(Synth("--out " + testing::Quoted(out.path() / "plain") +
                                      " --frames 1 --supersampling 1 --save-frames --noise 0"));
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const cv::Mat a = cv::imread((out.path() / "frames/00000.png").string());
  const cv::Mat b = cv::imread((out.path() / "plain/frames/00000.png").string());
  const cv::Mat labels = cv::imread((out.path() / "labels/00000.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(a.empty() || b.empty() || labels.empty());
  int body = 0, differ = 0, background_differ = 0;
  for (int v = 0; v < a.rows; ++v) {
    for (int u = 0; u < a.cols; ++u) {
      const bool changed = cv::norm(a.at<cv::Vec3b>(v, u), b.at<cv::Vec3b>(v, u)) > 20.0;
      if (labels.at<uint8_t>(v, u) > 0) {
        ++body;
        differ += changed;
      } else {
        background_differ += changed;
      }
    }
  }
  EXPECT_GT(differ, body / 2) << "of " << body << " body pixels";
  EXPECT_EQ(background_differ, 0);
}

TEST_F(SynthCommand, GroundTruthIsReadableWithH5py) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  const std::string script =
      "import h5py, sys\n"
      "f = h5py.File(sys.argv[1], 'r')\n"
      "assert f.attrs['format'] == 'conetrack.groundtruth', f.attrs['format']\n"
      "assert f.attrs['status'] == 'complete'\n"
      "assert f['pose'].shape == (8, 25), f['pose'].shape\n"
      "assert f['joints3d'].shape == (8, 15, 3)\n"
      "assert f['joints2d'].shape == (8, 15, 2)\n"
      "assert list(f['joints3d'].attrs['joint_names'])[0] in ('pelvis', b'pelvis')\n"
      "assert f['camera/camera_matrix'].shape == (3, 3)\n"
      "print('h5py ok', f['joints2d'][0, 0, 0])\n";
  testing::WriteTextFile(dir_->path() / "check.py", script);
  // Debian's interpreter, where scripts/setup.sh installs python3-h5py.
  const auto r = RunCommand("/usr/bin/python3 " + testing::Quoted(dir_->path() / "check.py") + " " +
                            testing::Quoted(dir_->path() / "groundtruth.h5"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("h5py ok"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace conetrack
