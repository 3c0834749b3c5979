#include "conetrack/mocap/animation_report.h"

#include <fmt/format.h>

#include <string>
#include <vector>

namespace conetrack::mocap {
namespace {

bool IsAsf(const Skeleton& s) { return s.format == SkeletonFormat::kAsf; }

}  // namespace

nlohmann::json AnimationReportJson(const Animation& a) {
  const Skeleton& s = a.skeleton;
  nlohmann::json j;
  j["file"] = a.source;
  j["format"] = IsAsf(s) ? "asf/amc" : "bvh";
  if (IsAsf(s)) j["skeleton"] = s.source;
  j["frames"] = a.NumFrames();
  j["fps"] = a.fps;
  j["duration_s"] = a.DurationSeconds();
  j["num_joints"] = s.NumJoints();
  nlohmann::json joints = nlohmann::json::array();
  for (const Joint& joint : s.joints)
    joints.push_back({{"name", joint.name},
                      {"parent", joint.parent < 0 ? nlohmann::json(nullptr)
                                                  : nlohmann::json(s.joints[joint.parent].name)},
                      {"num_channels", joint.channels.size()}});
  j["joints"] = joints;
  nlohmann::json channels = nlohmann::json::array();
  for (const ChannelRange& r : ChannelRanges(a))
    channels.push_back({{"joint", r.joint},
                        {"channel", r.channel},
                        {"unit", r.unit},
                        {"min", r.min},
                        {"max", r.max}});
  j["channels"] = channels;
  return j;
}

std::string AnimationReportText(const Animation& a) {
  const Skeleton& s = a.skeleton;
  std::string out = fmt::format("file:       {}\n", a.source);
  if (IsAsf(s)) out += fmt::format("skeleton:   {}\n", s.source);
  out += fmt::format("format:     {}\n", IsAsf(s) ? "ASF/AMC" : "BVH");
  out += fmt::format("frames:     {}\nframe rate: {:.6g} Hz\nduration:   {:.3f} s\n", a.NumFrames(),
                     a.fps, a.DurationSeconds());
  out += fmt::format("joints:     {}\n", s.NumJoints());
  for (const Joint& joint : s.joints)
    out += fmt::format("  {:<20} parent {:<20} {} channels\n", joint.name,
                       joint.parent < 0 ? "-" : s.joints[joint.parent].name, joint.channels.size());
  out += fmt::format("channels:   {}\n", s.num_channels);
  out += fmt::format("  {:<20} {:<10} {:>12} {:>12}  unit\n", "joint", "channel", "min", "max");
  for (const ChannelRange& r : ChannelRanges(a))
    out += fmt::format("  {:<20} {:<10} {:>12.4f} {:>12.4f}  {}\n", r.joint, r.channel, r.min,
                       r.max, r.unit);
  return out;
}

}  // namespace conetrack::mocap
