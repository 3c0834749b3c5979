#include "conetrack/likelihood/occlusion.h"

#include <gtest/gtest.h>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/random.h"
#include "testing/walking_scene.h"

namespace conetrack::likelihood {
namespace {

// OcclusionTest gives camera::IsOccluded's answer for points on the parts'
// surfaces: boundary generators and random surface points, over a walk.
TEST(OcclusionTest, AgreesWithIsOccludedOnSurfacePoints) {
  const testing::WalkingScene scene = testing::MakeWalkingScene(20);
  int hidden = 0, checked = 0;
  for (int frame = 0; frame < 20; ++frame) {
    const camera::ProjectedBody body = camera::ProjectBody(
        scene.camera, *scene.model, body::ForwardKinematics(scene.poses[frame]));
    const OcclusionTest test(body, scene.camera, 1.0);
    Rng rng(3, {static_cast<uint64_t>(frame)});
    for (int p = 0; p < static_cast<int>(body.parts.size()); ++p) {
      const auto& part = body.parts[p];
      if (!part.has_boundaries) continue;
      for (const auto& b : part.boundaries) {
        for (int k = 0; k < 16; ++k) {
          const double s = rng.Uniform();
          const Eigen::Vector3d x = b.start_in_world + s * (b.end_in_world - b.start_in_world);
          Eigen::Vector2d px;
          ASSERT_TRUE(scene.camera.Project(x, &px));
          const bool expected = camera::IsOccluded(body, scene.camera, p, x, 1.0);
          EXPECT_EQ(test.Hidden(p, x, px), expected) << "frame " << frame << " part " << p;
          hidden += expected;
          ++checked;
        }
      }
    }
  }
  // The walk seen from the side hides a good share of the far limbs.
  EXPECT_GT(hidden, checked / 20);
  EXPECT_LT(hidden, checked / 2);
}

}  // namespace
}  // namespace conetrack::likelihood
