#include "conetrack/synth/clothing.h"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>

#include "conetrack/core/error.h"
#include "conetrack/core/random.h"
#include "conetrack/synth/appearance.h"

namespace conetrack::synth {
namespace {

constexpr uint64_t kClothingStream = 0xc107e5;
constexpr double kMinTorsoPx = 40.0;
constexpr double kPatchPerTorso = 0.3;
constexpr double kModelTorsoMm = 520.0;  // models/body/sidenbladh.yaml, torso length

// The thigh midpoint of a side whose hip and knee are labelled.
bool ThighMidpoint(const LabelledPhoto& photo, Eigen::Vector2d* midpoint) {
  for (const std::string side : {"left", "right"}) {
    const auto hip = photo.joints.find(side + "_hip"), knee = photo.joints.find(side + "_knee");
    if (hip != photo.joints.end() && knee != photo.joints.end()) {
      *midpoint = 0.5 * (hip->second + knee->second);
      return true;
    }
  }
  return false;
}

}  // namespace

ClothingPhotos CutClothing(const std::vector<LabelledPhoto>& photos, uint64_t seed,
                           const std::string& labels_source) {
  if (photos.empty()) throw InputError(labels_source, 0, "has no labelled image");
  Rng rng(seed, {kClothingStream});
  const int start = rng.UniformInt(0, static_cast<int>(photos.size()) - 1);
  for (size_t k = 0; k < photos.size(); ++k) {
    const LabelledPhoto& photo = photos[(start + k) % photos.size()];
    const auto& j = photo.joints;
    Eigen::Vector2d thigh;
    if (!j.contains("neck") || !j.contains("left_hip") || !j.contains("right_hip") ||
        !ThighMidpoint(photo, &thigh))
      continue;
    const Eigen::Vector2d hips = 0.5 * (j.at("left_hip") + j.at("right_hip"));
    const double torso_px = (j.at("neck") - hips).norm();
    if (torso_px < kMinTorsoPx) continue;
    const cv::Mat image = cv::imread(photo.image.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw InputError(photo.image.string(), 0, "cannot decode the image");
    const int side = static_cast<int>(kPatchPerTorso * torso_px);
    ClothingPhotos clothing;
    clothing.photos = {cv::Mat(), PhotoPatch(image, 0.5 * (j.at("neck") + hips), side),
                       PhotoPatch(image, thigh, side), cv::Mat()};
    clothing.mm_per_px = kModelTorsoMm / torso_px;
    clothing.source = photo.image.string();
    return clothing;
  }
  throw InputError(labels_source, 0,
                   fmt::format("no image has the neck, both hips and a knee labelled with a torso "
                               "of at least {} px",
                               kMinTorsoPx));
}

}  // namespace conetrack::synth
