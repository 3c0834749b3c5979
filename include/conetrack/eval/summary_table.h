// An Evaluation (metrics.h) as the text table `conetrack evaluate` prints:
// one row per metric (mean, median, max, std over the frames; "n/a" where
// no frame has a finite value), the per-joint root-relative and 2D errors
// (mean, max: a lost limb shows as its elbow and wrist), and the first track
// failure.
#pragma once

#include <string>

#include "conetrack/eval/metrics.h"

namespace conetrack::eval {

// The table, lines ending in '\n'.
std::string SummaryTable(const Evaluation& e);

}  // namespace conetrack::eval
