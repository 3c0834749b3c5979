// The failure detector's trained logistic model (reinit/failure_training.h;
// `conetrack train-failure`) as an HDF5 file; the shipped one is
// models/failure/default.h5.
//
// Layout (h5py-readable; strings UTF-8):
//   /            attributes format = "conetrack.failure_model", format_version = 1,
//                conetrack_version, created (ISO 8601 UTC), features [F] str (the
//                weights' inputs, reinit::kChainFeatureNames), bias float64,
//                lost_mm float64 (a chain was labelled lost beyond this root-
//                relative end-joint error), manifest str (JSON: the training runs,
//                sample counts, the fit's options and its training AUC)
//   /weights     [F] float64
// Errors (missing file, another format or version, F disagreeing, non-finite
// numbers) are InputError naming the file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "conetrack/reinit/failure_training.h"

namespace conetrack::io {

struct FailureModelFile {
  reinit::LogisticModel model;
  std::vector<std::string> features;
  double lost_mm = 100.0;
  std::string manifest_json = "{}";
};

void WriteFailureModel(const std::filesystem::path& path, const FailureModelFile& file);
FailureModelFile ReadFailureModel(const std::filesystem::path& path);

}  // namespace conetrack::io
