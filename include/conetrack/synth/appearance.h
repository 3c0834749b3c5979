// Surface appearance of the rendered cones: one procedural, clothing-like
// texture per part, defined in the part's own cone coordinates so that it
// moves with the part (edges and optical flow on the limbs then carry
// texture, as in real video).
//
// Texture coordinates of a surface point p of part k (renderer.h):
//   s      = axial position from the proximal disc (mm), 0..length;
//   w      = angle about the axis / 2 pi, in [0, 1), measured in the part
//            frame from a fixed reference direction perpendicular to the axis
//            (the part's x axis, or its y axis if x is the axis);
//   c      = 2 pi max(r_proximal, r_distal), the circumference (mm);
//   x = w c (mm around), y = s (mm along).
// Every periodic feature around the axis has a whole number of periods in c,
// so the texture has no seam. The albedo (BGR, 0..1) of a pattern is
//   kPlain:   primary;
//   kStripes: primary or secondary in bands across the axis,
//             secondary where frac(y / scale) < 0.5;
//   kWoven:   a basket weave of threads of width `scale` (alternate cells
//             run along x or y; each thread has a cosine-shaded profile),
//             mixed from primary towards secondary by a coarse noise;
//   kPlaid:   bands of width 0.3 scale in both x and y, secondary where one
//             band lies (half-way) or two cross (fully);
//   kPhoto:   a photograph of cloth (`photo`, e.g. a patch cut from a real
//             image of a person, PhotoPatch), tiled by mirroring (the
//             mirrored copies meet without a jump, so there is no seam), one
//             pixel of it covering scale mm; around the axis the tile is
//             stretched to the nearest whole number of mirrored pairs, and
//             it is sampled bilinearly at (x / scale, y / scale) pixels;
// each multiplied by (1 + noise_amplitude (2 n - 1)), with n in [0, 1) a
// two-octave value noise (bilinear lattice noise with smoothstep weights,
// cell noise_scale mm; Perlin, "An image synthesizer", SIGGRAPH 1985).
// The noise is a hash of (texture_seed, part, lattice cell): deterministic,
// independent of the renderer's seed (which drives sensor noise only).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "conetrack/body/body_model.h"

namespace conetrack::synth {

enum class Pattern { kPlain, kStripes, kWoven, kPlaid, kPhoto };

struct PartAppearance {
  // Texture pattern (see the file comment).
  Pattern pattern = Pattern::kPlain;
  // Main albedo, BGR, each in [0, 1].
  Eigen::Vector3d primary_bgr = Eigen::Vector3d(0.5, 0.5, 0.5);
  // Second albedo of stripes, weave and plaid, BGR, each in [0, 1].
  Eigen::Vector3d secondary_bgr = Eigen::Vector3d(0.8, 0.8, 0.8);
  // Stripe period, thread width or check size (mm), or the size of one
  // pixel of `photo` (mm); > 0.
  double scale_mm = 60.0;
  // Relative albedo variation of the value noise, in [0, 1).
  double noise_amplitude = 0.1;
  // Lattice cell of the value noise (mm), > 0.
  double noise_scale_mm = 30.0;
  // kPhoto only: the cloth image, CV_32FC3 BGR in [0, 1], at least 2 x 2.
  std::shared_ptr<const cv::Mat> photo;

  // Throws InputError naming the field that is out of range.
  void Check() const;
};

struct Appearance {
  // One entry per part of the model, in the model's part order.
  std::vector<PartAppearance> parts;
  // Selects the texture's noise pattern (not the sensor noise).
  uint64_t texture_seed = 0;

  // Throws InputError if an entry is invalid or parts.size() differs from
  // model.NumParts().
  void Check(const body::BodyModel& model) const;

  // Skin on the head and hands, a blue and white striped long-sleeved shirt
  // on the torso and arms, woven denim trousers on the thighs and shins, dark
  // shoes on the feet. Parts are classed by name: "head", "hand" -> skin;
  // "thigh", "shin", "leg", "calf" -> trousers; "foot" -> shoes; anything
  // else (torso, arms) -> shirt.
  static Appearance Default(const body::BodyModel& model);
  // The same classes with colours, patterns and scales drawn from
  // Rng(seed, {appearance stream}): a different person for every seed.
  static Appearance Random(const body::BodyModel& model, uint64_t seed);
  // Random(model, seed) with the shirt, trousers and shoes (and, if given,
  // skin) replaced by photographs: `photos` holds one CV_8UC3 image per
  // class in the order skin, shirt, trousers, shoes, any of them empty to
  // keep the procedural texture; `mm_per_px` is the size of a photo pixel on
  // the body. A little value noise is kept so that tiles do not repeat
  // exactly.
  static Appearance WithPhotos(const body::BodyModel& model, uint64_t seed,
                               const std::vector<cv::Mat>& photos, double mm_per_px);
};

// A patch of cloth from a photograph of a person: the axis-aligned square of
// side `side_px` centred at `centre_px` (clipped to the image), as CV_8UC3.
// Used to cut clothing from labelled images (the midpoint of a shoulder-hip
// pair is on the shirt, of a hip-knee pair on the trousers). Throws
// InputError if the square does not overlap the image by at least 4 x 4 px.
cv::Mat PhotoPatch(const cv::Mat& image, const Eigen::Vector2d& centre_px, int side_px);

// Albedo (BGR, 0..1) of `appearance` at texture coordinates (w, s) of a part
// with circumference `circumference_mm`; `key` distinguishes parts (the
// renderer passes a hash of texture_seed and the part index).
Eigen::Vector3d TextureAlbedo(const PartAppearance& appearance, uint64_t key, double w,
                              double s_mm, double circumference_mm);

}  // namespace conetrack::synth
