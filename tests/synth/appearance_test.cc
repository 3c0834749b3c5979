#include "conetrack/synth/appearance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "synth/synth_fixtures.h"

namespace conetrack::synth {
namespace {

PartAppearance WithPattern(Pattern pattern) {
  PartAppearance a;
  a.pattern = pattern;
  a.primary_bgr = {0.2, 0.3, 0.6};
  a.secondary_bgr = {0.9, 0.8, 0.7};
  a.scale_mm = 23.0;
  a.noise_amplitude = 0.2;
  a.noise_scale_mm = 17.0;
  return a;
}

TEST(Texture, IsSeamlessAroundTheAxis) {
  // w and w + 1 are the same generator line of the cone: the texture is
  // periodic in w, so crossing w = 0 continues the pattern (no seam). The
  // circumferences are chosen so that features do not divide them evenly.
  for (const Pattern pattern : {Pattern::kPlain, Pattern::kStripes, Pattern::kWoven, Pattern::kPlaid}) {
    const PartAppearance a = WithPattern(pattern);
    for (const double circumference : {2 * kPi * 40, 2 * kPi * 131.0, 2 * kPi * 145.0}) {
      for (const double w : {0.001, 0.013, 0.2, 0.77}) {
        for (double s = 1.0; s < 500.0; s += 13.7) {
          const Eigen::Vector3d below = TextureAlbedo(a, 7, -w, s, circumference);
          const Eigen::Vector3d above = TextureAlbedo(a, 7, 1.0 - w, s, circumference);
          EXPECT_LT((below - above).cwiseAbs().maxCoeff(), 1e-9)
              << "pattern " << static_cast<int>(pattern) << " c " << circumference << " s " << s;
        }
      }
    }
  }
}

TEST(Texture, HasContrastAndStaysInRange) {
  for (const Pattern pattern : {Pattern::kPlain, Pattern::kStripes, Pattern::kWoven, Pattern::kPlaid}) {
    const PartAppearance a = WithPattern(pattern);
    double sum = 0, sum2 = 0;
    int n = 0;
    for (double w = 0.0; w < 1.0; w += 0.0137) {
      for (double s = 0.0; s < 400.0; s += 3.1) {
        const Eigen::Vector3d c = TextureAlbedo(a, 3, w, s, 2 * kPi * 60.0);
        ASSERT_TRUE((c.array() >= 0.0).all() && (c.array() <= 1.0).all());
        sum += c.mean();
        sum2 += c.mean() * c.mean();
        ++n;
      }
    }
    const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    // The plain pattern has only its noise; the others have real structure.
    EXPECT_GT(sd, pattern == Pattern::kPlain ? 0.01 : 0.05) << "pattern " << static_cast<int>(pattern);
  }
}

TEST(Texture, DependsOnTheKey) {
  const PartAppearance a = WithPattern(Pattern::kPlain);
  int differ = 0;
  for (double s = 0.0; s < 300.0; s += 10.0) {
    differ += (TextureAlbedo(a, 1, 0.3, s, 300.0) - TextureAlbedo(a, 2, 0.3, s, 300.0)).norm() > 1e-3;
  }
  EXPECT_GT(differ, 20);
}

// A 5 x 3 photo whose pixel (r, c) is (c / 10, r / 10, 0.5) + a fixed pattern.
std::shared_ptr<const cv::Mat> TestPhoto() {
  auto photo = std::make_shared<cv::Mat>(3, 5, CV_32FC3);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 5; ++c)
      photo->at<cv::Vec3f>(r, c) = cv::Vec3f(0.1f * c, 0.1f * r, 0.5f + 0.03f * ((r * 7 + c * 3) % 5));
  return photo;
}

TEST(Texture, PhotoShowsItsPixelsTiledByMirroring) {
  PartAppearance a;
  a.pattern = Pattern::kPhoto;
  a.photo = TestPhoto();
  a.scale_mm = 4.0;
  a.noise_amplitude = 0.0;
  ASSERT_NO_THROW(a.Check());
  // 5 px of 4 mm: a mirrored pair is 40 mm, so 10 pairs fit a 400 mm
  // circumference exactly and pixel centres sit at x = 4 (c + 1/2) mm.
  const double circumference = 400.0;
  const cv::Mat& photo = *a.photo;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 5; ++c) {
      const double w = 4.0 * (c + 0.5) / circumference, s = 4.0 * (r + 0.5);
      const cv::Vec3f p = photo.at<cv::Vec3f>(r, c);
      const Eigen::Vector3d expected(p[0], p[1], p[2]);
      EXPECT_LT((TextureAlbedo(a, 1, w, s, circumference) - expected).norm(), 1e-6) << r << "," << c;
      // The mirrored copy: pixel c again at x = 40 - 4 (c + 1/2) mm, and row r
      // again at s = 24 - 4 (r + 1/2) mm.
      const double w_mirror = (40.0 - 4.0 * (c + 0.5)) / circumference;
      EXPECT_LT((TextureAlbedo(a, 1, w_mirror, 24.0 - s, circumference) - expected).norm(), 1e-6);
    }
  }
  // Between two pixel centres it interpolates.
  const cv::Vec3f p0 = photo.at<cv::Vec3f>(1, 1), p1 = photo.at<cv::Vec3f>(1, 2);
  const Eigen::Vector3d mid = 0.5 * Eigen::Vector3d(p0[0] + p1[0], p0[1] + p1[1], p0[2] + p1[2]);
  EXPECT_LT((TextureAlbedo(a, 1, 8.0 / circumference, 6.0, circumference) - mid).norm(), 1e-6);
}

TEST(Texture, PhotoIsSeamlessAroundTheAxisAtAnyCircumference) {
  PartAppearance a;
  a.pattern = Pattern::kPhoto;
  a.photo = TestPhoto();
  a.scale_mm = 3.3;
  a.noise_amplitude = 0.1;
  for (const double circumference : {2 * kPi * 40, 2 * kPi * 131.0}) {
    for (double s = 0.5; s < 200.0; s += 7.3) {
      const Eigen::Vector3d below = TextureAlbedo(a, 7, -1e-4, s, circumference);
      const Eigen::Vector3d above = TextureAlbedo(a, 7, 1e-4, s, circumference);
      EXPECT_LT((below - above).norm(), 2e-3) << "c " << circumference << " s " << s;
    }
  }
}

TEST(Appearance, WithPhotosDressesClothesInPhotosAndKeepsProceduralSkin) {
  const auto model = testing::FullBody();
  cv::Mat shirt(20, 20, CV_8UC3, cv::Scalar(200, 10, 10)), trousers(30, 10, CV_8UC3, cv::Scalar(5, 5, 90));
  const Appearance a = Appearance::WithPhotos(*model, 3, {cv::Mat(), shirt, trousers, cv::Mat()}, 2.5);
  EXPECT_NO_THROW(a.Check(*model));
  const PartAppearance& torso = a.parts[model->RequirePart("torso")];
  const PartAppearance& thigh = a.parts[model->RequirePart("left_thigh")];
  const PartAppearance& head = a.parts[model->RequirePart("head")];
  EXPECT_EQ(torso.pattern, Pattern::kPhoto);
  EXPECT_EQ(thigh.pattern, Pattern::kPhoto);
  EXPECT_NE(head.pattern, Pattern::kPhoto);
  EXPECT_DOUBLE_EQ(torso.scale_mm, 2.5);
  const Eigen::Vector3d c = TextureAlbedo(torso, 1, 0.3, 50.0, 2 * kPi * 145.0);
  EXPECT_NEAR(c[0], 200.0 / 255.0, 0.05);  // the photo's colour, up to the 5% noise
  EXPECT_NEAR(c[2], 10.0 / 255.0, 0.01);
  EXPECT_THROW(Appearance::WithPhotos(*model, 3, {shirt}, 2.5), InputError);
  EXPECT_THROW(Appearance::WithPhotos(*model, 3, {cv::Mat(), shirt, trousers, cv::Mat()}, 0.0), InputError);
}

TEST(Appearance, PhotoPatchCutsTheSquareAndRejectsOneOutside) {
  cv::Mat image(50, 60, CV_8UC3);
  for (int r = 0; r < 50; ++r)
    for (int c = 0; c < 60; ++c) image.at<cv::Vec3b>(r, c) = cv::Vec3b(uint8_t(c), uint8_t(r), 7);
  const cv::Mat patch = PhotoPatch(image, {30.0, 20.0}, 10);
  ASSERT_EQ(patch.rows, 10);
  ASSERT_EQ(patch.cols, 10);
  EXPECT_EQ(patch.at<cv::Vec3b>(0, 0), cv::Vec3b(25, 15, 7));
  EXPECT_EQ(PhotoPatch(image, {58.0, 2.0}, 10).size(), cv::Size(7, 7));  // clipped at the border
  EXPECT_THROW(PhotoPatch(image, {200.0, 20.0}, 10), InputError);
}

TEST(Appearance, DefaultDressesPartsByName) {
  const auto model = testing::FullBody();
  const Appearance a = Appearance::Default(*model);
  EXPECT_NO_THROW(a.Check(*model));
  const PartAppearance& head = a.parts[model->RequirePart("head")];
  const PartAppearance& hand = a.parts[model->RequirePart("left_hand")];
  const PartAppearance& torso = a.parts[model->RequirePart("torso")];
  const PartAppearance& arm = a.parts[model->RequirePart("right_forearm")];
  const PartAppearance& thigh = a.parts[model->RequirePart("right_thigh")];
  const PartAppearance& shin = a.parts[model->RequirePart("left_shin")];
  EXPECT_EQ(head.pattern, Pattern::kPlain);
  EXPECT_EQ(head.primary_bgr, hand.primary_bgr);
  EXPECT_EQ(torso.pattern, Pattern::kStripes);
  EXPECT_EQ(arm.primary_bgr, torso.primary_bgr);
  EXPECT_EQ(thigh.pattern, Pattern::kWoven);
  EXPECT_EQ(shin.primary_bgr, thigh.primary_bgr);
  EXPECT_NE(thigh.primary_bgr, torso.primary_bgr);
}

TEST(Appearance, RandomIsValidAndDeterministicPerSeed) {
  const auto model = testing::FullBody();
  const Appearance a = Appearance::Random(*model, 5), b = Appearance::Random(*model, 5),
                   c = Appearance::Random(*model, 6);
  EXPECT_NO_THROW(a.Check(*model));
  EXPECT_NO_THROW(c.Check(*model));
  const int torso = model->RequirePart("torso");
  EXPECT_EQ(a.parts[torso].primary_bgr, b.parts[torso].primary_bgr);
  EXPECT_NE(a.parts[torso].primary_bgr, c.parts[torso].primary_bgr);
}

TEST(Appearance, CheckRejectsInvalidEntries) {
  const auto model = testing::FullBody();
  Appearance a = Appearance::Default(*model);
  a.parts.pop_back();
  EXPECT_THROW(a.Check(*model), InputError);
  a = Appearance::Default(*model);
  a.parts[2].primary_bgr.x() = 1.5;
  EXPECT_THROW(a.Check(*model), InputError);
  a = Appearance::Default(*model);
  a.parts[0].scale_mm = 0.0;
  EXPECT_THROW(a.Check(*model), InputError);
  a = Appearance::Default(*model);
  a.parts[0].noise_amplitude = 1.0;
  EXPECT_THROW(a.Check(*model), InputError);
}

}  // namespace
}  // namespace conetrack::synth
