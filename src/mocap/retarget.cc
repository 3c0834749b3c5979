#include "conetrack/mocap/retarget.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "conetrack/core/error.h"

namespace conetrack::mocap {
namespace {

CorrespondenceTable AsfTable() {
  return {{{"lhipjoint", "rhipjoint"},
           {"thorax"},
           {"head"},
           {"lclavicle"},
           {"lhumerus"},
           {"lradius"},
           {"rclavicle"},
           {"rhumerus"},
           {"rradius"},
           {"lhipjoint"},
           {"lfemur"},
           {"ltibia"},
           {"rhipjoint"},
           {"rfemur"},
           {"rtibia"}}};
}

CorrespondenceTable BvhTable() {
  return {{{"LeftUpLeg", "RightUpLeg"},
           {"Spine1"},
           {"Head_end"},
           {"LeftArm"},
           {"LeftForeArm"},
           {"LeftHand"},
           {"RightArm"},
           {"RightForeArm"},
           {"RightHand"},
           {"LeftUpLeg"},
           {"LeftLeg"},
           {"LeftFoot"},
           {"RightUpLeg"},
           {"RightLeg"},
           {"RightFoot"}}};
}

double MaxJointResidual(const body::Joints3d& a, const body::Joints3d& b) {
  return (a - b).colwise().norm().maxCoeff();
}

}  // namespace

const CorrespondenceTable& Correspondence(SkeletonFamily family) {
  static const CorrespondenceTable asf = AsfTable();
  static const CorrespondenceTable bvh = BvhTable();
  return family == SkeletonFamily::kCmuAsf ? asf : bvh;
}

std::string FamilyName(SkeletonFamily family) {
  return family == SkeletonFamily::kCmuAsf ? "cmu_asf" : "cmu_bvh";
}

std::vector<body::Joints3d> MapJoints(const JointTrajectories& motion) {
  if (motion.frames.empty()) throw InputError(motion.source, 0, "the motion has no frames");
  const CorrespondenceTable& table = Correspondence(motion.family);
  std::array<std::vector<int>, body::kNumJoints> sources;
  for (int j = 0; j < body::kNumJoints; ++j) {
    for (const std::string& name : table[j]) {
      const int index = motion.Index(name);
      if (index < 0)
        throw InputError(motion.source, 0,
                         fmt::format("the {} skeleton has no point '{}' (needed for the body's {})",
                                     FamilyName(motion.family), name, body::kJointNames[j]));
      sources[j].push_back(index);
    }
  }
  std::vector<body::Joints3d> targets(motion.frames.size());
  for (size_t f = 0; f < motion.frames.size(); ++f) {
    const Eigen::Matrix3Xd& points = motion.frames[f];
    CONETRACK_CHECK(points.cols() == motion.NumJoints(), "frame {} has {} points, the motion {}", f,
                    points.cols(), motion.NumJoints());
    for (int j = 0; j < body::kNumJoints; ++j) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int index : sources[j]) sum += points.col(index);
      targets[f].col(j) = sum / static_cast<double>(sources[j].size());
    }
  }
  return targets;
}

JointTrajectories Resample(const JointTrajectories& motion, double fps) {
  if (!(fps > 0) || !std::isfinite(fps))
    throw InputError(fmt::format("output frame rate must be > 0 Hz (got {})", fps));
  if (motion.frames.empty()) throw InputError(motion.source, 0, "the motion has no frames");
  if (!(motion.fps > 0))
    throw InputError(motion.source, 0, fmt::format("the motion's frame rate is {} Hz", motion.fps));
  if (fps == motion.fps) return motion;
  JointTrajectories out = motion;
  out.fps = fps;
  out.frames.clear();
  const double ratio = motion.fps / fps;  // input frames per output frame
  const int last = motion.NumFrames() - 1;
  // Tolerance so that exact multiples (i * 4.0) are not lost to rounding.
  const int count = static_cast<int>(std::floor(last / ratio + 1e-9)) + 1;
  for (int i = 0; i < count; ++i) {
    const double s = i * ratio;
    int k = static_cast<int>(std::floor(s + 1e-9));
    k = std::min(k, last);
    const double a = std::max(0.0, s - k);
    if (a < 1e-9 || k == last) {
      out.frames.push_back(motion.frames[k]);
    } else {
      out.frames.push_back((1.0 - a) * motion.frames[k] + a * motion.frames[k + 1]);
    }
  }
  return out;
}

void RetargetOptions::VisitFields(OptionVisitor& v) {
  v.Number("output_fps", &output_fps, Range::AtLeast(0), "Output frame rate (Hz); 0 = the input's");
  v.Text(
      "fit_body", "Fit the body's dimensions to the subject (true) or keep the model's (false)",
      [this] { return std::string(fit_body ? "true" : "false"); },
      [this](const std::string& text) {
        if (text != "true" && text != "false")
          throw InputError(fmt::format("fit_body must be true or false (got '{}')", text));
        fit_body = text == "true";
      });
  v.Number("restart_threshold_mm", &restart_threshold_mm, Range::Above(0),
           "Largest joint residual (mm) after a warm-started solve above which restarts are tried");
  v.Section("solver", "The per-frame IK solver", FieldsOf(solver), "IK options");
}

void RetargetOptions::Check() const {
  CheckFieldsOf(*this, "retarget options");
  solver.Check();
}

RetargetResult Retarget(const JointTrajectories& motion, const body::BodyModel& model,
                        const RetargetOptions& options,
                        const std::function<void(int frames_done)>& on_frame) {
  options.Check();
  RetargetResult result;
  result.input_fps = motion.fps;
  result.input_frames = motion.NumFrames();
  const std::vector<body::Joints3d> all_targets = MapJoints(motion);
  if (options.fit_body) {
    result.dimensions = MeasureBody(all_targets);
    result.dimensions.scale = SizeRatio(result.dimensions, ModelDimensions(model));
    result.model = std::make_shared<const body::BodyModel>(FitBodyModel(model, result.dimensions));
  } else {
    result.model = std::make_shared<const body::BodyModel>(model);
    result.dimensions = ModelDimensions(model);
  }
  const double fps = options.output_fps > 0 ? options.output_fps : motion.fps;
  result.fps = fps;
  result.targets = fps == motion.fps ? all_targets : MapJoints(Resample(motion, fps));

  const PoseSolver solver(result.model, options.solver);
  const int n = static_cast<int>(result.targets.size());
  result.poses.reserve(n);
  result.joints.reserve(n);
  result.residual_mm.resize(n, body::kNumJoints);

  // The best of the restarts: each restart pose's limbs under the torso
  // aligned with these targets (and `warm`'s limbs likewise, if given).
  const auto restart = [&](const body::Joints3d& targets, const body::BodyPose* warm,
                           const body::BodyPose* previous) {
    PoseSolver::Solution best{
        body::BodyPose(result.model), {}, std::numeric_limits<double>::infinity(), 0};
    std::vector<body::BodyPose> starts;
    for (const body::BodyPose& limbs : solver.restart_poses())
      starts.push_back(solver.InitialPose(targets, &limbs));
    if (warm) starts.push_back(solver.InitialPose(targets, warm));
    for (const body::BodyPose& start : starts) {
      PoseSolver::Solution s = solver.Solve(targets, start, previous);
      if (s.cost < best.cost) best = std::move(s);
    }
    return best;
  };

  for (int f = 0; f < n; ++f) {
    const body::Joints3d& targets = result.targets[f];
    PoseSolver::Solution solution{body::BodyPose(result.model), {}, 0.0, 0};
    if (f == 0) {
      solution = restart(targets, nullptr, nullptr);
    } else {
      const body::BodyPose& previous = result.poses.back();
      solution = solver.Solve(targets, previous, &previous);
      if (MaxJointResidual(solution.joints, targets) > options.restart_threshold_mm) {
        ++result.restarts;
        PoseSolver::Solution other = restart(targets, &previous, &previous);
        if (other.cost < solution.cost) solution = std::move(other);
      }
    }
    result.residual_mm.row(f) = (solution.joints - targets).colwise().norm();
    result.poses.push_back(solution.pose);
    result.joints.push_back(solution.joints);
    if (on_frame) on_frame(f + 1);
  }

  for (int j = 0; j < body::kNumJoints; ++j) {
    result.per_joint[j].mean_mm = result.residual_mm.col(j).mean();
    result.per_joint[j].max_mm = result.residual_mm.col(j).maxCoeff();
  }
  result.overall.mean_mm = result.residual_mm.mean();
  result.overall.max_mm = result.residual_mm.maxCoeff();
  return result;
}

}  // namespace conetrack::mocap
