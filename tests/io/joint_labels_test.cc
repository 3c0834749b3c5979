#include "conetrack/io/joint_labels.h"

#include <gtest/gtest.h>

#include <fstream>

#include "conetrack/core/error.h"
#include "testing/testing.h"

namespace conetrack::io {
namespace {

// A CSV with the header and one complete image, then `extra` rows.
std::filesystem::path WriteLabels(const testing::TempDir& dir, const std::string& extra,
                                  const std::string& header = "image,joint,x,y,visible") {
  const auto path = dir.path() / "joints.csv";
  std::ofstream out(path);
  out << header << "\n";
  for (int j = 0; j < kNumLspJoints; ++j) {
    out << "a.jpg," << kLspJointNames[j] << "," << 10 + j << "," << 20.5 + j << "," << (j == 3 ? 0 : 1)
        << "\n";
  }
  out << extra;
  return path;
}

std::string ErrorOf(const std::filesystem::path& path) {
  try {
    ReadJointLabels(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(JointLabels, ReadsCoordinatesAndVisibility) {
  testing::TempDir dir;
  const auto images = ReadJointLabels(WriteLabels(dir, ""));
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(images[0].image, "a.jpg");
  EXPECT_EQ(images[0].At("right_knee"), Eigen::Vector2d(11, 21.5));
  EXPECT_EQ(images[0].At("head_top"), Eigen::Vector2d(23, 33.5));
  EXPECT_FALSE(images[0].Visible("left_hip"));
  EXPECT_THROW(images[0].At("left_hip"), InputError);
  EXPECT_TRUE(images[0].Visible("neck"));
}

TEST(JointLabels, MalformedRowsNameTheFileLineAndExpectation) {
  testing::TempDir dir;
  EXPECT_NE(ErrorOf(WriteLabels(dir, "", "image,joint,x,y")).find("joints.csv:1: expected the header"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteLabels(dir, "b.jpg,neck,1,2\n")).find("joints.csv:16: expected 5"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteLabels(dir, "b.jpg,nose,1,2,1\n")).find("joints.csv:16: unknown joint 'nose'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteLabels(dir, "b.jpg,neck,1,two,1\n")).find("joints.csv:16: y must be a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteLabels(dir, "b.jpg,neck,1,2,7\n")).find("joints.csv:16: visible must be 0 or 1"),
            std::string::npos);
  // b.jpg stops after one joint: the image is incomplete.
  EXPECT_NE(ErrorOf(WriteLabels(dir, "b.jpg,neck,1,2,1\n")).find("image 'b.jpg' has no row for joint"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteLabels(dir, "a.jpg,neck,1,2,1\n")).find("joints.csv:16: joint 'neck' given twice"),
            std::string::npos);
  std::string complete_b;
  for (const auto joint : kLspJointNames) complete_b += "b.jpg," + std::string(joint) + ",1,2,1\n";
  EXPECT_NE(ErrorOf(WriteLabels(dir, complete_b + "a.jpg,neck,1,2,1\n"))
                .find("joints.csv:30: rows of image 'a.jpg' are not consecutive"),
            std::string::npos);
  EXPECT_NE(ErrorOf(dir.path() / "absent.csv").find("cannot open"), std::string::npos);
}

TEST(JointLabelsData, LspetHas3000ImagesWithMostJointsVisible) {
  CONETRACK_REQUIRE_DATA(path, "images/lspet/joints.csv");
  const auto images = ReadJointLabels(path);
  ASSERT_EQ(images.size(), 3000u);
  EXPECT_EQ(images.front().image, "im00001.jpg");
  EXPECT_EQ(images.back().image, "im03000.jpg");
  int visible = 0;
  for (const auto& image : images)
    for (bool v : image.visible) visible += v;
  EXPECT_EQ(visible, 36984);  // the data README's count
}

}  // namespace
}  // namespace conetrack::io
