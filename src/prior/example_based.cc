#include "conetrack/prior/example_based.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "conetrack/core/error.h"
#include "conetrack/core/rotation.h"

namespace conetrack::prior {
namespace {

// Which DOFs are the joints, the root translation and the root rotation.
struct Layout {
  int num_dofs = 0;
  std::vector<int> joints;
  std::vector<int> translation;  // x, y, z
  int rotation = -1;
};

Layout LayoutOf(const body::BodyModel& model) {
  Layout layout;
  layout.num_dofs = model.NumDofs();
  layout.translation = model.global_translation_dofs();
  layout.rotation = model.global_rotation_dof();
  bool ok = layout.rotation >= 0 && layout.translation.size() == 3;
  for (int a = 0; ok && a < 3; ++a)
    ok = model.dof(layout.translation[a]).axis == Eigen::Vector3d::Unit(a);
  int root_dofs = 0;
  for (int i = 0; i < model.NumDofs(); ++i) {
    if (model.part(model.dof(i).part).parent >= 0) {
      layout.joints.push_back(i);
    } else {
      ++root_dofs;
    }
  }
  if (!ok || root_dofs != 6) {
    throw InputError(fmt::format(
        "example prior: model '{}' must have a root of 3 prismatic DOFs along x, y, z and a "
        "rotation vector (6 root DOFs; got {})",
        model.name(), root_dofs));
  }
  if (layout.joints.empty())
    throw InputError(fmt::format("example prior: model '{}' has no joint DOFs", model.name()));
  return layout;
}

// H(R): the rotation about world +z by the yaw of R (the horizontal heading
// of the body's forward axis +y).
double YawOf(const Eigen::Matrix3d& world_from_root);

Eigen::Matrix3d Heading(const Eigen::Matrix3d& world_from_root) {
  return AxisAngle(Eigen::Vector3d::UnitZ(), YawOf(world_from_root));
}

// The yaw psi of R (Heading(R) = Rz(psi)) and the tilt t = Log(H(R)^T R):
// R = Rz(psi) Exp(t), so (psi, t) holds R exactly.
double YawOf(const Eigen::Matrix3d& world_from_root) {
  const Eigen::Vector3d f = world_from_root.col(1);
  return std::atan2(-f.x(), f.y());
}
Eigen::Vector3d TiltOf(const Eigen::Matrix3d& world_from_root) {
  return SO3Log(Heading(world_from_root).transpose() * world_from_root);
}

// psi wrapped into (-pi, pi].
double WrapAngle(double psi) {
  const double wrapped = std::remainder(psi, 2.0 * std::numbers::pi);
  return wrapped == -std::numbers::pi ? std::numbers::pi : wrapped;
}

// Feature (1) of pose q with history velocities v[0..w-2] (v[0] the latest).
Eigen::VectorXd FeatureOf(const Layout& layout, const std::shared_ptr<const body::BodyModel>& model,
                          const Eigen::VectorXd& q, const Eigen::VectorXd* velocities, int window,
                          double lambda, double mu) {
  const int nj = static_cast<int>(layout.joints.size());
  Eigen::VectorXd x(nj * window + 9);
  for (int k = 0; k < nj; ++k) x[k] = q[layout.joints[k]];
  for (int lag = 0; lag + 1 < window; ++lag)
    for (int k = 0; k < nj; ++k) x[nj * (lag + 1) + k] = lambda * velocities[lag][layout.joints[k]];
  const Eigen::Matrix3d rotation = body::BodyPose(model, q).GlobalRotation();
  const Eigen::Matrix3d heading = Heading(rotation);
  Eigen::Vector3d dp;
  for (int a = 0; a < 3; ++a) dp[a] = velocities[0][layout.translation[a]];
  // Scaled entry by entry (as training scales its columns), so that a
  // snippet's feature rebuilt from a latent state is bit-identical.
  const Eigen::Vector3d root = heading.transpose() * dp;
  const Eigen::Vector3d tilt = TiltOf(rotation);
  for (int a = 0; a < 3; ++a) {
    x[nj * window + a] = mu * root[a];
    x[nj * window + 3 + a] = tilt[a];
    x[nj * window + 6 + a] = lambda * velocities[0][layout.rotation + a];
  }
  return x;
}

// Folds q into [lo, hi] as off mirrors (ConstantVelocity's kReflect).
double Reflect(double q, double lo, double hi) {
  if (q >= lo && q <= hi) return q;
  if (std::isfinite(lo) && std::isfinite(hi)) {
    const double width = hi - lo;
    if (width <= 0.0) return lo;
    const double k = std::floor((q - lo) / width);
    const double r = (q - lo) - k * width;
    const bool odd = std::fmod(std::fabs(k), 2.0) == 1.0;
    return std::clamp(odd ? hi - r : lo + r, lo, hi);
  }
  return q < lo ? 2.0 * lo - q : 2.0 * hi - q;
}

double TraceVariance(const Eigen::MatrixXd& block) {
  if (block.rows() < 2) return 0.0;
  const Eigen::RowVectorXd mean = block.colwise().mean();
  return (block.rowwise() - mean).squaredNorm() / static_cast<double>(block.rows());
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw InputError(fmt::format("example model: {}", what));
}

}  // namespace

void ExampleBasedOptions::VisitFields(OptionVisitor& v) {
  v.Integer("leaf_size", &leaf_size, Range::AtLeast(1), "Snippets per leaf of the search tree");
  v.Integer("descents", &descents, Range::AtLeast(1),
            "Descents of the tree per query (approximate nearest neighbours)");
  v.Number("tau", &tau, Range::AtLeast(0), "Softness of the match weights");
  v.Number("kernel_floor", &kernel_floor, Range::Above(0), "Smallest kernel width");
  v.Number("kernel_relative", &kernel_relative, Range::AtLeast(0),
           "Kernel width relative to the nearest match's distance");
  v.Number("max_distance", &max_distance,
           Range::Above(0).Infinite().Note("infinity: never fall back"),
           "Farthest match before falling back to a random walk");
  v.Number("beta", &beta, Range::Closed(0, 1), "Pull of the pose towards the matched snippet");
  v.Number("joint_noise", &joint_noise, Range::AtLeast(0), "Noise on each joint (rad)");
  v.Number("root_translation_noise", &root_translation_noise, Range::AtLeast(0),
           "Noise on the root's step (mm)");
  v.Number("root_rotation_noise", &root_rotation_noise, Range::AtLeast(0),
           "Noise on the root's rotation step (rad)");
}

void ExampleBasedOptions::Check() const { CheckFieldsOf(*this, "example prior options"); }

void ExampleTrainOptions::VisitFields(OptionVisitor& v) {
  v.Integer("window", &window, Range::AtLeast(2), "Frames of history per snippet");
  v.Integer("stride", &stride, Range::AtLeast(1), "A snippet every n-th frame");
  v.Integer("pca_dims", &pca_dims, Range::AtLeast(0).Note("0: by pca_variance"),
            "Dimension of the search space (0: by pca_variance)");
  v.Number("pca_variance", &pca_variance, Range::OpenClosed(0, 1),
           "Variance fraction the search space keeps when pca_dims is 0");
  v.Number("velocity_weight", &velocity_weight, Range::AtLeast(0).Note("0: from the data"),
           "lambda, the velocity's weight in the snippet distance (0: from the data)");
  v.Number("root_weight", &root_weight, Range::AtLeast(0).Note("0: from the data"),
           "mu, the root's weight in the snippet distance (0: from the data)");
  v.Integer("min_snippets", &min_snippets, Range::AtLeast(1),
            "Fewest snippets a database may have");
  v.Number("max_joint_step", &max_joint_step, Range::Above(0),
           "Snippets with a joint step above this (rad/frame) are left out (retargeting jumps)");
}

void ExampleTrainOptions::Check() const { CheckFieldsOf(*this, "example prior training options"); }

void ExampleModel::CheckConsistent() const {
  const int d = static_cast<int>(dof_names.size());
  const int n = NumSnippets();
  const int nj = NumJoints();
  Require(d > 0, "dof_names is empty");
  Require(window >= 2, fmt::format("window must be >= 2 (got {})", window));
  Require(nj > 0, "joint_dofs is empty");
  for (int k = 0; k < nj; ++k)
    Require(
        joint_dofs[k] >= 0 && joint_dofs[k] < d && (k == 0 || joint_dofs[k] > joint_dofs[k - 1]),
        fmt::format("joint_dofs must be increasing DOF indices in [0, {})", d));
  Require(n >= 1, "has no snippets");
  Require(FeatureDim() == nj * window + 9,
          fmt::format("features have {} columns, expected {} (|J| w + 9)", FeatureDim(),
                      nj * window + 9));
  Require(joint_steps.rows() == n && joint_steps.cols() == nj,
          fmt::format("joint_steps must be {} x {}", n, nj));
  Require(root_translation_steps.rows() == n && root_translation_steps.cols() == 3,
          fmt::format("root_translation_steps must be {} x 3", n));
  Require(root_rotation_steps.rows() == n && root_rotation_steps.cols() == 4,
          fmt::format("root_rotation_steps must be {} x 4 (yaw step, tilt step)", n));
  Require(static_cast<int>(trial_index.size()) == n && static_cast<int>(frame_index.size()) == n,
          fmt::format("trial_index and frame_index must have {} entries", n));
  Require(!trial_names.empty() && motion_types.size() == trial_names.size(),
          "trial_names and motion_types must be non-empty and of one length");
  for (int i = 0; i < n; ++i)
    Require(trial_index[i] >= 0 && trial_index[i] < static_cast<int>(trial_names.size()) &&
                frame_index[i] >= 0,
            fmt::format("snippet {}: trial {} / frame {} out of range", i, trial_index[i],
                        frame_index[i]));
  Require(pca_mean.size() == FeatureDim(),
          fmt::format("pca_mean must have {} entries", FeatureDim()));
  Require(pca_basis.rows() == FeatureDim() && PcaDim() >= 1 && PcaDim() <= FeatureDim(),
          fmt::format("pca_basis must be {} x d, 1 <= d <= {}", FeatureDim(), FeatureDim()));
  Require(step_spread.size() == d && (step_spread.array() >= 0).all(),
          fmt::format("step_spread must have {} entries >= 0", d));
  Require(std::isfinite(velocity_weight) && velocity_weight > 0 && std::isfinite(root_weight) &&
              root_weight > 0,
          "velocity_weight and root_weight must be finite and > 0");
  Require(std::isfinite(fps) && fps > 0, "fps must be finite and > 0");
  Require(explained_variance >= 0.0 && explained_variance <= 1.0 + 1e-9,
          "explained_variance must be in [0, 1]");
  Require(features.allFinite() && joint_steps.allFinite() && root_translation_steps.allFinite() &&
              root_rotation_steps.allFinite() && pca_mean.allFinite() && pca_basis.allFinite() &&
              step_spread.allFinite(),
          "values must be finite");
}

ExampleModel TrainExampleModel(const body::BodyModel& model, const std::vector<MotionTrial>& trials,
                               const ExampleTrainOptions& options) {
  options.Check();
  const Layout layout = LayoutOf(model);
  const auto shared = std::make_shared<const body::BodyModel>(model);
  const int d = layout.num_dofs;
  const int nj = static_cast<int>(layout.joints.size());
  const int w = options.window;
  if (trials.empty()) throw InputError("example prior training: no trials");
  for (const MotionTrial& trial : trials) {
    if (!(trial.fps > 0) || std::fabs(trial.fps - trials.front().fps) > 1e-9) {
      throw InputError(fmt::format(
          "example prior training: trial '{}' is at {} Hz, trial '{}' at {} Hz (all must share "
          "one rate > 0)",
          trial.name, trial.fps, trials.front().name, trials.front().fps));
    }
    for (int f = 0; f < trial.NumFrames(); ++f) {
      if (trial.poses[f].size() != d || !trial.poses[f].allFinite()) {
        throw InputError(fmt::format(
            "example prior training: trial '{}' frame {}: pose has {} values (model '{}' has {} "
            "DOFs) or is not finite",
            trial.name, f, trial.poses[f].size(), model.name(), d));
      }
    }
  }

  // Raw features (lambda = mu = 1) and continuations.
  std::vector<Eigen::VectorXd> raw;
  std::vector<Eigen::VectorXd> next_velocity;  // v(t+1) = q(t+1) (-) q(t)
  std::vector<Eigen::Vector3d> translation_step;
  std::vector<Eigen::Vector4d> rotation_step;  // yaw step, tilt step
  ExampleModel out;
  std::vector<int> snippets_per_trial(trials.size(), 0);
  int skipped_fast = 0;  // snippets with a joint step above max_joint_step
  for (size_t ti = 0; ti < trials.size(); ++ti) {
    const MotionTrial& trial = trials[ti];
    const int frames = trial.NumFrames();
    if (frames < w + 1) continue;
    std::vector<Eigen::VectorXd> v(frames);  // v[f] = q(f) (-) q(f-1)
    for (int f = 1; f < frames; ++f)
      v[f] =
          body::BodyPose(shared, trial.poses[f]).Minus(body::BodyPose(shared, trial.poses[f - 1]));
    const auto too_fast = [&](const Eigen::VectorXd& velocity) {
      for (int j : layout.joints)
        if (std::fabs(velocity[j]) > options.max_joint_step) return true;
      return false;
    };
    for (int t = w - 1; t + 1 < frames; t += options.stride) {
      bool skip = too_fast(v[t + 1]);
      for (int lag = 0; lag + 1 < w; ++lag) skip = skip || too_fast(v[t - lag]);
      if (skip) {
        ++skipped_fast;
        continue;
      }
      std::vector<Eigen::VectorXd> history(w - 1);
      for (int lag = 0; lag + 1 < w; ++lag) history[lag] = v[t - lag];
      raw.push_back(FeatureOf(layout, shared, trial.poses[t], history.data(), w, 1.0, 1.0));
      next_velocity.push_back(v[t + 1]);
      const Eigen::Matrix3d heading =
          Heading(body::BodyPose(shared, trial.poses[t]).GlobalRotation());
      Eigen::Vector3d dp;
      for (int a = 0; a < 3; ++a)
        dp[a] = trial.poses[t + 1][layout.translation[a]] - trial.poses[t][layout.translation[a]];
      translation_step.push_back(heading.transpose() * dp);
      const Eigen::Matrix3d r0 = body::BodyPose(shared, trial.poses[t]).GlobalRotation();
      const Eigen::Matrix3d r1 = body::BodyPose(shared, trial.poses[t + 1]).GlobalRotation();
      Eigen::Vector4d rs;
      rs[0] = WrapAngle(YawOf(r1) - YawOf(r0));
      rs.tail<3>() = TiltOf(r1) - TiltOf(r0);
      rotation_step.push_back(rs);
      out.trial_index.push_back(static_cast<int>(ti));
      out.frame_index.push_back(t);
      ++snippets_per_trial[ti];
    }
  }
  const int n = static_cast<int>(raw.size());
  if (n < options.min_snippets) {
    throw InputError(fmt::format(
        "example prior training: {} snippets from {} trials, need at least {} (min_snippets; a "
        "trial of T frames gives T - w snippets, w = {})",
        n, trials.size(), options.min_snippets, w));
  }
  const int f_dim = nj * w + 9;
  Eigen::MatrixXd features(n, f_dim);
  for (int i = 0; i < n; ++i) features.row(i) = raw[i].transpose();

  // Weights (2).
  const double pose_var = TraceVariance(features.leftCols(nj));
  const double vel_var = TraceVariance(features.middleCols(nj, nj));
  const double root_var = TraceVariance(features.middleCols(nj * w, 3));
  const double lambda = options.velocity_weight > 0 ? options.velocity_weight
                        : vel_var > 0               ? std::sqrt(pose_var / vel_var)
                                                    : 1.0;
  const double mu = options.root_weight > 0 ? options.root_weight
                    : root_var > 0          ? std::sqrt(pose_var / root_var)
                                            : 1.0;
  if (!(std::isfinite(lambda) && lambda > 0 && std::isfinite(mu) && mu > 0)) {
    throw InputError(fmt::format(
        "example prior training: the trials' joint angles do not vary (pose variance {}), so "
        "the feature weights cannot be set from the data",
        pose_var));
  }
  features.middleCols(nj, nj * (w - 1)) *= lambda;
  features.middleCols(nj * w, 3) *= mu;
  features.rightCols(3) *= lambda;

  // PCA.
  const Eigen::VectorXd mean = features.colwise().mean().transpose();
  const Eigen::MatrixXd centred = features.rowwise() - mean.transpose();
  const Eigen::MatrixXd cov = centred.transpose() * centred / static_cast<double>(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const Eigen::VectorXd values = eig.eigenvalues().reverse().cwiseMax(0.0);
  const Eigen::MatrixXd vectors = eig.eigenvectors().rowwise().reverse();
  const double total = values.sum();
  if (!(total > 0)) throw InputError("example prior training: the snippet features do not vary");
  int dims = options.pca_dims;
  if (dims == 0) {
    double sum = 0.0;
    while (dims < f_dim && sum < options.pca_variance * total) sum += values[dims++];
  }
  if (dims > f_dim) {
    throw InputError(
        fmt::format("example prior training options: pca_dims {} exceeds the feature dimension {}",
                    dims, f_dim));
  }
  Eigen::MatrixXd basis = vectors.leftCols(dims);
  for (int c = 0; c < dims; ++c) {  // a fixed sign: the largest entry positive
    Eigen::Index arg = 0;
    basis.col(c).cwiseAbs().maxCoeff(&arg);
    if (basis(arg, c) < 0) basis.col(c) *= -1.0;
  }

  out.dof_names.reserve(d);
  for (int i = 0; i < d; ++i) out.dof_names.push_back(model.dof(i).name);
  out.joint_dofs = layout.joints;
  out.window = w;
  out.velocity_weight = lambda;
  out.root_weight = mu;
  out.fps = trials.front().fps;
  out.features = std::move(features);
  out.joint_steps.resize(n, nj);
  out.root_translation_steps.resize(n, 3);
  out.root_rotation_steps.resize(n, 4);
  Eigen::VectorXd sum_sq = Eigen::VectorXd::Zero(d);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < nj; ++k) out.joint_steps(i, k) = next_velocity[i][layout.joints[k]];
    out.root_translation_steps.row(i) = translation_step[i].transpose();
    out.root_rotation_steps.row(i) = rotation_step[i].transpose();
    sum_sq += next_velocity[i].cwiseAbs2();
  }
  out.step_spread = (sum_sq / static_cast<double>(n)).cwiseSqrt();
  for (const MotionTrial& trial : trials) {
    out.trial_names.push_back(trial.name);
    out.motion_types.push_back(trial.motion_type);
  }
  out.pca_mean = mean;
  out.pca_basis = std::move(basis);
  out.explained_variance = std::min(1.0, values.head(dims).sum() / total);

  nlohmann::json manifest;
  manifest["type"] = "example";
  nlohmann::json trial_list = nlohmann::json::array();
  for (size_t ti = 0; ti < trials.size(); ++ti) {
    trial_list.push_back({{"name", trials[ti].name},
                          {"motion_type", trials[ti].motion_type},
                          {"frames", trials[ti].NumFrames()},
                          {"snippets", snippets_per_trial[ti]}});
  }
  manifest["trials"] = trial_list;
  manifest["options"] = {{"window", w},
                         {"stride", options.stride},
                         {"pca_dims", options.pca_dims},
                         {"pca_variance", options.pca_variance},
                         {"velocity_weight", options.velocity_weight},
                         {"root_weight", options.root_weight},
                         {"min_snippets", options.min_snippets},
                         {"max_joint_step", options.max_joint_step}};
  manifest["snippets_too_fast"] = skipped_fast;
  manifest["num_snippets"] = n;
  manifest["feature_dim"] = f_dim;
  manifest["pca_dim"] = dims;
  manifest["explained_variance"] = out.explained_variance;
  manifest["velocity_weight"] = lambda;
  manifest["root_weight"] = mu;
  manifest["fps"] = out.fps;
  out.manifest_json = manifest.dump();
  out.CheckConsistent();
  return out;
}

namespace {

// z = B^T (x - m); the tree and the queries both use it, so that a snippet's
// own feature projects bit-identically onto its tree point.
Eigen::VectorXd ProjectFeature(const ExampleModel& e, const Eigen::VectorXd& x) {
  const Eigen::VectorXd centred = x - e.pca_mean;
  return e.pca_basis.transpose() * centred;
}

SnippetTree MakeTree(const std::shared_ptr<const body::BodyModel>& model,
                     const std::shared_ptr<const ExampleModel>& examples,
                     const ExampleBasedOptions& options) {
  CONETRACK_CHECK(model != nullptr, "ExampleBased needs a body model");
  CONETRACK_CHECK(examples != nullptr, "ExampleBased needs an example model");
  options.Check();
  examples->CheckConsistent();
  const std::vector<std::string> names = model->DofNames();
  if (names != examples->dof_names) {
    throw InputError(fmt::format("example prior: model '{}' has DOFs [{}], the example model [{}]",
                                 model->name(), fmt::join(names, ", "),
                                 fmt::join(examples->dof_names, ", ")));
  }
  if (LayoutOf(*model).joints != examples->joint_dofs)
    throw InputError("example prior: the example model's joint_dofs are not the model's joints");
  SnippetTree::Points z(examples->NumSnippets(), examples->PcaDim());
  for (int i = 0; i < examples->NumSnippets(); ++i) {
    const Eigen::VectorXd x = examples->features.row(i).transpose();
    z.row(i) = ProjectFeature(*examples, x).transpose();
  }
  return SnippetTree(std::move(z), options.leaf_size);
}

}  // namespace

ExampleBased::ExampleBased(std::shared_ptr<const body::BodyModel> model,
                           std::shared_ptr<const ExampleModel> examples,
                           const ExampleBasedOptions& options)
    : model_(std::move(model)),
      examples_(std::move(examples)),
      options_(options),
      tree_(MakeTree(model_, examples_, options_)) {
  const Layout layout = LayoutOf(*model_);
  num_dofs_ = layout.num_dofs;
  window_ = examples_->window;
  joints_ = layout.joints;
  translation_ = layout.translation;
  rotation_ = layout.rotation;
  tilt_column_ = static_cast<int>(joints_.size()) * window_ + 3;
  lower_ = model_->LowerLimits();
  upper_ = model_->UpperLimits();
  noise_sigma_ = Eigen::VectorXd::Constant(num_dofs_, options_.joint_noise);
  for (int a = 0; a < 3; ++a) {
    noise_sigma_[translation_[a]] = options_.root_translation_noise;
    noise_sigma_[rotation_ + a] = options_.root_rotation_noise;
  }
  for (int a = 0; a < 3; ++a) {
    const body::Dof& dof = model_->dof(rotation_ + a);
    if (std::isfinite(dof.min) || std::isfinite(dof.max)) {
      throw InputError(fmt::format(
          "example prior: model '{}' bounds the global rotation component '{}'; the prior moves "
          "the global rotation on SO(3) and needs it unbounded",
          model_->name(), dof.name));
    }
  }
}

void ExampleBased::CheckPose(const body::BodyPose& pose) const {
  if (pose.model().NumDofs() != num_dofs_) {
    throw InputError(
        fmt::format("example prior: pose of model '{}' has {} DOFs, the prior's model '{}' {}",
                    pose.model().name(), pose.model().NumDofs(), model_->name(), num_dofs_));
  }
  const std::vector<std::string> bad = body::BodyPose(model_, pose.values()).LimitViolations();
  if (!bad.empty()) {
    throw InputError(fmt::format("example prior: initial pose outside the model's limits: {}",
                                 fmt::join(bad, "; ")));
  }
}

Eigen::VectorXd ExampleBased::MakeLatent(const body::BodyPose& pose,
                                         const std::vector<Eigen::VectorXd>& velocities) const {
  CheckPose(pose);
  CONETRACK_CHECK(static_cast<int>(velocities.size()) == window_ - 1,
                  "need {} history velocities, got {}", window_ - 1, velocities.size());
  Eigen::VectorXd latent(LatentDim());
  latent.head(num_dofs_) = pose.values();
  for (int k = 0; k + 1 < window_; ++k) {
    CONETRACK_CHECK(velocities[k].size() == num_dofs_, "velocity {} has {} entries, expected {}", k,
                    velocities[k].size(), num_dofs_);
    latent.segment(num_dofs_ * (k + 1), num_dofs_) = velocities[k];
  }
  return latent;
}

Eigen::VectorXd ExampleBased::LatentOfTrial(const MotionTrial& trial, int t) const {
  CONETRACK_CHECK(t >= window_ - 1 && t < trial.NumFrames(),
                  "frame {} of trial '{}' ({} frames) has no full window of {}", t, trial.name,
                  trial.NumFrames(), window_);
  std::vector<Eigen::VectorXd> velocities(window_ - 1);
  for (int k = 0; k + 1 < window_; ++k) {
    velocities[k] = body::BodyPose(model_, trial.poses[t - k])
                        .Minus(body::BodyPose(model_, trial.poses[t - k - 1]));
  }
  return MakeLatent(body::BodyPose(model_, trial.poses[t]), velocities);
}

Eigen::VectorXd ExampleBased::Init(const body::BodyPose& pose, Rng& /*rng*/) const {
  return MakeLatent(pose,
                    std::vector<Eigen::VectorXd>(window_ - 1, Eigen::VectorXd::Zero(num_dofs_)));
}

Eigen::VectorXd ExampleBased::InitMoving(const body::BodyPose& previous, const body::BodyPose& pose,
                                         Rng& /*rng*/) const {
  CheckPose(previous);
  CheckPose(pose);
  const Eigen::VectorXd v =
      body::BodyPose(model_, pose.values()).Minus(body::BodyPose(model_, previous.values()));
  return MakeLatent(pose, std::vector<Eigen::VectorXd>(window_ - 1, v));
}

body::BodyPose ExampleBased::ToPose(const Eigen::VectorXd& latent) const {
  CheckLatent(latent);
  return body::BodyPose(model_, latent.head(num_dofs_));
}

Eigen::VectorXd ExampleBased::Feature(const Eigen::VectorXd& latent) const {
  CheckLatent(latent);
  std::vector<Eigen::VectorXd> velocities(window_ - 1);
  for (int k = 0; k + 1 < window_; ++k)
    velocities[k] = latent.segment(num_dofs_ * (k + 1), num_dofs_);
  Layout layout;
  layout.num_dofs = num_dofs_;
  layout.joints = joints_;
  layout.translation = translation_;
  layout.rotation = rotation_;
  return FeatureOf(layout, model_, latent.head(num_dofs_), velocities.data(), window_,
                   examples_->velocity_weight, examples_->root_weight);
}

Eigen::VectorXd ExampleBased::Project(const Eigen::VectorXd& feature) const {
  CONETRACK_CHECK(feature.size() == examples_->FeatureDim(), "feature has {} entries, expected {}",
                  feature.size(), examples_->FeatureDim());
  return ProjectFeature(*examples_, feature);
}

ExampleBased::Search ExampleBased::FindSnippet(const Eigen::VectorXd& feature, Rng& rng) const {
  Search s;
  s.candidates =
      tree_.ProbabilisticSearch(Project(feature), options_.tau, options_.descents, rng, &s.leaves);
  const Eigen::MatrixXd& x = examples_->features;
  s.distance.resize(s.candidates.size());
  s.min_distance = std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < s.candidates.size(); ++c) {
    s.distance[c] = (x.row(s.candidates[c]).transpose() - feature).norm();
    s.min_distance = std::min(s.min_distance, s.distance[c]);
  }
  const double sigma = options_.kernel_floor + options_.kernel_relative * s.min_distance;
  s.weight.resize(s.candidates.size());
  double total = 0.0;
  for (size_t c = 0; c < s.candidates.size(); ++c) {
    const double excess = s.distance[c] * s.distance[c] - s.min_distance * s.min_distance;
    s.weight[c] = std::exp(-excess / (2.0 * sigma * sigma));
    total += s.weight[c];
  }
  for (double& weight : s.weight) weight /= total;
  if (s.min_distance > options_.max_distance) return s;
  const double u = rng.Uniform();
  double cumulative = 0.0;
  s.chosen = s.candidates.back();
  for (size_t c = 0; c < s.candidates.size(); ++c) {
    cumulative += s.weight[c];
    if (u < cumulative) {
      s.chosen = s.candidates[c];
      break;
    }
  }
  return s;
}

Eigen::VectorXd ExampleBased::Step(const Eigen::VectorXd& latent, const Search& search,
                                   Rng& rng) const {
  const int n = num_dofs_;
  Eigen::VectorXd noise(n);
  for (int i = 0; i < n; ++i) noise[i] = noise_sigma_[i] * rng.Normal();
  const body::BodyPose pose(model_, latent.head(n));
  Eigen::VectorXd step(n);
  if (search.chosen < 0) {
    step = latent.segment(n, n) + noise;
  } else {
    const int i = search.chosen;
    const ExampleModel& e = *examples_;
    step.setZero();
    for (size_t k = 0; k < joints_.size(); ++k) {
      const int j = joints_[k];
      step[j] = e.joint_steps(i, k) + options_.beta * (e.features(i, k) - latent[j]) + noise[j];
    }
    Eigen::Vector3d u = e.root_translation_steps.row(i).transpose();
    for (int a = 0; a < 3; ++a) u[a] += noise[translation_[a]];
    const Eigen::Matrix3d rotation = pose.GlobalRotation();
    const Eigen::Vector3d dp = Heading(rotation) * u;
    for (int a = 0; a < 3; ++a) step[translation_[a]] = dp[a];
    // (5): the heading turns by the snippet's yaw step, the tilt follows the
    // snippet's tilt step and is pulled towards its tilt like the joints.
    const Eigen::Vector3d tilt = TiltOf(rotation);
    const Eigen::Vector3d matched_tilt = e.features.row(i).segment<3>(tilt_column_).transpose();
    Eigen::Vector3d next_tilt = tilt + e.root_rotation_steps.row(i).tail<3>().transpose() +
                                options_.beta * (matched_tilt - tilt);
    next_tilt.head<2>() += noise.segment<2>(rotation_);
    const double next_yaw = YawOf(rotation) + e.root_rotation_steps(i, 0) + noise[rotation_ + 2];
    body::BodyPose moved = pose.Plus(step);
    moved.SetGlobalRotation(AxisAngle(Eigen::Vector3d::UnitZ(), next_yaw) * SO3Exp(next_tilt));
    Eigen::VectorXd next = moved.values();
    return ReflectJoints(next);
  }
  return ReflectJoints(pose.Plus(step).values());
}

Eigen::VectorXd ExampleBased::ReflectJoints(Eigen::VectorXd q) const {
  for (int j = 0; j < num_dofs_; ++j) {
    if (model_->dof(j).type != body::DofType::kRotationVector)
      q[j] = Reflect(q[j], lower_[j], upper_[j]);
  }
  return q;
}

Eigen::VectorXd ExampleBased::Propagate(const Eigen::VectorXd& latent, Rng& rng) const {
  CheckLatent(latent);
  Rng search_rng = rng.Derive({0});
  Rng noise_rng = rng.Derive({1});
  const Search search = FindSnippet(Feature(latent), search_rng);
  const int n = num_dofs_;
  const Eigen::VectorXd next = Step(latent, search, noise_rng);
  Eigen::VectorXd out(LatentDim());
  out.head(n) = next;
  out.segment(n, n) = body::BodyPose(model_, next).Minus(body::BodyPose(model_, latent.head(n)));
  for (int k = 2; k < window_; ++k) out.segment(n * k, n) = latent.segment(n * (k - 1), n);
  return out;
}

Eigen::VectorXd ExampleBased::Diffuse(const Eigen::VectorXd& latent,
                                      const Eigen::VectorXd& dof_scales, Rng& rng) const {
  CheckDiffuseArguments(latent, dof_scales, num_dofs_);
  const int n = num_dofs_;
  Eigen::VectorXd step(n);
  for (int i = 0; i < n; ++i) step[i] = dof_scales[i] * examples_->step_spread[i] * rng.Normal();
  Eigen::VectorXd out = latent;
  out.head(n) = body::BodyPose(model_, latent.head(n)).Plus(step).values();
  for (int j = 0; j < n; ++j) {
    if (dof_scales[j] != 0 && model_->dof(j).type != body::DofType::kRotationVector)
      out[j] = Reflect(out[j], lower_[j], upper_[j]);
    if (dof_scales[j] == 0 && model_->dof(j).type != body::DofType::kRotationVector)
      out[j] = latent[j];
  }
  // Plus round-trips the rotation vector through Exp/Log; an unmoved rotation keeps its bits.
  if (dof_scales.segment<3>(rotation_).isZero())
    out.segment<3>(rotation_) = latent.segment<3>(rotation_);
  return out;
}

}  // namespace conetrack::prior
