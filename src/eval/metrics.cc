#include "conetrack/eval/metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <unordered_map>

#include "conetrack/core/error.h"

namespace conetrack::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json Number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

nlohmann::json SummaryJson(const MetricSummary& s) {
  return {{"count", s.count},
          {"mean", Number(s.mean)},
          {"median", Number(s.median)},
          {"std", Number(s.std)},
          {"max", Number(s.max)}};
}

// "nan" for NaN, and "0" for -0 (a signed error that is exactly 0).
std::string CsvNumber(double x) {
  if (std::isnan(x)) return "nan";
  return fmt::format("{}", x == 0.0 ? 0.0 : x);
}

nlohmann::json PerJointJson(const Evaluation& evaluation) {
  nlohmann::json per_joint = nlohmann::json::object();
  for (int j = 0; j < body::kNumJoints; ++j)
    per_joint[std::string(body::kJointNames[j])] = {
        {"root_relative_mm", SummaryJson(evaluation.joint_root_relative_mm[j])},
        {"error_2d_px", SummaryJson(evaluation.joint_2d_px[j])}};
  return per_joint;
}

}  // namespace

void MetricsOptions::VisitFields(OptionVisitor& v) {
  v.Number("pck_threshold_mm", &pck_threshold_mm, Range::Above(0),
           "PCK3D: a joint is correct within this distance (mm)");
  v.Number("pck_threshold_px", &pck_threshold_px, Range::Above(0),
           "PCK2D: a joint is correct within this distance (px)");
  v.Number("failure_threshold_mm", &failure_threshold_mm, Range::Above(0),
           "A frame fails when the root-relative MPJPE exceeds this (mm)");
  v.Integer("failure_frames", &failure_frames, Range::AtLeast(1),
            "A track fails after this many failed frames in a row");
}

void MetricsOptions::Check() const { CheckFieldsOf(*this); }

int FirstFailure(const std::vector<double>& errors, double threshold_mm, int frames) {
  CONETRACK_CHECK(frames >= 1, "FirstFailure needs frames >= 1 (got {})", frames);
  int run = 0;
  for (int i = 0; i < static_cast<int>(errors.size()); ++i) {
    run = std::isfinite(errors[i]) && errors[i] > threshold_mm ? run + 1 : 0;
    if (run == frames) return i - frames + 1;
  }
  return -1;
}

FrameErrors ComputeFrameErrors(int64_t frame_index, const body::Joints3d& est3d,
                               const body::Joints3d& gt3d, const camera::Joints2d& est2d,
                               const camera::Joints2d& gt2d, const MetricsOptions& options,
                               const Eigen::Vector3d& camera_center_in_world) {
  constexpr int kJ = body::kNumJoints;
  FrameErrors e;
  e.frame_index = frame_index;
  double sum = 0, sum_rr = 0, sum_along = 0, sum_across = 0;
  int correct3d = 0;
  for (int j = 0; j < kJ; ++j) {
    const double d = (est3d.col(j) - gt3d.col(j)).norm();
    sum += d;
    if (d <= options.pck_threshold_mm) ++correct3d;
    const Eigen::Vector3d rr = (est3d.col(j) - est3d.col(0)) - (gt3d.col(j) - gt3d.col(0));
    e.joint_root_relative_mm[j] = rr.norm();
    sum_rr += e.joint_root_relative_mm[j];
    const Eigen::Vector3d ray = (gt3d.col(j) - camera_center_in_world).normalized();
    const double along = rr.dot(ray);
    sum_along += std::abs(along);
    sum_across += (rr - along * ray).norm();
  }
  e.mpjpe_mm = sum / kJ;
  e.mpjpe_root_relative_mm = sum_rr / kJ;
  e.rr_along_ray_mm = sum_along / kJ;
  e.rr_across_ray_mm = sum_across / kJ;
  e.root_depth_mm =
      (est3d.col(0) - gt3d.col(0)).dot((gt3d.col(0) - camera_center_in_world).normalized());
  e.pck3d = static_cast<double>(correct3d) / kJ;

  double sum2d = 0;
  int both_finite = 0, gt_finite = 0, correct2d = 0;
  for (int j = 0; j < kJ; ++j) {
    e.joint_2d_px[j] = kNaN;
    if (!gt2d.col(j).allFinite()) continue;
    ++gt_finite;
    if (!est2d.col(j).allFinite()) continue;
    ++both_finite;
    const double d = (est2d.col(j) - gt2d.col(j)).norm();
    e.joint_2d_px[j] = d;
    sum2d += d;
    if (d <= options.pck_threshold_px) ++correct2d;
  }
  e.error_2d_px = both_finite > 0 ? sum2d / both_finite : kNaN;
  e.pck2d = gt_finite > 0 ? static_cast<double>(correct2d) / gt_finite : kNaN;
  return e;
}

MetricSummary Summarize(const std::vector<double>& values) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  MetricSummary s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) {
    s.mean = s.median = s.std = s.max = kNaN;
    return s;
  }
  const double n = static_cast<double>(v.size());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / n;
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(ss / n);
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  s.median = v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  s.max = v.back();
  return s;
}

Evaluation Evaluate(const JointTrack& results, const JointTrack& gt, const MetricsOptions& options,
                    const std::string& results_name, const std::string& gt_name) {
  options.Check();
  for (const JointTrack* track : {&results, &gt})
    CONETRACK_CHECK(track->joints3d.size() == track->frame_indices.size() &&
                        track->joints2d.size() == track->frame_indices.size(),
                    "Evaluate: a JointTrack of {} frame indices, {} 3D and {} 2D joint sets",
                    track->frame_indices.size(), track->joints3d.size(), track->joints2d.size());
  if (!std::ranges::equal(results.dof_names, gt.dof_names)) {
    std::string detail =
        fmt::format("{} DOFs against {}", results.dof_names.size(), gt.dof_names.size());
    const size_t common = std::min(results.dof_names.size(), gt.dof_names.size());
    for (size_t i = 0; i < common; ++i)
      if (results.dof_names[i] != gt.dof_names[i]) {
        detail =
            fmt::format("DOF {} is '{}' against '{}'", i, results.dof_names[i], gt.dof_names[i]);
        break;
      }
    throw InputError(results_name, 0,
                     fmt::format("the DOF layout differs from that of the ground truth {} ({})",
                                 gt_name, detail));
  }
  const int n = static_cast<int>(results.frame_indices.size());
  const int m = static_cast<int>(gt.frame_indices.size());
  if (n != m && (results.complete || n > m))
    throw InputError(
        results_name, 0,
        fmt::format("{} frames, but the ground truth {} has {} frames", n, gt_name, m));

  std::unordered_map<int64_t, int> gt_row;
  for (int i = 0; i < m; ++i) gt_row.emplace(gt.frame_indices[i], i);
  std::unordered_map<int64_t, int> seen;
  Evaluation evaluation;
  evaluation.options = options;
  evaluation.results_complete = results.complete;
  evaluation.num_ground_truth_frames = m;
  for (int i = 0; i < n; ++i) {
    const int64_t index = results.frame_indices[i];
    const auto it = gt_row.find(index);
    if (it == gt_row.end())
      throw InputError(
          results_name, 0,
          fmt::format("frame {} (row {}) is not in the ground truth {}", index, i, gt_name));
    if (!seen.emplace(index, i).second)
      throw InputError(results_name, 0, fmt::format("frame {} appears twice", index));
    const int g = it->second;
    evaluation.frames.push_back(ComputeFrameErrors(index, results.joints3d[i], gt.joints3d[g],
                                                   results.joints2d[i], gt.joints2d[g], options,
                                                   gt.camera_center_in_world));
  }

  // `value`: a FrameErrors field (member pointer) or a function of a frame.
  const auto summarize = [&](auto value) {
    std::vector<double> values;
    for (const FrameErrors& f : evaluation.frames) values.push_back(std::invoke(value, f));
    return Summarize(values);
  };
  evaluation.mpjpe_mm = summarize(&FrameErrors::mpjpe_mm);
  evaluation.mpjpe_root_relative_mm = summarize(&FrameErrors::mpjpe_root_relative_mm);
  evaluation.rr_along_ray_mm = summarize(&FrameErrors::rr_along_ray_mm);
  evaluation.rr_across_ray_mm = summarize(&FrameErrors::rr_across_ray_mm);
  evaluation.root_depth_abs_mm =
      summarize([](const FrameErrors& f) { return std::abs(f.root_depth_mm); });
  evaluation.error_2d_px = summarize(&FrameErrors::error_2d_px);
  evaluation.pck3d = summarize(&FrameErrors::pck3d);
  evaluation.pck2d = summarize(&FrameErrors::pck2d);
  for (int j = 0; j < body::kNumJoints; ++j) {
    evaluation.joint_root_relative_mm[j] =
        summarize([j](const FrameErrors& f) { return f.joint_root_relative_mm[j]; });
    evaluation.joint_2d_px[j] = summarize([j](const FrameErrors& f) { return f.joint_2d_px[j]; });
  }
  std::vector<double> rr;
  for (const FrameErrors& f : evaluation.frames) rr.push_back(f.mpjpe_root_relative_mm);
  evaluation.failure_frame = FirstFailure(rr, options.failure_threshold_mm, options.failure_frames);
  return evaluation;
}

void WriteFramesCsv(const Evaluation& evaluation, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path.string(), 0, "cannot create the per-frame errors CSV file");
  out << "frame_index,mpjpe_mm,mpjpe_root_relative_mm,error_2d_px,pck3d,pck2d,rr_along_ray_mm,"
         "rr_across_ray_mm,root_depth_mm\n";
  for (const FrameErrors& f : evaluation.frames)
    out << f.frame_index << ',' << CsvNumber(f.mpjpe_mm) << ','
        << CsvNumber(f.mpjpe_root_relative_mm) << ',' << CsvNumber(f.error_2d_px) << ','
        << CsvNumber(f.pck3d) << ',' << CsvNumber(f.pck2d) << ',' << CsvNumber(f.rr_along_ray_mm)
        << ',' << CsvNumber(f.rr_across_ray_mm) << ',' << CsvNumber(f.root_depth_mm) << '\n';
  out.close();
  if (!out) throw InputError(path.string(), 0, "could not write the per-frame errors CSV file");
}

nlohmann::json ToJson(const Evaluation& evaluation) {
  return {{"num_frames", evaluation.NumFrames()},
          {"num_ground_truth_frames", evaluation.num_ground_truth_frames},
          {"results_complete", evaluation.results_complete},
          {"options",
           {{"pck_threshold_mm", evaluation.options.pck_threshold_mm},
            {"pck_threshold_px", evaluation.options.pck_threshold_px},
            {"failure_threshold_mm", evaluation.options.failure_threshold_mm},
            {"failure_frames", evaluation.options.failure_frames}}},
          {"metrics",
           {{"mpjpe_mm", SummaryJson(evaluation.mpjpe_mm)},
            {"mpjpe_root_relative_mm", SummaryJson(evaluation.mpjpe_root_relative_mm)},
            {"error_2d_px", SummaryJson(evaluation.error_2d_px)},
            {"pck3d", SummaryJson(evaluation.pck3d)},
            {"pck2d", SummaryJson(evaluation.pck2d)},
            {"rr_along_ray_mm", SummaryJson(evaluation.rr_along_ray_mm)},
            {"rr_across_ray_mm", SummaryJson(evaluation.rr_across_ray_mm)},
            {"root_depth_abs_mm", SummaryJson(evaluation.root_depth_abs_mm)}}},
          {"per_joint", PerJointJson(evaluation)},
          {"failure",
           {{"failed", evaluation.failed()},
            {"first_frame",
             evaluation.failed()
                 ? nlohmann::json(evaluation.frames[evaluation.failure_frame].frame_index)
                 : nlohmann::json(nullptr)},
            {"threshold_mm", evaluation.options.failure_threshold_mm},
            {"frames", evaluation.options.failure_frames}}}};
}

}  // namespace conetrack::eval
