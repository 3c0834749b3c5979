#include "clothing.h"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "conetrack/core/error.h"
#include "conetrack/core/random.h"
#include "conetrack/io/joint_labels.h"
#include "conetrack/synth/appearance.h"

namespace conetrack::tools {
namespace {

constexpr uint64_t kClothingStream = 0xc107e5;
constexpr double kMinTorsoPx = 40.0;
constexpr double kPatchPerTorso = 0.3;
constexpr double kModelTorsoMm = 520.0;  // models/body/sidenbladh.yaml, torso length

// The thigh midpoint of a side whose hip and knee are labelled.
bool ThighMidpoint(const io::LabelledImage& image, Eigen::Vector2d* midpoint) {
  for (const char* side : {"left", "right"}) {
    const std::string hip = std::string(side) + "_hip", knee = std::string(side) + "_knee";
    if (image.Visible(hip) && image.Visible(knee)) {
      *midpoint = 0.5 * (image.At(hip) + image.At(knee));
      return true;
    }
  }
  return false;
}

}  // namespace

ClothingPhotos LoadClothingPhotos(const std::filesystem::path& dir, uint64_t seed, int max_images) {
  std::vector<io::LabelledImage> labels = io::ReadJointLabels(dir / "joints.csv");
  if (max_images > 0 && static_cast<int>(labels.size()) > max_images) labels.resize(max_images);
  if (labels.empty()) throw InputError((dir / "joints.csv").string(), 0, "has no labelled image");
  Rng rng(seed, {kClothingStream});
  const int start = rng.UniformInt(0, static_cast<int>(labels.size()) - 1);
  for (size_t k = 0; k < labels.size(); ++k) {
    const io::LabelledImage& image = labels[(start + k) % labels.size()];
    Eigen::Vector2d thigh;
    if (!image.Visible("neck") || !image.Visible("left_hip") || !image.Visible("right_hip") ||
        !ThighMidpoint(image, &thigh))
      continue;
    const Eigen::Vector2d hips = 0.5 * (image.At("left_hip") + image.At("right_hip"));
    const double torso_px = (image.At("neck") - hips).norm();
    if (torso_px < kMinTorsoPx) continue;
    const cv::Mat photo = cv::imread((dir / image.image).string(), cv::IMREAD_COLOR);
    if (photo.empty()) throw InputError((dir / image.image).string(), 0, "cannot decode the image");
    const int side = static_cast<int>(kPatchPerTorso * torso_px);
    ClothingPhotos clothing;
    clothing.photos = {cv::Mat(), synth::PhotoPatch(photo, 0.5 * (image.At("neck") + hips), side),
                       synth::PhotoPatch(photo, thigh, side), cv::Mat()};
    clothing.mm_per_px = kModelTorsoMm / torso_px;
    clothing.source = (dir / image.image).string();
    return clothing;
  }
  throw InputError((dir / "joints.csv").string(), 0,
                   fmt::format("no image has the neck, both hips and a knee labelled with a torso of at "
                               "least {} px", kMinTorsoPx));
}

}  // namespace conetrack::tools
