#include "conetrack/synth/clothing.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "conetrack/core/error.h"
#include "testing/testing.h"

namespace conetrack::synth {
namespace {

// A 200 x 300 blue photo with a red shirt around (100, 100) and green
// trousers around (90, 190), labelled with a 100 px torso.
LabelledPhoto WritePerson(const std::filesystem::path& path) {
  cv::Mat image(300, 200, CV_8UC3, cv::Scalar(255, 0, 0));
  cv::rectangle(image, cv::Rect(80, 80, 41, 41), cv::Scalar(0, 0, 255), cv::FILLED);
  cv::rectangle(image, cv::Rect(70, 170, 41, 41), cv::Scalar(0, 255, 0), cv::FILLED);
  EXPECT_TRUE(cv::imwrite(path.string(), image));
  return {path,
          {{"neck", {100, 50}}, {"left_hip", {90, 150}}, {"right_hip", {110, 150}},
           {"left_knee", {90, 230}}}};
}

TEST(CutClothing, CutsShirtAndTrousersFromTheOneUsablePhoto) {
  conetrack::testing::TempDir dir;
  const LabelledPhoto person = WritePerson(dir.path() / "person.png");
  LabelledPhoto small = person;  // a torso of 30 px: too small
  small.joints["neck"] = {100, 120};
  LabelledPhoto no_knee = person;
  no_knee.joints.erase("left_knee");
  for (uint64_t seed : {1, 2, 3, 4, 5}) {
    const ClothingPhotos c = CutClothing({small, person, no_knee}, seed, "joints.csv");
    EXPECT_EQ(c.source, person.image.string());
    ASSERT_EQ(c.photos.size(), 4u);
    EXPECT_TRUE(c.photos[0].empty());  // skin: procedural
    EXPECT_TRUE(c.photos[3].empty());  // shoes: procedural
    EXPECT_NEAR(c.mm_per_px, 520.0 / 100.0, 1e-12);
    // Side 0.3 x 100 px, inside the painted squares.
    EXPECT_EQ(c.photos[1].cols, 30);
    EXPECT_EQ(c.photos[2].rows, 30);
    const cv::Scalar shirt = cv::mean(c.photos[1]), trousers = cv::mean(c.photos[2]);
    EXPECT_NEAR(shirt[2], 255.0, 1.0);
    EXPECT_NEAR(shirt[0], 0.0, 1.0);
    EXPECT_NEAR(trousers[1], 255.0, 1.0);
    EXPECT_NEAR(trousers[0], 0.0, 1.0);
  }
}

TEST(CutClothing, NoUsablePhotoIsAnInputErrorNamingTheLabels) {
  conetrack::testing::TempDir dir;
  LabelledPhoto no_neck = WritePerson(dir.path() / "person.png");
  no_neck.joints.erase("neck");
  EXPECT_THROW(CutClothing({}, 1, "joints.csv"), InputError);
  try {
    CutClothing({no_neck}, 1, "labels/joints.csv");
    FAIL() << "no usable photo";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("labels/joints.csv"), std::string::npos) << e.what();
  }
  LabelledPhoto missing = WritePerson(dir.path() / "person.png");
  missing.image = dir.path() / "absent.png";
  EXPECT_THROW(CutClothing({missing}, 1, "joints.csv"), InputError);
}

}  // namespace
}  // namespace conetrack::synth
