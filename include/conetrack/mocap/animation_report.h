// What `conetrack mocap-info` says about a motion-capture file (skeleton.h
// Animation): its frames, rate, duration, joints (name, parent, number of
// channels) and every channel's range over the frames (ChannelRanges:
// angles in degrees as the file stores them, translations in mm).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "conetrack/mocap/skeleton.h"

namespace conetrack::mocap {

// {file, format ("asf/amc" | "bvh"), skeleton (ASF only), frames, fps,
// duration_s, num_joints, joints: [{name, parent (null at the root),
// num_channels}], channels: [{joint, channel, unit, min, max}]}.
nlohmann::json AnimationReportJson(const Animation& a);
// The same as text, lines ending in '\n'.
std::string AnimationReportText(const Animation& a);

}  // namespace conetrack::mocap
