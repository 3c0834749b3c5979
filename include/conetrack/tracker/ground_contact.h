// A ground-contact factor on the pose: the lowest ankle stays at the floor.
//
// Why: a monocular view fixes a body's position along the line of sight only
// through its image size (a 200 mm slide at 6.2 m changes it by 3%), which
// the likelihood's edges barely resolve: on the benchmark walk and jog seen
// at -60 degrees the tracked root slides up to 434 mm along the line of
// sight at the shipped settings (docs/results/depth.md).
// A camera above the feet sees a foot moved towards it along its own ray
// rise: at height h_c and distance D the foot ray climbs (h_c - h_f) / D per
// mm, 0.18 for the benchmark's camera at 1.2 m and 6.2 m. A walker keeps a
// foot on the floor, so a body that slid towards the camera with its image
// kept would have to float; the factor penalises that (the ground-contact
// constraint of Brubaker, Fleet & Hertzmann, "Physics-based person
// tracking using the anthropomorphic walker", IJCV 87, 2010, here reduced to
// its static part: a soft term on the lowest foot's height).
//
// With h = min(z of the ankles) - floor (mm; world +z up, body_model.h):
//   log g(h) = -h^2 / (2 sigma_above^2)   for h >= 0 (both feet in the air)
//            = -h^2 / (2 sigma_below^2)   for h <  0 (a foot in the floor)
// a factor of the target density, p(x | I) ~ p(I | x) g(x) p(x | past), in
// every weighting that moves the feet (the root's and the legs' layers and
// the final one; filter::ParticleScore::log_factor). It is not tempered with
// the likelihood: the annealing's beta (< 1 in a layer that keeps half the
// particles) would shrink it with the image's evidence (tempered, it moved
// the test walk's ankles by 15-21 mm, untempered by 98-118 mm, for a floor
// 150 mm off;
// Tracker.GroundContactFactorPullsTheAnklesToTheFloor). Each of
// those layers selects with it again, so its effective spread in the
// partitioned search is narrower than sigma (the layers are a search, the
// final weighting the target). The floor is the ankles' contact
// level, by default the lower ankle of the start pose (a start with both
// feet in the air, a jog's flight, puts it too high by the flight's height;
// give it explicitly then). Off by default: it holds the depth of runs
// whose feet leave the floor (shipped settings: mean slide 159 -> 132 mm on
// the walk, 130 -> 68 mm on the jog) but not a slide along the floor with
// the feet on it, which is what the best setting does (walk 71 -> 114 mm
// worse; docs/results/depth.md).
#pragma once

#include <cmath>
#include <limits>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/options.h"

namespace conetrack::tracker {

struct GroundContactOptions {
  // Use the factor.
  bool enabled = false;
  // World z of the ankles' contact level (mm); NaN: the start pose's lower
  // ankle. In a configuration file "start" or a number.
  double floor_mm = std::numeric_limits<double>::quiet_NaN();
  // Spread of the lowest ankle's height above the floor (mm, > 0): wide
  // enough for a jog's flight (about 100 mm) to cost little.
  double sigma_above_mm = 60.0;
  // Spread below it (mm, > 0): a foot in the floor is implausible.
  double sigma_below_mm = 20.0;
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

// The height of the lower ankle (body::kJointNames' left_ankle, right_ankle)
// in the world (mm).
double LowestAnkleZ(const body::Joints3d& joints);

// log g(h) of the header for the lowest ankle of `joints` above floor_mm
// (finite); 0 when !options.enabled.
double GroundLogFactor(const body::Joints3d& joints, double floor_mm,
                       const GroundContactOptions& options);

}  // namespace conetrack::tracker
