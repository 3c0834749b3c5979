#include "conetrack/io/results.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/io/body_model_io.h"
#include "testing/testing.h"

namespace conetrack::io {
namespace {

using conetrack::testing::RunCommand;
using conetrack::testing::TempDir;
using conetrack::testing::WriteTextFile;

constexpr int kDofs = 25;
constexpr int kParticles = 7;

std::shared_ptr<const body::BodyModel> DefaultModel() {
  return std::make_shared<const body::BodyModel>(
      ReadBodyModel(conetrack::testing::SourceDir() / "models/body/sidenbladh.yaml"));
}

camera::Camera TestCamera() {
  Eigen::Matrix3d k;
  k << 1000.25, 0, 383.5, 0, 1001.75, 287.5, 0, 0, 1;
  Eigen::VectorXd d(4);
  d << -0.12, 0.034, 0.001, -0.0005;
  return camera::Camera(
      768, 576, k, d,
      camera::LookAt(Eigen::Vector3d(500, -5000, 1500), Eigen::Vector3d(0, 0, 1000)));
}

ResultsMetadata Metadata(bool save_particles) {
  ResultsMetadata m;
  m.fps = 29.97;
  m.config_yaml = "particles: 7\nprior: constant_velocity\n";
  m.video = "out/walk/video.avi";
  m.seed = 0xfedcba9876543210ULL;  // above INT64_MAX: stored bit for bit
  m.num_particles = kParticles;
  m.prior = "constant_velocity";
  m.cues = {"edge", "ridge"};
  m.save_particles = save_particles;
  return m;
}

// Deterministic frame contents with awkward doubles; the particle matrices
// live in the caller (the frame only points to them).
struct FrameData {
  ResultsFrame frame;
  Eigen::MatrixXd particles;
  Eigen::VectorXd log_weights;
};
FrameData FrameOf(int i) {
  FrameData data;
  ResultsFrame& f = data.frame;
  f.frame_index = 10 + i;
  f.mean_pose.resize(kDofs);
  f.map_pose.resize(kDofs);
  for (int j = 0; j < kDofs; ++j) {
    f.mean_pose[j] = std::sin(0.1 * i + j) * (j < 3 ? 1000.0 : 1.0) / 3.0;
    f.map_pose[j] = std::cos(0.2 * i + j) / 7.0;
  }
  for (int c = 0; c < body::kNumJoints; ++c) {
    for (int r = 0; r < 3; ++r) f.joints3d(r, c) = i * 1000.0 + c * 10.0 + r + 1.0 / 7.0;
    for (int r = 0; r < 2; ++r) f.joints2d(r, c) = i + c * 20.0 + r * 0.5 + 1.0 / 3.0;
    f.joint_spread[c] = c + i / 11.0;
  }
  f.ess = 3.25 + i;
  f.log_likelihood = -1234.5 / (i + 1);
  f.flags = i % 2 == 0 ? kFlagResampled : (kFlagResampled | kFlagDegenerateWeights);
  data.particles.resize(kDofs, kParticles);
  for (int p = 0; p < kParticles; ++p)
    for (int j = 0; j < kDofs; ++j) data.particles(j, p) = i * 100.0 + p + j / 9.0;
  data.log_weights.resize(kParticles);
  for (int p = 0; p < kParticles; ++p) data.log_weights[p] = -p / 3.0 - i;
  return data;
}

void Append(ResultsWriter* w, int i, bool with_particles) {
  FrameData data = FrameOf(i);
  if (with_particles) {
    data.frame.particle_poses = &data.particles;
    data.frame.log_weights = &data.log_weights;
  }
  w->AppendFrame(data.frame);
}

void ExpectFrame(const Results& r, int row, int i) {
  const FrameData data = FrameOf(i);
  const ResultsFrame& f = data.frame;
  EXPECT_EQ(r.frame_indices[row], f.frame_index);
  EXPECT_EQ(Eigen::VectorXd(r.mean_poses.row(row).transpose()), f.mean_pose) << row;
  EXPECT_EQ(Eigen::VectorXd(r.map_poses.row(row).transpose()), f.map_pose) << row;
  EXPECT_EQ(r.joints3d[row], f.joints3d) << row;
  EXPECT_EQ(r.joints2d[row], f.joints2d) << row;
  EXPECT_EQ(Eigen::VectorXd(r.joint_spread.row(row).transpose()), Eigen::VectorXd(f.joint_spread));
  EXPECT_EQ(r.ess[row], f.ess);
  EXPECT_EQ(r.log_likelihood[row], f.log_likelihood);
  EXPECT_EQ(r.flags[row], f.flags);
  if (r.save_particles) {
    EXPECT_EQ(r.particle_poses[row], data.particles) << row;
    EXPECT_EQ(r.log_weights[row], data.log_weights) << row;
  }
}

void RoundTrip(bool save_particles) {
  TempDir dir;
  const auto model = DefaultModel();
  const camera::Camera cam = TestCamera();
  {
    ResultsWriter w(dir / "r.h5", cam, *model, Metadata(save_particles));
    for (int i = 0; i < 6; ++i) Append(&w, i, save_particles);
    EXPECT_EQ(w.num_frames(), 6);
    w.Close();
  }
  const Results r = ReadResults(dir / "r.h5");
  const ResultsMetadata m = Metadata(save_particles);
  EXPECT_EQ(r.status, "complete");
  EXPECT_TRUE(r.complete());
  EXPECT_EQ(r.fps, m.fps);
  EXPECT_EQ(r.config_yaml, m.config_yaml);
  EXPECT_EQ(ReadResultsConfig(dir / "r.h5"), m.config_yaml);
  EXPECT_EQ(r.video, m.video);
  EXPECT_EQ(r.seed, m.seed);
  EXPECT_EQ(r.num_particles, kParticles);
  EXPECT_EQ(r.prior, m.prior);
  EXPECT_EQ(r.cues, m.cues);
  EXPECT_EQ(r.save_particles, save_particles);
  EXPECT_EQ(r.conetrack_version, Version());
  EXPECT_EQ(r.created.size(), 20u) << r.created;
  ASSERT_EQ(r.dof_names.size(), size_t{kDofs});
  for (int j = 0; j < kDofs; ++j) {
    EXPECT_EQ(r.dof_names[j], model->dof(j).name);
    EXPECT_EQ(r.dof_units[j], j < 3 ? "mm" : "rad");
  }
  ASSERT_EQ(r.NumFrames(), 6);
  ASSERT_EQ(r.mean_poses.rows(), 6);
  ASSERT_EQ(r.mean_poses.cols(), kDofs);
  ASSERT_EQ(r.joint_spread.cols(), body::kNumJoints);
  EXPECT_EQ(r.particle_poses.size(), save_particles ? 6u : 0u);
  EXPECT_EQ(r.log_weights.size(), save_particles ? 6u : 0u);
  for (int i = 0; i < 6; ++i) ExpectFrame(r, i, i);
  EXPECT_EQ(BodyModelToYaml(*r.body_model), BodyModelToYaml(*model));
  EXPECT_EQ(r.camera.width(), 768);
  EXPECT_EQ(r.camera.camera_matrix(), cam.camera_matrix());
  EXPECT_EQ(r.camera.distortion(), cam.distortion());
  EXPECT_EQ(r.camera.cam_from_world().translation(), cam.cam_from_world().translation());
}

TEST(Results, RoundTripWithoutParticles) { RoundTrip(false); }
TEST(Results, RoundTripWithParticles) { RoundTrip(true); }

TEST(Results, LayoutAsDocumentedForH5py) {
  TempDir dir;
  const auto model = DefaultModel();
  {
    ResultsWriter w(dir / "r.h5", TestCamera(), *model, Metadata(true));
    for (int i = 0; i < 3; ++i) Append(&w, i, true);
    w.Close();
  }
  const std::string script = R"(
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
a = f.attrs
assert a["format"] == "conetrack.results", a["format"]
assert int(a["format_version"]) == 1 and a["status"] == "complete"
assert float(a["fps"]) == 29.97 and a["video"] == "out/walk/video.avi"
assert int(a["num_particles"]) == 7 and a["prior"] == "constant_velocity"
assert list(a["cues"]) == ["edge", "ridge"], a["cues"]
assert a["seed"].dtype == np.int64
for k, shape in (("pose", (3, 25)), ("map_pose", (3, 25)), ("joints3d", (3, 15, 3)),
                 ("joints2d", (3, 15, 2)), ("joint_spread", (3, 15)), ("ess", (3,)),
                 ("log_likelihood", (3,)), ("flags", (3,)), ("frame_index", (3,)),
                 ("particles/pose", (3, 7, 25)), ("particles/log_weights", (3, 7))):
    assert f[k].shape == shape, (k, f[k].shape)
assert f["flags"].dtype == np.int64 and list(f["flags"][:]) == [2, 3, 2]
assert list(f["frame_index"][:]) == [10, 11, 12]
assert list(f["pose"].attrs["dof_names"])[:2] == ["global_tx", "global_ty"]
assert abs(f["particles/pose"][2, 3, 9] - (200 + 3 + 1)) < 1e-12
assert abs(f["joints3d"][2, 4, 1] - (2000 + 40 + 1 + 1 / 7)) < 1e-12
assert f["camera/camera_matrix"].shape == (3, 3) and "yaml" in f["body_model"].attrs
print("layout ok")
)";
  WriteTextFile(dir / "check.py", script);
  const auto result =
      RunCommand("/usr/bin/python3 " + (dir / "check.py").string() + " " + (dir / "r.h5").string());
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("layout ok"), std::string::npos) << result.output;
}

// A child writes 5 frames and dies without Close: the 5 frames are readable,
// by ReadResults and by h5py in SWMR mode.
// The failure detector's /reinit rows (frames with and without searches, a
// chain not watched) come back as written, and the events carry their
// frames' indices.
TEST(Results, ReinitJudgementsAndEventsRoundTrip) {
  TempDir dir;
  ResultsMetadata m = Metadata(false);
  m.reinit_chains = {"torso", "left_arm", "right_arm"};
  m.reinit_features = {"a", "b"};
  const auto reinit_frame = [](int i) {
    FrameData data = FrameOf(i);
    ResultsFrame& f = data.frame;
    f.reinit_features.resize(2, 3);
    f.reinit_features << std::nan(""), 0.5 + i, -1.25 * i, std::nan(""), 3.0 / (i + 1), 7.0;
    f.reinit_probability = Eigen::Vector3d(std::nan(""), 0.1 * i, 0.9);
    f.reinit_lost = {0, 0, i >= 2 ? 1 : 0};
    if (i == 2 || i == 3) f.reinit_events.push_back({0, 2, 0.9, -50.5, -10.25 + i, 1234, 10 * i});
    if (i == 3) f.reinit_events.push_back({0, 1, 0.3, -5.0, -5.0, 99, 0});
    return data;
  };
  {
    ResultsWriter w(dir / "r.h5", TestCamera(), *DefaultModel(), m);
    for (int i = 0; i < 4; ++i) w.AppendFrame(reinit_frame(i).frame);
    w.Close();
  }
  const Results r = ReadResults(dir / "r.h5");
  EXPECT_EQ(r.reinit_chains, m.reinit_chains);
  EXPECT_EQ(r.reinit_features, m.reinit_features);
  ASSERT_EQ(r.NumFrames(), 4);
  ASSERT_EQ(r.reinit_feature_rows.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const ResultsFrame f = reinit_frame(i).frame;
    EXPECT_TRUE(std::isnan(r.reinit_feature_rows[i](0, 0)));
    EXPECT_EQ(r.reinit_feature_rows[i].rightCols(2), f.reinit_features.rightCols(2)) << i;
    EXPECT_TRUE(std::isnan(r.reinit_probability(i, 0)));
    EXPECT_EQ(r.reinit_probability(i, 1), 0.1 * i);
    EXPECT_EQ(r.reinit_lost(i, 2), i >= 2 ? 1.0 : 0.0);
  }
  ASSERT_EQ(r.reinit_events.size(), 3u);
  EXPECT_EQ(r.reinit_events[0].frame_index, 12);
  EXPECT_EQ(r.reinit_events[0].chain, 2);
  EXPECT_EQ(r.reinit_events[0].score_after, -8.25);
  EXPECT_EQ(r.reinit_events[0].evaluations, 1234);
  EXPECT_EQ(r.reinit_events[0].injected, 20);
  EXPECT_EQ(r.reinit_events[2].frame_index, 13);
  EXPECT_EQ(r.reinit_events[2].chain, 1);
  EXPECT_EQ(r.reinit_events[2].injected, 0);

  // A file of a run without the detector has no /reinit: nothing is read.
  {
    ResultsWriter w(dir / "plain.h5", TestCamera(), *DefaultModel(), Metadata(false));
    Append(&w, 0, false);
    w.Close();
  }
  const Results plain = ReadResults(dir / "plain.h5");
  EXPECT_TRUE(plain.reinit_chains.empty());
  EXPECT_TRUE(plain.reinit_events.empty());
  // Rows not sized to the metadata's chains are the caller's bug.
  ResultsWriter w(dir / "bad.h5", TestCamera(), *DefaultModel(), m);
  FrameData bad = reinit_frame(0);
  bad.frame.reinit_lost.pop_back();
  EXPECT_THROW(w.AppendFrame(bad.frame), InternalError);
}

TEST(Results, KilledWriterLeavesItsFramesReadable) {
  TempDir dir;
  const std::filesystem::path path = dir / "killed.h5";
  const auto model = DefaultModel();
  const camera::Camera cam = TestCamera();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      ResultsWriter w(path, cam, *model, Metadata(true));
      for (int i = 0; i < 5; ++i) Append(&w, i, true);
      raise(SIGKILL);  // dies with the writer open
    } catch (...) {
      _exit(3);
    }
    _exit(4);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;

  const Results r = ReadResults(path);
  EXPECT_EQ(r.status, "incomplete");
  EXPECT_FALSE(r.complete());
  ASSERT_EQ(r.NumFrames(), 5);
  ASSERT_TRUE(r.save_particles);
  for (int i = 0; i < 5; ++i) ExpectFrame(r, i, i);

  const std::string script = R"(
import sys, json, h5py
with h5py.File(sys.argv[1], "r", swmr=True) as f:
    n = min(d.shape[0] for d in f.values() if isinstance(d, h5py.Dataset))
    n = min([n] + [d.shape[0] for d in f["particles"].values()])
    print(json.dumps({"status": f.attrs["status"], "n": n,
                      "frame_index": f["frame_index"][:n].tolist()}))
)";
  WriteTextFile(dir / "read.py", script);
  const auto result =
      RunCommand("/usr/bin/python3 " + (dir / "read.py").string() + " " + path.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json out = nlohmann::json::parse(result.output);
  EXPECT_EQ(out["status"], "incomplete");
  EXPECT_EQ(out["n"], 5);
  EXPECT_EQ(out["frame_index"], nlohmann::json({10, 11, 12, 13, 14}));
}

TEST(Results, OtherFormatsAndMissingFilesNameTheFile) {
  TempDir dir;
  const auto model = DefaultModel();
  {
    GroundTruthWriter w(dir / "gt.h5", TestCamera(), *model, 25.0, "");
    w.Close();
  }
  const InputError e = conetrack::testing::ErrorOf([&] { ReadResults(dir / "gt.h5"); });
  EXPECT_EQ(e.file(), (dir / "gt.h5").string());
  EXPECT_NE(e.message().find("not a conetrack results file (format 'conetrack.groundtruth'"),
            std::string::npos)
      << e.what();
  const InputError missing = conetrack::testing::ErrorOf([&] { ReadResults(dir / "no.h5"); });
  EXPECT_EQ(missing.file(), (dir / "no.h5").string());
  // And the ground-truth reader refuses a results file.
  {
    ResultsWriter w(dir / "r.h5", TestCamera(), *model, Metadata(false));
    w.Close();
  }
  const InputError gt_error = conetrack::testing::ErrorOf([&] { ReadGroundTruth(dir / "r.h5"); });
  EXPECT_NE(gt_error.message().find("not a conetrack ground-truth file"), std::string::npos);
  EXPECT_EQ(ReadResults(dir / "r.h5").NumFrames(), 0);
}

TEST(Results, BadMetadataIsAnInputErrorAndBadFramesAnInternalError) {
  TempDir dir;
  const auto model = DefaultModel();
  ResultsMetadata m = Metadata(false);
  m.fps = 0;
  EXPECT_THROW(ResultsWriter(dir / "a.h5", TestCamera(), *model, m), InputError);
  m = Metadata(false);
  m.num_particles = 0;
  EXPECT_THROW(ResultsWriter(dir / "a.h5", TestCamera(), *model, m), InputError);

  ResultsWriter plain(dir / "b.h5", TestCamera(), *model, Metadata(false));
  FrameData data = FrameOf(0);
  data.frame.mean_pose.resize(3);
  EXPECT_THROW(plain.AppendFrame(data.frame), InternalError);
  data = FrameOf(0);
  data.frame.map_pose.resize(26);
  EXPECT_THROW(plain.AppendFrame(data.frame), InternalError);

  ResultsWriter with_particles(dir / "c.h5", TestCamera(), *model, Metadata(true));
  data = FrameOf(0);
  EXPECT_THROW(with_particles.AppendFrame(data.frame), InternalError);  // no particles
  Eigen::MatrixXd too_few = data.particles.leftCols(3);
  data.frame.particle_poses = &too_few;
  data.frame.log_weights = &data.log_weights;
  EXPECT_THROW(with_particles.AppendFrame(data.frame), InternalError);
  EXPECT_EQ(with_particles.num_frames(), 0);
}

}  // namespace
}  // namespace conetrack::io
