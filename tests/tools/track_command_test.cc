// End-to-end: `conetrack track` on a short synthetic sequence: results,
// CSV and overlay; identical results for 1 and 2 threads; a killed run keeps
// its finished frames; bad input fails with one line.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>

#include "conetrack/io/ground_truth.h"
#include "conetrack/io/results.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::Quoted;
using testing::RunCommand;
using testing::TempDir;

class TrackCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const testing::CommandResult synth = RunCommand(testing::ConetrackCommand(
        "synth --out " + Quoted(dir_->path() / "seq") + " --frames 24 --supersampling 1"));
    ASSERT_EQ(synth.exit_code, 0) << synth.output;
  }
  static void TearDownTestSuite() { delete dir_; }

  // The track command line on the sequence, with `args` appended.
  static std::string Track(const std::string& out, const std::string& args) {
    return TrackFrom(dir_->path() / "seq" / "groundtruth.h5", out, args);
  }
  // The same from the initial pose (or ground truth) `init`.
  static std::string TrackFrom(const std::filesystem::path& init, const std::string& out,
                               const std::string& args) {
    const auto seq = dir_->path() / "seq";
    return testing::ConetrackCommand("track " + Quoted(seq / "video.avi") + " --camera " +
                                     Quoted(seq / "camera.yaml") + " --init " + Quoted(init) +
                                     " --out " + Quoted(dir_->path() / out) + " " + args);
  }
  static TempDir* dir_;
};
TempDir* TrackCommand::dir_ = nullptr;

TEST_F(TrackCommand, WritesResultsCsvAndOverlay) {
  const auto csv = dir_->path() / "a.csv";
  const auto overlay = dir_->path() / "a.mp4";
  const testing::CommandResult r = RunCommand(
      Track("a.h5", "--particles 60 --frames 6 --csv " + Quoted(csv) + " --overlay " +
                        Quoted(overlay) + " --overlay-particles --save-particles"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const io::Results results = io::ReadResults(dir_->path() / "a.h5");
  EXPECT_TRUE(results.complete());
  ASSERT_EQ(results.NumFrames(), 6);
  EXPECT_EQ(results.num_particles, 60);
  // The default likelihood: the shipped learned model's three cues.
  EXPECT_EQ(results.cues, (std::vector<std::string>{"edge", "ridge", "flow"}));
  ASSERT_EQ(results.particle_poses.size(), 6u);
  EXPECT_EQ(results.particle_poses[0].cols(), 60);
  EXPECT_TRUE(results.mean_poses.allFinite());
  EXPECT_EQ(results.frame_indices.front(), 0);
  EXPECT_GT(std::filesystem::file_size(overlay), 10000u);
  std::ifstream in(csv);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 7);  // header and 6 frames
  EXPECT_NE(r.output.find("ESS"), std::string::npos) << r.output;
}

TEST_F(TrackCommand, ResultsAreBitIdenticalForOneAndTwoThreads) {
  for (const char* threads : {"1", "2"}) {
    const testing::CommandResult r = RunCommand(std::string("OMP_NUM_THREADS=") + threads + " " +
                                                Track(std::string("t") + threads + ".h5",
                                                      "--particles 80 --frames 5 --seed 9"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const io::Results one = io::ReadResults(dir_->path() / "t1.h5");
  const io::Results two = io::ReadResults(dir_->path() / "t2.h5");
  ASSERT_EQ(one.NumFrames(), 5);
  EXPECT_EQ(one.mean_poses, two.mean_poses);
  EXPECT_EQ(one.map_poses, two.map_poses);
  EXPECT_EQ(one.ess, two.ess);
  EXPECT_EQ(one.log_likelihood, two.log_likelihood);
}

TEST_F(TrackCommand, KilledRunKeepsEveryFinishedFrame) {
  const auto out = dir_->path() / "killed.h5";
  // Start a long run, wait until h5py sees 3 frames, kill it with SIGKILL.
  const std::string script = fmt::format(
      "{} > /dev/null 2>&1 & pid=$!; "
      "for i in $(seq 1 600); do "
      "  n=$(/usr/bin/python3 -c \"import h5py; f = h5py.File('{}', 'r', swmr=True); "
      "print(f['pose'].shape[0])\" 2>/dev/null || echo 0); "
      "  [ \"$n\" -ge 3 ] && break; sleep 0.1; "
      "done; kill -9 $pid; wait $pid; echo killed",
      Track("killed.h5", "--particles 400"), out.string());
  const testing::CommandResult r = RunCommand(script);
  ASSERT_NE(r.output.find("killed"), std::string::npos) << r.output;
  const io::Results results = io::ReadResults(out);
  EXPECT_FALSE(results.complete());
  EXPECT_GE(results.NumFrames(), 3);
  EXPECT_LT(results.NumFrames(), 24);
  EXPECT_TRUE(results.mean_poses.allFinite());
  const testing::CommandResult py = RunCommand(
      "/usr/bin/python3 -c \"import h5py, numpy; f = h5py.File('" + out.string() +
      "', 'r', swmr=True); n = min(f[k].shape[0] for k in ('pose', 'joints3d', 'ess')); "
      "print(n, f.attrs['status'], bool(numpy.isfinite(f['pose'][:n]).all()))\"");
  ASSERT_EQ(py.exit_code, 0) << py.output;
  EXPECT_NE(py.output.find("incomplete True"), std::string::npos) << py.output;
}

// The error line of a failing track run (exit code 1, one line).
std::string ErrorLine(const std::string& command) {
  const testing::CommandResult r = RunCommand(command);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  return r.output;
}

TEST_F(TrackCommand, BadInputGivesOneClearLine) {
  EXPECT_NE(ErrorLine(Track("bad.h5", "--particles 0"))
                .find("conetrack track: error: particles must be in [1, 1000000] (got 0)"),
            std::string::npos);
  EXPECT_NE(ErrorLine(Track("bad.h5", "--prior walking-pca")).find("walking-pca"),
            std::string::npos);
  EXPECT_NE(ErrorLine(Track("bad.h5", "--cues edge,colour")).find("unknown cue 'colour'"),
            std::string::npos);
  EXPECT_NE(ErrorLine(Track("bad.h5", "--cues edge,ridge --likelihood-model placeholder"))
                .find("cue 'ridge' needs a learned likelihood model"),
            std::string::npos);
  EXPECT_NE(ErrorLine(Track("bad.h5", "--likelihood-model " + Quoted(dir_->path() / "none.h5")))
                .find("none.h5 does not exist"),
            std::string::npos);
  EXPECT_NE(ErrorLine(Track("bad.h5", "--cues edge,ridge --cue-weights 1,2,3"))
                .find("--cue-weights: 3 weights for 2 cues"),
            std::string::npos);

  const auto pose = dir_->path() / "bent.yaml";
  testing::WriteTextFile(pose, "units: degrees\npose: {global_tz: 950, right_knee: 200}\n");
  const std::string bent = ErrorLine(TrackFrom(pose, "bad.h5", ""));
  EXPECT_NE(bent.find("bent.yaml"), std::string::npos) << bent;
  EXPECT_NE(bent.find("right_knee"), std::string::npos) << bent;

  const auto seq = dir_->path() / "seq";
  const auto small = dir_->path() / "small.yaml";
  testing::WriteTextFile(small,
                         "%YAML:1.0\n---\nimage_width: 320\nimage_height: 240\n"
                         "camera_matrix: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [300, 0, "
                         "160, 0, 300, 120, 0, 0, 1]}\n"
                         "distortion_coefficients: !!opencv-matrix {rows: 0, cols: 1, dt: d, "
                         "data: []}\n");
  const std::string size = ErrorLine(testing::ConetrackCommand(
      "track " + Quoted(seq / "video.avi") + " --camera " + Quoted(small) + " --init " +
      Quoted(seq / "groundtruth.h5") + " --out " + Quoted(dir_->path() / "bad.h5")));
  EXPECT_NE(size.find("the camera's image is 320x240, but the video"), std::string::npos) << size;

  EXPECT_NE(ErrorLine(Track("bad.h5", "--init-frame 99")).find("--init-frame 99"),
            std::string::npos);

  const auto config = dir_->path() / "bad_config.yaml";
  testing::WriteTextFile(config, "particles: 50\nannealing: {survival: 1.5}\n");
  EXPECT_NE(ErrorLine(Track("bad.h5", "--config " + Quoted(config)))
                .find("bad_config.yaml:2: annealing survival must be in (0, 1) (got 1.5)"),
            std::string::npos);
  // A name no prior or cue has is reported at its line too, before any file is read.
  testing::WriteTextFile(config, "particles: 50\nprior: constant_velocity\n");
  EXPECT_NE(ErrorLine(Track("bad.h5", "--config " + Quoted(config)))
                .find("bad_config.yaml:2: unknown motion prior type 'constant_velocity'"),
            std::string::npos);
  testing::WriteTextFile(config, "cues: [edge, flo]\n");
  EXPECT_NE(ErrorLine(Track("bad.h5", "--config " + Quoted(config)))
                .find("bad_config.yaml:1: unknown cue 'flo' (known: edge, ridge, flow)"),
            std::string::npos);
  const std::string not_results =
      ErrorLine(Track("bad.h5", "--config " + Quoted(seq / "groundtruth.h5")));
  EXPECT_NE(not_results.find("not a conetrack results file"), std::string::npos) << not_results;
}

// A configuration file sets what has no flag of its own (the legs' noise of
// the constant-velocity prior, the annealing), a flag given overrides its
// key, and the results' config holds every setting the run used.
TEST_F(TrackCommand, ConfigFileSetsTheRunAndFlagsOverrideIt) {
  const auto config = dir_->path() / "legs.yaml";
  testing::WriteTextFile(config,
                         "particles: 50\nseed: 4\n"
                         "constant_velocity:\n"
                         "  right_leg: {position: 0.2}\n"
                         "  left_leg: {position: 0.2}\n"
                         "annealing: {survival: 0.3}\n");
  const testing::CommandResult with = RunCommand(
      Track("legs.h5", "--frames 4 --particles 40 --config " + Quoted(config)));
  ASSERT_EQ(with.exit_code, 0) << with.output;
  const testing::CommandResult without =
      RunCommand(Track("plain.h5", "--frames 4 --particles 40 --seed 4"));
  ASSERT_EQ(without.exit_code, 0) << without.output;
  const io::Results legs = io::ReadResults(dir_->path() / "legs.h5");
  const io::Results plain = io::ReadResults(dir_->path() / "plain.h5");
  EXPECT_EQ(legs.num_particles, 40);  // the flag
  EXPECT_EQ(legs.seed, 4u);           // the file
  EXPECT_NE(legs.config_yaml.find("particles: 40\n"), std::string::npos) << legs.config_yaml;
  EXPECT_NE(legs.config_yaml.find("right_leg: {position: 0.2, velocity: 0.0045}"),
            std::string::npos)
      << legs.config_yaml;
  EXPECT_NE(legs.config_yaml.find(
                "annealing: {survival: 0.3, diffusion: 0.5, decay: 0.5, final_survival: 0}"),
            std::string::npos)
      << legs.config_yaml;
  ASSERT_EQ(legs.NumFrames(), 4);
  EXPECT_NE(legs.mean_poses, plain.mean_poses);  // the file's settings were used
  // The final weighting's survival reaches the tracker too.
  testing::WriteTextFile(config, "particles: 40\nseed: 4\nannealing: {final_survival: 0.5}\n");
  ASSERT_EQ(RunCommand(Track("tempered.h5", "--frames 4 --config " + Quoted(config))).exit_code, 0);
  const io::Results tempered = io::ReadResults(dir_->path() / "tempered.h5");
  EXPECT_NE(tempered.config_yaml.find("final_survival: 0.5}"), std::string::npos)
      << tempered.config_yaml;
  EXPECT_NE(tempered.mean_poses, plain.mean_poses);
}

// The README's block of default settings is the command's defaults: a run
// with it as --config records the same settings as a run without.
TEST_F(TrackCommand, TheReadmesDefaultSettingsAreTheDefaults) {
  std::ifstream readme(testing::SourceDir() / "README.md");
  ASSERT_TRUE(readme);
  std::string line, block;
  bool in_section = false, in_block = false;
  while (std::getline(readme, line)) {
    if (line.rfind("**Tracking configuration**", 0) == 0) in_section = true;
    if (in_section && line == "```yaml") {
      in_block = true;
    } else if (in_block && line == "```") {
      break;
    } else if (in_block) {
      block += line + "\n";
    }
  }
  ASSERT_NE(block.find("constant_velocity:"), std::string::npos) << "no settings block";
  const auto config = dir_->path() / "readme_defaults.yaml";
  testing::WriteTextFile(config, block);
  const std::string args = "--frames 2 --particles 30";
  ASSERT_EQ(RunCommand(Track("readme.h5", args + " --config " + Quoted(config))).exit_code, 0);
  ASSERT_EQ(RunCommand(Track("defaults.h5", args)).exit_code, 0);
  const io::Results with = io::ReadResults(dir_->path() / "readme.h5");
  const io::Results without = io::ReadResults(dir_->path() / "defaults.h5");
  EXPECT_EQ(with.config_yaml, without.config_yaml);
  EXPECT_EQ(with.mean_poses, without.mean_poses);
}

// A results file given as --config repeats its run's settings: the same
// poses bit for bit; a flag given changes just its own setting.
// --islands 2: the results hold both islands' particles (weights summing to
// 1), the config records the count, the first island alone is the run of
// the seed, and the estimate differs from it.
TEST_F(TrackCommand, IslandsAreRecordedWithAllTheirParticles) {
  const std::string args = "--frames 3 --particles 30 --seed 5 --save-particles";
  ASSERT_EQ(RunCommand(Track("two.h5", args + " --islands 2")).exit_code, 0);
  ASSERT_EQ(RunCommand(Track("one.h5", args)).exit_code, 0);
  const io::Results two = io::ReadResults(dir_->path() / "two.h5");
  const io::Results one = io::ReadResults(dir_->path() / "one.h5");
  EXPECT_EQ(two.num_particles, 60);
  EXPECT_NE(two.config_yaml.find("islands: 2"), std::string::npos) << two.config_yaml;
  ASSERT_EQ(two.particle_poses.size(), 3u);
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(two.particle_poses[t].cols(), 60);
    EXPECT_NEAR(two.log_weights[t].array().exp().sum(), 1.0, 1e-9);
    EXPECT_EQ(two.particle_poses[t].leftCols(30), one.particle_poses[t]) << t;
  }
  EXPECT_NE(two.joints3d.back(), one.joints3d.back());
  EXPECT_NE(ErrorLine(Track("bad.h5", "--islands 0")).find("islands must be in [1, 64] (got 0)"),
            std::string::npos);
}

// `--reinit auto` is recorded with the run's settings, and a bad mode is
// one clear line (the recovery itself: tests/tracker/reinit_test.cc).
TEST_F(TrackCommand, ReinitModeIsASettingOfTheRun) {
  const std::string args = "--frames 3 --particles 30 --seed 5";
  const testing::CommandResult r = RunCommand(Track("reinit.h5", args + " --reinit auto"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const io::Results results = io::ReadResults(dir_->path() / "reinit.h5");
  EXPECT_NE(results.config_yaml.find("mode: auto"), std::string::npos) << results.config_yaml;
  ASSERT_EQ(RunCommand(Track("no_reinit.h5", args)).exit_code, 0);
  const io::Results plain = io::ReadResults(dir_->path() / "no_reinit.h5");
  EXPECT_NE(plain.config_yaml.find("mode: off"), std::string::npos);
  const std::string bad = ErrorLine(Track("bad.h5", "--reinit sometimes"));
  EXPECT_NE(bad.find("--reinit: unknown mode 'sometimes' (known: auto, detect, off)"),
            std::string::npos)
      << bad;
}

// `--body ground-truth` tracks with the ground truth's own model, its hands
// and feet included, where the default leaves them out; the run differs, and
// a pose file, which has no model, is refused.
TEST_F(TrackCommand, GroundTruthBodyKeepsTheHandsAndFeet) {
  const std::string args = "--frames 3 --particles 30 --seed 5";
  ASSERT_EQ(RunCommand(Track("whole.h5", args + " --body ground-truth")).exit_code, 0);
  ASSERT_EQ(RunCommand(Track("parts.h5", args)).exit_code, 0);
  const io::GroundTruth gt = io::ReadGroundTruth(dir_->path() / "seq" / "groundtruth.h5");
  const io::Results whole = io::ReadResults(dir_->path() / "whole.h5");
  const io::Results parts = io::ReadResults(dir_->path() / "parts.h5");
  ASSERT_EQ(gt.body_model->NumParts(), 14);
  EXPECT_EQ(whole.body_model->NumParts(), 14);
  EXPECT_EQ(parts.body_model->NumParts(), 10);
  EXPECT_EQ(whole.body_model->DofNames(), parts.body_model->DofNames());
  EXPECT_NE(whole.config_yaml.find("body: ground-truth"), std::string::npos) << whole.config_yaml;
  EXPECT_NE(whole.joints3d.back(), parts.joints3d.back());

  const auto pose = dir_->path() / "standing.yaml";
  testing::WriteTextFile(pose, "pose: {global_tz: 950}\n");
  const std::string error = ErrorLine(TrackFrom(pose, "bad.h5", "--body ground-truth"));
  EXPECT_NE(error.find("standing.yaml: --body ground-truth needs a ground-truth file (.h5) as "
                       "--init, not a pose file"),
            std::string::npos)
      << error;
}

TEST_F(TrackCommand, ResultsFileRepeatsItsRun) {
  const auto config = dir_->path() / "first.yaml";
  testing::WriteTextFile(config,
                         "resampling: {scheme: residual, ess_threshold: 1}\n"
                         "constant_velocity: {limit_policy: clamp}\n");
  const std::string first_args = "--frames 4 --particles 40 --seed 6 --passes 1 --config " +
                                 Quoted(config);
  ASSERT_EQ(RunCommand(Track("first.h5", first_args)).exit_code, 0);
  const std::string again_args = "--frames 4 --config " + Quoted(dir_->path() / "first.h5");
  const testing::CommandResult again = RunCommand(Track("again.h5", again_args));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  const testing::CommandResult reseeded = RunCommand(Track("reseeded.h5", again_args + " --seed 7"));
  ASSERT_EQ(reseeded.exit_code, 0) << reseeded.output;
  const io::Results first = io::ReadResults(dir_->path() / "first.h5");
  const io::Results repeat = io::ReadResults(dir_->path() / "again.h5");
  const io::Results other = io::ReadResults(dir_->path() / "reseeded.h5");
  EXPECT_NE(first.config_yaml.find("resampling: {scheme: residual, ess_threshold: 1}"),
            std::string::npos)
      << first.config_yaml;
  EXPECT_EQ(repeat.config_yaml, first.config_yaml);
  EXPECT_EQ(repeat.mean_poses, first.mean_poses);
  EXPECT_EQ(repeat.ess, first.ess);
  EXPECT_EQ(other.seed, 7u);
  EXPECT_NE(other.mean_poses, first.mean_poses);
}

}  // namespace
}  // namespace conetrack
