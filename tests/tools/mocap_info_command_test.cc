// End-to-end: `conetrack mocap-info` on shared BVH and AMC files, and on a
// malformed file.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::Quoted;
using testing::RunCommand;
using testing::TempDir;

// stdout only (stderr discarded).
testing::CommandResult MocapInfoStdout(const std::string& args) {
  return RunCommand("{ " + testing::ConetrackCommand("mocap-info " + args) + " 2>/dev/null; }");
}

const nlohmann::json* FindChannel(const nlohmann::json& j, const std::string& joint,
                                  const std::string& channel) {
  for (const nlohmann::json& c : j["channels"])
    if (c["joint"] == joint && c["channel"] == channel) return &c;
  return nullptr;
}

TEST(MocapInfoCommand, BvhJson) {
  CONETRACK_REQUIRE_DATA(bvh, "mocap/cmu_bvh/walking_1.bvh");
  const auto r = MocapInfoStdout(Quoted(bvh) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["format"], "bvh");
  EXPECT_EQ(j["frames"], 343);
  EXPECT_NEAR(j["fps"].get<double>(), 120.0, 1e-3);
  EXPECT_NEAR(j["duration_s"].get<double>(), 343 / 120.0, 1e-4);
  EXPECT_EQ(j["num_joints"], 38);
  EXPECT_EQ(j["joints"][0]["name"], "Hips");
  EXPECT_TRUE(j["joints"][0]["parent"].is_null());
  EXPECT_EQ(j["channels"].size(), 96u);
  // The walker's hips stay between 0.5 and 1.5 m high (README: 90-105 cm
  // standing); the knee bends by tens of degrees about x.
  const nlohmann::json* hips_y = FindChannel(j, "Hips", "Yposition");
  ASSERT_NE(hips_y, nullptr);
  EXPECT_EQ((*hips_y)["unit"], "mm");
  EXPECT_GT((*hips_y)["min"].get<double>(), 500.0);
  EXPECT_LT((*hips_y)["max"].get<double>(), 1500.0);
  const nlohmann::json* knee = FindChannel(j, "LeftLeg", "Xrotation");
  ASSERT_NE(knee, nullptr);
  EXPECT_EQ((*knee)["unit"], "deg");
  EXPECT_GT((*knee)["max"].get<double>() - (*knee)["min"].get<double>(), 20.0);
}

TEST(MocapInfoCommand, AmcJsonWithFps) {
  CONETRACK_REQUIRE_DATA(amc, "mocap/cmu_amc/35/walk30_00.amc");
  const auto r = MocapInfoStdout(Quoted(amc) + " --fps 30 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["format"], "asf/amc");
  EXPECT_EQ(j["frames"], 90);
  EXPECT_EQ(j["fps"], 30.0);
  EXPECT_NEAR(j["duration_s"].get<double>(), 3.0, 1e-12);
  EXPECT_EQ(j["num_joints"], 31);
  EXPECT_NE(j["skeleton"].get<std::string>().find("35.asf"), std::string::npos);
  const nlohmann::json* femur = FindChannel(j, "lfemur", "rx");
  ASSERT_NE(femur, nullptr);
  EXPECT_LT((*femur)["min"].get<double>(), (*femur)["max"].get<double>());
}

TEST(MocapInfoCommand, AmcTextWithExplicitAsf) {
  CONETRACK_REQUIRE_DATA(asf, "mocap/cmu_amc/07/07-walk.asf");
  CONETRACK_REQUIRE_DATA(amc, "mocap/cmu_amc/07/07_01.amc");
  const auto r = MocapInfoStdout(Quoted(amc) + " --asf " + Quoted(asf));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("frames:     316"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frame rate: 120 Hz"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("duration:   2.633 s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("joints:     31"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lfemur"), std::string::npos) << r.output;
}

TEST(MocapInfoCommand, MalformedFileIsOneLineAndExitCode1) {
  TempDir dir;
  testing::WriteTextFile(dir / "bad.bvh",
                         "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition "
                         "Yposition Zposition\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n");
  const auto r = RunCommand(testing::ConetrackCommand("mocap-info " + Quoted(dir / "bad.bvh")));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(r.output.find("conetrack mocap-info: error: " + (dir / "bad.bvh").string() + ":10: "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("expected 2 frames"), std::string::npos) << r.output;

  const auto missing =
      RunCommand(testing::ConetrackCommand("mocap-info " + Quoted(dir / "none.amc")));
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("no such file"), std::string::npos) << missing.output;
  const auto fps = RunCommand(testing::ConetrackCommand("mocap-info x.amc --fps 0"));
  EXPECT_EQ(fps.exit_code, 1) << fps.output;
  EXPECT_NE(fps.output.find("amc_fps must be > 0"), std::string::npos) << fps.output;
}

TEST(MocapInfoCommand, Help) {
  const auto r = RunCommand(testing::ConetrackCommand("mocap-info --help"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* word : {"--asf", "--fps", "--json", "degrees", "30 Hz"})
    EXPECT_NE(r.output.find(word), std::string::npos) << word;
}

}  // namespace
}  // namespace conetrack
