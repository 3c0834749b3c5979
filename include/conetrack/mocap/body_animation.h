// A pose sequence of the cone body as a motion-capture animation, so that a
// tracked or retargeted motion can be written as BVH (WriteBvh, bvh.h) and
// opened in Blender or any BVH reader (`conetrack export --bvh`).
//
// Skeleton (BVH layout, skeleton.h): one joint per body part, named as the
// part, in the model's part order, plus an End Site "<part>_end" at the
// distal end of each part without children. File frame: Y up, the body
// facing +Z at rest, as the CMU files (file = ConetrackFromMocap()^T x
// conetrack), so that BVH readers show the body upright. Units: cm in the
// file (mm_per_file_unit 10).
//   OFFSET of part i = F offset_i (F = ConetrackFromMocap()^T; the root's is 0)
//   End Site OFFSET  = F direction_i length_i
// Channels: the root `Xposition Yposition Zposition Zrotation Xrotation
// Yrotation`, every other part `Zrotation Xrotation Yrotation`
// (M = Rz Rx Ry, as in the shared CMU BVH files), parts without DOFs
// included (their angles stay 0). Values, from the body's forward
// kinematics (R_i = world_from_part_i rotation, t = root origin):
//   root position  = F t (mm)
//   root rotation  = Euler ZXY of F R_root F^T
//   part rotation  = Euler ZXY of F (R_parent^T R_i) F^T
// The Euler angles of each joint are chosen frame to frame nearest to the
// previous frame's (of the two ZXY solutions, each unwrapped by 2 pi), so
// that curves in an animation editor do not jump. The BVH's forward
// kinematics then reproduces every part origin and distal end, hence the 15
// joints, to the printed precision.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/mocap/skeleton.h"

namespace conetrack::mocap {

// poses: one DOF vector (model.NumDofs(), mm / radians) per frame; fps > 0.
// Throws InputError on a pose of the wrong size or fps <= 0.
Animation BodyAnimation(const body::BodyModel& model, const std::vector<Eigen::VectorXd>& poses,
                        double fps);

// Angles (a, b, c) in radians with M = Rz(a) Rx(b) Ry(c), of the two
// solutions (each shifted by multiples of 2 pi) the one nearest `near`.
Eigen::Vector3d EulerZxyNear(const Eigen::Matrix3d& m, const Eigen::Vector3d& near);

}  // namespace conetrack::mocap
