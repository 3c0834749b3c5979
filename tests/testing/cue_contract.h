// The contract every likelihood Cue meets (cue.h), as one shared test
// (ARCHITECTURE.md, convention 8): run ExpectCueContract on each cue.
#pragma once

#include "conetrack/likelihood/cue.h"
#include "testing/walking_scene.h"

namespace conetrack::testing {

// Records GoogleTest failures (EXPECT_*) unless, on frame `frame` of `scene`
// (features computed with the cue's needs, Cue::AddFeatureNeeds, edge scales
// {1, 2, 4} unless the cue sets others; for frame > 0 the previous frame's
// pyramid and the true pose of frame - 1 as the previous body, which a flow
// cue compensates the motion from):
//   - the score at the true pose is finite with num_samples > 0, and is
//     bit-identical over repeated calls;
//   - it exceeds the score of each of the poses displaced sideways (image x)
//     or vertically by 60, 120 and 240 mm: the cue prefers the truth;
//   - scores of 64 perturbed poses evaluated concurrently (OpenMP) equal
//     the serial ones bit for bit;
//   - a body behind the camera scores 0 with 0 samples;
//   - a body half outside the image gets a finite score;
//   - features restricted to an ROI that holds the body with a 16 px margin
//     give the same score as whole-image features (to 1e-9 relative).
void ExpectCueContract(const likelihood::Cue& cue, const WalkingScene& scene, int frame);

}  // namespace conetrack::testing
