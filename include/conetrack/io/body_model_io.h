// Body-model files (YAML): reading, with an error for every malformed input
// that names the file, the line and the problem, and writing.
//
// Format (models/body/sidenbladh.yaml is the reference; units mm and radians):
//
//   name: sidenbladh                 # required
//   parts:                           # required; the first part is the root
//     - name: torso                  # required, unique
//       parent: torso                # omitted (or null) for the root only; the
//                                    # parent must be listed before the part
//       offset: [0, 0, 520]          # required: joint in the parent's frame (mm)
//       direction: [0, 0, 1]         # required: cone axis in the part frame,
//                                    # normalised on reading (zero is an error)
//       length: 520                  # required, > 0 (mm)
//       radius_proximal: 130         # required, > 0 (mm)
//       radius_distal: 145           # required, > 0 (mm)
//       optional: false              # default false (hands, feet)
//       dofs:                        # default none; applied in the order listed
//         - name: neck_flexion       # required, unique over the model
//           type: revolute           # revolute (default) | prismatic | rotation_vector
//           axis: -x                 # required: x|y|z|-x|-y|-z or [x, y, z] (normalised)
//           min: -0.70               # radians (revolute) or mm (prismatic);
//           max: 0.90                # omitted: unbounded (.inf / -.inf also accepted)
//   joints:                          # required: each of the 15 HumanEva joints
//     - {name: pelvis, part: torso, at: proximal}   # at: proximal | distal | [x, y, z]
//
// Unknown keys are errors (a misspelt `lenght` must not silently fall back to
// a default). Vectors within 1e-12 of unit length are kept as written, so a
// model written by BodyModelToYaml reads back bit for bit.
//
// Errors: InputError with the file and the 1-based line, e.g.
//   models/body/x.yaml:12: part 'left_shin': radius_distal must be > 0 mm (got -3)
// Checks that BodyModel::Create makes (the global rotation layout, optional
// parents, ...) are reported with the file and, where the message names a
// part, DOF or joint, the line where the file defines it.
#pragma once

#include <filesystem>
#include <string>

#include "conetrack/body/body_model.h"
#include "conetrack/core/options.h"

namespace conetrack::io {

struct BodyModelReadOptions {
  // Standing height of the subject (mm): 0 keeps the file's size, otherwise
  // the model is BodyModel::ScaledToHeight(height_mm). The height is that of
  // the whole model, optional parts (feet) included, even when
  // optional_parts is false.
  double height_mm = 0.0;
  // Keep the optional parts (hands, feet); false gives WithoutOptionalParts().
  bool optional_parts = true;

  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  // Throws InputError if height_mm is negative or not finite.
  void Check() const;
};

// Reads a body-model file. Throws InputError (file, line, problem) for a
// missing or unreadable file and for every malformed input.
body::BodyModel ReadBodyModel(const std::filesystem::path& path,
                              const BodyModelReadOptions& options = {});

// Parses body-model YAML text; `source_name` is used as the file in errors.
body::BodyModel ParseBodyModelYaml(const std::string& text, const std::string& source_name);

// The model as YAML in the format above. Round trip:
// ParseBodyModelYaml(BodyModelToYaml(m), ...) equals m in every number.
std::string BodyModelToYaml(const body::BodyModel& model);

}  // namespace conetrack::io
