#include "conetrack/io/results.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/timing.h"
#include "h5_common.h"

namespace conetrack::io {
namespace {

constexpr const char* kRowDatasets[] = {"pose",           "map_pose",     "joints3d",
                                        "joints2d",       "joint_spread", "ess",
                                        "log_likelihood", "flags",        "frame_index"};

std::span<const double> Row(const Eigen::VectorXd& v) {
  return {v.data(), static_cast<size_t>(v.size())};
}

constexpr const char* kEventDoubles[] = {"probability", "score_before", "score_after"};
constexpr const char* kEventInts[] = {"frame_index", "chain", "evaluations", "injected"};

void AddReinitDatasets(H5Writer* w, const ResultsMetadata& m) {
  const auto c = static_cast<int64_t>(m.reinit_chains.size());
  const auto f = static_cast<int64_t>(m.reinit_features.size());
  w->CreateGroup("reinit");
  w->SetAttributes("reinit", {{"chains", m.reinit_chains}, {"features", m.reinit_features}});
  w->AddRowDataset("reinit/features", {c, f}, H5Type::kFloat64);
  w->AddRowDataset("reinit/probability", {c}, H5Type::kFloat64);
  w->AddRowDataset("reinit/lost", {c}, H5Type::kInt64);
  w->CreateGroup("reinit/events");
  for (const char* name : kEventDoubles)
    w->AddRowDataset(fmt::format("reinit/events/{}", name), {}, H5Type::kFloat64);
  for (const char* name : kEventInts)
    w->AddRowDataset(fmt::format("reinit/events/{}", name), {}, H5Type::kInt64);
}

void AppendReinit(H5Writer* w, const ResultsFrame& frame) {
  w->AppendRow("reinit/features",
               std::span<const double>(frame.reinit_features.data(), frame.reinit_features.size()));
  w->AppendRow("reinit/probability", Row(frame.reinit_probability));
  w->AppendRow("reinit/lost", std::span<const int64_t>(frame.reinit_lost));
  for (const ResultsReinitEvent& e : frame.reinit_events) {
    const double doubles[] = {e.probability, e.score_before, e.score_after};
    const int64_t ints[] = {frame.frame_index, e.chain, e.evaluations, e.injected};
    for (int k = 0; k < 3; ++k)
      w->AppendRow(fmt::format("reinit/events/{}", kEventDoubles[k]), {&doubles[k], 1});
    for (int k = 0; k < 4; ++k)
      w->AppendRow(fmt::format("reinit/events/{}", kEventInts[k]), {&ints[k], 1});
  }
}

// /reinit of a file whose frames [0, n) are read; the events of later
// (unfinished) frames are dropped.
void ReadReinit(const H5Reader& reader, int64_t n, Results* r) {
  r->reinit_chains = reader.StringArrayAttribute("reinit", "chains");
  r->reinit_features = reader.StringArrayAttribute("reinit", "features");
  const auto c = static_cast<int64_t>(r->reinit_chains.size());
  const auto f = static_cast<int64_t>(r->reinit_features.size());
  internal::ExpectRowShape(reader, "reinit/features", {c, f});
  internal::ExpectRowShape(reader, "reinit/probability", {c});
  internal::ExpectRowShape(reader, "reinit/lost", {c});
  const std::vector<double> features = reader.ReadDoubles("reinit/features", n);
  const std::vector<double> probability = reader.ReadDoubles("reinit/probability", n);
  const std::vector<int64_t> lost = reader.ReadInt64s("reinit/lost", n);
  r->reinit_probability.resize(n, c);
  r->reinit_lost.resize(n, c);
  for (int64_t i = 0; i < n; ++i) {
    r->reinit_feature_rows.push_back(
        Eigen::Map<const Eigen::MatrixXd>(features.data() + i * c * f, f, c));
    for (int64_t k = 0; k < c; ++k) {
      r->reinit_probability(i, k) = probability[i * c + k];
      r->reinit_lost(i, k) = static_cast<double>(lost[i * c + k]);
    }
  }
  const int64_t e = reader.CompleteRows("reinit/events");
  std::vector<std::vector<double>> d;
  std::vector<std::vector<int64_t>> k;
  for (const char* name : kEventDoubles)
    d.push_back(reader.ReadDoubles(fmt::format("reinit/events/{}", name), e));
  for (const char* name : kEventInts)
    k.push_back(reader.ReadInt64s(fmt::format("reinit/events/{}", name), e));
  const int64_t last = n > 0 ? r->frame_indices[n - 1] : -1;
  for (int64_t i = 0; i < e; ++i) {
    const ResultsReinitEvent event{k[0][i], k[1][i], d[0][i], d[1][i], d[2][i], k[2][i], k[3][i]};
    if (event.frame_index > last) break;
    if (event.chain < 0 || event.chain >= c)
      throw InputError(reader.path().string(), 0,
                       fmt::format("reinit event {}: chain {} of {}", i, event.chain, c));
    r->reinit_events.push_back(event);
  }
}

}  // namespace

ResultsWriter::ResultsWriter(const std::filesystem::path& path, const camera::Camera& camera,
                             const body::BodyModel& body_model, const ResultsMetadata& metadata)
    : num_dofs_(body_model.NumDofs()),
      num_particles_(metadata.num_particles),
      save_particles_(metadata.save_particles) {
  if (!(metadata.fps > 0) || !std::isfinite(metadata.fps))
    throw InputError(path.string(), 0,
                     fmt::format("results fps must be > 0 (got {})", metadata.fps));
  if (metadata.num_particles <= 0)
    throw InputError(
        path.string(), 0,
        fmt::format("results num_particles must be > 0 (got {})", metadata.num_particles));
  writer_ = std::make_unique<H5Writer>(path);
  writer_->SetAttributes("/", {{"format", std::string(kResultsFormat)},
                               {"format_version", kResultsFormatVersion},
                               {"conetrack_version", std::string(Version())},
                               {"created", UtcNowIso8601()},
                               {"fps", metadata.fps},
                               {"config", metadata.config_yaml},
                               {"video", metadata.video},
                               {"seed", std::bit_cast<int64_t>(metadata.seed)},
                               {"num_particles", int64_t{metadata.num_particles}},
                               {"prior", metadata.prior},
                               {"cues", metadata.cues}});

  const H5Attributes dofs = internal::DofAttributes(body_model);
  const std::vector<std::string> joint_names = internal::JointNames();
  writer_->AddRowDataset("pose", {num_dofs_}, H5Type::kFloat64, dofs);
  writer_->AddRowDataset("map_pose", {num_dofs_}, H5Type::kFloat64, dofs);
  writer_->AddRowDataset("joints3d", {body::kNumJoints, 3}, H5Type::kFloat64,
                         {{"joint_names", joint_names},
                          {"units", std::string("mm")},
                          {"frame", std::string("world")}});
  writer_->AddRowDataset("joints2d", {body::kNumJoints, 2}, H5Type::kFloat64,
                         {{"joint_names", joint_names}, {"units", std::string("px")}});
  writer_->AddRowDataset("joint_spread", {body::kNumJoints}, H5Type::kFloat64,
                         {{"joint_names", joint_names}, {"units", std::string("mm")}});
  writer_->AddRowDataset("ess", {}, H5Type::kFloat64);
  writer_->AddRowDataset("log_likelihood", {}, H5Type::kFloat64);
  writer_->AddRowDataset("flags", {}, H5Type::kInt64);
  writer_->AddRowDataset("frame_index", {}, H5Type::kInt64);
  if (save_particles_) {
    writer_->CreateGroup("particles");
    writer_->AddRowDataset("particles/pose", {num_particles_, num_dofs_}, H5Type::kFloat64, dofs);
    writer_->AddRowDataset("particles/log_weights", {num_particles_}, H5Type::kFloat64);
  }

  reinit_chains_ = static_cast<int64_t>(metadata.reinit_chains.size());
  reinit_features_ = static_cast<int64_t>(metadata.reinit_features.size());
  if (reinit_chains_ > 0) AddReinitDatasets(writer_.get(), metadata);

  internal::WriteCameraGroup(writer_.get(), camera);
  internal::WriteBodyModelGroup(writer_.get(), body_model);
  writer_->StartSwmr();
}

void ResultsWriter::AppendFrame(const ResultsFrame& frame) {
  CONETRACK_CHECK(frame.mean_pose.size() == num_dofs_, "mean pose has {} values, the model {} DOFs",
                  frame.mean_pose.size(), num_dofs_);
  CONETRACK_CHECK(frame.map_pose.size() == num_dofs_, "MAP pose has {} values, the model {} DOFs",
                  frame.map_pose.size(), num_dofs_);
  if (save_particles_) {
    CONETRACK_CHECK(frame.particle_poses != nullptr && frame.log_weights != nullptr,
                    "save_particles is set but frame {} has no particles", frame.frame_index);
    CONETRACK_CHECK(
        frame.particle_poses->rows() == num_dofs_ && frame.particle_poses->cols() == num_particles_,
        "particle poses are {}x{}, expected {}x{} (D x P)", frame.particle_poses->rows(),
        frame.particle_poses->cols(), num_dofs_, num_particles_);
    CONETRACK_CHECK(frame.log_weights->size() == num_particles_, "{} log-weights for {} particles",
                    frame.log_weights->size(), num_particles_);
  }
  if (reinit_chains_ > 0) {
    CONETRACK_CHECK(frame.reinit_features.rows() == reinit_features_ &&
                        frame.reinit_features.cols() == reinit_chains_ &&
                        frame.reinit_probability.size() == reinit_chains_ &&
                        static_cast<int64_t>(frame.reinit_lost.size()) == reinit_chains_,
                    "frame {}: reinit rows not sized to {} chains x {} features", frame.frame_index,
                    reinit_chains_, reinit_features_);
    for (const ResultsReinitEvent& e : frame.reinit_events)
      CONETRACK_CHECK(e.chain >= 0 && e.chain < reinit_chains_, "reinit event of chain {}",
                      e.chain);
    AppendReinit(writer_.get(), frame);
  }
  // Eigen's column-major 3x15 (2x15, D x P) is C-order [15][3] ([15][2], [P][D]).
  writer_->AppendRow("pose", Row(frame.mean_pose));
  writer_->AppendRow("map_pose", Row(frame.map_pose));
  writer_->AppendRow("joints3d",
                     std::span<const double>(frame.joints3d.data(), frame.joints3d.size()));
  writer_->AppendRow("joints2d",
                     std::span<const double>(frame.joints2d.data(), frame.joints2d.size()));
  writer_->AppendRow("joint_spread",
                     std::span<const double>(frame.joint_spread.data(), frame.joint_spread.size()));
  writer_->AppendRow("ess", std::span<const double>(&frame.ess, 1));
  writer_->AppendRow("log_likelihood", std::span<const double>(&frame.log_likelihood, 1));
  writer_->AppendRow("flags", std::span<const int64_t>(&frame.flags, 1));
  if (save_particles_) {
    writer_->AppendRow("particles/pose",
                       std::span<const double>(frame.particle_poses->data(),
                                               static_cast<size_t>(frame.particle_poses->size())));
    writer_->AppendRow("particles/log_weights", Row(*frame.log_weights));
  }
  // frame_index last: a reader that trusts it sees only whole frames.
  writer_->AppendRow("frame_index", std::span<const int64_t>(&frame.frame_index, 1));
  writer_->Flush();
  ++num_frames_;
}

void ResultsWriter::Close() { writer_->Close(); }

std::string ReadResultsConfig(const std::filesystem::path& path) {
  const H5Reader reader(path);
  internal::CheckFormat(reader, kResultsFormat, kResultsFormatVersion, "results");
  return reader.StringAttribute("/", "config");
}

Results ReadResults(const std::filesystem::path& path) {
  const H5Reader reader(path);
  const std::string source = path.string();
  internal::CheckFormat(reader, kResultsFormat, kResultsFormatVersion, "results");
  Results r;
  r.fps = reader.NumberAttribute("/", "fps");
  r.config_yaml = reader.StringAttribute("/", "config");
  r.video = reader.StringAttribute("/", "video");
  r.seed = std::bit_cast<uint64_t>(reader.IntAttribute("/", "seed"));
  r.num_particles = static_cast<int>(reader.IntAttribute("/", "num_particles"));
  r.prior = reader.StringAttribute("/", "prior");
  r.cues = reader.StringArrayAttribute("/", "cues");
  r.status = reader.StringAttribute("/", "status");
  r.conetrack_version = reader.StringAttribute("/", "conetrack_version");
  r.created = reader.StringAttribute("/", "created");
  if (r.num_particles <= 0)
    throw InputError(source, 0, fmt::format("num_particles must be > 0 (got {})", r.num_particles));
  r.body_model = internal::ReadBodyModelGroup(reader, "pose", &r.dof_names, &r.dof_units);
  const int d = r.body_model->NumDofs();
  const int p = r.num_particles;

  for (const char* name : kRowDatasets)
    if (!reader.Exists(name))
      throw InputError(source, 0, fmt::format("missing dataset '{}'", name));
  internal::ExpectRowShape(reader, "pose", {d});
  internal::ExpectRowShape(reader, "map_pose", {d});
  internal::ExpectRowShape(reader, "joints3d", {body::kNumJoints, 3});
  internal::ExpectRowShape(reader, "joints2d", {body::kNumJoints, 2});
  internal::ExpectRowShape(reader, "joint_spread", {body::kNumJoints});
  for (const char* name : {"ess", "log_likelihood", "flags", "frame_index"})
    internal::ExpectRowShape(reader, name, {});
  // After a kill the row datasets may differ by the frame in progress.
  int64_t n = reader.CompleteRows("/");
  r.save_particles = reader.Exists("particles");
  if (r.save_particles) {
    internal::ExpectRowShape(reader, "particles/pose", {p, d});
    internal::ExpectRowShape(reader, "particles/log_weights", {p});
    n = std::min(n, reader.CompleteRows("particles"));
  }
  if (reader.Exists("reinit")) n = std::min(n, reader.CompleteRows("reinit"));

  const std::vector<double> pose = reader.ReadDoubles("pose", n);
  const std::vector<double> map_pose = reader.ReadDoubles("map_pose", n);
  const std::vector<double> j3 = reader.ReadDoubles("joints3d", n);
  const std::vector<double> j2 = reader.ReadDoubles("joints2d", n);
  const std::vector<double> spread = reader.ReadDoubles("joint_spread", n);
  const std::vector<double> ess = reader.ReadDoubles("ess", n);
  const std::vector<double> log_likelihood = reader.ReadDoubles("log_likelihood", n);
  r.flags = reader.ReadInt64s("flags", n);
  r.frame_indices = reader.ReadInt64s("frame_index", n);
  r.mean_poses.resize(n, d);
  r.map_poses.resize(n, d);
  r.joint_spread.resize(n, body::kNumJoints);
  r.ess = Eigen::Map<const Eigen::VectorXd>(ess.data(), n);
  r.log_likelihood = Eigen::Map<const Eigen::VectorXd>(log_likelihood.data(), n);
  for (int64_t i = 0; i < n; ++i) {
    for (int j = 0; j < d; ++j) {
      r.mean_poses(i, j) = pose[i * d + j];
      r.map_poses(i, j) = map_pose[i * d + j];
    }
    for (int j = 0; j < body::kNumJoints; ++j)
      r.joint_spread(i, j) = spread[i * body::kNumJoints + j];
    r.joints3d.push_back(Eigen::Map<const body::Joints3d>(j3.data() + i * 3 * body::kNumJoints));
    r.joints2d.push_back(Eigen::Map<const Joints2d>(j2.data() + i * 2 * body::kNumJoints));
  }
  if (r.save_particles) {
    const std::vector<double> particles = reader.ReadDoubles("particles/pose", n);
    const std::vector<double> log_weights = reader.ReadDoubles("particles/log_weights", n);
    for (int64_t i = 0; i < n; ++i) {
      r.particle_poses.push_back(
          Eigen::Map<const Eigen::MatrixXd>(particles.data() + i * p * d, d, p));
      r.log_weights.push_back(Eigen::Map<const Eigen::VectorXd>(log_weights.data() + i * p, p));
    }
  }
  if (reader.Exists("reinit")) ReadReinit(reader, n, &r);
  r.camera = internal::ReadCameraGroup(reader);
  return r;
}

}  // namespace conetrack::io
