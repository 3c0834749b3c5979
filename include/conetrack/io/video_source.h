// Frames in, frames out: VideoSource reads a video file or a directory of
// images; VideoWriter and WriteImage write them.
//
// VideoSource
// - A video file is decoded with OpenCV's FFmpeg backend (cv::CAP_FFMPEG).
//   Its frame count comes from CAP_PROP_FRAME_COUNT, which containers may get
//   wrong; it is verified by seeking to the last claimed frame (it must
//   decode, the one after must not) and, when that fails or no count is
//   given, established by decoding (grab) the whole file once. A video that
//   states no frame rate is given 25 fps, with a warning.
// - A directory is read as an image sequence: its files with extension png,
//   jpg, jpeg, bmp, tif or tiff (any case), sorted by file name as strings
//   (so number them with leading zeros: frame_0009.png < frame_0010.png).
//   Other files are ignored. Every image must decode and have the size of the
//   first one.
// - Frames come as BGR CV_8UC3, or CV_8UC1 with `grayscale`. The frame index
//   is the 0-based index of the frame in the source (file or sorted list).
// - The selection: source frames first_frame, first_frame + step, ..., at
//   most num_frames of them (-1: up to the end).
// Errors (InputError naming the path): the path does not exist, cannot be
// opened as a video, has no frames or images, first_frame lies beyond the
// end, an image in a directory cannot be read (the file is named) or has
// another size.
//
// VideoWriter picks the codec by extension. On Debian 12's OpenCV 4.6
// (FFmpeg 5.1) all three are available and read back frame for frame:
//   .avi -> MJPG (Motion JPEG; lossy, every frame a key frame)
//   .mp4 -> mp4v (MPEG-4 Part 2; lossy)
//   .mkv -> FFV1 (lossless; exact frames, for results that are re-analysed)
#pragma once

#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/image/gaussian_derivatives.h"

namespace conetrack::io {

struct VideoSourceOptions {
  // Index of the first source frame to read (0-based).
  int first_frame = 0;
  // How many frames Read() returns at most; -1 reads to the end.
  int num_frames = -1;
  // Read every step-th source frame (>= 1).
  int step = 1;
  // Return CV_8UC1 grey frames instead of BGR CV_8UC3.
  bool grayscale = false;
  // Frame rate reported by fps() for an image directory (frames per second, > 0).
  double fps_for_images = 25.0;

  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  // Throws InputError naming the field that is out of range.
  void Check() const;
};

class VideoSource {
 public:
  // Opens `path` (a video file or an image directory). Throws InputError.
  explicit VideoSource(const std::filesystem::path& path, const VideoSourceOptions& options = {});

  VideoSource(VideoSource&&) = default;
  VideoSource& operator=(VideoSource&&) = default;

  const std::filesystem::path& path() const { return path_; }
  bool is_image_directory() const { return !images_.empty(); }
  int width() const { return width_; }    // pixels
  int height() const { return height_; }  // pixels
  // Frame rate of the source (frames per second); the returned frames are
  // fps() / step apart in time.
  double fps() const { return fps_; }
  // Frames Read() returns in all (the selected range).
  int NumFrames() const { return num_selected_; }
  // Frames in the whole source.
  int NumSourceFrames() const { return num_source_frames_; }

  // The next frame of the selection and its source index; false after the
  // last one. Throws InputError if an image of a directory cannot be read.
  bool Read(cv::Mat* frame, int* frame_index = nullptr);

 private:
  void OpenVideo();
  void OpenImageDirectory();
  int CountVideoFrames();
  void SeekVideo(int frame);
  cv::Mat ReadImage(int index) const;

  std::filesystem::path path_;
  VideoSourceOptions options_;
  cv::VideoCapture capture_;
  std::vector<std::filesystem::path> images_;
  int width_ = 0;
  int height_ = 0;
  double fps_ = 0.0;
  int num_source_frames_ = 0;
  int num_selected_ = 0;
  int returned_ = 0;       // frames returned so far
  int next_position_ = 0;  // source index the capture will decode next
};

class VideoWriter {
 public:
  VideoWriter() = default;
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Creates `path` (.avi, .mp4 or .mkv; see the table above) for frames of
  // `size` at `fps`. Throws InputError when the extension is unknown, the
  // directory does not exist or FFmpeg cannot open the file for writing.
  void Open(const std::filesystem::path& path, double fps, cv::Size size);
  bool is_open() const { return writer_.isOpened(); }
  // Appends a frame of the opened size: CV_8UC3 (BGR) or CV_8UC1 (written as
  // grey BGR). Throws InputError on another size or type.
  void Write(const cv::Mat& frame);
  // Finishes the file (also done by the destructor).
  void Close();
  int frames_written() const { return frames_written_; }

  // "MJPG", "mp4v" or "FFV1" for a path's extension; throws InputError otherwise.
  static std::string FourccForPath(const std::filesystem::path& path);

 private:
  cv::VideoWriter writer_;
  std::filesystem::path path_;
  cv::Size size_;
  int frames_written_ = 0;
};

// Writes one image (format by extension, as cv::imwrite). Throws InputError
// naming the path when the directory does not exist, the extension has no
// encoder or the write fails.
void WriteImage(const std::filesystem::path& path, const cv::Mat& image);

// A background to render over (synth/renderer.h): `path` itself when it is an image file (.png, .jpg, .jpeg,
// .bmp, .tif, .tiff, .webp, .ppm, .pgm; any case), read in colour, else
// frame `frame` (0-based) of the video or image directory `path`.
// InputError naming the file ("background file does not exist", "cannot
// decode the background image", "could not read a background frame").
cv::Mat ReadBackgroundImage(const std::filesystem::path& path, int frame);

// Reads `video` frame by frame (grey) and calls visit(row, frame) with the
// frame's features (image::ComputeFrameFeatures with `options`) and, from the
// second frame on, the previous frame's pyramid in frame.previous_levels.
void ForEachFeatureFrame(const std::filesystem::path& video, const image::FeatureOptions& options,
                         const std::function<void(int row, image::FrameFeatures& frame)>& visit);

}  // namespace conetrack::io
