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
