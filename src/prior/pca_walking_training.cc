// Training of the PCA walking model (pca_walking.h): gait-cycle segmentation,
// resampling, PCA, and the model's checks.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "conetrack/core/error.h"
#include "conetrack/prior/pca_walking.h"

namespace conetrack::prior {
namespace {

bool Finite(double x) { return std::isfinite(x); }

void Require(bool ok, const std::string& message) {
  if (!ok) throw InputError(message);
}

// The joint DOFs of `model`: every DOF not on the root part.
std::vector<int> JointDofs(const body::BodyModel& model) {
  std::vector<int> out;
  for (int i = 0; i < model.NumDofs(); ++i)
    if (model.part(model.dof(i).part).parent >= 0) out.push_back(i);
  return out;
}

void CheckTrial(const body::BodyModel& model, const MotionTrial& trial) {
  Require(Finite(trial.fps) && trial.fps > 0,
          fmt::format("walking prior training: trial '{}' has fps {} (must be > 0)", trial.name,
                      trial.fps));
  for (int f = 0; f < trial.NumFrames(); ++f) {
    const Eigen::VectorXd& q = trial.poses[f];
    Require(q.size() == model.NumDofs(),
            fmt::format("walking prior training: trial '{}' frame {} has {} DOFs, the body model "
                        "'{}' has {} (another DOF layout)",
                        trial.name, f, q.size(), model.name(), model.NumDofs()));
    Require(q.allFinite(), fmt::format("walking prior training: trial '{}' frame {} is not finite",
                                       trial.name, f));
  }
}

}  // namespace

void PeriodicCubicWeights(double phase, int phase_samples, int index[4], double weight[4]) {
  CONETRACK_CHECK(phase_samples >= 4 && std::isfinite(phase), "bad phase {} or P {}", phase,
                  phase_samples);
  const double s = (phase - std::floor(phase)) * phase_samples;
  const double base = std::floor(s);
  const double a = s - base;
  const int i1 = static_cast<int>(base) % phase_samples;
  for (int i = 0; i < 4; ++i) index[i] = (i1 - 1 + i + phase_samples) % phase_samples;
  const double a2 = a * a, a3 = a2 * a;
  weight[0] = 0.5 * (-a3 + 2 * a2 - a);
  weight[1] = 0.5 * (3 * a3 - 5 * a2 + 2);
  weight[2] = 0.5 * (-3 * a3 + 4 * a2 + a);
  weight[3] = 0.5 * (a3 - a2);
}

void PcaWalkingTrainOptions::VisitFields(OptionVisitor& v) {
  v.Integer("phase_samples", &phase_samples, Range::AtLeast(4), "Phase samples per cycle");
  v.Number("explained_variance", &explained_variance, Range::OpenClosed(0, 1),
           "Keep the fewest modes explaining this fraction of the variance");
  v.Integer("num_modes", &num_modes, Range::AtLeast(0),
            "Keep exactly this many modes (0: by explained_variance)");
  v.Number("fps", &fps, Range::Above(0), "Frame rate of the model (Hz)");
  TextField(v, "right_hip_dof", &right_hip_dof, "The right hip's flexion DOF (the phase marker)");
  TextField(v, "left_hip_dof", &left_hip_dof, "The left hip's flexion DOF (the phase marker)");
  v.Number("smoothing_s", &smoothing_s, Range::AtLeast(0),
           "Width of the moving average smoothing the marker (s)");
  v.Number("hysteresis", &hysteresis, Range::AtLeast(0),
           "Hysteresis of the crossing detector (rad)");
  v.Number("min_period_s", &min_period_s, Range::Above(0), "Shortest walking cycle (s)");
  v.Number("max_period_s", &max_period_s, Range::Above(0), "Longest walking cycle (s)");
  v.Number("min_amplitude", &min_amplitude, Range::AtLeast(0),
           "Least peak-to-peak range of the marker within a cycle (rad)");
  v.Integer("min_cycles", &min_cycles, Range::AtLeast(3), "Fewest cycles over all trials");
}

void PcaWalkingTrainOptions::Check() const {
  CheckFieldsOf(*this, "walking prior training options");
  if (right_hip_dof.empty() || left_hip_dof.empty())
    throw InputError("walking prior training options: right_hip_dof and left_hip_dof name DOFs");
  if (!(max_period_s >= min_period_s))
    throw InputError(fmt::format(
        "walking prior training options: max_period_s must be >= min_period_s (got {}, {})",
        max_period_s, min_period_s));
}

void PcaWalkingModel::Check() const {
  const auto fail = [](const std::string& what) {
    throw InputError(fmt::format("walking model: {}", what));
  };
  const int d = static_cast<int>(dof_names.size());
  const int j = NumCycleDofs();
  const int p = phase_samples;
  const int k = num_modes;
  if (d < 1) fail("dof_names is empty");
  if (j < 1) fail("cycle_dofs is empty");
  for (int i = 0; i < j; ++i) {
    if (cycle_dofs[i] < 0 || cycle_dofs[i] >= d || (i > 0 && cycle_dofs[i] <= cycle_dofs[i - 1]))
      fail(fmt::format("cycle_dofs must be increasing indices into the {} DOFs (got {})", d,
                       fmt::join(cycle_dofs, ", ")));
  }
  if (p < 4) fail(fmt::format("phase_samples must be >= 4 (got {})", p));
  if (k < 1) fail(fmt::format("num_modes must be >= 1 (got {})", k));
  if (mean.rows() != p || mean.cols() != j)
    fail(fmt::format("mean is {} x {}, expected P x J = {} x {}", mean.rows(), mean.cols(), p, j));
  if (modes.rows() != static_cast<Eigen::Index>(p) * j || modes.cols() != k)
    fail(fmt::format("modes is {} x {}, expected P J x k = {} x {}", modes.rows(), modes.cols(),
                     p * j, k));
  if (mode_sd.size() != k)
    fail(fmt::format("mode_sd has {} entries, expected k = {}", mode_sd.size(), k));
  if (explained_variance.size() < k)
    fail(fmt::format("explained_variance has {} entries, fewer than k = {}",
                     explained_variance.size(), k));
  if (residual_sd.size() != j)
    fail(fmt::format("residual_sd has {} entries, expected J = {}", residual_sd.size(), j));
  if (!mean.allFinite() || !modes.allFinite() || !mode_sd.allFinite() ||
      !explained_variance.allFinite() || !residual_sd.allFinite())
    fail("mean, modes, mode_sd, explained_variance and residual_sd must be finite");
  if ((mode_sd.array() <= 0).any()) fail("mode_sd must be > 0");
  if ((residual_sd.array() < 0).any()) fail("residual_sd must be >= 0");
  if ((explained_variance.array() < 0).any() || (explained_variance.array() > 1).any() ||
      std::abs(explained_variance.sum() - 1.0) > 1e-6)
    fail(fmt::format("explained_variance must be fractions in [0, 1] that sum to 1 (sum {})",
                     explained_variance.sum()));
  const double orthonormality =
      (modes.transpose() * modes - Eigen::MatrixXd::Identity(k, k)).lpNorm<Eigen::Infinity>();
  if (orthonormality > 1e-8)
    fail(fmt::format("modes are not orthonormal (|U^T U - I| = {:.3g})", orthonormality));
  if (!(Finite(fps) && fps > 0)) fail(fmt::format("fps must be > 0 (got {})", fps));
  if (!(Finite(speed_min) && Finite(speed_max) && Finite(speed_mean) && Finite(speed_sd) &&
        speed_min > 0 && speed_min <= speed_mean && speed_mean <= speed_max && speed_sd >= 0 &&
        speed_max < 0.5))
    fail(
        fmt::format("phase speeds must satisfy 0 < min <= mean <= max < 0.5, sd >= 0 (got min "
                    "{}, mean {}, max {}, sd {})",
                    speed_min, speed_mean, speed_max, speed_sd));
  if (trial_names.size() != cycles_per_trial.size())
    fail(fmt::format("{} trial names but {} cycle counts", trial_names.size(),
                     cycles_per_trial.size()));
}

GaitCycles SegmentGaitCycles(const body::BodyModel& model, const MotionTrial& trial,
                             const PcaWalkingTrainOptions& options) {
  options.Check();
  CheckTrial(model, trial);
  const int right = model.RequireDof(options.right_hip_dof);
  const int left = model.RequireDof(options.left_hip_dof);
  const int n = trial.NumFrames();
  GaitCycles out;
  if (n < 3) return out;
  std::vector<double> marker(n), smooth(n);
  for (int f = 0; f < n; ++f) marker[f] = trial.poses[f][right] - trial.poses[f][left];
  const int half = static_cast<int>(std::lround(0.5 * options.smoothing_s * trial.fps));
  for (int f = 0; f < n; ++f) {
    const int lo = std::max(0, f - half), hi = std::min(n - 1, f + half);
    double sum = 0;
    for (int g = lo; g <= hi; ++g) sum += marker[g];
    smooth[f] = sum / (hi - lo + 1);
  }
  // Upward zero crossings, each after the marker went below -hysteresis.
  std::vector<double> crossings;
  bool armed = smooth[0] < -options.hysteresis;
  for (int f = 1; f < n; ++f) {
    if (armed && smooth[f - 1] < 0 && smooth[f] >= 0) {
      crossings.push_back(f - 1 + (-smooth[f - 1]) / (smooth[f] - smooth[f - 1]));
      armed = false;
    }
    if (smooth[f] < -options.hysteresis) armed = true;
  }
  for (size_t i = 1; i < crossings.size(); ++i) {
    const double start = crossings[i - 1], end = crossings[i];
    const double period_s = (end - start) / trial.fps;
    double lo = smooth[static_cast<int>(std::ceil(start))], hi = lo;
    for (int f = static_cast<int>(std::ceil(start)); f <= static_cast<int>(std::floor(end)); ++f) {
      lo = std::min(lo, smooth[f]);
      hi = std::max(hi, smooth[f]);
    }
    if (period_s < options.min_period_s || period_s > options.max_period_s ||
        hi - lo < options.min_amplitude) {
      ++out.rejected;
      continue;
    }
    out.start.push_back(start);
    out.end.push_back(end);
  }
  return out;
}

Eigen::VectorXd ResampleCycle(const MotionTrial& trial, const std::vector<int>& cycle_dofs,
                              double start, double end, int phase_samples) {
  const int n = trial.NumFrames();
  CONETRACK_CHECK(start >= 0 && end > start && end <= n - 1 && phase_samples >= 1,
                  "cycle [{}, {}) outside the {} frames of '{}'", start, end, n, trial.name);
  const int j = static_cast<int>(cycle_dofs.size());
  Eigen::VectorXd v(static_cast<Eigen::Index>(phase_samples) * j);
  for (int p = 0; p < phase_samples; ++p) {
    const double t = start + (end - start) * p / phase_samples;
    const int f0 = std::min(static_cast<int>(std::floor(t)), n - 1);
    const int f1 = std::min(f0 + 1, n - 1);
    const double a = t - f0;
    for (int i = 0; i < j; ++i) {
      const int dof = cycle_dofs[i];
      v[p * j + i] = (1 - a) * trial.poses[f0][dof] + a * trial.poses[f1][dof];
    }
  }
  return v;
}

PcaWalkingModel TrainPcaWalking(const body::BodyModel& model,
                                const std::vector<MotionTrial>& trials,
                                const PcaWalkingTrainOptions& options) {
  options.Check();
  for (const MotionTrial& trial : trials) CheckTrial(model, trial);
  PcaWalkingModel out;
  out.dof_names = model.DofNames();
  out.cycle_dofs = JointDofs(model);
  out.phase_samples = options.phase_samples;
  out.fps = options.fps;
  const int p = options.phase_samples;
  const int j = out.NumCycleDofs();
  Require(j > 0,
          fmt::format("walking prior training: body model '{}' has no joint DOFs", model.name()));

  struct Cycle {
    int trial;
    double start, end;
  };
  std::vector<Cycle> cycles;
  std::vector<Eigen::VectorXd> vectors;
  std::vector<int> rejected;
  for (size_t t = 0; t < trials.size(); ++t) {
    const GaitCycles found = SegmentGaitCycles(model, trials[t], options);
    out.trial_names.push_back(trials[t].name);
    out.cycles_per_trial.push_back(static_cast<int>(found.start.size()));
    rejected.push_back(found.rejected);
    for (size_t c = 0; c < found.start.size(); ++c) {
      cycles.push_back({static_cast<int>(t), found.start[c], found.end[c]});
      vectors.push_back(ResampleCycle(trials[t], out.cycle_dofs, found.start[c], found.end[c], p));
    }
  }
  const int n = static_cast<int>(cycles.size());
  if (n < options.min_cycles) {
    std::vector<std::string> per_trial;
    for (size_t t = 0; t < trials.size(); ++t)
      per_trial.push_back(fmt::format("{}: {} kept, {} rejected", trials[t].name,
                                      out.cycles_per_trial[t], rejected[t]));
    throw InputError(fmt::format(
        "walking prior training: {} gait cycles found in {} trials, need at least {} (periods "
        "{}-{} s, marker range >= {} rad){}{}",
        n, trials.size(), options.min_cycles, options.min_period_s, options.max_period_s,
        options.min_amplitude, per_trial.empty() ? "" : "; ", fmt::join(per_trial, "; ")));
  }

  // PCA of the cycle vectors.
  const Eigen::Index dim = static_cast<Eigen::Index>(p) * j;
  Eigen::MatrixXd data(n, dim);
  for (int c = 0; c < n; ++c) data.row(c) = vectors[c].transpose();
  const Eigen::VectorXd mean = data.colwise().mean().transpose();
  data.rowwise() -= mean.transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(data, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const int components = static_cast<int>(std::min<Eigen::Index>(n - 1, dim));
  const double total = s.head(components).squaredNorm();
  Require(total > 0, "walking prior training: the gait cycles are all identical (no variance)");
  out.explained_variance = s.head(components).array().square() / total;
  int k = options.num_modes;
  if (k > components)
    throw InputError(
        fmt::format("walking prior training: num_modes = {} but {} cycles give only "
                    "{} components",
                    k, n, components));
  if (k == 0) {
    double cumulative = 0;
    while (k < components && cumulative < options.explained_variance - 1e-12)
      cumulative += out.explained_variance[k++];
  }
  out.num_modes = k;
  out.modes = svd.matrixV().leftCols(k);
  for (int m = 0; m < k; ++m) {  // a fixed sign: the largest entry positive
    Eigen::Index at;
    out.modes.col(m).cwiseAbs().maxCoeff(&at);
    if (out.modes(at, m) < 0) out.modes.col(m) *= -1;
  }
  out.mode_sd = s.head(k) / std::sqrt(static_cast<double>(n - 1));
  Require((out.mode_sd.array() > 1e-12).all(),
          fmt::format("walking prior training: a kept component of the {} has no variance "
                      "(num_modes {} is more than the cycles vary in)",
                      k, options.num_modes));
  out.mean =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          mean.data(), p, j);

  // Phase speeds, cycles/frame at the model's fps.
  Eigen::VectorXd speeds(n);
  for (int c = 0; c < n; ++c)
    speeds[c] = trials[cycles[c].trial].fps / ((cycles[c].end - cycles[c].start) * options.fps);
  out.speed_mean = speeds.mean();
  out.speed_sd = n > 1 ? std::sqrt((speeds.array() - out.speed_mean).square().sum() / (n - 1)) : 0;
  out.speed_min = speeds.minCoeff();
  out.speed_max = speeds.maxCoeff();

  // Residual of every frame of a kept cycle about its own k-mode cycle.
  Eigen::VectorXd sum_sq = Eigen::VectorXd::Zero(j);
  Eigen::VectorXd reconstruction_rms(n);
  int frames = 0;
  for (int c = 0; c < n; ++c) {
    const Eigen::VectorXd coefficients = out.modes.transpose() * (vectors[c] - mean);
    const Eigen::VectorXd cycle = mean + out.modes * coefficients;
    reconstruction_rms[c] = std::sqrt((cycle - vectors[c]).squaredNorm() / dim);
    const MotionTrial& trial = trials[cycles[c].trial];
    for (int f = static_cast<int>(std::ceil(cycles[c].start)); f < cycles[c].end; ++f) {
      int index[4];
      double weight[4];
      PeriodicCubicWeights((f - cycles[c].start) / (cycles[c].end - cycles[c].start), p, index,
                           weight);
      for (int i = 0; i < j; ++i) {
        double value = 0;
        for (int w = 0; w < 4; ++w) value += weight[w] * cycle[index[w] * j + i];
        const double e = trial.poses[f][out.cycle_dofs[i]] - value;
        sum_sq[i] += e * e;
      }
      ++frames;
    }
  }
  out.residual_sd = (sum_sq / std::max(frames, 1)).cwiseSqrt();

  nlohmann::json manifest;
  manifest["trials"] = nlohmann::json::array();
  for (size_t t = 0; t < trials.size(); ++t) {
    manifest["trials"].push_back({{"name", trials[t].name},
                                  {"motion_type", trials[t].motion_type},
                                  {"fps", trials[t].fps},
                                  {"frames", trials[t].NumFrames()},
                                  {"cycles", out.cycles_per_trial[t]},
                                  {"rejected_cycles", rejected[t]}});
  }
  manifest["options"] = {{"phase_samples", options.phase_samples},
                         {"explained_variance", options.explained_variance},
                         {"num_modes", options.num_modes},
                         {"fps", options.fps},
                         {"phase_marker", options.right_hip_dof + " - " + options.left_hip_dof},
                         {"smoothing_s", options.smoothing_s},
                         {"hysteresis", options.hysteresis},
                         {"min_period_s", options.min_period_s},
                         {"max_period_s", options.max_period_s},
                         {"min_amplitude", options.min_amplitude},
                         {"min_cycles", options.min_cycles}};
  std::vector<double> cumulative(components);
  std::partial_sum(out.explained_variance.data(), out.explained_variance.data() + components,
                   cumulative.begin());
  manifest["figures"] = {
      {"cycles", n},
      {"frames_in_cycles", frames},
      {"num_modes", k},
      {"explained_variance_kept", cumulative[k - 1]},
      {"cumulative_explained_variance", cumulative},
      {"speed_mean", out.speed_mean},
      {"speed_sd", out.speed_sd},
      {"speed_min", out.speed_min},
      {"speed_max", out.speed_max},
      {"period_mean_s", 1.0 / (out.speed_mean * options.fps)},
      {"cycle_reconstruction_rms_mean_rad", reconstruction_rms.mean()},
      {"cycle_reconstruction_rms_max_rad", reconstruction_rms.maxCoeff()},
      {"residual_sd_rad", std::vector<double>(out.residual_sd.data(), out.residual_sd.data() + j)}};
  out.manifest_json = manifest.dump();
  out.Check();
  return out;
}

}  // namespace conetrack::prior
