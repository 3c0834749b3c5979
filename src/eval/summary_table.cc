#include "conetrack/eval/summary_table.h"

#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <string>

namespace conetrack::eval {
namespace {

std::string Cell(double x, int precision) {
  return std::isfinite(x) ? fmt::format("{:>11.{}f}", x, precision) : fmt::format("{:>11}", "n/a");
}

void AppendPerJoint(const Evaluation& e, std::string* out) {
  fmt::format_to(std::back_inserter(*out), "{:<30}{:>11}{:>11}{:>11}{:>11}\n", "per joint",
                 "rr mean mm", "rr max mm", "2D mean px", "2D max px");
  for (int j = 0; j < body::kNumJoints; ++j)
    fmt::format_to(std::back_inserter(*out), "  {:<28}{}{}{}{}\n", body::kJointNames[j],
                   Cell(e.joint_root_relative_mm[j].mean, 1),
                   Cell(e.joint_root_relative_mm[j].max, 1), Cell(e.joint_2d_px[j].mean, 1),
                   Cell(e.joint_2d_px[j].max, 1));
}

}  // namespace

std::string SummaryTable(const Evaluation& e) {
  std::string out =
      fmt::format("{:<30}{:>11}{:>11}{:>11}{:>11}\n", "metric", "mean", "median", "max", "std");
  const auto row = [&](const std::string& name, const MetricSummary& s, int precision) {
    out += fmt::format("{:<30}{}{}{}{}\n", name, Cell(s.mean, precision), Cell(s.median, precision),
                       Cell(s.max, precision), Cell(s.std, precision));
  };
  row("MPJPE (mm)", e.mpjpe_mm, 2);
  row("MPJPE root-relative (mm)", e.mpjpe_root_relative_mm, 2);
  row("  along the rays (mm)", e.rr_along_ray_mm, 2);
  row("  across the rays (mm)", e.rr_across_ray_mm, 2);
  row("root depth |error| (mm)", e.root_depth_abs_mm, 2);
  row("2D joint error (px)", e.error_2d_px, 2);
  row(fmt::format("PCK3D @ {:g} mm (fraction)", e.options.pck_threshold_mm), e.pck3d, 3);
  row(fmt::format("PCK2D @ {:g} px (fraction)", e.options.pck_threshold_px), e.pck2d, 3);
  AppendPerJoint(e, &out);
  if (e.failed())
    out +=
        fmt::format("track failure: from frame {} (root-relative MPJPE > {:g} mm for {} frames)\n",
                    e.frames[e.failure_frame].frame_index, e.options.failure_threshold_mm,
                    e.options.failure_frames);
  else
    out += fmt::format("track failure: none (root-relative MPJPE never > {:g} mm for {} frames)\n",
                       e.options.failure_threshold_mm, e.options.failure_frames);
  return out;
}

}  // namespace conetrack::eval
