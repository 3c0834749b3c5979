// Labelled images (LSP joints.csv, io/joint_labels.h) as the likelihood's
// training and evaluation read them: a range of them with their visible
// joints, and each image's grey features at the edge and ridge scales.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/likelihood/training.h"

namespace conetrack::experiment {

// One labelled image: its 1-based number in the CSV, its file, its visible
// joints.
struct LabelledImageFile {
  int number = 0;
  std::filesystem::path path;
  likelihood::JointPositions2d joints;
};
struct LabelledRange {
  std::filesystem::path images_dir;
  std::vector<LabelledImageFile> images;
};

// Images first .. first + count - 1 (1-based, CSV order) of `labels`, found in
// `images` (empty: the CSV's directory). InputError for first < 1, count < 1,
// a range beyond the file, a missing directory, or what ReadJointLabels finds.
LabelledRange ReadLabelledRange(const std::filesystem::path& labels,
                                const std::filesystem::path& images, int first, int count);

// The image's grey features at the edge and ridge scales (whole image).
image::FrameFeatures ImageFeatures(const LabelledImageFile& file,
                                   const std::vector<double>& edge_sigmas,
                                   const std::vector<double>& ridge_sigmas);

// Runs scripts/plot_likelihood.py MODEL DIR; returns the PNGs it wrote.
std::vector<std::string> PlotLikelihoodModel(const std::filesystem::path& model,
                                             const std::filesystem::path& dir);

}  // namespace conetrack::experiment
