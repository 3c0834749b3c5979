// Pictures of motion samples (`conetrack sample-prior`, prior/prior_samples.h):
// a strip (one row per sample, one column every E frames) or the frames of
// a video (a grid of the samples).
//
// Each sample has its own camera, fixed over its frames: a side view
// (looking at the start pose's right side, horizontally, so that walking
// forward moves the body to the right of the picture), placed so that the
// cones of all its frames fit in a tile. A tile shows the cones' footprints
// (camera/cone_projection.h) painted far to near: left parts blue, right
// parts red, the rest grey, on a light background with the lowest point of
// the sample's motion as a ground line.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "conetrack/body/body_pose.h"
#include "conetrack/camera/camera.h"
#include "conetrack/core/options.h"

namespace conetrack::synth {

// Strip layout: a column of row labels on the left, a row of column labels on top (px).
inline constexpr int kSheetLabelWidth = 36;
inline constexpr int kSheetHeaderHeight = 22;

// The camera on the right of `start` (its facing direction made horizontal,
// +y of the root if it lies face up or down), looking horizontally at the
// motion, with a 30-degree horizontal field of view, that shows every cone of
// `poses` with a 100 mm margin inside a width x height image.
camera::Camera SideViewCamera(const std::vector<body::BodyPose>& poses, const body::BodyPose& start,
                              int width, int height);

// The height (world z, mm) of the lowest point of `poses`' cones.
double LowestPoint(const std::vector<body::BodyPose>& poses);

// One tile: the cones of `pose` seen by `camera` (left parts blue, right red,
// the rest grey, on (245, 245, 245)), and the ground line at height
// `ground_z` (mm) at the depth of the nearest body point.
cv::Mat DrawConesTile(const camera::Camera& camera, const body::BodyPose& pose, double ground_z);

struct SampleSheetOptions {
  int tile_width = 160;                // px, in [32, 2048]
  int tile_height = 200;               // px, in [32, 2048]
  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  // InputError naming the field unless both sizes are in [32, 2048].
  void Check() const;
};

class SampleSheet {
 public:
  // samples[k][f]: sample k at frame f = 0 .. N (the same N for all, K >= 1);
  // the cameras are SideViewCamera(samples[k], start, ...).
  SampleSheet(std::vector<std::vector<body::BodyPose>> samples, const body::BodyPose& start,
              const SampleSheetOptions& options);

  int NumSamples() const { return static_cast<int>(samples_.size()); }
  int NumFrames() const { return static_cast<int>(samples_.front().size()) - 1; }
  // The strip's columns: frames 0, every, 2 every, ... <= N (every >= 1).
  std::vector<int> StripColumns(int every) const;
  // (kSheetLabelWidth + columns x tile width) x (kSheetHeaderHeight + K x
  // tile height) px: row k is sample k (labelled k + 1), column c frame
  // columns[c] (labelled "f F"), on white with grey separators.
  cv::Mat Strip(const std::vector<int>& columns) const;
  // Columns and rows of the video grid: ceil(sqrt(K)) columns.
  int GridColumns() const;
  int GridRows() const;
  // The video frame size: the grid of tiles under a header row, each side
  // rounded up to an even number (for the codecs).
  cv::Size VideoSize() const;
  // Frame f of the video: every sample's tile at frame f (labelled k + 1) in
  // the grid, `title` in the header.
  cv::Mat VideoFrame(int f, const std::string& title) const;

 private:
  std::vector<std::vector<body::BodyPose>> samples_;
  SampleSheetOptions options_;
  std::vector<camera::Camera> cameras_;
  std::vector<double> ground_;
};

}  // namespace conetrack::synth
