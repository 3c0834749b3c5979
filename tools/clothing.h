// Clothing for synthetic people cut from photographs of real people (the
// labelled images of shared/data/images/lspet): `synth --clothing-photos`.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace conetrack::tools {

struct ClothingPhotos {
  // Skin, shirt, trousers, shoes (synth::Appearance::WithPhotos order); the
  // skin and shoes stay empty (procedural).
  std::vector<cv::Mat> photos;
  double mm_per_px = 0.0;  // size of a photo pixel on the body
  std::string source;      // the image the patches came from
};

// Picks a labelled image of `dir` (which holds joints.csv and the images) at
// random for `seed`: the first, from a random start, whose neck, hips and one
// hip-knee pair are labelled with a torso (neck to mid-hip) of at least 40 px.
// The shirt is the square around the torso's midpoint, the trousers the one
// around the thigh's midpoint, each of side 0.3 torso lengths; a photo pixel
// is 520 mm / torso length (the default model's pelvis-to-neck length).
// Only the first `max_images` images of joints.csv are candidates (0: all),
// so that held-out evaluation images can be kept out. Throws InputError if
// the directory has no usable image.
ClothingPhotos LoadClothingPhotos(const std::filesystem::path& dir, uint64_t seed, int max_images = 0);

}  // namespace conetrack::tools
