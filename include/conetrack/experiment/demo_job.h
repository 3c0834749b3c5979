// The whole pipeline on synthetic data: a walking sequence rendered with
// exact ground truth (synth_job.h), tracked from the true first pose with
// the learned edge, ridge and flow likelihood and, for comparison, with the
// placeholder edge model and with the motion prior alone (track_job.h), each
// evaluated (evaluation_job.h) with its errors CSV and plot.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/eval/metrics.h"

namespace conetrack::experiment {

struct DemoOptions {
  std::filesystem::path out = "out/demo";
  int frames = 60;
  int particles = 500;
  uint64_t seed = 1;
  void VisitFields(OptionVisitor& v);  // frames, particles, seed
  void Check() const;
};

struct DemoRun {
  std::string name;  // "learned edge+ridge+flow", ...
  std::filesystem::path dir;  // results.h5, overlay.mp4, joints.csv, errors.csv, errors.png
  eval::Evaluation evaluation;
};

struct DemoResult {
  std::filesystem::path sequence;  // video.avi, groundtruth.h5, camera.yaml
  std::vector<DemoRun> runs;
};

DemoResult RunDemo(const DemoOptions& options);

}  // namespace conetrack::experiment
