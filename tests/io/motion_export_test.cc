#include "conetrack/io/motion_export.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "conetrack/core/error.h"
#include "conetrack/io/body_model_io.h"
#include "testing/testing.h"

namespace conetrack::io {
namespace {

using conetrack::testing::TempDir;

// Three frames (indices 10..12) at 20 fps of the default body with distinct values.
std::filesystem::path WriteGroundTruth(const std::filesystem::path& dir) {
  const body::BodyModel model =
      ReadBodyModel(conetrack::testing::SourceDir() / "models/body/sidenbladh.yaml");
  const camera::Camera camera = camera::Camera::FromFieldOfView(
      640, 480, 1.0, camera::LookAt(Eigen::Vector3d(0, -4000, 1000), Eigen::Vector3d(0, 0, 1000)));
  GroundTruthWriter w(dir / "gt.h5", camera, model, 20.0, "");
  for (int f = 0; f < 3; ++f) {
    Eigen::VectorXd q = Eigen::VectorXd::Constant(model.NumDofs(), 0.01 * f);
    body::Joints3d j3 = body::Joints3d::Constant(100.0 * f + 0.5);
    j3(2, 14) = 1234.5 + f;
    Joints2d j2 = Joints2d::Constant(10.0 * f + 0.25);
    w.AppendFrame(10 + f, q, j3, j2);
  }
  w.Close();
  return dir / "gt.h5";
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

TEST(MotionExport, GroundTruthToCsvAndJson) {
  TempDir dir;
  const ExportedMotion m = ReadExportedMotion(WriteGroundTruth(dir.path()));
  EXPECT_EQ(m.kind, "groundtruth");
  EXPECT_EQ(m.fps, 20.0);
  ASSERT_EQ(m.poses.size(), 3u);
  EXPECT_EQ(m.frame_indices, (std::vector<int64_t>{10, 11, 12}));

  WriteMotionCsv(dir.path() / "m.csv", m);
  std::ifstream csv(dir.path() / "m.csv");
  std::string header, line;
  std::getline(csv, header);
  const std::vector<std::string> names = Split(header);
  ASSERT_EQ(names.size(), 2u + m.dof_names.size() + 15 * 5);
  EXPECT_EQ(names[0], "frame");
  EXPECT_EQ(names[1], "time_s");
  EXPECT_EQ(names[2], m.dof_names[0]);
  EXPECT_EQ(names.back(), "right_ankle_v_px");
  EXPECT_EQ(names[names.size() - 3], "right_ankle_z_mm");
  int rows = 0;
  std::vector<std::string> last;
  while (std::getline(csv, line)) {
    last = Split(line);
    ++rows;
  }
  EXPECT_EQ(rows, 3);
  ASSERT_EQ(last.size(), names.size());
  EXPECT_EQ(last[0], "12");
  EXPECT_DOUBLE_EQ(std::stod(last[1]), 2 / 20.0);
  EXPECT_DOUBLE_EQ(std::stod(last[2]), 0.02);
  EXPECT_DOUBLE_EQ(std::stod(last[names.size() - 3]), 1236.5);
  EXPECT_DOUBLE_EQ(std::stod(last.back()), 20.25);

  WriteMotionJson(dir.path() / "m.json", m);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir.path() / "m.json"));
  EXPECT_EQ(j["format"], "conetrack.motion");
  EXPECT_EQ(j["source"], "groundtruth");
  EXPECT_EQ(j["joint_names"].size(), 15u);
  ASSERT_EQ(j["frames"].size(), 3u);
  EXPECT_EQ(j["frames"][1]["frame"], 11);
  EXPECT_DOUBLE_EQ(j["frames"][1]["pose"][4].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(j["frames"][2]["joints3d"][14][2].get<double>(), 1236.5);
  EXPECT_DOUBLE_EQ(j["frames"][2]["joints2d"][3][0].get<double>(), 20.25);
}

TEST(MotionExport, MissingFileAndUnwritableOutputsAreInputErrors) {
  TempDir dir;
  EXPECT_THROW(ReadExportedMotion(dir.path() / "none.h5"), InputError);
  const ExportedMotion m = ReadExportedMotion(WriteGroundTruth(dir.path()));
  EXPECT_THROW(WriteMotionCsv(dir.path() / "no_dir" / "m.csv", m), InputError);
  EXPECT_THROW(WriteMotionJson(dir.path() / "no_dir" / "m.json", m), InputError);
}

}  // namespace
}  // namespace conetrack::io
