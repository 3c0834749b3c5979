#include "h5_common.h"

#include <fmt/format.h>

#include "conetrack/core/error.h"
#include "conetrack/core/rotation.h"
#include "conetrack/io/body_model_io.h"

namespace conetrack::io::internal {

std::vector<std::string> JointNames() {
  return {body::kJointNames.begin(), body::kJointNames.end()};
}

H5Attributes DofAttributes(const body::BodyModel& body_model) {
  std::vector<std::string> dof_names, dof_units;
  for (const body::Dof& d : body_model.dofs()) {
    dof_names.push_back(d.name);
    dof_units.push_back(d.type == body::DofType::kPrismatic ? "mm" : "rad");
  }
  return {{"dof_names", dof_names}, {"dof_units", dof_units}};
}

void WriteCameraGroup(H5Writer* writer, const camera::Camera& camera) {
  writer->CreateGroup("camera");
  writer->SetAttributes("camera", {{"image_width", int64_t{camera.width()}},
                                   {"image_height", int64_t{camera.height()}}});
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> k = camera.camera_matrix();
  writer->WriteDataset("camera/camera_matrix", {3, 3}, std::span<const double>(k.data(), 9));
  const int n = camera.num_distortion_coefficients();
  writer->WriteDataset("camera/distortion_coefficients", {n},
                       std::span<const double>(camera.distortion().data(), static_cast<size_t>(n)));
  const Eigen::Vector3d w = SO3Log(camera.cam_from_world().linear());
  const Eigen::Vector3d t = camera.cam_from_world().translation();
  writer->WriteDataset("camera/cam_from_world_rotation", {3}, std::span<const double>(w.data(), 3));
  writer->WriteDataset("camera/cam_from_world_translation", {3},
                       std::span<const double>(t.data(), 3));
}

void WriteBodyModelGroup(H5Writer* writer, const body::BodyModel& body_model) {
  writer->CreateGroup("body_model");
  writer->SetAttributes("body_model",
                        {{"name", body_model.name()}, {"yaml", BodyModelToYaml(body_model)}});
}

void CheckFormat(const H5Reader& reader, const std::string& format, int64_t version,
                 const std::string& kind) {
  const std::string source = reader.path().string();
  if (!reader.HasAttribute("/", "format"))
    throw InputError(source, 0,
                     fmt::format("not a conetrack {} file (no root attribute 'format')", kind));
  const std::string found = reader.StringAttribute("/", "format");
  if (found != format)
    throw InputError(
        source, 0,
        fmt::format("not a conetrack {} file (format '{}', expected '{}')", kind, found, format));
  const int64_t found_version = reader.IntAttribute("/", "format_version");
  if (found_version != version)
    throw InputError(source, 0,
                     fmt::format("{} format_version {} is not supported (this build reads {})",
                                 kind, found_version, version));
}

std::shared_ptr<const body::BodyModel> ReadBodyModelGroup(const H5Reader& reader,
                                                          const std::string& pose_dataset,
                                                          std::vector<std::string>* dof_names,
                                                          std::vector<std::string>* dof_units) {
  const std::string source = reader.path().string();
  *dof_names = reader.StringArrayAttribute(pose_dataset, "dof_names");
  *dof_units = reader.StringArrayAttribute(pose_dataset, "dof_units");
  auto model = std::make_shared<const body::BodyModel>(ParseBodyModelYaml(
      reader.StringAttribute("body_model", "yaml"), source + ":/body_model/yaml"));
  const int d = model->NumDofs();
  bool same_dofs = static_cast<int>(dof_names->size()) == d;
  for (int i = 0; same_dofs && i < d; ++i) same_dofs = (*dof_names)[i] == model->dof(i).name;
  if (!same_dofs)
    throw InputError(
        source, 0,
        fmt::format("{} dof_names do not match the DOFs of the stored body model", pose_dataset));
  return model;
}

camera::Camera ReadCameraGroup(const H5Reader& reader) {
  const std::string source = reader.path().string();
  const std::vector<double> k = reader.ReadDoubles("camera/camera_matrix");
  const std::vector<double> dist = reader.ReadDoubles("camera/distortion_coefficients");
  const std::vector<double> w = reader.ReadDoubles("camera/cam_from_world_rotation");
  const std::vector<double> t = reader.ReadDoubles("camera/cam_from_world_translation");
  if (k.size() != 9 || w.size() != 3 || t.size() != 3)
    throw InputError(source, 0, "the camera group has datasets of unexpected sizes");
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();
  cam_from_world.linear() = SO3Exp(Eigen::Vector3d(w[0], w[1], w[2]));
  cam_from_world.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  try {
    return camera::Camera(
        static_cast<int>(reader.IntAttribute("camera", "image_width")),
        static_cast<int>(reader.IntAttribute("camera", "image_height")),
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k.data()),
        Eigen::Map<const Eigen::VectorXd>(dist.data(), static_cast<Eigen::Index>(dist.size())),
        cam_from_world);
  } catch (const InputError& e) {
    throw WithFile(e, source);
  }
}

void ExpectRowShape(const H5Reader& reader, const std::string& dataset,
                    const std::vector<int64_t>& row) {
  if (!reader.Exists(dataset))
    throw InputError(reader.path().string(), 0, fmt::format("missing dataset '{}'", dataset));
  const std::vector<int64_t> shape = reader.Shape(dataset);
  if (shape.empty() || std::vector<int64_t>(shape.begin() + 1, shape.end()) != row)
    throw InputError(reader.path().string(), 0,
                     fmt::format("dataset '{}' has an unexpected shape", dataset));
}

}  // namespace conetrack::io::internal
