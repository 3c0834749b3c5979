#include "conetrack/io/ground_truth.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/rotation.h"
#include "conetrack/io/body_model_io.h"

namespace conetrack::io {
namespace {

constexpr const char* kRowDatasets[] = {"pose", "joints3d", "joints2d", "frame_index"};

std::string UtcNowIso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

std::vector<std::string> JointNames() {
  return {body::kJointNames.begin(), body::kJointNames.end()};
}

}  // namespace

GroundTruthWriter::GroundTruthWriter(const std::filesystem::path& path,
                                     const camera::Camera& camera,
                                     const body::BodyModel& body_model, double fps,
                                     const std::string& config_yaml)
    : num_dofs_(body_model.NumDofs()) {
  if (!(fps > 0) || !std::isfinite(fps))
    throw InputError(path.string(), 0, fmt::format("ground-truth fps must be > 0 (got {})", fps));
  writer_ = std::make_unique<H5Writer>(path);
  writer_->SetAttributes("/", {{"format", std::string(kGroundTruthFormat)},
                               {"format_version", kGroundTruthFormatVersion},
                               {"conetrack_version", std::string(Version())},
                               {"created", UtcNowIso8601()},
                               {"fps", fps},
                               {"config", config_yaml}});

  std::vector<std::string> dof_names, dof_units;
  for (const body::Dof& d : body_model.dofs()) {
    dof_names.push_back(d.name);
    dof_units.push_back(d.type == body::DofType::kPrismatic ? "mm" : "rad");
  }
  writer_->AddRowDataset("pose", {num_dofs_}, H5Type::kFloat64,
                         {{"dof_names", dof_names}, {"dof_units", dof_units}});
  writer_->AddRowDataset("joints3d", {body::kNumJoints, 3}, H5Type::kFloat64,
                         {{"joint_names", JointNames()},
                          {"units", std::string("mm")},
                          {"frame", std::string("world")}});
  writer_->AddRowDataset("joints2d", {body::kNumJoints, 2}, H5Type::kFloat64,
                         {{"joint_names", JointNames()}, {"units", std::string("px")}});
  writer_->AddRowDataset("frame_index", {}, H5Type::kInt64);

  writer_->CreateGroup("camera");
  writer_->SetAttributes("camera", {{"image_width", int64_t{camera.width()}},
                                    {"image_height", int64_t{camera.height()}}});
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> k = camera.camera_matrix();
  writer_->WriteDataset("camera/camera_matrix", {3, 3}, std::span<const double>(k.data(), 9));
  const int n = camera.num_distortion_coefficients();
  writer_->WriteDataset(
      "camera/distortion_coefficients", {n},
      std::span<const double>(camera.distortion().data(), static_cast<size_t>(n)));
  const Eigen::Vector3d w = SO3Log(camera.cam_from_world().linear());
  const Eigen::Vector3d t = camera.cam_from_world().translation();
  writer_->WriteDataset("camera/cam_from_world_rotation", {3},
                        std::span<const double>(w.data(), 3));
  writer_->WriteDataset("camera/cam_from_world_translation", {3},
                        std::span<const double>(t.data(), 3));

  writer_->CreateGroup("body_model");
  writer_->SetAttributes("body_model",
                         {{"name", body_model.name()}, {"yaml", BodyModelToYaml(body_model)}});
  writer_->StartSwmr();
}

void GroundTruthWriter::AppendFrame(int64_t frame_index, const Eigen::VectorXd& pose_values,
                                    const body::Joints3d& joints3d, const Joints2d& joints2d) {
  CONETRACK_CHECK(pose_values.size() == num_dofs_, "pose has {} values, the model {} DOFs",
                  pose_values.size(), num_dofs_);
  // Eigen's column-major 3x15 (2x15) is C-order [15][3] ([15][2]).
  writer_->AppendRow("pose", std::span<const double>(pose_values.data(), pose_values.size()));
  writer_->AppendRow("joints3d", std::span<const double>(joints3d.data(), joints3d.size()));
  writer_->AppendRow("joints2d", std::span<const double>(joints2d.data(), joints2d.size()));
  writer_->AppendRow("frame_index", std::span<const int64_t>(&frame_index, 1));
  writer_->Flush();
  ++num_frames_;
}

void GroundTruthWriter::Close() { writer_->Close(); }

GroundTruth ReadGroundTruth(const std::filesystem::path& path) {
  const H5Reader reader(path);
  const std::string source = path.string();
  if (!reader.HasAttribute("/", "format"))
    throw InputError(source, 0, "not a conetrack ground-truth file (no root attribute 'format')");
  const std::string format = reader.StringAttribute("/", "format");
  if (format != kGroundTruthFormat)
    throw InputError(source, 0,
                     fmt::format("not a conetrack ground-truth file (format '{}', expected '{}')",
                                 format, kGroundTruthFormat));
  const int64_t version = reader.IntAttribute("/", "format_version");
  if (version != kGroundTruthFormatVersion)
    throw InputError(
        source, 0,
        fmt::format("ground-truth format_version {} is not supported (this build reads {})",
                    version, kGroundTruthFormatVersion));
  GroundTruth gt;
  gt.fps = reader.NumberAttribute("/", "fps");
  gt.status = reader.StringAttribute("/", "status");
  gt.conetrack_version = reader.StringAttribute("/", "conetrack_version");
  gt.created = reader.StringAttribute("/", "created");
  gt.config_yaml = reader.StringAttribute("/", "config");
  gt.dof_names = reader.StringArrayAttribute("pose", "dof_names");
  gt.dof_units = reader.StringArrayAttribute("pose", "dof_units");

  gt.body_model = std::make_shared<const body::BodyModel>(ParseBodyModelYaml(
      reader.StringAttribute("body_model", "yaml"), source + ":/body_model/yaml"));
  const int d = gt.body_model->NumDofs();
  bool same_dofs = static_cast<int>(gt.dof_names.size()) == d;
  for (int i = 0; same_dofs && i < d; ++i)
    same_dofs = gt.dof_names[i] == gt.body_model->dof(i).name;
  if (!same_dofs)
    throw InputError(source, 0, "pose dof_names do not match the DOFs of the stored body model");

  for (const char* name : kRowDatasets)
    if (!reader.Exists(name))
      throw InputError(source, 0, fmt::format("missing dataset '{}'", name));
  // After a kill the row datasets may differ by the frame in progress.
  const int64_t n = reader.CompleteRows("/");
  const auto expect_shape = [&](const char* name, std::vector<int64_t> row) {
    std::vector<int64_t> shape = reader.Shape(name);
    if (shape.empty() || std::vector<int64_t>(shape.begin() + 1, shape.end()) != row)
      throw InputError(source, 0, fmt::format("dataset '{}' has an unexpected shape", name));
  };
  expect_shape("pose", {d});
  expect_shape("joints3d", {body::kNumJoints, 3});
  expect_shape("joints2d", {body::kNumJoints, 2});
  expect_shape("frame_index", {});

  const std::vector<double> pose = reader.ReadDoubles("pose", n);
  const std::vector<double> j3 = reader.ReadDoubles("joints3d", n);
  const std::vector<double> j2 = reader.ReadDoubles("joints2d", n);
  gt.frame_indices = reader.ReadInt64s("frame_index", n);
  gt.poses.resize(n, d);
  for (int64_t i = 0; i < n; ++i) {
    for (int j = 0; j < d; ++j) gt.poses(i, j) = pose[i * d + j];
    gt.joints3d.push_back(Eigen::Map<const body::Joints3d>(j3.data() + i * 3 * body::kNumJoints));
    gt.joints2d.push_back(Eigen::Map<const Joints2d>(j2.data() + i * 2 * body::kNumJoints));
  }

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
    gt.camera = camera::Camera(
        static_cast<int>(reader.IntAttribute("camera", "image_width")),
        static_cast<int>(reader.IntAttribute("camera", "image_height")),
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k.data()),
        Eigen::Map<const Eigen::VectorXd>(dist.data(), static_cast<Eigen::Index>(dist.size())),
        cam_from_world);
  } catch (const InputError& e) {
    throw WithFile(e, source);
  }
  return gt;
}

}  // namespace conetrack::io
