#include "conetrack/synth/appearance.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/random.h"

namespace conetrack::synth {
namespace {

constexpr uint64_t kAppearanceStream = 0xa99ea2;

uint64_t Mix(uint64_t x) { return SplitMix64(x); }

// Value in [0, 1) at lattice node (ix, iy).
double Lattice(uint64_t key, int64_t ix, int64_t iy) {
  const uint64_t h = Mix(key ^ Mix(static_cast<uint64_t>(ix) ^ Mix(static_cast<uint64_t>(iy) + 0x632BE59BD9B4E019ull)));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

int64_t Wrap(int64_t i, int64_t period) {
  const int64_t m = i % period;
  return m < 0 ? m + period : m;
}

// Bilinear value noise with smoothstep weights, periodic in x with
// `period_x` cells; x and y in cells.
double ValueNoise(uint64_t key, double x, double y, int64_t period_x) {
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3.0 - 2.0 * tx), sy = ty * ty * (3.0 - 2.0 * ty);
  const int64_t ix0 = Wrap(static_cast<int64_t>(fx), period_x);
  const int64_t ix1 = Wrap(ix0 + 1, period_x);
  const int64_t iy = static_cast<int64_t>(fy);
  const double v00 = Lattice(key, ix0, iy), v10 = Lattice(key, ix1, iy);
  const double v01 = Lattice(key, ix0, iy + 1), v11 = Lattice(key, ix1, iy + 1);
  const double a = v00 + sx * (v10 - v00), b = v01 + sx * (v11 - v01);
  return a + sy * (b - a);
}

// Whole number (>= `multiple`, a multiple of it) of features of size
// `size_mm` around a circumference.
int64_t PeriodsAround(double circumference_mm, double size_mm, int64_t multiple = 1) {
  const double n = std::round(circumference_mm / (size_mm * static_cast<double>(multiple)));
  return multiple * std::max<int64_t>(1, static_cast<int64_t>(n));
}

double Frac(double x) { return x - std::floor(x); }

// Index into a mirrored tiling of n samples: ..., 1, 0, 0, 1, ..., n-1, n-1, n-2, ...
int Mirror(int64_t i, int n) {
  const int64_t m = Wrap(i, 2 * static_cast<int64_t>(n));
  return static_cast<int>(m < n ? m : 2 * n - 1 - m);
}

// Bilinear sample of the mirrored tiling of `photo` (CV_32FC3) at pixel
// coordinates (u, v), (0, 0) the centre of its top-left pixel.
Eigen::Vector3d SampleMirrored(const cv::Mat& photo, double u, double v) {
  const double fu = std::floor(u), fv = std::floor(v);
  const double tu = u - fu, tv = v - fv;
  const int64_t iu = static_cast<int64_t>(fu), iv = static_cast<int64_t>(fv);
  const int u0 = Mirror(iu, photo.cols), u1 = Mirror(iu + 1, photo.cols);
  const int v0 = Mirror(iv, photo.rows), v1 = Mirror(iv + 1, photo.rows);
  auto at = [&](int r, int c) {
    const cv::Vec3f& p = photo.at<cv::Vec3f>(r, c);
    return Eigen::Vector3d(p[0], p[1], p[2]);
  };
  const Eigen::Vector3d top = (1 - tu) * at(v0, u0) + tu * at(v0, u1);
  const Eigen::Vector3d bottom = (1 - tu) * at(v1, u0) + tu * at(v1, u1);
  return (1 - tv) * top + tv * bottom;
}

void CheckColour(const Eigen::Vector3d& c, const char* field) {
  for (int i = 0; i < 3; ++i) {
    if (!(c[i] >= 0.0 && c[i] <= 1.0)) {
      throw InputError(fmt::format("appearance: {} must have BGR components in [0, 1] (got {}, {}, {})",
                                   field, c[0], c[1], c[2]));
    }
  }
}

enum class Clothing { kSkin, kShirt, kTrousers, kShoes };

Clothing ClassOf(const std::string& part_name) {
  auto has = [&](const char* word) { return part_name.find(word) != std::string::npos; };
  if (has("head") || has("hand")) return Clothing::kSkin;
  if (has("thigh") || has("shin") || has("leg") || has("calf")) return Clothing::kTrousers;
  if (has("foot") || has("feet")) return Clothing::kShoes;
  return Clothing::kShirt;
}

Appearance FromClasses(const body::BodyModel& model, const std::array<PartAppearance, 4>& by_class,
                       uint64_t texture_seed) {
  Appearance appearance;
  appearance.texture_seed = texture_seed;
  appearance.parts.reserve(model.NumParts());
  for (const body::Part& part : model.parts()) {
    appearance.parts.push_back(by_class[static_cast<int>(ClassOf(part.name))]);
  }
  return appearance;
}

}  // namespace

void PartAppearance::Check() const {
  CheckColour(primary_bgr, "primary_bgr");
  CheckColour(secondary_bgr, "secondary_bgr");
  if (!(scale_mm > 0.0 && std::isfinite(scale_mm))) {
    throw InputError(fmt::format("appearance: scale_mm must be > 0 (got {})", scale_mm));
  }
  if (!(noise_amplitude >= 0.0 && noise_amplitude < 1.0)) {
    throw InputError(fmt::format("appearance: noise_amplitude must be in [0, 1) (got {})", noise_amplitude));
  }
  if (!(noise_scale_mm > 0.0 && std::isfinite(noise_scale_mm))) {
    throw InputError(fmt::format("appearance: noise_scale_mm must be > 0 (got {})", noise_scale_mm));
  }
  if (pattern == Pattern::kPhoto &&
      (!photo || photo->type() != CV_32FC3 || photo->rows < 2 || photo->cols < 2)) {
    throw InputError("appearance: a photo texture needs a CV_32FC3 image of at least 2 x 2 pixels");
  }
}

void Appearance::Check(const body::BodyModel& model) const {
  if (static_cast<int>(parts.size()) != model.NumParts()) {
    throw InputError(fmt::format("appearance: has {} part entries, model '{}' has {} parts",
                                 parts.size(), model.name(), model.NumParts()));
  }
  for (size_t i = 0; i < parts.size(); ++i) {
    try {
      parts[i].Check();
    } catch (const InputError& e) {
      throw InputError(fmt::format("part '{}': {}", model.part(static_cast<int>(i)).name, e.message()));
    }
  }
}

Appearance Appearance::Default(const body::BodyModel& model) {
  std::array<PartAppearance, 4> c;
  c[0] = {Pattern::kPlain, {0.52, 0.62, 0.84}, {0.45, 0.55, 0.78}, 20.0, 0.06, 20.0, nullptr};
  c[1] = {Pattern::kStripes, {0.62, 0.33, 0.14}, {0.90, 0.90, 0.88}, 50.0, 0.08, 25.0, nullptr};
  c[2] = {Pattern::kWoven, {0.38, 0.24, 0.14}, {0.62, 0.48, 0.36}, 15.0, 0.12, 40.0, nullptr};
  c[3] = {Pattern::kPlain, {0.10, 0.10, 0.12}, {0.20, 0.20, 0.22}, 20.0, 0.10, 15.0, nullptr};
  return FromClasses(model, c, 0);
}

Appearance Appearance::Random(const body::BodyModel& model, uint64_t seed) {
  Rng rng(seed, {kAppearanceStream});
  auto colour = [&](double lo, double hi) {
    return Eigen::Vector3d(rng.Uniform(lo, hi), rng.Uniform(lo, hi), rng.Uniform(lo, hi));
  };
  static constexpr std::array<std::array<double, 3>, 5> kSkins = {{{0.52, 0.62, 0.84},
                                                                   {0.40, 0.52, 0.74},
                                                                   {0.30, 0.40, 0.58},
                                                                   {0.20, 0.28, 0.42},
                                                                   {0.62, 0.72, 0.90}}};
  const auto& skin = kSkins[rng.UniformInt(0, static_cast<int>(kSkins.size()) - 1)];
  std::array<PartAppearance, 4> c;
  c[0].pattern = Pattern::kPlain;
  c[0].primary_bgr = Eigen::Vector3d(skin[0], skin[1], skin[2]);
  c[0].secondary_bgr = c[0].primary_bgr * 0.9;
  c[0].scale_mm = 20.0;
  c[0].noise_amplitude = rng.Uniform(0.03, 0.08);
  c[0].noise_scale_mm = 20.0;

  static constexpr std::array<Pattern, 4> kShirts = {Pattern::kStripes, Pattern::kPlaid,
                                                     Pattern::kWoven, Pattern::kPlain};
  c[1].pattern = kShirts[rng.UniformInt(0, 3)];
  c[1].primary_bgr = colour(0.05, 0.95);
  c[1].secondary_bgr = colour(0.05, 0.95);
  c[1].scale_mm = rng.Uniform(25.0, 90.0);
  c[1].noise_amplitude = rng.Uniform(0.05, 0.2);
  c[1].noise_scale_mm = rng.Uniform(15.0, 50.0);

  static constexpr std::array<Pattern, 3> kTrousers = {Pattern::kWoven, Pattern::kPlain,
                                                       Pattern::kPlaid};
  c[2].pattern = kTrousers[rng.UniformInt(0, 2)];
  c[2].primary_bgr = colour(0.05, 0.7);
  c[2].secondary_bgr = colour(0.05, 0.8);
  c[2].scale_mm = rng.Uniform(12.0, 60.0);
  c[2].noise_amplitude = rng.Uniform(0.05, 0.2);
  c[2].noise_scale_mm = rng.Uniform(20.0, 60.0);

  c[3].pattern = Pattern::kPlain;
  c[3].primary_bgr = colour(0.03, 0.5);
  c[3].secondary_bgr = c[3].primary_bgr;
  c[3].scale_mm = 20.0;
  c[3].noise_amplitude = rng.Uniform(0.05, 0.15);
  c[3].noise_scale_mm = 15.0;
  return FromClasses(model, c, seed);
}

Appearance Appearance::WithPhotos(const body::BodyModel& model, uint64_t seed,
                                  const std::vector<cv::Mat>& photos, double mm_per_px) {
  if (photos.size() != 4) {
    throw InputError(fmt::format("appearance: WithPhotos needs 4 photos (skin, shirt, trousers, "
                                 "shoes), got {}", photos.size()));
  }
  if (!(mm_per_px > 0.0 && std::isfinite(mm_per_px))) {
    throw InputError(fmt::format("appearance: mm_per_px must be > 0 (got {})", mm_per_px));
  }
  Appearance appearance = Random(model, seed);
  std::array<std::shared_ptr<const cv::Mat>, 4> by_class;
  for (int k = 0; k < 4; ++k) {
    if (photos[k].empty()) continue;
    if (photos[k].type() != CV_8UC3) throw InputError("appearance: photos must be CV_8UC3 (BGR)");
    auto photo = std::make_shared<cv::Mat>();
    photos[k].convertTo(*photo, CV_32FC3, 1.0 / 255.0);
    by_class[k] = std::move(photo);
  }
  for (int i = 0; i < model.NumParts(); ++i) {
    const auto& photo = by_class[static_cast<int>(ClassOf(model.part(i).name))];
    if (!photo) continue;
    PartAppearance& part = appearance.parts[i];
    part.pattern = Pattern::kPhoto;
    part.photo = photo;
    part.scale_mm = mm_per_px;
    part.noise_amplitude = 0.05;
  }
  return appearance;
}

cv::Mat PhotoPatch(const cv::Mat& image, const Eigen::Vector2d& centre_px, int side_px) {
  const int half = side_px / 2;
  const cv::Rect wanted(static_cast<int>(std::lround(centre_px.x())) - half,
                        static_cast<int>(std::lround(centre_px.y())) - half, side_px, side_px);
  const cv::Rect clipped = wanted & cv::Rect(0, 0, image.cols, image.rows);
  if (clipped.width < 4 || clipped.height < 4) {
    throw InputError(fmt::format("photo patch at ({:.1f}, {:.1f}) px, side {} px, lies outside the "
                                 "{}x{} image", centre_px.x(), centre_px.y(), side_px, image.cols,
                                 image.rows));
  }
  cv::Mat patch = image(clipped).clone();
  if (patch.channels() == 1) cv::cvtColor(patch, patch, cv::COLOR_GRAY2BGR);
  return patch;
}

Eigen::Vector3d TextureAlbedo(const PartAppearance& a, uint64_t key, double w, double s_mm,
                              double circumference_mm) {
  Eigen::Vector3d albedo = a.primary_bgr;
  switch (a.pattern) {
    case Pattern::kPlain:
      break;
    case Pattern::kStripes:
      albedo = Frac(s_mm / a.scale_mm) < 0.5 ? a.secondary_bgr : a.primary_bgr;
      break;
    case Pattern::kWoven: {
      // An even number of cells around keeps the checkerboard of thread
      // directions seamless.
      const int64_t around = PeriodsAround(circumference_mm, a.scale_mm, 2);
      const double cu = w * static_cast<double>(around), cv = s_mm / a.scale_mm;
      const int64_t iu = static_cast<int64_t>(std::floor(cu)), iv = static_cast<int64_t>(std::floor(cv));
      const bool along_u = ((iu + iv) & 1) == 0;
      const double across = along_u ? Frac(cv) : Frac(cu);
      const double profile = 0.7 + 0.3 * std::sin(kPi * across);
      const int64_t coarse_around = PeriodsAround(circumference_mm, 4.0 * a.scale_mm);
      const double n = ValueNoise(Mix(key ^ 0x77), w * static_cast<double>(coarse_around),
                                  s_mm / (4.0 * a.scale_mm), coarse_around);
      albedo = (a.primary_bgr + 0.6 * n * (a.secondary_bgr - a.primary_bgr)) * profile;
      break;
    }
    case Pattern::kPhoto: {
      // A whole number of mirrored pairs around the circumference.
      const cv::Mat& photo = *a.photo;
      const int64_t pairs = PeriodsAround(circumference_mm, 2.0 * photo.cols * a.scale_mm);
      const double u = w * static_cast<double>(pairs) * 2.0 * photo.cols - 0.5;
      albedo = SampleMirrored(photo, u, s_mm / a.scale_mm - 0.5);
      break;
    }
    case Pattern::kPlaid: {
      const int64_t around = PeriodsAround(circumference_mm, a.scale_mm);
      const double band_u = Frac(w * static_cast<double>(around)) < 0.3 ? 1.0 : 0.0;
      const double band_v = Frac(s_mm / a.scale_mm) < 0.3 ? 1.0 : 0.0;
      albedo = a.primary_bgr + 0.5 * (band_u + band_v) * (a.secondary_bgr - a.primary_bgr);
      break;
    }
  }
  if (a.noise_amplitude > 0.0) {
    const int64_t around = PeriodsAround(circumference_mm, a.noise_scale_mm);
    const double x = w * static_cast<double>(around), y = s_mm / a.noise_scale_mm;
    const double n = (2.0 / 3.0) * ValueNoise(key, x, y, around) +
                     (1.0 / 3.0) * ValueNoise(Mix(key), 2.0 * x, 2.0 * y, 2 * around);
    albedo *= 1.0 + a.noise_amplitude * (2.0 * n - 1.0);
  }
  return albedo.cwiseMin(1.0).cwiseMax(0.0);
}

}  // namespace conetrack::synth
