#include "conetrack/io/pose_io.h"

#include <gtest/gtest.h>

#include <functional>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/io/body_model_io.h"
#include "testing/testing.h"

namespace conetrack::io {
namespace {

using conetrack::testing::ErrorOf;

using conetrack::testing::TempDir;
using conetrack::testing::WriteTextFile;

std::shared_ptr<const body::BodyModel> DefaultModel() {
  return std::make_shared<const body::BodyModel>(
      ReadBodyModel(conetrack::testing::SourceDir() / "models/body/sidenbladh.yaml"));
}

body::BodyPose SomePose(std::shared_ptr<const body::BodyModel> model) {
  body::BodyPose pose(model);
  for (int i = 0; i < model->NumDofs(); ++i) pose.mutable_values()[i] = 0.01 * (i + 1) / 3.0 - 0.05;
  pose.Set("global_tz", 987.654321);
  pose.Set("left_knee", 1.0 / 7.0);
  return pose;
}

TEST(PoseIo, YamlAndJsonRoundTripsInRadiansAreExact) {
  const auto model = DefaultModel();
  const body::BodyPose pose = SomePose(model);
  TempDir dir;
  for (const char* name : {"pose.yaml", "pose.yml", "pose.json"}) {
    WritePose(dir / name, pose);
    const body::BodyPose back = ReadPose(dir / name, model);
    EXPECT_EQ(back.values(), pose.values()) << name;
  }
}

TEST(PoseIo, DegreesConvertAnglesButNotTranslations) {
  const auto model = DefaultModel();
  const body::BodyPose pose = SomePose(model);
  TempDir dir;
  for (const char* name : {"deg.yaml", "deg.json"}) {
    WritePose(dir / name, pose, AngleUnit::kDegrees);
    const body::BodyPose back = ReadPose(dir / name, model);
    EXPECT_TRUE(back.values().isApprox(pose.values(), 1e-14)) << name;
    EXPECT_EQ(back.Get("global_tz"), 987.654321) << name;  // mm, untouched
  }
  const body::BodyPose p = ParsePose("units: degrees\npose:\n  left_elbow: 90\n  global_tx: 90\n",
                                     PoseFormat::kYaml, "p.yaml", model);
  EXPECT_DOUBLE_EQ(p.Get("left_elbow"), kPi / 2);
  EXPECT_EQ(p.Get("global_tx"), 90);
}

TEST(PoseIo, OmittedDofsAreZero) {
  const auto model = DefaultModel();
  const body::BodyPose p = ParsePose(R"({"units": "radians", "pose": {"right_knee": 0.5}})",
                                     PoseFormat::kJson, "p.json", model);
  for (int i = 0; i < model->NumDofs(); ++i)
    EXPECT_EQ(p.values()[i], model->dof(i).name == "right_knee" ? 0.5 : 0.0);
  const body::BodyPose empty =
      ParsePose("units: radians\npose: {}\n", PoseFormat::kYaml, "p.yaml", model);
  EXPECT_TRUE(empty.values().isZero());
}

TEST(PoseIo, UnknownDofListsTheValidNames) {
  const auto model = DefaultModel();
  InputError e = ErrorOf([&] {
    ParsePose("units: radians\npose:\n  left_knee: 0.1\n  left_kne: 0.2\n", PoseFormat::kYaml,
              "p.yaml", model);
  });
  EXPECT_EQ(e.file(), "p.yaml");
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(e.message().find("unknown DOF 'left_kne'"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("global_tx, global_ty"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("left_knee"), std::string::npos) << e.what();

  e = ErrorOf([&] {
    ParsePose("{\"units\": \"radians\",\n \"pose\": {\n  \"neck\": 1}}", PoseFormat::kJson,
              "p.json", model);
  });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.message().find("unknown DOF 'neck' (the model 'sidenbladh' has: global_tx"),
            std::string::npos)
      << e.what();
}

TEST(PoseIo, MalformedFiles) {
  const auto model = DefaultModel();
  const auto yaml_error = [&](const std::string& text) {
    return ErrorOf([&] { ParsePose(text, PoseFormat::kYaml, "p.yaml", model); });
  };
  const auto json_error = [&](const std::string& text) {
    return ErrorOf([&] { ParsePose(text, PoseFormat::kJson, "p.json", model); });
  };
  InputError e = yaml_error("pose:\n  left_knee: 0.1\n");
  EXPECT_NE(e.message().find("missing field 'units'"), std::string::npos) << e.what();
  e = yaml_error("units: grads\npose: {}\n");
  EXPECT_EQ(e.line(), 1);
  EXPECT_NE(e.message().find("units must be radians or degrees (got 'grads')"), std::string::npos);
  e = yaml_error("units: radians\npose:\n  left_knee: bent\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.message().find("DOF 'left_knee' must be a number (got 'bent')"), std::string::npos)
      << e.what();
  e = yaml_error("units: radians\npose:\n  left_knee: 1\n  left_knee: 2\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(e.message().find("given twice"), std::string::npos) << e.what();
  e = yaml_error("units: radians\nposes: {}\n");
  EXPECT_NE(e.message().find("unknown key 'poses'"), std::string::npos) << e.what();
  e = yaml_error("units: radians\npose: [1, 2\n");
  EXPECT_NE(e.message().find("YAML syntax error"), std::string::npos) << e.what();

  e = json_error("{\"units\": \"radians\",\n \"pose\": {\"left_knee\": 1,}}");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.message().find("JSON syntax error"), std::string::npos) << e.what();
  e = json_error("{\"units\": \"radians\",\n \"pose\": {\"left_knee\": \"1\"}}");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.message().find("must be a number"), std::string::npos) << e.what();
  e = json_error("{\"units\": \"radians\",\n \"pose\": {\"left_knee\": 1,\n \"left_knee\": 2}}");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.message().find("key 'left_knee' is given twice"), std::string::npos) << e.what();
  e = json_error("{\"pose\": {}}");
  EXPECT_NE(e.message().find("units"), std::string::npos) << e.what();
}

TEST(PoseIo, FileErrorsNameThePath) {
  const auto model = DefaultModel();
  TempDir dir;
  InputError e = ErrorOf([&] { ReadPose(dir / "missing.yaml", model); });
  EXPECT_EQ(e.file(), (dir / "missing.yaml").string());
  EXPECT_NE(e.message().find("no such file"), std::string::npos);
  WriteTextFile(dir / "pose.txt", "units: radians\npose: {}\n");
  e = ErrorOf([&] { ReadPose(dir / "pose.txt", model); });
  EXPECT_NE(e.message().find("unknown pose file extension '.txt'"), std::string::npos) << e.what();
  e = ErrorOf([&] { WritePose(dir / "no_dir" / "pose.yaml", body::BodyPose(model)); });
  EXPECT_NE(e.message().find("does not exist"), std::string::npos) << e.what();
}

TEST(PoseIo, ValuesOutsideLimitsAreTheCallersBusiness) {
  const auto model = DefaultModel();
  const body::BodyPose p =
      ParsePose("units: radians\npose: {left_knee: -2}\n", PoseFormat::kYaml, "p.yaml", model);
  EXPECT_EQ(p.Get("left_knee"), -2);
  EXPECT_FALSE(p.LimitViolations().empty());
}

}  // namespace
}  // namespace conetrack::io
