#include "conetrack/io/ground_truth.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <functional>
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

std::shared_ptr<const body::BodyModel> DefaultModel() {
  return std::make_shared<const body::BodyModel>(
      ReadBodyModel(conetrack::testing::SourceDir() / "models/body/sidenbladh.yaml"));
}

camera::Camera TestCamera() {
  Eigen::Matrix3d k;
  k << 1000.25, 0, 383.5, 0, 1001.75, 287.5, 0, 0, 1;
  Eigen::VectorXd d(5);
  d << -0.12, 0.034, 0.001, -0.0005, 0.0;
  return camera::Camera(
      768, 576, k, d,
      camera::LookAt(Eigen::Vector3d(500, -5000, 1500), Eigen::Vector3d(0, 0, 1000)));
}

// Deterministic frame contents with awkward doubles.
Eigen::VectorXd PoseOf(int frame, int num_dofs) {
  Eigen::VectorXd q(num_dofs);
  for (int j = 0; j < num_dofs; ++j)
    q[j] = std::sin(0.1 * frame + j) * (j < 3 ? 1000.0 : 1.0) / 3.0;
  return q;
}
body::Joints3d Joints3dOf(int frame) {
  body::Joints3d j;
  for (int c = 0; c < body::kNumJoints; ++c)
    for (int r = 0; r < 3; ++r) j(r, c) = frame * 1000.0 + c * 10.0 + r + 1.0 / 7.0;
  return j;
}
Joints2d Joints2dOf(int frame) {
  Joints2d j;
  for (int c = 0; c < body::kNumJoints; ++c)
    for (int r = 0; r < 2; ++r) j(r, c) = frame + c * 20.0 + r * 0.5 + 1.0 / 3.0;
  return j;
}

const char* kConfig = "# synth config\nseed: 7\nframes: 12\nprior: {type: walking, speed: 1.2}\n";

// A python3 that has h5py, or "" (the interpreter on PATH may lack it).
std::string PythonWithH5py() {
  static const std::string found = [] {
    for (const char* python : {"python3", "/usr/bin/python3"})
      if (RunCommand(std::string(python) + " -c 'import h5py, numpy'").exit_code == 0)
        return python;
    return "";
  }();
  return found;
}

TEST(GroundTruth, RoundTripIsBitIdentical) {
  TempDir dir;
  const auto model = DefaultModel();
  const camera::Camera cam = TestCamera();
  {
    GroundTruthWriter w(dir / "gt.h5", cam, *model, 30.0, kConfig);
    for (int i = 0; i < 12; ++i)
      w.AppendFrame(100 + i, PoseOf(i, 25), Joints3dOf(i), Joints2dOf(i));
    EXPECT_EQ(w.num_frames(), 12);
    w.Close();
  }
  const GroundTruth gt = ReadGroundTruth(dir / "gt.h5");
  EXPECT_EQ(gt.status, "complete");
  EXPECT_TRUE(gt.complete());
  EXPECT_EQ(gt.fps, 30.0);
  EXPECT_EQ(gt.config_yaml, kConfig);
  EXPECT_EQ(gt.conetrack_version, Version());
  // ISO 8601 UTC: YYYY-MM-DDTHH:MM:SSZ.
  const std::string pattern = "dddd-dd-ddTdd:dd:ddZ";
  ASSERT_EQ(gt.created.size(), pattern.size()) << gt.created;
  for (size_t i = 0; i < pattern.size(); ++i)
    EXPECT_TRUE(pattern[i] == 'd' ? std::isdigit(static_cast<unsigned char>(gt.created[i])) != 0
                                  : gt.created[i] == pattern[i])
        << gt.created;
  ASSERT_EQ(gt.NumFrames(), 12);
  ASSERT_EQ(gt.dof_names.size(), 25u);
  for (int j = 0; j < 25; ++j) {
    EXPECT_EQ(gt.dof_names[j], model->dof(j).name);
    EXPECT_EQ(gt.dof_units[j], j < 3 ? "mm" : "rad");
  }
  ASSERT_EQ(gt.poses.rows(), 12);
  ASSERT_EQ(gt.poses.cols(), 25);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(gt.frame_indices[i], 100 + i);
    EXPECT_EQ(Eigen::VectorXd(gt.poses.row(i).transpose()), PoseOf(i, 25)) << i;
    EXPECT_EQ(gt.joints3d[i], Joints3dOf(i)) << i;
    EXPECT_EQ(gt.joints2d[i], Joints2dOf(i)) << i;
  }
  EXPECT_EQ(BodyModelToYaml(*gt.body_model), BodyModelToYaml(*model));
  EXPECT_EQ(gt.camera.width(), 768);
  EXPECT_EQ(gt.camera.height(), 576);
  EXPECT_EQ(gt.camera.camera_matrix(), cam.camera_matrix());
  EXPECT_EQ(gt.camera.distortion(), cam.distortion());
  EXPECT_EQ(gt.camera.num_distortion_coefficients(), 5);
  EXPECT_EQ(gt.camera.cam_from_world().translation(), cam.cam_from_world().translation());
  EXPECT_LT(
      (gt.camera.cam_from_world().linear() - cam.cam_from_world().linear()).cwiseAbs().maxCoeff(),
      1e-15);
}

TEST(GroundTruth, LayoutAsDocumentedForH5py) {
  const std::string python = PythonWithH5py();
  if (python.empty()) GTEST_SKIP() << "no python3 with h5py";
  TempDir dir;
  const auto model = DefaultModel();
  {
    GroundTruthWriter w(dir / "gt.h5", TestCamera(), *model, 25.0, kConfig);
    for (int i = 0; i < 3; ++i) w.AppendFrame(i, PoseOf(i, 25), Joints3dOf(i), Joints2dOf(i));
    w.Close();
  }
  const std::string script = R"(
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
a = f.attrs
assert a["format"] == "conetrack.groundtruth", a["format"]
assert int(a["format_version"]) == 1
assert a["status"] == "complete"
assert float(a["fps"]) == 25.0
assert a["config"].startswith("# synth config")
assert isinstance(a["created"], str) and a["created"].endswith("Z")
assert isinstance(a["conetrack_version"], str)
p = f["pose"]
assert p.shape == (3, 25) and p.dtype == np.float64, (p.shape, p.dtype)
assert list(p.attrs["dof_names"])[:4] == ["global_tx", "global_ty", "global_tz", "global_rx"]
assert list(p.attrs["dof_units"])[:4] == ["mm", "mm", "mm", "rad"]
j3 = f["joints3d"]
assert j3.shape == (3, 15, 3) and j3.dtype == np.float64
assert j3.attrs["units"] == "mm" and j3.attrs["frame"] == "world"
assert list(j3.attrs["joint_names"])[:3] == ["pelvis", "thorax", "head"]
assert abs(j3[2, 4, 1] - (2000 + 40 + 1 + 1 / 7)) < 1e-12, j3[2, 4, 1]
j2 = f["joints2d"]
assert j2.shape == (3, 15, 2) and j2.attrs["units"] == "px"
assert abs(j2[1, 3, 1] - (1 + 60 + 0.5 + 1 / 3)) < 1e-12
assert f["frame_index"].dtype == np.int64 and list(f["frame_index"][:]) == [0, 1, 2]
c = f["camera"]
assert int(c.attrs["image_width"]) == 768 and int(c.attrs["image_height"]) == 576
assert c["camera_matrix"].shape == (3, 3) and c["camera_matrix"][0, 2] == 383.5
assert c["distortion_coefficients"].shape == (5,)
assert c["cam_from_world_rotation"].shape == (3,)
assert c["cam_from_world_translation"].shape == (3,)
b = f["body_model"]
assert b.attrs["name"] == "sidenbladh" and "left_shin" in b.attrs["yaml"]
print("layout ok")
)";
  WriteTextFile(dir / "check.py", script);
  const auto result =
      RunCommand(python + " " + (dir / "check.py").string() + " " + (dir / "gt.h5").string());
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("layout ok"), std::string::npos) << result.output;
}

// A child writes frames and is killed with SIGKILL; every frame it had
// completed must be readable, by the C++ reader and by h5py.
void KillWhileWriting(int sleep_us, int kill_after) {
  TempDir dir;
  const std::filesystem::path path = dir / "killed.h5";
  const auto model = DefaultModel();
  const camera::Camera cam = TestCamera();
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    try {
      GroundTruthWriter w(path, cam, *model, 25.0, kConfig);
      for (int i = 0; i < 100000; ++i) {
        w.AppendFrame(i, PoseOf(i, 25), Joints3dOf(i), Joints2dOf(i));
        if (write(fds[1], &i, sizeof(i)) != sizeof(i)) _exit(4);
        if (sleep_us > 0) usleep(sleep_us);
      }
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  close(fds[1]);
  int completed = 0, value = 0;
  while (completed < kill_after && read(fds[0], &value, sizeof(value)) == sizeof(value))
    completed = value + 1;
  ASSERT_EQ(completed, kill_after) << "the writer stopped early";
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  while (read(fds[0], &value, sizeof(value)) == sizeof(value)) completed = value + 1;
  close(fds[0]);

  // Every frame reported complete is there; at most the one in progress more.
  const GroundTruth gt = ReadGroundTruth(path);
  EXPECT_EQ(gt.status, "incomplete");
  EXPECT_GE(gt.NumFrames(), completed);
  EXPECT_LE(gt.NumFrames(), completed + 1);
  for (int i = 0; i < gt.NumFrames(); ++i) {
    ASSERT_EQ(gt.frame_indices[i], i);
    EXPECT_EQ(Eigen::VectorXd(gt.poses.row(i).transpose()), PoseOf(i, 25)) << i;
    EXPECT_EQ(gt.joints3d[i], Joints3dOf(i)) << i;
    EXPECT_EQ(gt.joints2d[i], Joints2dOf(i)) << i;
  }
  EXPECT_EQ(gt.body_model->NumDofs(), 25);
  EXPECT_EQ(gt.config_yaml, kConfig);

  const std::string python = PythonWithH5py();
  if (python.empty()) {
    std::cout << "[  NOTE    ] no python3 with h5py: the h5py half is skipped\n";
    return;
  }
  const std::string script = R"(
import sys, json, h5py
with h5py.File(sys.argv[1], "r", swmr=True) as f:
    n = min(f[k].shape[0] for k in ("pose", "joints3d", "joints2d", "frame_index"))
    print(json.dumps({"status": f.attrs["status"], "n": n,
                      "pose": f["pose"][:n].tolist(),
                      "joints3d": f["joints3d"][:n].tolist(),
                      "frame_index": f["frame_index"][:n].tolist()}))
)";
  WriteTextFile(dir / "read.py", script);
  const auto result = RunCommand(python + " " + (dir / "read.py").string() + " " + path.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json out = nlohmann::json::parse(result.output);
  EXPECT_EQ(out["status"], "incomplete");
  const int n = out["n"].get<int>();
  EXPECT_EQ(n, gt.NumFrames());
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(out["frame_index"][i].get<int64_t>(), i);
    const Eigen::VectorXd q = PoseOf(i, 25);
    for (int j = 0; j < 25; ++j) EXPECT_EQ(out["pose"][i][j].get<double>(), q[j]) << i << " " << j;
    const body::Joints3d joints = Joints3dOf(i);
    for (int c = 0; c < body::kNumJoints; ++c)
      for (int r = 0; r < 3; ++r) EXPECT_EQ(out["joints3d"][i][c][r].get<double>(), joints(r, c));
  }
}

TEST(GroundTruth, KilledWriterLeavesEveryCompletedFrameReadable) {
  KillWhileWriting(/*sleep_us=*/20000, /*kill_after=*/4);
}

TEST(GroundTruth, KilledAtFullSpeedLeavesAConsistentFile) {
  // No pause between frames: the kill lands in the middle of writing.
  KillWhileWriting(/*sleep_us=*/0, /*kill_after=*/200);
}

TEST(GroundTruth, UnwritablePathAndWrongFiles) {
  TempDir dir;
  const auto model = DefaultModel();
  try {
    GroundTruthWriter w(dir / "no_such_dir" / "gt.h5", TestCamera(), *model, 25.0, "");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "no_such_dir" / "gt.h5").string());
  }
  EXPECT_THROW(GroundTruthWriter(dir / "gt.h5", TestCamera(), *model, 0.0, ""), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "gt.h5"));
  WriteTextFile(dir / "file", "x");
  EXPECT_THROW(GroundTruthWriter(dir / "file" / "gt.h5", TestCamera(), *model, 25.0, ""),
               InputError);
  try {
    ReadGroundTruth(dir / "missing.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "missing.h5").string());
  }
  {
    H5Writer w(dir / "other.h5");
    w.SetAttribute("/", "format", std::string("something.else"));
    w.Close();
  }
  try {
    ReadGroundTruth(dir / "other.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("not a conetrack ground-truth file (format 'something.else'"),
              std::string::npos)
        << e.what();
  }
}

TEST(GroundTruth, ZeroFramesAndNoDistortion) {
  TempDir dir;
  const auto model = DefaultModel();
  const camera::Camera cam = camera::Camera::FromFieldOfView(320, 240, 0.8);
  {
    GroundTruthWriter w(dir / "empty.h5", cam, *model, 25.0, "");
    w.Close();
  }
  const GroundTruth gt = ReadGroundTruth(dir / "empty.h5");
  EXPECT_TRUE(gt.complete());
  EXPECT_EQ(gt.NumFrames(), 0);
  EXPECT_EQ(gt.poses.rows(), 0);
  EXPECT_EQ(gt.camera.num_distortion_coefficients(), 0);
  EXPECT_EQ(gt.camera.camera_matrix(), cam.camera_matrix());
}

}  // namespace
}  // namespace conetrack::io
