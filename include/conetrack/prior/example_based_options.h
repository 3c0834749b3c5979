// Run-time options of the example-based prior (example_based.h), kept apart
// so that MotionPriorOptions (motion_prior.h) can hold them by value. The
// training options (what goes into the database) are ExampleTrainOptions in
// example_based.h; these say how the database is searched and continued.
//
// Units: feature units are those of the snippet feature x of example_based.h
// (radians for the joint angles, the weighted velocities likewise), so a
// feature distance of 0.1 is roughly "0.1 rad of joint angle in total".
#pragma once

#include "conetrack/core/options.h"

#include <limits>

namespace conetrack::prior {

struct ExampleBasedOptions {
  // Most snippets in a leaf of the snippet kd-tree (snippet_tree.h), >= 1.
  int leaf_size = 12;
  // Probabilistic descents per search (L of snippet_tree.h), >= 1; the
  // snippets of the distinct leaves reached are pooled as candidates.
  int descents = 6;
  // Softness of the descent, feature units (>= 0): at a node the query's
  // side is taken with probability Phi(|x - s| / tau), s the split value.
  // 0 makes the descent deterministic (always the query's side).
  double tau = 0.05;
  // Kernel width over the candidates' full-feature distances d_i (feature
  // units): sigma = kernel_floor + kernel_relative * min_i d_i, weights
  // exp(-(d_i^2 - d_min^2) / (2 sigma^2)). kernel_floor > 0, kernel_relative >= 0.
  double kernel_floor = 0.02;
  double kernel_relative = 0.5;
  // When the nearest candidate is farther than this (feature units, > 0;
  // infinity = never) the step falls back to constant velocity with the
  // noise below (example_based.h). Off by default: a particle that falls back
  // keeps its root's angular velocity, drifts further from every snippet and
  // never returns: with 2.0 (a held-out walk, CMU 35_01, against 314
  // snippets of 3 other walks and a jog has d_min 0.47 on average, 0.86 at
  // most), samples of the walk 07_01 tumbled within a second and the
  // 10-step prediction error on the held-out trials was 415 mm against 198
  // mm without fallback (`conetrack evaluate-prior`).
  double max_distance = std::numeric_limits<double>::infinity();
  // beta in [0, 1]: the pull of the joints towards the matched snippet's pose
  // per step, which keeps the particle on poses the database has seen. (It
  // costs one-step accuracy where the database is sparse: on the held-out
  // walk above, noise-free, rms joint error 0.0137 rad at beta 0, 0.0139 at
  // 0.1, 0.0156 at 0.2, 0.0257 at 0.5, against 0.0195 for constant velocity.)
  double beta = 0.1;
  // Per-frame Gaussian noise of a step: joint angles (rad), the root
  // translation (mm, per axis) and the root rotation (rad, body frame). >= 0.
  double joint_noise = 0.02;
  double root_translation_noise = 3.0;
  double root_rotation_noise = 0.01;

  // Throws InputError naming the field that is out of range.
  // The fields' table (core/options.h).
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

}  // namespace conetrack::prior
