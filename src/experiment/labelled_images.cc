#include "conetrack/experiment/labelled_images.h"

#include <fmt/format.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>

#include "conetrack/core/error.h"
#include "conetrack/experiment/resources.h"
#include "conetrack/io/joint_labels.h"

namespace conetrack::experiment {

namespace fs = std::filesystem;

LabelledRange ReadLabelledRange(const fs::path& labels, const fs::path& images, int first,
                                int count) {
  if (first < 1) throw InputError(fmt::format("--first must be >= 1 (got {})", first));
  if (count < 1) throw InputError(fmt::format("--count must be >= 1 (got {})", count));
  const std::vector<io::LabelledImage> all = io::ReadJointLabels(labels);
  const int64_t last = static_cast<int64_t>(first) + count - 1;
  if (last > static_cast<int64_t>(all.size()))
    throw InputError(labels.string(), 0,
                     fmt::format("--first {} --count {} asks for images {}..{}, but the file "
                                 "labels {} images",
                                 first, count, first, last, all.size()));
  LabelledRange range;
  range.images_dir = images.empty() ? labels.parent_path() : images;
  if (range.images_dir.empty()) range.images_dir = ".";
  if (!fs::is_directory(range.images_dir))
    throw InputError(range.images_dir.string(), 0, "image directory not found (--images)");
  for (int i = first; i <= last; ++i) {
    const io::LabelledImage& l = all[i - 1];
    LabelledImageFile f;
    f.number = i;
    f.path = range.images_dir / l.image;
    for (int j = 0; j < io::kNumLspJoints; ++j)
      if (l.visible[j]) f.joints.emplace(std::string(io::kLspJointNames[j]), l.joints_px.col(j));
    range.images.push_back(std::move(f));
  }
  return range;
}

image::FrameFeatures ImageFeatures(const LabelledImageFile& file,
                                   const std::vector<double>& edge_sigmas,
                                   const std::vector<double>& ridge_sigmas) {
  const cv::Mat grey = cv::imread(file.path.string(), cv::IMREAD_GRAYSCALE);
  if (grey.empty()) throw InputError(file.path.string(), 0, "cannot read the image");
  image::FeatureOptions options;
  options.sigmas = edge_sigmas;
  options.ridge_sigmas = ridge_sigmas;
  options.second_order = false;
  return image::ComputeFrameFeatures(grey, options);
}

std::vector<std::string> PlotLikelihoodModel(const fs::path& model, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw InputError(dir.string(), 0, "cannot create the plot directory");
  const std::string output = experiment::RunPlotScript("plot_likelihood.py", {model, dir}, dir);
  // The script prints one written file per line.
  std::vector<std::string> files;
  size_t at = 0;
  while (at < output.size()) {
    const size_t end = std::min(output.find('\n', at), output.size());
    if (end > at) files.push_back(output.substr(at, end - at));
    at = end + 1;
  }
  return files;
}

}  // namespace conetrack::experiment
