// Malformed ASF, AMC and BVH files give an InputError naming the file, the
// line and what was expected.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <functional>

#include "conetrack/mocap/animation_file.h"
#include "conetrack/mocap/asf_amc.h"
#include "conetrack/mocap/bvh.h"
#include "conetrack/mocap/motion_file.h"
#include "mocap_fixtures.h"
#include "testing/testing.h"

namespace conetrack::mocap {
namespace {

using ::conetrack::testing::ErrorOf;
using ::conetrack::testing::TempDir;
using ::conetrack::testing::WriteTextFile;
namespace fs = std::filesystem;

// `text` with its 1-based line `number` replaced by `line` (removed if
// `line` is nullptr).
std::string WithLine(const std::string& text, int number, const char* line) {
  size_t start = 0;
  for (int i = 1; i < number; ++i) start = text.find('\n', start) + 1;
  const size_t end = text.find('\n', start) + 1;
  return text.substr(0, start) + (line ? std::string(line) + "\n" : "") + text.substr(end);
}

void ExpectError(const std::function<void()>& f, const fs::path& file, int line,
                 const std::string& expected) {
  const InputError e = ErrorOf(f);
  const std::string what = e.what();
  EXPECT_EQ(e.file(), file.string()) << what;
  EXPECT_EQ(e.line(), line) << what;
  const std::string prefix =
      line > 0 ? fmt::format("{}:{}: ", file.string(), line) : fmt::format("{}: ", file.string());
  EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
  EXPECT_NE(what.find(expected), std::string::npos) << "'" << expected << "' not in: " << what;
}

class Malformed : public ::testing::Test {
 protected:
  fs::path Asf(const std::string& text) {
    WriteTextFile(dir_ / "t.asf", text);
    return dir_ / "t.asf";
  }
  fs::path Amc(const std::string& text) {
    WriteTextFile(dir_ / "t.amc", text);
    return dir_ / "t.amc";
  }
  fs::path Bvh(const std::string& text) {
    WriteTextFile(dir_ / "t.bvh", text);
    return dir_ / "t.bvh";
  }
  Skeleton Small() { return ReadAsf(Asf(testing::SmallAsf())); }
  std::function<void()> ReadingAmc(const std::string& text) {
    const Skeleton s = Small();
    const fs::path p = Amc(text);
    return [s, p] { ReadAmc(p, s); };
  }
  std::function<void()> ReadingAsf(const std::string& text) {
    const fs::path p = Asf(text);
    return [p] { ReadAsf(p); };
  }
  std::function<void()> ReadingBvh(const std::string& text) {
    const fs::path p = Bvh(text);
    return [p] { ReadBvh(p); };
  }
  TempDir dir_;
};

TEST_F(Malformed, AmcTruncatedAtEndOfFile) {
  // The last frame loses its last bone line (line 11, thigh).
  ExpectError(ReadingAmc(WithLine(testing::SmallAmc(), 11, nullptr)), dir_ / "t.amc", 10,
              "end of file (truncated?) in frame 2: expected a line for every bone with dof, "
              "missing 'thigh'");
}

TEST_F(Malformed, AmcFrameMissingABone) {
  // Frame 1 loses shin (line 7); the error is at the next frame's line.
  ExpectError(ReadingAmc(WithLine(testing::SmallAmc(), 7, nullptr)), dir_ / "t.amc", 7,
              "frame 1: expected a line for every bone with dof, missing 'shin'");
}

TEST_F(Malformed, AmcBoneNotInBonedata) {
  ExpectError(ReadingAmc(WithLine(testing::SmallAmc(), 7, "knee 20")), dir_ / "t.amc", 7,
              "bone 'knee' is not in the skeleton's :bonedata");
}

TEST_F(Malformed, AmcValueCountMismatch) {
  ExpectError(ReadingAmc(WithLine(testing::SmallAmc(), 6, "thigh 10 0")), dir_ / "t.amc", 6,
              "bone 'thigh': expected 3 values (dof rx ry rz), got 2");
  ExpectError(ReadingAmc(WithLine(testing::SmallAmc(), 5, "root 1 17 2 0 0 0 0")), dir_ / "t.amc",
              5, "bone 'root': expected 6 values (order tx ty tz rx ry rz), got 7");
}

TEST_F(Malformed, AmcNonNumber) {
  ExpectError(ReadingAmc(WithLine(testing::SmallAmc(), 9, "shin 3O")), dir_ / "t.amc", 9,
              "bone 'shin' value 1: expected a number, got '3O'");
  ExpectError(ReadingAmc(WithLine(testing::SmallAmc(), 9, "shin nan")), dir_ / "t.amc", 9,
              "expected a number, got 'nan'");
}

TEST_F(Malformed, AmcFrameNumbersAndHeader) {
  ExpectError(ReadingAmc(WithLine(testing::SmallAmc(), 8, "3")), dir_ / "t.amc", 8,
              "expected frame number 2, got 3");
  ExpectError(ReadingAmc(WithLine(testing::SmallAmc(), 4, "")), dir_ / "t.amc", 5,
              "expected a frame number before bone 'root'");
  ExpectError(ReadingAmc(":FULLY-SPECIFIED\n:DEGREES\n"), dir_ / "t.amc", 2,
              "expected frames, found none");
  ExpectError(ReadingAmc(WithLine(testing::SmallAmc(), 9, "root 1 17 2 0 0 0")), dir_ / "t.amc", 10,
              "bone 'root' appears twice in frame 2 (first at line 9)");
}

TEST_F(Malformed, AsfHierarchyBoneNotInBonedata) {
  ExpectError(ReadingAsf(WithLine(testing::SmallAsf(), 46, "    thigh shin knee")), dir_ / "t.asf",
              46, "bone 'knee' in :hierarchy is not in :bonedata");
  ExpectError(ReadingAsf(WithLine(testing::SmallAsf(), 45, "    ankle thigh")), dir_ / "t.asf", 45,
              "bone 'ankle' in :hierarchy is not in :bonedata");
}

TEST_F(Malformed, AsfBoneNotInHierarchy) {
  ExpectError(ReadingAsf(WithLine(testing::SmallAsf(), 46, nullptr)), dir_ / "t.asf", 33,
              "bone 'shin' is not connected to the root in :hierarchy");
}

TEST_F(Malformed, AsfNonNumberAndCounts) {
  ExpectError(ReadingAsf(WithLine(testing::SmallAsf(), 26, "    length 8x")), dir_ / "t.asf", 26,
              "length: expected a number, got '8x'");
  ExpectError(ReadingAsf(WithLine(testing::SmallAsf(), 25, "    direction 0 -1")), dir_ / "t.asf",
              25, "'direction' expects 3 numbers, got 2");
  ExpectError(ReadingAsf(WithLine(testing::SmallAsf(), 31, nullptr)), dir_ / "t.asf", 29,
              "bone 'thigh': expected 3 limits (min max) for dof 'rx ry rz', got 4 numbers");
  ExpectError(ReadingAsf(WithLine(testing::SmallAsf(), 28, "    dof rx ry rq")), dir_ / "t.asf", 28,
              "expected a degree of freedom (rx ry rz tx ty tz l), got 'rq'");
  ExpectError(ReadingAsf(WithLine(testing::SmallAsf(), 27, "    axis 0 0 20 XXY")), dir_ / "t.asf",
              27, "expected an axis order (a permutation of XYZ), got 'XXY'");
  ExpectError(ReadingAsf(WithLine(testing::SmallAsf(), 26, "    lenght 8")), dir_ / "t.asf", 26,
              "expected id, name, direction, length, axis, dof, limits or end, got 'lenght'");
}

TEST_F(Malformed, AsfTruncated) {
  // The file ends inside the third bone (after line 37).
  std::string text = testing::SmallAsf();
  size_t cut = 0;
  for (int i = 0; i < 37; ++i) cut = text.find('\n', cut) + 1;
  ExpectError(ReadingAsf(text.substr(0, cut)), dir_ / "t.asf", 37,
              "end of file in the bone starting at line 33: expected 'end'");
}

TEST_F(Malformed, BvhFewerFrameLinesThanFrames) {
  ExpectError(ReadingBvh(WithLine(testing::SmallBvh(), 21, nullptr)), dir_ / "t.bvh", 20,
              "end of file (truncated?): expected 3 frames (Frames: at line 17), got 2");
  ExpectError(ReadingBvh(testing::SmallBvh() + "1 2 3 4 5 6 7 8 9\n"), dir_ / "t.bvh", 22,
              "expected 3 frames (Frames: at line 17), found more lines");
}

TEST_F(Malformed, BvhValueCountMismatch) {
  ExpectError(ReadingBvh(WithLine(testing::SmallBvh(), 20, "1 90 3 10 20 30 40 50")),
              dir_ / "t.bvh", 20, "frame 2: expected 9 values (one per channel), got 8");
}

TEST_F(Malformed, BvhChannelCountMismatch) {
  ExpectError(ReadingBvh(WithLine(testing::SmallBvh(), 9, "\t\tCHANNELS 3 Yrotation Xrotation")),
              dir_ / "t.bvh", 10, "joint 'Leg': expected 3 channel names (Xposition");
  ExpectError(ReadingBvh(WithLine(testing::SmallBvh(), 9, "\t\tCHANNELS 3 Yrotation Xrotation W")),
              dir_ / "t.bvh", 9, "got 'W'");
}

TEST_F(Malformed, BvhNonNumberAndStructure) {
  ExpectError(ReadingBvh(WithLine(testing::SmallBvh(), 8, "\t\tOFFSET 0 -4O 0")), dir_ / "t.bvh", 8,
              "joint 'Leg' OFFSET: expected a number, got '-4O'");
  ExpectError(ReadingBvh(WithLine(testing::SmallBvh(), 19, "1 90 2 0 0 0 0 x 0")), dir_ / "t.bvh",
              19, "frame 1 value 8: expected a number, got 'x'");
  ExpectError(ReadingBvh(WithLine(testing::SmallBvh(), 18, "Frame Time: 0")), dir_ / "t.bvh", 18,
              "Frame Time: expected > 0");
  ExpectError(ReadingBvh(WithLine(testing::SmallBvh(), 14, nullptr)), dir_ / "t.bvh", 14,
              "end of HIERARCHY: expected JOINT, End Site or '}' in joint 'Hips'");
  ExpectError(ReadingBvh(WithLine(testing::SmallBvh(), 16, "MOTIONS")), dir_ / "t.bvh", 21,
              "expected a MOTION section, found none");
}

TEST_F(Malformed, MissingFiles) {
  const fs::path none = dir_ / "none";
  ExpectError([&] { ReadAsf(none / "x.asf"); }, none / "x.asf", 0,
              "cannot open ASF skeleton: no such file");
  ExpectError([&] { ReadAmc(none / "x.amc", Small()); }, none / "x.amc", 0,
              "cannot open AMC motion: no such file");
  ExpectError([&] { ReadBvh(none / "x.bvh"); }, none / "x.bvh", 0,
              "cannot open BVH file: no such file");
  ExpectError([&] { ReadMotionFile(none / "x.bvh"); }, none / "x.bvh", 0, "no such file");
  ExpectError([&] { ReadMotionFile(none / "x.amc"); }, none / "x.amc", 0, "no such file");
  MotionFileOptions options;
  options.asf = none / "x.asf";
  const fs::path amc = Amc(testing::SmallAmc());
  ExpectError([&] { ReadMotionFile(amc, options); }, none / "x.asf", 0,
              "cannot open ASF skeleton: no such file");
}

TEST_F(Malformed, MotionFileChoices) {
  const fs::path amc = Amc(testing::SmallAmc());
  ExpectError([&] { ReadMotionFile(dir_ / "x.c3d"); }, dir_ / "x.c3d", 0,
              "unknown motion file type '.c3d': expected .amc or .bvh");
  ExpectError([&] { ReadMotionFile(amc); }, amc, 0, "no .asf skeleton in");
  Asf(testing::SmallAsf());
  WriteTextFile(dir_ / "u.asf", testing::SmallAsf());
  ExpectError([&] { ReadMotionFile(amc); }, amc, 0, "several .asf skeletons in");
  MotionFileOptions options;
  options.amc_fps = -1;
  const std::string what = ErrorOf([&] { ReadMotionFile(amc, options); }).what();
  EXPECT_NE(what.find("amc_fps must be > 0 (got -1)"), std::string::npos) << what;
}

}  // namespace
}  // namespace conetrack::mocap
