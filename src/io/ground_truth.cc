#include "conetrack/io/ground_truth.h"

#include <fmt/format.h>

#include <cmath>

#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/timing.h"
#include "h5_common.h"

namespace conetrack::io {
namespace {

constexpr const char* kRowDatasets[] = {"pose", "joints3d", "joints2d", "frame_index"};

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

  writer_->AddRowDataset("pose", {num_dofs_}, H5Type::kFloat64,
                         internal::DofAttributes(body_model));
  writer_->AddRowDataset("joints3d", {body::kNumJoints, 3}, H5Type::kFloat64,
                         {{"joint_names", internal::JointNames()},
                          {"units", std::string("mm")},
                          {"frame", std::string("world")}});
  writer_->AddRowDataset("joints2d", {body::kNumJoints, 2}, H5Type::kFloat64,
                         {{"joint_names", internal::JointNames()}, {"units", std::string("px")}});
  writer_->AddRowDataset("frame_index", {}, H5Type::kInt64);

  internal::WriteCameraGroup(writer_.get(), camera);
  internal::WriteBodyModelGroup(writer_.get(), body_model);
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
  internal::CheckFormat(reader, kGroundTruthFormat, kGroundTruthFormatVersion, "ground-truth");
  GroundTruth gt;
  gt.fps = reader.NumberAttribute("/", "fps");
  gt.status = reader.StringAttribute("/", "status");
  gt.conetrack_version = reader.StringAttribute("/", "conetrack_version");
  gt.created = reader.StringAttribute("/", "created");
  gt.config_yaml = reader.StringAttribute("/", "config");
  gt.body_model = internal::ReadBodyModelGroup(reader, "pose", &gt.dof_names, &gt.dof_units);
  const int d = gt.body_model->NumDofs();

  for (const char* name : kRowDatasets)
    if (!reader.Exists(name))
      throw InputError(path.string(), 0, fmt::format("missing dataset '{}'", name));
  // After a kill the row datasets may differ by the frame in progress.
  const int64_t n = reader.CompleteRows("/");
  internal::ExpectRowShape(reader, "pose", {d});
  internal::ExpectRowShape(reader, "joints3d", {body::kNumJoints, 3});
  internal::ExpectRowShape(reader, "joints2d", {body::kNumJoints, 2});
  internal::ExpectRowShape(reader, "frame_index", {});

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
  gt.camera = internal::ReadCameraGroup(reader);
  return gt;
}

}  // namespace conetrack::io
