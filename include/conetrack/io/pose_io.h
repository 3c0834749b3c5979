// Pose files: a value for each named DOF of a body model, in YAML or JSON
// (chosen by the extension: .yaml / .yml or .json).
//
//   YAML                              JSON
//   units: degrees                    {"units": "radians",
//   pose:                              "pose": {"global_tz": 1000,
//     global_tz: 1000                           "left_knee": 0.3}}
//     left_knee: 17
//
// - `units` (required): "radians" or "degrees". It applies to the angles,
//   i.e. revolute and rotation_vector DOFs; prismatic DOFs (the global
//   translation) are always in mm.
// - `pose` (required): DOF name -> number. DOFs that are omitted are 0 (the
//   zero pose: identity global rotation, standing upright at the origin).
// - An unknown DOF name is an error that lists the model's DOFs; a name given
//   twice, an unknown top-level key or a non-number is an error too. Errors
//   name the file and the line (for JSON, the line where the key first
//   appears).
// - Values outside the DOF limits are NOT rejected here: the caller decides
//   (BodyPose::LimitViolations).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"

namespace conetrack::io {

enum class PoseFormat { kYaml, kJson };
enum class AngleUnit { kRadians, kDegrees };

// By extension: .yaml / .yml -> kYaml, .json -> kJson; anything else throws
// InputError naming the file.
PoseFormat PoseFormatForPath(const std::filesystem::path& path);

body::BodyPose ReadPose(const std::filesystem::path& path,
                        std::shared_ptr<const body::BodyModel> model);
body::BodyPose ParsePose(const std::string& text, PoseFormat format, const std::string& source_name,
                         std::shared_ptr<const body::BodyModel> model);

// Every DOF, in model order. Radians read back bit for bit; degrees are
// converted and read back to within rounding.
std::string PoseToText(const body::BodyPose& pose, PoseFormat format,
                       AngleUnit units = AngleUnit::kRadians);
void WritePose(const std::filesystem::path& path, const body::BodyPose& pose,
               AngleUnit units = AngleUnit::kRadians);

}  // namespace conetrack::io
