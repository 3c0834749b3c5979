// Private helpers shared by the io module's HDF5 formats (ground_truth.cc,
// results.cc): the root identification attributes, the /pose DOF
// attributes, and the /camera and /body_model groups, written and read the
// same way in every file (layout documented in ground_truth.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/camera/camera.h"
#include "conetrack/io/h5_store.h"

namespace conetrack::io::internal {

// body::kJointNames as strings.
std::vector<std::string> JointNames();

// The attributes dof_names [D] and dof_units [D] ("mm" or "rad") of a pose
// dataset.
H5Attributes DofAttributes(const body::BodyModel& body_model);

// Writes the /camera and /body_model groups (before StartSwmr).
void WriteCameraGroup(H5Writer* writer, const camera::Camera& camera);
void WriteBodyModelGroup(H5Writer* writer, const body::BodyModel& body_model);

// Checks the root attributes format and format_version; `kind` names the
// format in messages ("ground-truth", "results"). Throws InputError naming
// the file.
void CheckFormat(const H5Reader& reader, const std::string& format, int64_t version,
                 const std::string& kind);

// The body model of /body_model; throws InputError unless the dof_names
// attribute of `pose_dataset` matches its DOFs.
std::shared_ptr<const body::BodyModel> ReadBodyModelGroup(const H5Reader& reader,
                                                          const std::string& pose_dataset,
                                                          std::vector<std::string>* dof_names,
                                                          std::vector<std::string>* dof_units);

// The camera of /camera. Throws InputError naming the file.
camera::Camera ReadCameraGroup(const H5Reader& reader);

// Throws InputError unless `dataset` exists with shape [N, row...].
void ExpectRowShape(const H5Reader& reader, const std::string& dataset,
                    const std::vector<int64_t>& row);

}  // namespace conetrack::io::internal
