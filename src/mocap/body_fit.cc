#include "conetrack/mocap/body_fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

#include "conetrack/body/body_pose.h"
#include "conetrack/core/error.h"

namespace conetrack::mocap {
namespace {

// kJointNames indices.
enum Joint {
  kPelvis,
  kThorax,
  kHead,
  kLeftShoulder,
  kLeftElbow,
  kLeftWrist,
  kRightShoulder,
  kRightElbow,
  kRightWrist,
  kLeftHip,
  kLeftKnee,
  kLeftAnkle,
  kRightHip,
  kRightKnee,
  kRightAnkle
};

double Median(std::vector<double> v) {
  const size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + n / 2, v.end());
  const double upper = v[n / 2];
  if (n % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + n / 2));
}

double MedianOver(const std::vector<body::Joints3d>& frames,
                  const std::function<double(const body::Joints3d&)>& f) {
  std::vector<double> values;
  values.reserve(frames.size());
  for (const body::Joints3d& j : frames) values.push_back(f(j));
  return Median(std::move(values));
}

double Distance(const body::Joints3d& j, int a, int b) { return (j.col(a) - j.col(b)).norm(); }

bool Near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double scale) {
  return (a - b).norm() <= 1e-9 * std::max(1.0, scale);
}

// Sets part `i`'s length, moving the joints and child joints that sat at its
// distal end along with it.
void SetLength(body::BodyModel::Spec* spec, int i, double length) {
  body::Part& part = spec->parts[i];
  const Eigen::Vector3d old_end = part.length * part.direction;
  const Eigen::Vector3d new_end = length * part.direction;
  for (body::NamedJoint& j : spec->joints)
    if (j.part == i && Near(j.in_part, old_end, part.length)) j.in_part = new_end;
  for (body::Part& child : spec->parts)
    if (child.parent == i && Near(child.offset, old_end, part.length)) child.offset = new_end;
  part.length = length;
}

const body::NamedJoint& JointOf(const body::BodyModel::Spec& spec, int joint) {
  for (const body::NamedJoint& j : spec.joints)
    if (j.name == body::kJointNames[joint]) return j;
  throw InputError(fmt::format("body model has no joint '{}'", body::kJointNames[joint]));
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw InputError("cannot fit the body model's dimensions: " + what);
}

// The part whose proximal end is `joint`, checked to be a child of `parent`.
int ProximalPart(const body::BodyModel::Spec& spec, int joint, int parent) {
  const body::NamedJoint& j = JointOf(spec, joint);
  Require(j.in_part.norm() < 1e-9, fmt::format("joint '{}' is not at the proximal end of part '{}'",
                                               j.name, spec.parts[j.part].name));
  Require(spec.parts[j.part].parent == parent,
          fmt::format("joint '{}' is on part '{}', not on a child of part '{}'", j.name,
                      spec.parts[j.part].name, spec.parts[parent].name));
  return j.part;
}

void RequireDistal(const body::BodyModel::Spec& spec, int joint, int part) {
  const body::NamedJoint& j = JointOf(spec, joint);
  const body::Part& p = spec.parts[part];
  Require(j.part == part && Near(j.in_part, p.length * p.direction, p.length),
          fmt::format("joint '{}' is not at the distal end of part '{}'", j.name, p.name));
}

void FitLimb(body::BodyModel::Spec* spec, int proximal, int middle, int distal, double upper_mm,
             double lower_mm) {
  const int upper = ProximalPart(*spec, proximal, 0);
  const int lower = ProximalPart(*spec, middle, upper);
  Require(Near(spec->parts[lower].offset, spec->parts[upper].length * spec->parts[upper].direction,
               spec->parts[upper].length),
          fmt::format("part '{}' does not start at the distal end of '{}'", spec->parts[lower].name,
                      spec->parts[upper].name));
  RequireDistal(*spec, distal, lower);
  SetLength(spec, upper, upper_mm);
  SetLength(spec, lower, lower_mm);
}

// The root-frame offset of a shoulder or hip.
void SetRootOffset(body::BodyModel::Spec* spec, int joint, const Eigen::Vector3d& offset_mm) {
  body::Part& part = spec->parts[ProximalPart(*spec, joint, 0)];
  Require(part.offset.x() * offset_mm.x() > 0,
          fmt::format("part '{}' is on the other side (x = {} mm) from its joint in the mocap",
                      part.name, part.offset.x()));
  part.offset = offset_mm;
}

// The torso frame of body_fit.h (columns x right, y forward, z up) from the
// targets; identity if the hips or the thorax coincide with the pelvis.
Eigen::Matrix3d TorsoFrame(const body::Joints3d& j) {
  Eigen::Matrix3d B = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d right = j.col(kRightHip) - j.col(kLeftHip);
  if (right.norm() < 1e-9) return B;
  const Eigen::Vector3d x = right.normalized();
  const Eigen::Vector3d up = j.col(kThorax) - j.col(kPelvis);
  const Eigen::Vector3d z = up - up.dot(x) * x;
  if (z.norm() < 1e-9) return B;
  B.col(0) = x;
  B.col(2) = z.normalized();
  B.col(1) = B.col(2).cross(x);
  return B;
}

Eigen::Vector3d MedianInTorsoFrame(const std::vector<body::Joints3d>& frames, int joint) {
  Eigen::Vector3d out;
  std::array<std::vector<double>, 3> values;
  for (const body::Joints3d& j : frames) {
    const Eigen::Vector3d local = TorsoFrame(j).transpose() * (j.col(joint) - j.col(kPelvis));
    for (int c = 0; c < 3; ++c) values[c].push_back(local[c]);
  }
  for (int c = 0; c < 3; ++c) out[c] = Median(std::move(values[c]));
  return out;
}

}  // namespace

std::vector<std::pair<std::string, double>> BodyDimensions::Named() const {
  return {{"pelvis_to_thorax_mm", pelvis_to_thorax_mm},
          {"left_shoulder_x_mm", left_shoulder_mm.x()},
          {"left_shoulder_y_mm", left_shoulder_mm.y()},
          {"left_shoulder_z_mm", left_shoulder_mm.z()},
          {"right_shoulder_x_mm", right_shoulder_mm.x()},
          {"right_shoulder_y_mm", right_shoulder_mm.y()},
          {"right_shoulder_z_mm", right_shoulder_mm.z()},
          {"hip_half_width_mm", hip_half_width_mm},
          {"neck_to_head_top_mm", neck_to_head_top_mm},
          {"left_upper_arm_mm", left_upper_arm_mm},
          {"right_upper_arm_mm", right_upper_arm_mm},
          {"left_forearm_mm", left_forearm_mm},
          {"right_forearm_mm", right_forearm_mm},
          {"left_thigh_mm", left_thigh_mm},
          {"right_thigh_mm", right_thigh_mm},
          {"left_shin_mm", left_shin_mm},
          {"right_shin_mm", right_shin_mm},
          {"scale", scale}};
}

BodyDimensions MeasureBody(const std::vector<body::Joints3d>& frames) {
  if (frames.empty()) throw InputError("cannot measure a body on no frames");
  BodyDimensions d;
  const auto segment = [&](int a, int b) {
    return MedianOver(frames, [=](const body::Joints3d& j) { return Distance(j, a, b); });
  };
  d.pelvis_to_thorax_mm = segment(kPelvis, kThorax);
  d.neck_to_head_top_mm = segment(kThorax, kHead);
  d.hip_half_width_mm = segment(kLeftHip, kRightHip) / 2;
  d.left_shoulder_mm = MedianInTorsoFrame(frames, kLeftShoulder);
  d.right_shoulder_mm = MedianInTorsoFrame(frames, kRightShoulder);
  d.left_upper_arm_mm = segment(kLeftShoulder, kLeftElbow);
  d.right_upper_arm_mm = segment(kRightShoulder, kRightElbow);
  d.left_forearm_mm = segment(kLeftElbow, kLeftWrist);
  d.right_forearm_mm = segment(kRightElbow, kRightWrist);
  d.left_thigh_mm = segment(kLeftHip, kLeftKnee);
  d.right_thigh_mm = segment(kRightHip, kRightKnee);
  d.left_shin_mm = segment(kLeftKnee, kLeftAnkle);
  d.right_shin_mm = segment(kRightKnee, kRightAnkle);
  for (const auto& [name, value] : d.Named()) {
    // Shoulder coordinates may be negative (left x, or behind the pelvis).
    const bool signed_value = name.find("shoulder") != std::string::npos;
    if (!std::isfinite(value) || (!signed_value && !(value > 0)))
      throw InputError(fmt::format(
          "body dimension {} comes out as {} mm from the mocap points (coincident points?)", name,
          value));
  }
  if (!(d.left_shoulder_mm.x() < 0) || !(d.right_shoulder_mm.x() > 0))
    throw InputError(fmt::format(
        "the mocap's left shoulder is not on the body's left of the right one (torso-frame x "
        "{:.1f} and {:.1f} mm): left and right swapped?",
        d.left_shoulder_mm.x(), d.right_shoulder_mm.x()));
  return d;
}

BodyDimensions ModelDimensions(const body::BodyModel& model) {
  auto shared = std::make_shared<const body::BodyModel>(model);
  return MeasureBody({body::JointPositions(body::BodyPose(shared))});
}

double SizeRatio(const BodyDimensions& dims, const BodyDimensions& reference) {
  const auto sum = [](const BodyDimensions& d) {
    return d.pelvis_to_thorax_mm + d.left_shoulder_mm.norm() + d.right_shoulder_mm.norm() +
           d.hip_half_width_mm + d.neck_to_head_top_mm + d.left_upper_arm_mm +
           d.right_upper_arm_mm + d.left_forearm_mm + d.right_forearm_mm + d.left_thigh_mm +
           d.right_thigh_mm + d.left_shin_mm + d.right_shin_mm;
  };
  return sum(dims) / sum(reference);
}

body::BodyModel FitBodyModel(const body::BodyModel& model, const BodyDimensions& dims) {
  if (!(dims.scale > 0) || !std::isfinite(dims.scale))
    throw InputError(fmt::format("body scale must be > 0 (got {})", dims.scale));
  const body::BodyModel scaled = model.Scaled(dims.scale);
  body::BodyModel::Spec spec{scaled.name(), scaled.parts(), scaled.dofs(), scaled.joints()};

  const body::NamedJoint& pelvis = JointOf(spec, kPelvis);
  Require(pelvis.part == 0 && pelvis.in_part.norm() < 1e-9,
          "the pelvis is not the origin of the root part");
  Require(Near(spec.parts[0].direction, Eigen::Vector3d::UnitZ(), 1.0),
          "the root part's axis is not +z");
  RequireDistal(spec, kThorax, 0);
  const int head = JointOf(spec, kHead).part;
  Require(spec.parts[head].parent == 0 &&
              Near(spec.parts[head].offset, spec.parts[0].length * spec.parts[0].direction,
                   spec.parts[0].length),
          "the head part does not start at the thorax joint");
  RequireDistal(spec, kHead, head);

  SetLength(&spec, 0, dims.pelvis_to_thorax_mm);
  SetLength(&spec, head, dims.neck_to_head_top_mm);
  SetRootOffset(&spec, kLeftShoulder, dims.left_shoulder_mm);
  SetRootOffset(&spec, kRightShoulder, dims.right_shoulder_mm);
  // The pelvis is the hips' midpoint (retarget.h): the hips are on the x axis.
  SetRootOffset(&spec, kLeftHip, Eigen::Vector3d(-dims.hip_half_width_mm, 0, 0));
  SetRootOffset(&spec, kRightHip, Eigen::Vector3d(dims.hip_half_width_mm, 0, 0));
  FitLimb(&spec, kLeftShoulder, kLeftElbow, kLeftWrist, dims.left_upper_arm_mm,
          dims.left_forearm_mm);
  FitLimb(&spec, kRightShoulder, kRightElbow, kRightWrist, dims.right_upper_arm_mm,
          dims.right_forearm_mm);
  FitLimb(&spec, kLeftHip, kLeftKnee, kLeftAnkle, dims.left_thigh_mm, dims.left_shin_mm);
  FitLimb(&spec, kRightHip, kRightKnee, kRightAnkle, dims.right_thigh_mm, dims.right_shin_mm);
  return body::BodyModel::Create(std::move(spec));
}

}  // namespace conetrack::mocap
