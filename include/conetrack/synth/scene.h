// Placing a synthetic camera so that a whole sequence stays in view.
//
// Geometry. Let B be the axis-aligned box of the body's solid over all poses
// (the corners of the squares circumscribing every cone's end discs), c its
// centre and f the subject's mean facing direction (the root's +y axis,
// averaged over the poses, projected onto the floor). The camera centre is
//   eye = (c_x, c_y, 0) + d (cos a f + sin a (e_z x f)) + (0, 0, height),
// looking at c with world +z up in the image (camera::LookAt), d the
// horizontal distance, a the azimuth about +z from f: a = 0 faces the
// subject (frontal view), a = +-pi/2 sees it from its left / right side, a =
// pi from behind. The camera is FromFieldOfView (principal point at the
// centre, square pixels, no distortion).
//
// The sequence fits when every vertex of the 12-gon circumscribing each end
// disc of each cone, in every pose, is at depth > 10 mm and projects inside
// [margin, width - 1 - margin] x [margin, height - 1 - margin]. Since the
// solid lies in the convex hull of those vertices and a pinhole maps convex
// hulls in front of it to convex hulls, the whole body is then in the image.
// For a fixed eye the largest focal length that fits is closed form,
//   f_max(d) = min(((w - 1) / 2 - m) / max |x / z|, ((h - 1) / 2 - m) / max |y / z|),
// and f_max grows with d; the distance is found by doubling then bisection,
// starting 100 mm beyond the horizontal half-diagonal of B (the camera is
// never placed inside the box the subject sweeps).
#pragma once

#include <vector>

#include "conetrack/body/body_pose.h"
#include "conetrack/camera/camera.h"
#include "conetrack/core/options.h"

namespace conetrack::synth {

struct SequenceCameraOptions {
  // Image size, pixels; > 0.
  int width = 640;
  int height = 480;
  // Horizontal field of view, radians, in (0, pi); 0 = the narrowest that
  // fits at distance_mm (which must then be > 0).
  double horizontal_fov_rad = 0.8726646259971648;  // 50 degrees (camera.h)
  // Horizontal distance from the centre of the sequence to the camera, mm;
  // 0 = the nearest at which the sequence fits with horizontal_fov_rad.
  double distance_mm = 0.0;
  // Height of the camera centre above the floor (world z), mm.
  double camera_height_mm = 1000.0;
  // Azimuth about +z from the subject's facing direction, radians (see the
  // file comment); the default, -pi/2, is a side view from the subject's right.
  double azimuth_rad = -1.5707963267948966;
  // Free border kept around the body, pixels; >= 0.
  double margin_px = 8.0;

  // The fields' table (core/options.h), in radians (CameraPlacement is the
  // one in degrees that commands take and record).
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field that is out of range (margin_px:
  // below half the image's smaller side), or when fov and distance are both 0.
  void Check() const;
};

// SequenceCameraOptions as a person gives them (degrees), with a table
// (core/options.h): what `conetrack synth` and `retarget` take on the command
// line and record in their settings.
struct CameraPlacement {
  int width = 640;                   // px, > 0
  int height = 480;                  // px, > 0
  double distance_mm = 0.0;          // >= 0; 0 = the nearest that keeps the body in view
  double camera_height_mm = 1000.0;  // above the floor
  double azimuth_deg = -60.0;        // from the subject's facing direction
  double fov_deg = 50.0;             // horizontal, in [0, 180); 0 = the narrowest at distance_mm

  void VisitFields(OptionVisitor& v);
  // The fields' ranges, and fov_deg or distance_mm given (the rest of
  // SequenceCameraOptions::Check() is CameraForSequence's).
  void Check() const;
  SequenceCameraOptions ToOptions() const;
};

// A camera that keeps every pose of `poses` (non-empty, one model) in view.
// Throws InputError on invalid options, an empty sequence, or when a fixed
// distance and field of view cannot be honoured with the body in front of
// the camera. When both distance_mm and horizontal_fov_rad are given the
// camera is placed as asked without checking the fit.
camera::Camera CameraForSequence(const std::vector<body::BodyPose>& poses,
                                 const SequenceCameraOptions& options);

// True if every hull vertex (see the file comment) of every pose projects
// into the image with `margin_px` to spare.
bool SequenceInView(const camera::Camera& camera, const std::vector<body::BodyPose>& poses,
                    double margin_px = 0.0);

}  // namespace conetrack::synth
