// The options tables (core/options.h) of the synthetic sequence: every field
// has help, every bound is refused by Check(), and YAML round trips exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "conetrack/core/error.h"
#include "conetrack/io/options_yaml.h"
#include "conetrack/synth/renderer.h"
#include "conetrack/synth/scene.h"
#include "conetrack/synth/sequence_motion.h"
#include "conetrack/synth/walking.h"
#include "testing/options_contract.h"

namespace conetrack::synth {
namespace {

TEST(SynthOptionsTable, RenderOptions) {
  testing::ExpectOptionsContract(RenderOptions{}, "RenderOptions");
}
TEST(SynthOptionsTable, CameraPlacement) {
  testing::ExpectOptionsContract(CameraPlacement{}, "CameraPlacement");
}
TEST(SynthOptionsTable, SequenceCameraOptions) {
  testing::ExpectOptionsContract(SequenceCameraOptions{}, "SequenceCameraOptions");
  SequenceCameraOptions o;
  o.margin_px = 0.5 * (o.height - 1);  // no image left inside the margin
  EXPECT_THROW(o.Check(), InputError);
  o = {};
  o.horizontal_fov_rad = 0.0;  // needs a distance
  EXPECT_THROW(o.Check(), InputError);
  o.distance_mm = 3000.0;
  o.Check();
}
TEST(SynthOptionsTable, SequenceRenderOptions) {
  testing::ExpectOptionsContract(SequenceRenderOptions{}, "SequenceRenderOptions");
}
TEST(SynthOptionsTable, WalkingOptions) {
  testing::ExpectOptionsContract(WalkingOptions{}, "WalkingOptions");
}

TEST(SynthOptionsTable, WalkingStartRoundTripsAndRefusesBadText) {
  WalkingOptions o;
  SetField(FieldsOf(o), "start_xy_mm", "100,-50.5");
  WalkingOptions read;
  io::ReadOptionsYaml(io::OptionsYaml(FieldsOf(o)), "written", &read);
  EXPECT_EQ(read.start_xy_mm, Eigen::Vector2d(100, -50.5));
  EXPECT_THROW(SetField(FieldsOf(o), "start_xy_mm", "1"), InputError);
  EXPECT_THROW(SetField(FieldsOf(o), "start_xy_mm", "1,2,3"), InputError);
  EXPECT_THROW(SetField(FieldsOf(o), "start_xy_mm", "1,x"), InputError);
  SetField(FieldsOf(o), "start_xy_mm", "1,.inf");
  EXPECT_THROW(o.Check(), InputError);
}

// The render options' table has the keys of SequenceOptions' (synth.yaml).
TEST(SynthOptionsTable, SequenceRenderOptionsKeysAreThoseOfSequenceOptions) {
  SequenceOptions sequence;
  std::vector<std::string> keys;
  for (const OptionInfo& f : ListFields(FieldsOf(sequence))) keys.push_back(f.path);
  SequenceRenderOptions render = sequence.Rendering();
  for (const OptionInfo& f : ListFields(FieldsOf(render)))
    EXPECT_NE(std::find(keys.begin(), keys.end(), f.path), keys.end()) << f.path;
}

TEST(SynthOptionsTable, SequenceOptions) {
  testing::ExpectOptionsContract(SequenceOptions{}, "SequenceOptions");
}

// One level of keys, as synth.yaml records them.
TEST(SynthOptionsTable, SequenceOptionsKeysAreFlat) {
  SequenceOptions o;
  const std::string yaml = io::OptionsYaml(FieldsOf(o));
  for (const char* key : {"\nfps: 30\n", "\nnoise_sigma: 2\n", "\nazimuth_deg: -60\n",
                          "\namc_fps: 120\n", "\nwalk_speed_mm_per_s: 1270\n"})
    EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
}

TEST(SynthOptionsTable, CameraPlacementNeedsFovOrDistance) {
  CameraPlacement p;
  p.fov_deg = 0.0;
  EXPECT_THROW(p.Check(), InputError);
  p.distance_mm = 3000.0;
  p.Check();
  const SequenceCameraOptions o = p.ToOptions();
  EXPECT_EQ(o.horizontal_fov_rad, 0.0);
  EXPECT_DOUBLE_EQ(o.azimuth_rad, -60.0 * 3.14159265358979323846 / 180.0);
}

}  // namespace
}  // namespace conetrack::synth
