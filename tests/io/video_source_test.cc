#include "conetrack/io/video_source.h"

#include <gtest/gtest.h>

#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "conetrack/core/error.h"
#include "testing/testing.h"

namespace conetrack::io {
namespace {

using conetrack::testing::ErrorOf;

using conetrack::testing::TempDir;
using conetrack::testing::WriteTextFile;

// A frame whose content identifies its index: a moving bright square on a
// gradient, smooth enough for lossy codecs to keep it recognisable.
cv::Mat MakeFrame(int index, cv::Size size = {64, 48}) {
  cv::Mat frame(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      frame.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(2 * x), static_cast<uchar>(3 * y),
                                            static_cast<uchar>(20 * index));
  cv::rectangle(frame, cv::Rect(4 * index, 10, 12, 12), cv::Scalar(255, 255, 255), cv::FILLED);
  return frame;
}

double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar m = cv::mean(diff);
  return (m[0] + m[1] + m[2]) / 3.0;
}

// Seven frames, written out of order, plus files that are not frames.
void WriteImageDirectory(const std::filesystem::path& dir) {
  for (int i : {3, 0, 6, 1, 5, 2, 4}) {
    const char* ext = i == 4 ? "PNG" : i == 5 ? "bmp" : "png";
    WriteImage(dir / cv::format("frame_%04d.%s", i, ext), MakeFrame(i));
  }
  WriteTextFile(dir / "notes.txt", "not a frame");
  std::filesystem::create_directory(dir / "sub.png");
}

TEST(VideoSource, ImageDirectoryInFileNameOrder) {
  TempDir dir;
  WriteImageDirectory(dir.path());
  VideoSource source(dir.path());
  EXPECT_TRUE(source.is_image_directory());
  EXPECT_EQ(source.width(), 64);
  EXPECT_EQ(source.height(), 48);
  EXPECT_EQ(source.fps(), 25.0);
  EXPECT_EQ(source.NumFrames(), 7);
  EXPECT_EQ(source.NumSourceFrames(), 7);
  cv::Mat frame;
  int index = -1;
  for (int i = 0; i < 7; ++i) {
    ASSERT_TRUE(source.Read(&frame, &index));
    EXPECT_EQ(index, i);
    ASSERT_EQ(frame.type(), CV_8UC3);
    EXPECT_EQ(cv::norm(frame, MakeFrame(i), cv::NORM_INF), 0) << i;  // png and bmp are lossless
  }
  EXPECT_FALSE(source.Read(&frame, &index));
}

TEST(ForEachFeatureFrame, VisitsEveryFrameWithThePreviousPyramid) {
  TempDir dir;
  WriteImageDirectory(dir.path());
  image::FeatureOptions options;
  options.sigmas = {2.0};
  options.pyramid_levels = 2;
  std::vector<cv::Mat> levels_before;
  int rows = 0;
  ForEachFeatureFrame(dir.path(), options, [&](int row, image::FrameFeatures& frame) {
    EXPECT_EQ(row, rows++);
    EXPECT_EQ(frame.image_size, cv::Size(64, 48));
    ASSERT_EQ(frame.levels.size(), 2u);
    if (row == 0) {
      EXPECT_TRUE(frame.previous_levels.empty());
    } else {
      ASSERT_EQ(frame.previous_levels.size(), 2u);
      for (int l = 0; l < 2; ++l)
        EXPECT_EQ(cv::norm(frame.previous_levels[l], levels_before[l], cv::NORM_INF), 0.0);
      // Frames differ (the square moves), so does their pyramid.
      EXPECT_GT(cv::norm(frame.levels[0], frame.previous_levels[0], cv::NORM_INF), 0.0);
    }
    levels_before.clear();
    for (const cv::Mat& m : frame.levels) levels_before.push_back(m.clone());
  });
  EXPECT_EQ(rows, 7);
}

TEST(ReadBackgroundImage, AnImageFileItselfElseAFrameOfTheVideoOrDirectory) {
  TempDir dir;
  WriteImageDirectory(dir.path());
  // frame_0005.bmp is an image file: itself, whatever the frame asked for.
  EXPECT_EQ(cv::norm(ReadBackgroundImage(dir / "frame_0005.bmp", 3), MakeFrame(5), cv::NORM_INF), 0);
  WriteImage(dir / "upper.PNG", MakeFrame(2));
  EXPECT_EQ(cv::norm(ReadBackgroundImage(dir / "upper.PNG", 0), MakeFrame(2), cv::NORM_INF), 0);
  // The directory: its frame 3 (file-name order).
  const cv::Mat third = ReadBackgroundImage(dir.path(), 3);
  ASSERT_EQ(third.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(third, MakeFrame(3), cv::NORM_INF), 0);
  EXPECT_THROW(ReadBackgroundImage(dir / "absent.png", 0), InputError);
  WriteTextFile(dir / "fake.png", "not an image");
  EXPECT_THROW(ReadBackgroundImage(dir / "fake.png", 0), InputError);
}

TEST(VideoSource, ImageDirectoryRangeStepAndGrayscale) {
  TempDir dir;
  WriteImageDirectory(dir.path());
  VideoSourceOptions options;
  options.first_frame = 1;
  options.step = 2;
  options.num_frames = 2;
  options.grayscale = true;
  options.fps_for_images = 12.5;
  VideoSource source(dir.path(), options);
  EXPECT_EQ(source.NumFrames(), 2);
  EXPECT_EQ(source.fps(), 12.5);
  cv::Mat frame, gray;
  int index = -1;
  for (int expected : {1, 3}) {
    ASSERT_TRUE(source.Read(&frame, &index));
    EXPECT_EQ(index, expected);
    ASSERT_EQ(frame.type(), CV_8UC1);
    cv::cvtColor(MakeFrame(expected), gray, cv::COLOR_BGR2GRAY);
    EXPECT_LE(cv::norm(frame, gray, cv::NORM_INF), 1);
  }
  EXPECT_FALSE(source.Read(&frame));

  options = {};
  options.first_frame = 4;
  options.step = 2;
  EXPECT_EQ(VideoSource(dir.path(), options).NumFrames(), 2);  // 4, 6
  options.first_frame = 7;
  const InputError e = ErrorOf([&] { VideoSource(dir.path(), options); });
  EXPECT_NE(e.message().find("first_frame 7 is beyond the end (the source has 7 frames"),
            std::string::npos)
      << e.what();
}

TEST(VideoSource, UnreadableImageIsNamed) {
  TempDir dir;
  WriteImageDirectory(dir.path());
  WriteTextFile(dir / "frame_0002.png", "this is not a PNG");
  VideoSource source(dir.path());
  cv::Mat frame;
  ASSERT_TRUE(source.Read(&frame));
  ASSERT_TRUE(source.Read(&frame));
  const InputError e = ErrorOf([&] { source.Read(&frame); });
  EXPECT_EQ(e.file(), (dir / "frame_0002.png").string());
  EXPECT_NE(e.message().find("cannot read image"), std::string::npos) << e.what();

  WriteImage(dir / "frame_0002.png", MakeFrame(2));
  WriteImage(dir / "frame_0003.png", MakeFrame(3, {32, 32}));
  VideoSource resized(dir.path());
  const InputError size = ErrorOf([&] {
    while (resized.Read(&frame)) {
    }
  });
  EXPECT_EQ(size.file(), (dir / "frame_0003.png").string());
  EXPECT_NE(size.message().find("image is 32x32, but the sequence is 64x48"), std::string::npos)
      << size.what();
}

TEST(VideoSource, OpenErrors) {
  TempDir dir;
  InputError e = ErrorOf([&] { VideoSource(dir / "missing.avi"); });
  EXPECT_EQ(e.file(), (dir / "missing.avi").string());
  EXPECT_NE(e.message().find("no such file"), std::string::npos) << e.what();

  WriteTextFile(dir / "text.avi", "This is a text file, not a video.\n");
  e = ErrorOf([&] { VideoSource(dir / "text.avi"); });
  EXPECT_EQ(e.file(), (dir / "text.avi").string());
  EXPECT_NE(e.message().find("cannot open video"), std::string::npos) << e.what();

  {
    VideoWriter writer;
    writer.Open(dir / "zero.avi", 10, {64, 48});
  }
  e = ErrorOf([&] { VideoSource(dir / "zero.avi"); });
  EXPECT_EQ(e.file(), (dir / "zero.avi").string());
  EXPECT_NE(e.message().find("the video has no frames"), std::string::npos) << e.what();

  std::filesystem::create_directory(dir / "empty");
  WriteTextFile(dir / "empty" / "readme.txt", "no images here");
  e = ErrorOf([&] { VideoSource(dir / "empty"); });
  EXPECT_EQ(e.file(), (dir / "empty").string());
  EXPECT_NE(e.message().find("no images in the directory"), std::string::npos) << e.what();

  VideoSourceOptions options;
  options.step = 0;
  e = ErrorOf([&] { VideoSource(dir / "empty", options); });
  EXPECT_NE(e.message().find("step must be >= 1"), std::string::npos) << e.what();
  options = {};
  options.first_frame = -1;
  EXPECT_THROW(options.Check(), InputError);
  options = {};
  options.num_frames = -2;
  EXPECT_THROW(options.Check(), InputError);
  options = {};
  options.fps_for_images = 0;
  EXPECT_THROW(options.Check(), InputError);
}

class VideoWriterRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(VideoWriterRoundTrip, TenFramesReadBack) {
  TempDir dir;
  const std::filesystem::path path = dir / (std::string("out.") + GetParam());
  {
    VideoWriter writer;
    writer.Open(path, 15, {64, 48});
    EXPECT_TRUE(writer.is_open());
    for (int i = 0; i < 10; ++i) writer.Write(MakeFrame(i));
    writer.Write([] {
      cv::Mat gray;
      cv::cvtColor(MakeFrame(10), gray, cv::COLOR_BGR2GRAY);
      return gray;
    }());
    EXPECT_EQ(writer.frames_written(), 11);
  }
  VideoSource source(path);
  EXPECT_FALSE(source.is_image_directory());
  EXPECT_EQ(source.NumFrames(), 11);
  EXPECT_EQ(source.width(), 64);
  EXPECT_EQ(source.height(), 48);
  EXPECT_NEAR(source.fps(), 15, 1e-6);
  cv::Mat frame;
  int index = -1;
  const bool lossless = std::string(GetParam()) == "mkv";
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(source.Read(&frame, &index));
    EXPECT_EQ(index, i);
    const double error = MeanAbsDiff(frame, MakeFrame(i));
    if (lossless) {
      EXPECT_EQ(error, 0) << i;
    } else {
      EXPECT_LT(error, 6) << i;
    }
    // Closer to its own frame than to its neighbour.
    if (i > 0) {
      EXPECT_LT(error, MeanAbsDiff(frame, MakeFrame(i - 1))) << i;
    }
  }
  ASSERT_TRUE(source.Read(&frame));
  EXPECT_FALSE(source.Read(&frame));
}

INSTANTIATE_TEST_SUITE_P(Codecs, VideoWriterRoundTrip, ::testing::Values("avi", "mp4", "mkv"));

// A truncated file still claims its original frame count in the header;
// the count must come from what decodes.
TEST(VideoSource, UnreliableFrameCountIsVerifiedByReading) {
  TempDir dir;
  for (const char* ext : {"avi", "mkv"}) {
    const std::filesystem::path path = dir / (std::string("cut.") + ext);
    {
      VideoWriter writer;
      writer.Open(path, 25, {64, 48});
      for (int i = 0; i < 20; ++i) writer.Write(MakeFrame(i % 12));
    }
    std::filesystem::resize_file(path, std::filesystem::file_size(path) * 6 / 10);
    cv::VideoCapture capture(path.string(), cv::CAP_FFMPEG);
    ASSERT_EQ(capture.get(cv::CAP_PROP_FRAME_COUNT), 20) << ext << ": the header no longer lies";
    int decodable = 0;
    while (capture.grab()) ++decodable;
    ASSERT_LT(decodable, 20) << ext;
    ASSERT_GT(decodable, 0) << ext;

    VideoSource source(path);
    EXPECT_EQ(source.NumSourceFrames(), decodable) << ext;
    EXPECT_EQ(source.NumFrames(), decodable) << ext;
    cv::Mat frame;
    int read = 0;
    while (source.Read(&frame)) ++read;
    EXPECT_EQ(read, decodable) << ext;
  }
}

TEST(VideoWriter, CodecByExtension) {
  EXPECT_EQ(VideoWriter::FourccForPath("a.avi"), "MJPG");
  EXPECT_EQ(VideoWriter::FourccForPath("a.MP4"), "mp4v");
  EXPECT_EQ(VideoWriter::FourccForPath("a.mkv"), "FFV1");
  EXPECT_THROW(VideoWriter::FourccForPath("a.mov"), InputError);
}

TEST(VideoWriter, UnwritablePathsFail) {
  TempDir dir;
  VideoWriter writer;
  InputError e = ErrorOf([&] { writer.Open(dir / "no_dir" / "out.avi", 25, {64, 48}); });
  EXPECT_EQ(e.file(), (dir / "no_dir" / "out.avi").string());
  EXPECT_NE(e.message().find("does not exist"), std::string::npos) << e.what();
  // Below a regular file: even root cannot create it.
  WriteTextFile(dir / "file", "x");
  e = ErrorOf([&] { writer.Open(dir / "file" / "out.avi", 25, {64, 48}); });
  EXPECT_EQ(e.file(), (dir / "file" / "out.avi").string());
  e = ErrorOf([&] { writer.Open(dir / "out.mov", 25, {64, 48}); });
  EXPECT_NE(e.message().find("unknown video extension '.mov'"), std::string::npos) << e.what();

  writer.Open(dir / "ok.avi", 25, {64, 48});
  e = ErrorOf([&] { writer.Write(MakeFrame(0, {32, 32})); });
  EXPECT_NE(e.message().find("expected 64x48"), std::string::npos) << e.what();
}

TEST(WriteImage, ErrorsNameThePath) {
  TempDir dir;
  InputError e = ErrorOf([&] { WriteImage(dir / "no_dir" / "a.png", MakeFrame(0)); });
  EXPECT_EQ(e.file(), (dir / "no_dir" / "a.png").string());
  EXPECT_NE(e.message().find("does not exist"), std::string::npos) << e.what();
  e = ErrorOf([&] { WriteImage(dir / "a.unknown", MakeFrame(0)); });
  EXPECT_EQ(e.file(), (dir / "a.unknown").string());
  EXPECT_NE(e.message().find("cannot write image"), std::string::npos) << e.what();
  e = ErrorOf([&] { WriteImage(dir / "a.png", cv::Mat()); });
  EXPECT_NE(e.message().find("empty image"), std::string::npos) << e.what();
  WriteImage(dir / "a.png", MakeFrame(2));
  EXPECT_EQ(cv::norm(cv::imread((dir / "a.png").string()), MakeFrame(2), cv::NORM_INF), 0);
}

}  // namespace
}  // namespace conetrack::io
