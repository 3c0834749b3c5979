// Section 7 of the foundation issue: each bad input to `conetrack synth`
// gives a one-line error naming the file and the problem, a non-zero exit,
// and leaves no output behind.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "conetrack/io/video_source.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

using testing::RunCommand;
using testing::TempDir;

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    default_model_ = ReadFile(testing::SourceDir() / "models/body/sidenbladh.yaml");
    ASSERT_FALSE(default_model_.empty());
  }

  // Runs synth with `args`; expects failure with exactly one line of output
  // that contains every string of `expected`, and no output files.
  void ExpectError(const std::string& args, const std::vector<std::string>& expected) {
    const std::filesystem::path out = dir_ / "out";
    const auto r = RunCommand("cd " + testing::Quoted(dir_.path()) + " && " +
                              testing::ConetrackCommand("synth --frames 2 --out " +
                                                        testing::Quoted(out) + " " + args));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_EQ(r.output.rfind("conetrack synth: error: ", 0), 0u) << r.output;
    for (const auto& e : expected) EXPECT_NE(r.output.find(e), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out / "groundtruth.h5"));
    EXPECT_FALSE(std::filesystem::exists(out / "video.avi"));
    std::filesystem::remove_all(out);
  }

  std::string ModelWith(const std::string& from, const std::string& to) {
    std::string text = default_model_;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.substr(0, at) + to + text.substr(at + from.size());
  }

  TempDir dir_;
  std::string default_model_;
};

TEST_F(BadInput, MissingBodyModel) {
  ExpectError("--body nope.yaml", {"nope.yaml", "cannot open body model file"});
}

TEST_F(BadInput, CorruptBodyModel) {
  testing::WriteTextFile(dir_ / "corrupt.yaml", "name: x\nparts: [\n  - name: torso\n");
  ExpectError("--body corrupt.yaml", {"corrupt.yaml:3:", "YAML syntax error"});
}

TEST_F(BadInput, NegativeLength) {
  testing::WriteTextFile(dir_ / "neg.yaml", ModelWith("length: 430", "length: -430"));
  ExpectError("--body neg.yaml", {"neg.yaml:103:", "part 'right_thigh': length must be > 0 mm (got -430)"});
}

TEST_F(BadInput, NegativeRadius) {
  testing::WriteTextFile(dir_ / "negr.yaml", ModelWith("radius_distal: 95", "radius_distal: -95"));
  ExpectError("--body negr.yaml", {"negr.yaml:", "part 'head': radius_distal must be > 0 mm (got -95)"});
}

TEST_F(BadInput, UnknownPartName) {
  testing::WriteTextFile(dir_ / "part.yaml", ModelWith("parent: right_thigh", "parent: right_thig"));
  ExpectError("--body part.yaml", {"part.yaml:", "unknown parent part 'right_thig'"});
}

TEST_F(BadInput, UnknownDofNameInAPoseFile) {
  testing::WriteTextFile(dir_ / "pose.yaml", "units: radians\npose:\n  global_tz: 1000\n  left_kneee: 0.3\n");
  ExpectError("--pose pose.yaml", {"pose.yaml:4:", "unknown DOF 'left_kneee'"});
}

TEST_F(BadInput, MissingCamera) {
  ExpectError("--camera nocam.yaml", {"nocam.yaml", "cannot open camera file"});
}

TEST_F(BadInput, CorruptCamera) {
  testing::WriteTextFile(dir_ / "cam.yaml",
                         "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                         "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                         "   data: [ 500., 0., 320., 0., 500.");
  ExpectError("--camera cam.yaml", {"cam.yaml", "not a valid OpenCV FileStorage file"});
}

TEST_F(BadInput, VideoThatCannotBeOpened) {
  testing::WriteTextFile(dir_ / "fake.avi", "this is not a video\n");
  ExpectError("--background fake.avi", {"fake.avi", "cannot open video"});
}

TEST_F(BadInput, BackgroundImageThatCannotBeDecoded) {
  testing::WriteTextFile(dir_ / "fake.png", "this is not a PNG\n");
  ExpectError("--background fake.png", {"fake.png", "cannot decode the background image"});
}

TEST_F(BadInput, VideoWithNoFrames) {
  {
    io::VideoWriter writer;
    writer.Open(dir_ / "zero.avi", 10, cv::Size(64, 48));
    writer.Close();
  }
  ExpectError("--background zero.avi", {"zero.avi", "the video has no frames"});
  std::filesystem::create_directories(dir_ / "empty");
  ExpectError("--background empty", {"empty", "no images in the directory"});
}

TEST_F(BadInput, OutputPathThatCannotBeWritten) {
  testing::WriteTextFile(dir_ / "afile", "x");
  const auto r = RunCommand(
      testing::ConetrackCommand("synth --frames 2 --out " + testing::Quoted(dir_ / "afile/sub")));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(r.output.find("afile/sub: cannot create the output directory"), std::string::npos)
      << r.output;
}

TEST_F(BadInput, BadNumbersOnTheCommandLine) {
  ExpectError("--fps 0", {"--fps must be > 0 (got 0)"});
  ExpectError("--noise=-1", {"noise_sigma"});
}

}  // namespace
}  // namespace conetrack
