#include "conetrack/io/video_source.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "conetrack/core/error.h"
#include "file_util.h"

namespace conetrack::io {
namespace {

bool IsImageFile(const std::filesystem::path& path) {
  const std::string ext = internal::LowerExtension(path);
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
         ext == ".tiff";
}

}  // namespace

void VideoSourceOptions::VisitFields(OptionVisitor& v) {
  v.Integer("first_frame", &first_frame, Range::AtLeast(0),
            "Index of the first source frame to read (0-based)");
  v.Integer("num_frames", &num_frames, Range::AtLeast(-1).Note("-1 reads to the end"),
            "Most frames to read; -1 reads to the end");
  v.Integer("step", &step, Range::AtLeast(1), "Read every step-th source frame");
  BoolField(v, "grayscale", &grayscale, "Read grey frames (CV_8UC1) instead of BGR");
  v.Number("fps_for_images", &fps_for_images, Range::Above(0),
           "Frame rate of an image directory (frames/s), which does not record one");
}

// No context: "step must be >= 1 (got 0)" (tests/io/video_source_test pins it).
void VideoSourceOptions::Check() const { CheckFieldsOf(*this); }

VideoSource::VideoSource(const std::filesystem::path& path, const VideoSourceOptions& options)
    : path_(path), options_(options) {
  options_.Check();
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec))
    throw InputError(path_.string(), 0, "cannot open video: no such file or directory");
  if (std::filesystem::is_directory(path_, ec)) {
    OpenImageDirectory();
  } else {
    OpenVideo();
  }
  if (num_source_frames_ == 0)
    throw InputError(
        path_.string(), 0,
        is_image_directory() ? "no frames in the image directory" : "the video has no frames");
  if (options_.first_frame >= num_source_frames_)
    throw InputError(
        path_.string(), 0,
        fmt::format("first_frame {} is beyond the end (the source has {} frames, 0 to {})",
                    options_.first_frame, num_source_frames_, num_source_frames_ - 1));
  const int available = num_source_frames_ - options_.first_frame;
  num_selected_ = (available + options_.step - 1) / options_.step;
  if (options_.num_frames >= 0) num_selected_ = std::min(num_selected_, options_.num_frames);
  if (!is_image_directory()) SeekVideo(options_.first_frame);
}

void VideoSource::OpenImageDirectory() {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(path_, ec))
    if (entry.is_regular_file() && IsImageFile(entry.path())) images_.push_back(entry.path());
  if (ec)
    throw InputError(path_.string(), 0, fmt::format("cannot list the directory: {}", ec.message()));
  if (images_.empty())
    throw InputError(path_.string(), 0,
                     "no images in the directory (expected files ending in .png, .jpg, .jpeg, "
                     ".bmp, .tif or .tiff)");
  std::sort(images_.begin(), images_.end(), [](const auto& a, const auto& b) {
    return a.filename().string() < b.filename().string();
  });
  num_source_frames_ = static_cast<int>(images_.size());
  fps_ = options_.fps_for_images;
  if (options_.first_frame < num_source_frames_) {
    const cv::Mat first = ReadImage(options_.first_frame);
    width_ = first.cols;
    height_ = first.rows;
  }
}

void VideoSource::OpenVideo() {
  if (!capture_.open(path_.string(), cv::CAP_FFMPEG) || !capture_.isOpened())
    throw InputError(path_.string(), 0,
                     "cannot open video (FFmpeg cannot read this file: not a video, or a codec "
                     "this build lacks)");
  width_ = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH));
  height_ = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
  fps_ = capture_.get(cv::CAP_PROP_FPS);
  if (!(fps_ > 0) || !std::isfinite(fps_)) {
    spdlog::warn("{}: the video states no frame rate; assuming 25 fps", path_.string());
    fps_ = 25.0;
  }
  if (width_ <= 0 || height_ <= 0)
    throw InputError(path_.string(), 0, "cannot open video: it states no frame size");
  num_source_frames_ = CountVideoFrames();
}

int VideoSource::CountVideoFrames() {
  const double claimed_value = capture_.get(cv::CAP_PROP_FRAME_COUNT);
  const int claimed = std::isfinite(claimed_value) && claimed_value > 0 && claimed_value < 1e9
                          ? static_cast<int>(std::lround(claimed_value))
                          : 0;
  if (claimed > 0) {
    cv::VideoCapture probe(path_.string(), cv::CAP_FFMPEG);
    if (probe.isOpened() && probe.set(cv::CAP_PROP_POS_FRAMES, claimed - 1) &&
        static_cast<int>(std::lround(probe.get(cv::CAP_PROP_POS_FRAMES))) == claimed - 1 &&
        probe.grab() && !probe.grab())
      return claimed;
    spdlog::info("{}: the container's frame count ({}) does not check out; counting frames",
                 path_.string(), claimed);
  }
  cv::VideoCapture counter(path_.string(), cv::CAP_FFMPEG);
  int n = 0;
  while (counter.grab()) ++n;
  return n;
}

void VideoSource::SeekVideo(int frame) {
  next_position_ = 0;
  if (frame == 0) return;
  if (capture_.set(cv::CAP_PROP_POS_FRAMES, frame) &&
      static_cast<int>(std::lround(capture_.get(cv::CAP_PROP_POS_FRAMES))) == frame) {
    next_position_ = frame;
    return;
  }
  // The container does not seek exactly: decode from the start.
  capture_.release();
  if (!capture_.open(path_.string(), cv::CAP_FFMPEG))
    throw InputError(path_.string(), 0, "cannot reopen video");
  while (next_position_ < frame && capture_.grab()) ++next_position_;
}

cv::Mat VideoSource::ReadImage(int index) const {
  const std::filesystem::path& file = images_[index];
  cv::Mat image;
  try {
    image = cv::imread(file.string(), options_.grayscale ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw InputError(file.string(), 0, fmt::format("cannot read image: {}", e.err));
  }
  if (image.empty())
    throw InputError(file.string(), 0, "cannot read image (missing, truncated or not an image)");
  if (width_ > 0 && (image.cols != width_ || image.rows != height_))
    throw InputError(file.string(), 0,
                     fmt::format("image is {}x{}, but the sequence is {}x{} (from its first image)",
                                 image.cols, image.rows, width_, height_));
  return image;
}

bool VideoSource::Read(cv::Mat* frame, int* frame_index) {
  CONETRACK_CHECK(frame != nullptr, "Read needs an output frame");
  if (returned_ >= num_selected_) return false;
  const int index = options_.first_frame + returned_ * options_.step;
  if (is_image_directory()) {
    *frame = ReadImage(index);
  } else {
    while (next_position_ < index) {
      if (!capture_.grab()) break;
      ++next_position_;
    }
    cv::Mat decoded;
    if (next_position_ != index || !capture_.read(decoded) || decoded.empty()) {
      spdlog::warn("{}: the video ended at frame {}, before the {} frames expected", path_.string(),
                   next_position_, num_source_frames_);
      num_selected_ = returned_;
      return false;
    }
    ++next_position_;
    if (options_.grayscale && decoded.channels() == 3) {
      cv::cvtColor(decoded, *frame, cv::COLOR_BGR2GRAY);
    } else if (!options_.grayscale && decoded.channels() == 1) {
      cv::cvtColor(decoded, *frame, cv::COLOR_GRAY2BGR);
    } else {
      *frame = decoded;
    }
  }
  if (frame_index) *frame_index = index;
  ++returned_;
  return true;
}

VideoWriter::~VideoWriter() { Close(); }

std::string VideoWriter::FourccForPath(const std::filesystem::path& path) {
  const std::string ext = internal::LowerExtension(path);
  if (ext == ".avi") return "MJPG";
  if (ext == ".mp4") return "mp4v";
  if (ext == ".mkv") return "FFV1";
  throw InputError(path.string(), 0,
                   fmt::format("unknown video extension '{}' (use .avi for MJPG, .mp4 for mp4v or "
                               ".mkv for lossless FFV1)",
                               ext));
}

void VideoWriter::Open(const std::filesystem::path& path, double fps, cv::Size size) {
  Close();
  const std::string fourcc = FourccForPath(path);
  if (!(fps > 0) || !std::isfinite(fps))
    throw InputError(path.string(), 0, fmt::format("video frame rate must be > 0 (got {})", fps));
  if (size.width <= 0 || size.height <= 0)
    throw InputError(
        path.string(), 0,
        fmt::format("video frame size must be positive (got {}x{})", size.width, size.height));
  internal::CheckParentDirectory(path, "video");
  bool ok = false;
  try {
    ok = writer_.open(path.string(), cv::CAP_FFMPEG,
                      cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]), fps,
                      size, true);
  } catch (const cv::Exception& e) {
    throw InputError(path.string(), 0, fmt::format("cannot write video: {}", e.err));
  }
  if (!ok || !writer_.isOpened())
    throw InputError(
        path.string(), 0,
        fmt::format("cannot write video (FFmpeg could not create the file with codec {})", fourcc));
  path_ = path;
  size_ = size;
  frames_written_ = 0;
}

void VideoWriter::Write(const cv::Mat& frame) {
  CONETRACK_CHECK(writer_.isOpened(), "VideoWriter::Write before Open");
  if (frame.size() != size_ || frame.depth() != CV_8U ||
      (frame.channels() != 3 && frame.channels() != 1))
    throw InputError(path_.string(), 0,
                     fmt::format("video frame {} is {}x{} with {} channel(s) of depth {}; expected "
                                 "{}x{} CV_8UC3 or CV_8UC1",
                                 frames_written_, frame.cols, frame.rows, frame.channels(),
                                 frame.depth(), size_.width, size_.height));
  if (frame.channels() == 1) {
    cv::Mat bgr;
    cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
    writer_.write(bgr);
  } else {
    writer_.write(frame);
  }
  ++frames_written_;
}

void VideoWriter::Close() {
  if (writer_.isOpened()) writer_.release();
}

void WriteImage(const std::filesystem::path& path, const cv::Mat& image) {
  if (image.empty()) throw InputError(path.string(), 0, "cannot write an empty image");
  internal::CheckParentDirectory(path, "image");
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image);
  } catch (const cv::Exception& e) {
    throw InputError(path.string(), 0,
                     fmt::format("cannot write image ({}; extensions with an encoder include .png, "
                                 ".jpg, .bmp, .tif)",
                                 e.err));
  }
  if (!ok) throw InputError(path.string(), 0, "cannot write image (the file cannot be created)");
}

cv::Mat ReadBackgroundImage(const std::filesystem::path& path, int frame) {
  if (!std::filesystem::exists(path))
    throw InputError(path.string(), 0, "background file does not exist");
  const std::string ext = internal::LowerExtension(path);
  bool image_file = false;
  for (const char* e : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".ppm", ".pgm"})
    image_file = image_file || ext == e;
  if (std::filesystem::is_regular_file(path) && image_file) {
    const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw InputError(path.string(), 0, "cannot decode the background image");
    return image;
  }
  VideoSourceOptions options;
  options.first_frame = frame;
  options.num_frames = 1;
  VideoSource source(path, options);
  cv::Mat still;
  if (!source.Read(&still)) throw InputError(path.string(), 0, "could not read a background frame");
  return still;
}

void ForEachFeatureFrame(const std::filesystem::path& video, const image::FeatureOptions& options,
                         const std::function<void(int row, image::FrameFeatures& frame)>& visit) {
  VideoSourceOptions video_options;
  video_options.grayscale = true;
  VideoSource source(video, video_options);
  std::vector<cv::Mat> previous_levels;
  cv::Mat grey;
  for (int row = 0; source.Read(&grey); ++row) {
    image::FrameFeatures frame = image::ComputeFrameFeatures(grey, options);
    if (row > 0) frame.previous_levels = previous_levels;
    visit(row, frame);
    previous_levels = frame.levels;
  }
}

}  // namespace conetrack::io
