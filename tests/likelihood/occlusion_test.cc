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

// HiddenAlong (a run of points, four at a time) gives HiddenBy's and
// camera::IsOccluded's answer point for point: runs of 1 to 64 points along
// every boundary (lengths that end inside a group of four, and past 64: two
// words of bits), over perturbed poses of a walk, with the pixels in ROI
// coordinates (an offset) as the edge cue passes them.
TEST(OcclusionTest, HiddenAlongAgreesWithHiddenByAndIsOccluded) {
  const testing::WalkingScene scene = testing::MakeWalkingScene(12);
  const double offset_x = 37.0, offset_y = 11.0;
  int hidden = 0, checked = 0, in_box = 0;
  for (int frame = 0; frame < 12; ++frame) {
    Rng rng(5, {static_cast<uint64_t>(frame)});
    Eigen::VectorXd pose = scene.poses[frame].values();
    for (int k = 6; k < pose.size(); ++k) pose[k] += rng.Uniform(-0.3, 0.3);
    const camera::ProjectedBody body =
        camera::ProjectBody(scene.camera, *scene.model,
                            body::ForwardKinematics(body::BodyPose(scene.model, pose)));
    const OcclusionTest test(body, scene.camera, 1.0);
    for (int p = 0; p < static_cast<int>(body.parts.size()); ++p) {
      if (!body.parts[p].has_boundaries) continue;
      for (const auto& b : body.parts[p].boundaries) {
        const int n = 1 + (p * 7 + frame * 5 + (&b - body.parts[p].boundaries.data()) * 31) % 70;
        std::vector<double> u(n), v(n), depth(n), x(n), y(n), z(n);
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3d w = b.start_in_world + (k + 0.5) / n * (b.end_in_world - b.start_in_world);
          Eigen::Vector2d px;
          ASSERT_TRUE(scene.camera.Project(w, &px));
          u[k] = px.x() - offset_x;
          v[k] = px.y() - offset_y;
          depth[k] = (scene.camera.cam_from_world() * w).z();
          x[k] = w.x();
          y[k] = w.y();
          z[k] = w.z();
        }
        std::vector<uint8_t> along(n, 2);
        test.HiddenAlong(test.Candidates(p), n, u.data(), v.data(), offset_x, offset_y,
                         depth.data(), x.data(), y.data(), z.data(), along.data());
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3d w(x[k], y[k], z[k]);
          const uint64_t boxes = test.CandidatesAt(
              test.Candidates(p), Eigen::Vector2d(u[k] + offset_x, v[k] + offset_y), depth[k]);
          const bool by = boxes != 0 && test.HiddenBy(boxes, w);
          const bool expected = camera::IsOccluded(body, scene.camera, p, w, 1.0);
          ASSERT_LE(along[k], 1) << "point " << k << " of " << n << " not written";
          EXPECT_EQ(along[k] == 1, by) << "frame " << frame << " part " << p << " point " << k;
          EXPECT_EQ(along[k] == 1, expected) << "frame " << frame << " part " << p << " point " << k;
          hidden += expected;
          in_box += boxes != 0;
          ++checked;
        }
      }
    }
  }
  // Enough points in other parts' boxes, hidden or not, to exercise both answers.
  EXPECT_GT(in_box, checked / 10);
  EXPECT_GT(hidden, checked / 20);
  EXPECT_LT(hidden, in_box);
}

}  // namespace
}  // namespace conetrack::likelihood
