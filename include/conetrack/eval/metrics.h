// Error metrics of a tracking run against ground truth, per frame and
// summarised over the sequence. Both come in as JointTracks, views of the
// joints of a results and a ground-truth file (io/results.h,
// io/ground_truth.h) or of any other source: eval knows no file format.
//
// For a frame with estimated joints x_j and true joints y_j, j = 0..J-1
// (J = 15, body::kJointNames order; joint 0 is the root, "pelvis"):
//
//   MPJPE (mm), mean per-joint position error (Ionescu, Papava, Olaru &
//   Sminchisescu, "Human3.6M", TPAMI 36(7) 2014, Sec. 5.1):
//       mpjpe = (1/J) sum_j || x_j - y_j ||_2                (world frame)
//   Root-relative MPJPE (mm): the same after subtracting each skeleton's own
//   root (Human3.6M protocol 1), so a global offset costs nothing:
//       mpjpe_rr = (1/J) sum_j || (x_j - x_0) - (y_j - y_0) ||_2
//   (the root term is 0 and is counted in J, as in Human3.6M).
//   Its split along and across the line of sight (mm): with e_j = (x_j -
//   x_0) - (y_j - y_0) and r_j the unit ray from the camera centre to the
//   true joint y_j,
//       along_ray  = (1/J) sum_j |e_j . r_j|
//       across_ray = (1/J) sum_j || e_j - (e_j . r_j) r_j ||
//   (each <= mpjpe_rr <= their sum).
//   Root depth (mm, signed): the root's error along the line of sight to the
//   true root, (x_0 - y_0) . r_0, positive when the estimate is farther from
//   the camera than the truth; the slide along the line of sight that the
//   root-relative errors leave out (the global depth a monocular view fixes
//   only through the body's image size). Its summary is of |root depth|.
//   NaN without a camera centre. Moving a joint along r_j leaves its
//   pixel where it is, so along_ray is the part of the error a monocular
//   image shows least (the forward-backward ambiguity of a limb's tilt,
//   Sminchisescu & Triggs, "Kinematic jump processes for monocular 3D human
//   tracking", CVPR 2003), across_ray the part the likelihood sees. NaN
//   without a camera centre.
//   2D error (px): (1/J') sum_j || u_j - v_j ||_2 over the J' joints whose
//   estimated and true projections u_j, v_j are both finite (a joint behind
//   the camera has NaN pixels); NaN when J' = 0.
//   3D PCK (fraction in [0, 1]), percentage of correct keypoints: the
//   fraction of the J joints with || x_j - y_j || <= pck_threshold_mm. The
//   150 mm default is the threshold of the 3DPCK of Mehta et al., "Monocular
//   3D human pose estimation in the wild using improved CNN supervision"
//   (3DV 2017); unlike theirs ours is in the world frame, without root
//   alignment, because the tracker estimates the global position too.
//   2D PCK (fraction in [0, 1]): the fraction of the joints with a finite
//   true projection whose estimated projection is finite and within
//   pck_threshold_px pixels. A fixed pixel threshold, not the
//   size-normalised PCK of Yang & Ramanan (TPAMI 2013) or PCKh of Andriluka
//   et al. (CVPR 2014): the synthetic sequences have one subject at one
//   scale. NaN when no true projection is finite.
//
//   Per joint j (which limb a run loses): the root-relative distance
//   || (x_j - x_0) - (y_j - y_0) || (mm; 0 for the root) and the 2D distance
//   || u_j - v_j || (px; NaN unless both projections are finite); their
//   means over the joints are the root-relative MPJPE and, when every joint
//   projects, the 2D error.
//
//   Track failure: the run has failed at frame f when the root-relative
//   MPJPE exceeds failure_threshold_mm (150 mm) in each of the
//   failure_frames (10) consecutive frames f, f+1, ... (the failure criterion
//   of the motion-prior comparison, issue 6; root-relative so that a depth
//   offset, which a monocular tracker cannot see well, is not counted as
//   losing the body). A frame with a non-finite error breaks a run.
//
// Summaries (MetricSummary) are over the frames where the metric is finite:
// mean, median (mean of the two middle values for an even count), population
// standard deviation sqrt((1/n) sum (e_i - mean)^2) and maximum; all NaN when
// no frame has a finite value.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/options.h"
#include "conetrack/camera/joint_projection.h"

namespace conetrack::eval {

struct MetricsOptions {
  // A 3D joint is correct within this distance of the truth (mm); > 0.
  double pck_threshold_mm = 150.0;
  // A 2D joint is correct within this distance of the truth (px); > 0.
  double pck_threshold_px = 10.0;
  // Track failure: root-relative MPJPE above failure_threshold_mm (> 0) for
  // failure_frames (>= 1) consecutive frames.
  double failure_threshold_mm = 150.0;
  int failure_frames = 10;
  // Throws InputError naming the bad field.
  // The fields' table (core/options.h).
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

// The errors of one frame.
struct FrameErrors {
  int64_t frame_index = 0;
  double mpjpe_mm = 0;                // MPJPE, world frame (mm)
  double mpjpe_root_relative_mm = 0;  // MPJPE after root (pelvis) alignment (mm)
  double rr_along_ray_mm = 0;         // its part along the lines of sight (mm)
  double rr_across_ray_mm = 0;        // its part across them (mm)
  double root_depth_mm = 0;           // the root's error along its line of sight (mm, signed)
  double error_2d_px = 0;             // mean 2D joint error (px)
  double pck3d = 0;                   // fraction of joints within pck_threshold_mm
  double pck2d = 0;                   // fraction of joints within pck_threshold_px
  // Per joint (body::kJointNames order): root-relative error (mm), 2D error (px).
  std::array<double, body::kNumJoints> joint_root_relative_mm{};
  std::array<double, body::kNumJoints> joint_2d_px{};
};

// The errors of one frame (formulas above); the split along and across the
// lines of sight needs the centre of the camera that saw the truth.
FrameErrors ComputeFrameErrors(
    int64_t frame_index, const body::Joints3d& est3d, const body::Joints3d& gt3d,
    const camera::Joints2d& est2d, const camera::Joints2d& gt2d, const MetricsOptions& options,
    const Eigen::Vector3d& camera_center_in_world =
        Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));

// Statistics of one metric over the frames where it is finite.
struct MetricSummary {
  int count = 0;  // frames with a finite value
  double mean = 0;
  double median = 0;
  double std = 0;  // population standard deviation
  double max = 0;
};
// The summary of `values` (non-finite values are skipped).
MetricSummary Summarize(const std::vector<double>& values);

// The first index i with errors[i .. i + frames - 1] all > threshold_mm
// (finite), -1 when there is none (frames >= 1).
int FirstFailure(const std::vector<double>& errors, double threshold_mm, int frames);

struct Evaluation {
  MetricsOptions options;
  bool results_complete = true;  // false: the results file was left by an unfinished run
  int num_ground_truth_frames = 0;
  std::vector<FrameErrors> frames;  // in the results' frame order
  MetricSummary mpjpe_mm;
  MetricSummary mpjpe_root_relative_mm;
  MetricSummary rr_along_ray_mm;
  MetricSummary rr_across_ray_mm;
  MetricSummary root_depth_abs_mm;  // of |root_depth_mm|
  MetricSummary error_2d_px;
  MetricSummary pck3d;
  MetricSummary pck2d;
  // Per joint over the frames (body::kJointNames order).
  std::array<MetricSummary, body::kNumJoints> joint_root_relative_mm;
  std::array<MetricSummary, body::kNumJoints> joint_2d_px;
  // Index into `frames` of the first frame of the first failure run, -1 when
  // the run never failed.
  int failure_frame = -1;

  bool failed() const { return failure_frame >= 0; }
  int NumFrames() const { return static_cast<int>(frames.size()); }
};

// The joints of one run (or of its ground truth), frame by frame: a view of
// the caller's vectors (e.g. those of io::Results or io::GroundTruth), which
// must outlive the call it is passed to. frame_indices, joints3d and joints2d
// have one entry per frame (row), in the same order.
struct JointTrack {
  std::span<const std::string> dof_names;  // the pose's DOF layout; must match between the two
  std::span<const int64_t> frame_indices;
  std::span<const body::Joints3d> joints3d;    // world (mm)
  std::span<const camera::Joints2d> joints2d;  // pixels; NaN where not in front of the camera
  bool complete = true;  // false: left by an unfinished run (may lack its last frames)
  // The centre of the camera that saw the frames (world, mm), NaN when
  // unknown; the truth's gives the lines of sight of rr_along/across_ray_mm.
  Eigen::Vector3d camera_center_in_world =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// Evaluates every frame of `results` against the frame of `gt` with the same
// frame_index, the lines of sight from gt's camera centre. Throws InputError,
// naming both (results_name and gt_name, e.g. the files' paths), when the DOF
// layouts (dof_names) differ, when a results frame index is absent from the
// ground truth or repeated, or when the numbers of frames differ. Results
// left incomplete by a killed run (complete = false) may have fewer frames
// than the ground truth: their frames are evaluated (results_complete =
// false). A track whose three per-frame spans differ in length is an
// InternalError.
Evaluation Evaluate(const JointTrack& results, const JointTrack& gt, const MetricsOptions& options,
                    const std::string& results_name = "results",
                    const std::string& gt_name = "ground truth");

// The per-frame errors as CSV: a header row
//   frame_index,mpjpe_mm,mpjpe_root_relative_mm,error_2d_px,pck3d,pck2d,
//   rr_along_ray_mm,rr_across_ray_mm,root_depth_mm
// then one line per frame (numbers in shortest round-trip form, "nan" for
// NaN). Throws InputError naming the path when it cannot be written.
void WriteFramesCsv(const Evaluation& evaluation, const std::filesystem::path& path);

// The summary:
//   {"num_frames": N, "num_ground_truth_frames": M, "results_complete": bool,
//    "options": {"pck_threshold_mm": .., "pck_threshold_px": ..,
//                "failure_threshold_mm": .., "failure_frames": ..},
//    "metrics": {"mpjpe_mm": {"count", "mean", "median", "std", "max"},
//                "mpjpe_root_relative_mm": {..}, "error_2d_px": {..},
//                "pck3d": {..}, "pck2d": {..}, "rr_along_ray_mm": {..},
//                "rr_across_ray_mm": {..}, "root_depth_abs_mm": {..}},
//    "per_joint": {JOINT: {"root_relative_mm": {..}, "error_2d_px": {..}}, ..}
//                 (the 15 joints by body::kJointNames, e.g. "right_wrist"),
//    "failure": {"failed": bool, "first_frame": frame_index or null,
//                "threshold_mm": .., "frames": ..}}
// (NaN values are null).
nlohmann::json ToJson(const Evaluation& evaluation);

}  // namespace conetrack::eval
