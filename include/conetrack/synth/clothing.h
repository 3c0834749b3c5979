// Clothing for synthetic people cut from photographs of real people (e.g.
// the labelled images of shared/data/images/lspet): `synth --clothing-photos`.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace conetrack::synth {

// A photograph of a person and its visible joints (LSP names: "neck",
// "left_hip", "right_knee", ...; pixels).
struct LabelledPhoto {
  std::filesystem::path image;
  std::map<std::string, Eigen::Vector2d, std::less<>> joints;
};

struct ClothingPhotos {
  // Skin, shirt, trousers, shoes (Appearance::WithPhotos order); the skin
  // and shoes stay empty (procedural).
  std::vector<cv::Mat> photos;
  double mm_per_px = 0.0;  // size of a photo pixel on the body
  std::string source;      // the image the patches came from
};

// Picks one of `photos` at random for `seed`: the first, from a random start,
// whose neck, both hips and one hip-knee pair (left first) are labelled with
// a torso (neck to mid-hip) of at least 40 px. The shirt is the square
// around the torso's midpoint, the trousers the one around the thigh's
// midpoint, each of side 0.3 torso lengths (PhotoPatch); a photo pixel is
// 520 mm / torso length (the default model's pelvis-to-neck length).
// InputError naming `labels_source` if `photos` is empty or none is usable,
// naming the image if it cannot be decoded.
ClothingPhotos CutClothing(const std::vector<LabelledPhoto>& photos, uint64_t seed,
                           const std::string& labels_source);

}  // namespace conetrack::synth
