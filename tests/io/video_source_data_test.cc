// VideoSource on the shared sample video (video/vtest.avi: OpenCV's
// pedestrian sample, MS-MPEG-4 v3, 768x576, 10 fps, 795 frames).
#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "conetrack/core/error.h"
#include "conetrack/io/video_source.h"
#include "testing/testing.h"

namespace conetrack::io {
namespace {

TEST(VideoSourceData, VtestProperties) {
  CONETRACK_REQUIRE_DATA(path, "video/vtest.avi");
  const VideoSource source(path);
  EXPECT_FALSE(source.is_image_directory());
  EXPECT_EQ(source.width(), 768);
  EXPECT_EQ(source.height(), 576);
  EXPECT_DOUBLE_EQ(source.fps(), 10.0);
  EXPECT_EQ(source.NumSourceFrames(), 795);
  EXPECT_EQ(source.NumFrames(), 795);
}

TEST(VideoSourceData, RangeWithStepMatchesSequentialDecoding) {
  CONETRACK_REQUIRE_DATA(path, "video/vtest.avi");
  VideoSourceOptions options;
  options.first_frame = 100;
  options.num_frames = 5;
  options.step = 3;
  VideoSource source(path, options);
  EXPECT_EQ(source.NumFrames(), 5);

  // Reference: decode from the start with OpenCV directly.
  std::map<int, cv::Mat> reference;
  cv::VideoCapture capture(path.string(), cv::CAP_FFMPEG);
  cv::Mat f;
  for (int i = 0; i <= 112 && capture.read(f); ++i)
    if (i >= 100 && (i - 100) % 3 == 0) reference[i] = f.clone();
  ASSERT_EQ(reference.size(), 5u);

  cv::Mat frame;
  int index = -1;
  for (int expected : {100, 103, 106, 109, 112}) {
    ASSERT_TRUE(source.Read(&frame, &index));
    EXPECT_EQ(index, expected);
    ASSERT_EQ(frame.type(), CV_8UC3);
    EXPECT_EQ(frame.size(), cv::Size(768, 576));
    EXPECT_EQ(cv::norm(frame, reference[expected], cv::NORM_INF), 0) << expected;
  }
  EXPECT_FALSE(source.Read(&frame, &index));
}

TEST(VideoSourceData, GrayscaleAndTheEnd) {
  CONETRACK_REQUIRE_DATA(path, "video/vtest.avi");
  VideoSourceOptions options;
  options.first_frame = 790;
  options.step = 2;
  options.grayscale = true;
  VideoSource source(path, options);
  EXPECT_EQ(source.NumFrames(), 3);  // 790, 792, 794
  VideoSourceOptions color_options;
  color_options.first_frame = 790;
  VideoSource color(path, color_options);
  cv::Mat color_frame, gray;
  ASSERT_TRUE(color.Read(&color_frame));
  cv::cvtColor(color_frame, gray, cv::COLOR_BGR2GRAY);

  cv::Mat frame;
  int index = -1;
  std::vector<int> indices;
  while (source.Read(&frame, &index)) {
    ASSERT_EQ(frame.type(), CV_8UC1);
    if (index == 790) {
      EXPECT_EQ(cv::norm(frame, gray, cv::NORM_INF), 0);
    }
    indices.push_back(index);
  }
  EXPECT_EQ(indices, (std::vector<int>{790, 792, 794}));

  options.first_frame = 795;
  try {
    VideoSource beyond(path, options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(e.message().find("first_frame 795 is beyond the end (the source has 795 frames"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace conetrack::io
