#include "conetrack/mocap/retarget_report.h"

#include <fmt/format.h>

#include <string>

namespace conetrack::mocap {

nlohmann::json RetargetReportJson(const RetargetResult& r, const JointTrajectories& motion,
                                  const body::RootTurn& turn) {
  nlohmann::json per_joint = nlohmann::json::object();
  for (int j = 0; j < body::kNumJoints; ++j)
    per_joint[std::string(body::kJointNames[j])] = {{"mean_mm", r.per_joint[j].mean_mm},
                                                    {"max_mm", r.per_joint[j].max_mm}};
  nlohmann::json dims = nlohmann::json::object();
  for (const auto& [name, value] : r.dimensions.Named()) dims[name] = value;
  return {
      {"skeleton_family", FamilyName(motion.family)},
      {"input_frames", r.input_frames},
      {"input_fps", r.input_fps},
      {"frames", r.NumFrames()},
      {"fps", r.fps},
      {"residual",
       {{"mean_mm", r.overall.mean_mm}, {"max_mm", r.overall.max_mm}, {"per_joint", per_joint}}},
      {"body_dimensions", dims},
      {"largest_root_turn", {{"degrees_per_s", turn.degrees_per_s}, {"frame", turn.frame}}},
      {"restarts", r.restarts}};
}

std::string RetargetReportText(const RetargetResult& r, const body::RootTurn& turn) {
  std::string out = "residual |fitted joint - mocap point| (mm):\n";
  out += fmt::format("  {:<16}{:>10}{:>10}\n", "joint", "mean", "max");
  for (int j = 0; j < body::kNumJoints; ++j)
    out += fmt::format("  {:<16}{:>10.1f}{:>10.1f}\n", body::kJointNames[j], r.per_joint[j].mean_mm,
                       r.per_joint[j].max_mm);
  out += fmt::format("  {:<16}{:>10.1f}{:>10.1f}\n", "all", r.overall.mean_mm, r.overall.max_mm);
  out += fmt::format("fastest turn of the root: {:.0f} degrees/s, frames {} to {}\n",
                     turn.degrees_per_s, turn.frame - 1, turn.frame);
  out += "body dimensions fitted (mm):\n";
  for (const auto& [name, value] : r.dimensions.Named())
    out += fmt::format("  {:<24}{:>10.1f}\n", name, value);
  return out;
}

}  // namespace conetrack::mocap
