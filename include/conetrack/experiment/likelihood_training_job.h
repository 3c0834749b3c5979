// Learning the edge, ridge and flow likelihood histograms (likelihood/
// training.h; Sidenbladh & Black, IJCV 2003) from LSP-labelled images and
// synthetic sequences, written as a likelihood model with its manifest
// (io/likelihood_model_io.h). `conetrack train-likelihood` runs it.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "conetrack/experiment/labelled_images.h"
#include "conetrack/likelihood/histogram_model.h"
#include "conetrack/likelihood/training.h"
#include "conetrack/likelihood/training_report.h"

namespace conetrack::experiment {

struct LikelihoodTrainingJob {
  std::filesystem::path labels;
  std::filesystem::path images;  // empty: the labels file's directory
  int first = 1;
  int count = 2500;
  std::vector<std::filesystem::path> sequences;  // `conetrack synth` directories, for flow
  std::filesystem::path static_video;  // empty: $CONETRACK_DATA/video/vtest.avi
  std::filesystem::path out;           // the model (.h5)
  std::filesystem::path plots;         // empty: none
  std::filesystem::path body;          // empty: the default body model
  likelihood::TrainingRunOptions options;
  std::string command_line;  // for the manifest
};

struct LikelihoodTrainingResult {
  int num_images = 0, num_limbs = 0, num_flow_frames = 0;
  likelihood::LikelihoodModel model;
  nlohmann::json manifest;
  std::vector<std::string> plots;
  double seconds = 0;
};

// Every input and output location is checked before the long work; a
// failure leaves no model file behind.
LikelihoodTrainingResult RunLikelihoodTraining(const LikelihoodTrainingJob& job);

}  // namespace conetrack::experiment
