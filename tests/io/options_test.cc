// The options tables (core/options.h) of the io module's readers: every
// field has help, every bound is refused by Check(), and YAML round trips
// exactly.
#include <gtest/gtest.h>

#include <string>

#include "conetrack/core/error.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/options_yaml.h"
#include "conetrack/io/video_source.h"
#include "testing/options_contract.h"

namespace conetrack::io {
namespace {

TEST(IoOptionsTable, BodyModelReadOptions) {
  testing::ExpectOptionsContract(BodyModelReadOptions{}, "BodyModelReadOptions");
}
TEST(IoOptionsTable, VideoSourceOptions) {
  testing::ExpectOptionsContract(VideoSourceOptions{}, "VideoSourceOptions");
}

TEST(IoOptionsTable, BoolFieldsRoundTrip) {
  BodyModelReadOptions body;
  SetField(FieldsOf(body), "optional_parts", "false");
  BodyModelReadOptions body_read;
  ReadOptionsYaml(OptionsYaml(FieldsOf(body)), "written", &body_read);
  EXPECT_FALSE(body_read.optional_parts);
  VideoSourceOptions video;
  SetField(FieldsOf(video), "grayscale", "true");
  VideoSourceOptions video_read;
  ReadOptionsYaml(OptionsYaml(FieldsOf(video)), "written", &video_read);
  EXPECT_TRUE(video_read.grayscale);
}

// The messages say what 0 and -1 mean.
TEST(IoOptionsTable, SpecialValuesAreExplained) {
  BodyModelReadOptions body;
  body.height_mm = -1;
  try {
    body.Check();
    ADD_FAILURE() << "height_mm -1 passed";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("0 keeps the file's size"), std::string::npos) << e.message();
  }
  VideoSourceOptions video;
  video.num_frames = -1;
  video.Check();
  video.num_frames = -2;
  try {
    video.Check();
    ADD_FAILURE() << "num_frames -2 passed";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("-1 reads to the end"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace conetrack::io
