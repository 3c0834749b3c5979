#include "conetrack/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "conetrack/core/error.h"
#include "testing/testing.h"

namespace conetrack::eval {
namespace {

using conetrack::testing::ErrorOf;
using conetrack::testing::TempDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A skeleton with distinct joints (mm) and its "projection" (px).
body::Joints3d Skeleton() {
  body::Joints3d j;
  for (int c = 0; c < body::kNumJoints; ++c)
    j.col(c) = Eigen::Vector3d(10.0 * c, -3.0 * c, 1000 + 50.0 * c);
  return j;
}
camera::Joints2d Pixels() {
  camera::Joints2d j;
  for (int c = 0; c < body::kNumJoints; ++c)
    j.col(c) = Eigen::Vector2d(300 + 5.0 * c, 100 + 20.0 * c);
  return j;
}

TEST(Metrics, IdenticalSkeletonsHaveZeroErrorAndFullPck) {
  const FrameErrors e = ComputeFrameErrors(4, Skeleton(), Skeleton(), Pixels(), Pixels(), {});
  EXPECT_EQ(e.frame_index, 4);
  EXPECT_EQ(e.mpjpe_mm, 0.0);
  EXPECT_EQ(e.mpjpe_root_relative_mm, 0.0);
  EXPECT_EQ(e.error_2d_px, 0.0);
  EXPECT_EQ(e.pck3d, 1.0);
  EXPECT_EQ(e.pck2d, 1.0);
}

TEST(Metrics, ShiftedSkeletonHasMpjpeOfTheShiftAndNoRootRelativeError) {
  body::Joints3d shifted = Skeleton();
  shifted.colwise() += Eigen::Vector3d(30, 40, 0);
  camera::Joints2d moved = Pixels();
  moved.colwise() += Eigen::Vector2d(6, 8);  // 10 px
  MetricsOptions options;
  options.pck_threshold_mm = 49.0;
  options.pck_threshold_px = 10.0;  // inclusive
  const FrameErrors e = ComputeFrameErrors(0, shifted, Skeleton(), moved, Pixels(), options);
  EXPECT_NEAR(e.mpjpe_mm, 50.0, 1e-12);
  EXPECT_NEAR(e.mpjpe_root_relative_mm, 0.0, 1e-12);
  EXPECT_NEAR(e.error_2d_px, 10.0, 1e-12);
  EXPECT_EQ(e.pck3d, 0.0);
  EXPECT_EQ(e.pck2d, 1.0);
  options.pck_threshold_mm = 150.0;
  EXPECT_EQ(ComputeFrameErrors(0, shifted, Skeleton(), moved, Pixels(), options).pck3d, 1.0);
}

TEST(Metrics, OneJointOffBy200Millimetres) {
  body::Joints3d est = Skeleton();
  est(2, 7) += 200.0;  // a non-root joint
  camera::Joints2d est2d = Pixels();
  est2d(0, 3) += 30.0;
  const FrameErrors e = ComputeFrameErrors(0, est, Skeleton(), est2d, Pixels(), {});
  EXPECT_NEAR(e.mpjpe_mm, 200.0 / 15, 1e-12);
  EXPECT_NEAR(e.mpjpe_root_relative_mm, 200.0 / 15, 1e-12);
  EXPECT_NEAR(e.error_2d_px, 30.0 / 15, 1e-12);
  EXPECT_DOUBLE_EQ(e.pck3d, 14.0 / 15);
  EXPECT_DOUBLE_EQ(e.pck2d, 14.0 / 15);
  // The per-joint errors put the whole error on the joints that are off.
  for (int j = 0; j < body::kNumJoints; ++j) {
    EXPECT_NEAR(e.joint_root_relative_mm[j], j == 7 ? 200.0 : 0.0, 1e-12) << j;
    EXPECT_NEAR(e.joint_2d_px[j], j == 3 ? 30.0 : 0.0, 1e-12) << j;
  }
}

TEST(Metrics, RootOffsetMovesEveryJointInTheRootRelativeFrame) {
  body::Joints3d est = Skeleton();
  est(0, 0) += 150.0;  // only the pelvis is off
  const FrameErrors e = ComputeFrameErrors(0, est, Skeleton(), Pixels(), Pixels(), {});
  EXPECT_NEAR(e.mpjpe_mm, 150.0 / 15, 1e-12);
  // Every other joint is now 150 mm off relative to the root.
  EXPECT_NEAR(e.mpjpe_root_relative_mm, 14 * 150.0 / 15, 1e-12);
  EXPECT_EQ(e.pck3d, 1.0);  // 150 mm is within the (inclusive) threshold
}

TEST(Metrics, RootRelativeErrorSplitsAlongAndAcrossTheLinesOfSight) {
  const Eigen::Vector3d center(-200, 300, -500);
  const body::Joints3d truth = Skeleton();
  const Eigen::Vector3d ray = (truth.col(7) - center).normalized();
  const Eigen::Vector3d across = ray.cross(Eigen::Vector3d::UnitX()).normalized();
  body::Joints3d est = truth;
  est.col(7) += 100.0 * ray;  // the same pixel, 100 mm deeper
  FrameErrors e = ComputeFrameErrors(0, est, truth, Pixels(), Pixels(), {}, center);
  EXPECT_NEAR(e.rr_along_ray_mm, 100.0 / 15, 1e-9);
  EXPECT_NEAR(e.rr_across_ray_mm, 0.0, 1e-9);
  est.col(7) += 60.0 * across;
  e = ComputeFrameErrors(0, est, truth, Pixels(), Pixels(), {}, center);
  EXPECT_NEAR(e.rr_along_ray_mm, 100.0 / 15, 1e-9);
  EXPECT_NEAR(e.rr_across_ray_mm, 60.0 / 15, 1e-9);
  EXPECT_NEAR(e.mpjpe_root_relative_mm, std::hypot(100.0, 60.0) / 15, 1e-9);
  // Root-relative: a pelvis 50 mm off along its own ray moves the other 14
  // joints by -50 mm along that direction, mostly along their rays too.
  body::Joints3d root_off = truth;
  root_off.col(0) += 50.0 * (truth.col(0) - center).normalized();
  e = ComputeFrameErrors(0, root_off, truth, Pixels(), Pixels(), {}, center);
  EXPECT_GT(e.rr_along_ray_mm, 0.9 * 14 * 50.0 / 15);
  EXPECT_LT(e.rr_across_ray_mm, 0.3 * 14 * 50.0 / 15);
  EXPECT_LE(e.rr_along_ray_mm, e.mpjpe_root_relative_mm + 1e-9);
  // Without a camera centre there are no lines of sight.
  e = ComputeFrameErrors(0, est, truth, Pixels(), Pixels(), {});
  EXPECT_TRUE(std::isnan(e.rr_along_ray_mm));
  EXPECT_TRUE(std::isnan(e.rr_across_ray_mm));
  EXPECT_NEAR(e.mpjpe_root_relative_mm, std::hypot(100.0, 60.0) / 15, 1e-9);
}

TEST(Metrics, RootDepthIsTheRootsSignedErrorAlongItsLineOfSight) {
  const Eigen::Vector3d center(-200, 300, -500);
  const body::Joints3d truth = Skeleton();
  const Eigen::Vector3d ray = (truth.col(0) - center).normalized();
  const Eigen::Vector3d across = ray.cross(Eigen::Vector3d::UnitZ()).normalized();
  body::Joints3d est = truth;
  est.colwise() += 120.0 * ray + 40.0 * across;  // the whole body farther and aside
  FrameErrors e = ComputeFrameErrors(0, est, truth, Pixels(), Pixels(), {}, center);
  EXPECT_NEAR(e.root_depth_mm, 120.0, 1e-9);
  EXPECT_NEAR(e.mpjpe_root_relative_mm, 0.0, 1e-9);  // what root alignment hides
  est = truth;
  est.colwise() -= 70.0 * ray;  // nearer: negative
  e = ComputeFrameErrors(0, est, truth, Pixels(), Pixels(), {}, center);
  EXPECT_NEAR(e.root_depth_mm, -70.0, 1e-9);
  e = ComputeFrameErrors(0, est, truth, Pixels(), Pixels(), {});
  EXPECT_TRUE(std::isnan(e.root_depth_mm));
}

TEST(Metrics, JointsWithoutAProjectionAreSkippedOrMissed) {
  camera::Joints2d gt2d = Pixels(), est2d = Pixels();
  gt2d.col(1).setConstant(kNaN);   // behind the camera in the truth: not counted
  est2d.col(2).setConstant(kNaN);  // estimate not projectable: a miss
  est2d(1, 5) += 4.0;
  const FrameErrors e = ComputeFrameErrors(0, Skeleton(), Skeleton(), est2d, gt2d, {});
  EXPECT_NEAR(e.error_2d_px, 4.0 / 13, 1e-12);
  EXPECT_DOUBLE_EQ(e.pck2d, 13.0 / 14);
  EXPECT_TRUE(std::isnan(e.joint_2d_px[1]));
  EXPECT_TRUE(std::isnan(e.joint_2d_px[2]));
  EXPECT_NEAR(e.joint_2d_px[5], 4.0, 1e-12);
  EXPECT_EQ(e.joint_2d_px[6], 0.0);
  gt2d.setConstant(kNaN);
  const FrameErrors none = ComputeFrameErrors(0, Skeleton(), Skeleton(), est2d, gt2d, {});
  EXPECT_TRUE(std::isnan(none.error_2d_px));
  EXPECT_TRUE(std::isnan(none.pck2d));
}

TEST(Metrics, SummaryStatisticsOfKnownVectors) {
  const MetricSummary odd = Summarize({2, 4, 4, 4, 5, 5, 7, 9, 1});
  EXPECT_EQ(odd.count, 9);
  EXPECT_DOUBLE_EQ(odd.mean, 41.0 / 9);
  EXPECT_EQ(odd.median, 4.0);
  EXPECT_EQ(odd.max, 9.0);
  const MetricSummary even = Summarize({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_DOUBLE_EQ(even.mean, 5.0);
  EXPECT_DOUBLE_EQ(even.std, 2.0);  // the textbook population example
  EXPECT_DOUBLE_EQ(even.median, 4.5);
  const MetricSummary with_nan = Summarize({kNaN, 3.0, 1.0});
  EXPECT_EQ(with_nan.count, 2);
  EXPECT_DOUBLE_EQ(with_nan.mean, 2.0);
  EXPECT_DOUBLE_EQ(with_nan.std, 1.0);
  const MetricSummary empty = Summarize({});
  EXPECT_EQ(empty.count, 0);
  EXPECT_TRUE(std::isnan(empty.mean) && std::isnan(empty.max));
}

TEST(Metrics, FirstFailureNeedsTheWholeRunAboveTheThreshold) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // 9 frames above, a break, then 10 above from index 12.
  std::vector<double> e(30, 100.0);
  for (int i = 1; i <= 9; ++i) e[i] = 200.0;
  for (int i = 12; i <= 21; ++i) e[i] = 151.0;
  EXPECT_EQ(FirstFailure(e, 150.0, 10), 12);
  EXPECT_EQ(FirstFailure(e, 150.0, 9), 1);
  EXPECT_EQ(FirstFailure(e, 151.0, 10), -1);  // "above", not "at"
  e[16] = nan;                                // a missing frame breaks the run
  EXPECT_EQ(FirstFailure(e, 150.0, 10), -1);
  EXPECT_EQ(FirstFailure({}, 150.0, 1), -1);
  EXPECT_EQ(FirstFailure({151.0}, 150.0, 1), 0);
}

TEST(Metrics, OptionsCheck) {
  MetricsOptions o;
  o.Check();
  o.pck_threshold_mm = 0;
  EXPECT_NE(ErrorOf([&] { o.Check(); }).message().find("pck_threshold_mm"), std::string::npos);
  o = {};
  o.pck_threshold_px = -1;
  EXPECT_NE(ErrorOf([&] { o.Check(); }).message().find("pck_threshold_px"), std::string::npos);
  o = {};
  o.failure_threshold_mm = 0;
  EXPECT_NE(ErrorOf([&] { o.Check(); }).message().find("failure_threshold_mm"), std::string::npos);
  o = {};
  o.failure_frames = 0;
  EXPECT_NE(ErrorOf([&] { o.Check(); }).message().find("failure_frames"), std::string::npos);
}

// The joints of a run held in memory, as a results or ground-truth file
// gives them; seen by Evaluate through the JointTrack view.
struct Run {
  std::vector<std::string> dof_names;
  std::vector<int64_t> frame_indices;
  std::vector<body::Joints3d> joints3d;
  std::vector<camera::Joints2d> joints2d;
  bool complete = true;
  Eigen::Vector3d camera_center = Eigen::Vector3d::Zero();  // a default camera's

  operator JointTrack() const {
    return {dof_names, frame_indices, joints3d, joints2d, complete, camera_center};
  }
};

// Ground truth and results in memory: frames 0..n-1, results shifted by
// `shift` (mm) in 3D and by 5 px in u for odd frames.
struct Pair {
  Run gt;
  Run results;
};
Pair MakePair(int gt_frames, int result_frames, const Eigen::Vector3d& shift) {
  Pair p;
  const std::vector<std::string> dofs = {"global_tx", "global_ty", "global_tz"};
  p.gt.dof_names = p.results.dof_names = dofs;
  for (int i = 0; i < gt_frames; ++i) {
    p.gt.frame_indices.push_back(i);
    body::Joints3d j = Skeleton();
    j.colwise() += Eigen::Vector3d(i * 40.0, 0, 0);
    p.gt.joints3d.push_back(j);
    p.gt.joints2d.push_back(Pixels());
  }
  for (int i = 0; i < result_frames; ++i) {
    // In reverse order: matching is by frame_index, not by row.
    const int f = result_frames - 1 - i;
    p.results.frame_indices.push_back(f);
    // The true skeleton of frame f (also for frames the truth lacks).
    body::Joints3d j = Skeleton();
    j.colwise() += Eigen::Vector3d(f * 40.0, 0, 0) + shift;
    p.results.joints3d.push_back(j);
    camera::Joints2d px = Pixels();
    if (f % 2 == 1) px.row(0).array() += 5.0;
    p.results.joints2d.push_back(px);
  }
  return p;
}

TEST(Evaluate, MatchesFramesByIndexAndSummarises) {
  const Pair p = MakePair(4, 4, Eigen::Vector3d(30, 40, 0));
  const Evaluation e = Evaluate(p.results, p.gt, {});
  ASSERT_EQ(e.NumFrames(), 4);
  EXPECT_TRUE(e.results_complete);
  EXPECT_EQ(e.frames[0].frame_index, 3);
  EXPECT_NEAR(e.frames[0].error_2d_px, 5.0, 1e-12);
  EXPECT_NEAR(e.frames[1].error_2d_px, 0.0, 1e-12);
  EXPECT_NEAR(e.mpjpe_mm.mean, 50.0, 1e-12);
  EXPECT_NEAR(e.mpjpe_mm.max, 50.0, 1e-12);
  EXPECT_NEAR(e.mpjpe_mm.std, 0.0, 1e-12);
  EXPECT_NEAR(e.mpjpe_root_relative_mm.max, 0.0, 1e-12);
  EXPECT_NEAR(e.error_2d_px.mean, 2.5, 1e-12);
  EXPECT_NEAR(e.error_2d_px.median, 2.5, 1e-12);
  EXPECT_NEAR(e.error_2d_px.std, 2.5, 1e-12);
  EXPECT_EQ(e.pck3d.mean, 1.0);
  EXPECT_EQ(e.pck2d.mean, 1.0);

  const nlohmann::json j = ToJson(e);
  EXPECT_EQ(j["num_frames"], 4);
  EXPECT_EQ(j["results_complete"], true);
  EXPECT_EQ(j["options"]["pck_threshold_mm"], 150.0);
  EXPECT_NEAR(j["metrics"]["mpjpe_mm"]["mean"].get<double>(), 50.0, 1e-12);
  EXPECT_NEAR(j["metrics"]["error_2d_px"]["max"].get<double>(), 5.0, 1e-12);
  EXPECT_EQ(j["metrics"]["pck2d"]["count"], 4);
  EXPECT_NEAR(j["metrics"]["rr_along_ray_mm"]["max"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["metrics"]["rr_across_ray_mm"]["count"], 4);
  // Per joint: the 3D shift is global (no root-relative error); the 5 px of
  // the odd frames fall on every joint.
  ASSERT_EQ(j["per_joint"].size(), 15u);
  for (int k = 0; k < body::kNumJoints; ++k) {
    EXPECT_NEAR(e.joint_root_relative_mm[k].max, 0.0, 1e-12) << k;
    EXPECT_NEAR(e.joint_2d_px[k].mean, 2.5, 1e-12) << k;
    EXPECT_EQ(e.joint_2d_px[k].count, 4) << k;
  }
  EXPECT_NEAR(j["per_joint"]["right_wrist"]["error_2d_px"]["max"].get<double>(), 5.0, 1e-12);
  EXPECT_NEAR(j["per_joint"]["pelvis"]["root_relative_mm"]["mean"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["failure"]["failed"], false);
  EXPECT_TRUE(j["failure"]["first_frame"].is_null());
  EXPECT_EQ(j["failure"]["threshold_mm"], 150.0);
  EXPECT_EQ(j["failure"]["frames"], 10);

  TempDir dir;
  WriteFramesCsv(e, dir / "errors.csv");
  std::ifstream in(dir / "errors.csv");
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header,
            "frame_index,mpjpe_mm,mpjpe_root_relative_mm,error_2d_px,pck3d,pck2d,rr_along_ray_mm,"
            "rr_across_ray_mm,root_depth_mm");
  EXPECT_EQ(first.rfind("3,50", 0), 0u) << first;
  EXPECT_NE(first.find(",5,1,1"), std::string::npos) << first;
  EXPECT_EQ(ErrorOf([&] { WriteFramesCsv(e, dir / "no" / "x.csv"); }).file(),
            (dir / "no" / "x.csv").string());
}

TEST(Evaluate, DifferentFrameCountsNameBothFilesAndCounts) {
  const Pair p = MakePair(8, 5, Eigen::Vector3d::Zero());
  const InputError e = ErrorOf([&] { Evaluate(p.results, p.gt, {}, "run.h5", "gt.h5"); });
  EXPECT_EQ(e.file(), "run.h5");
  EXPECT_EQ(e.message(), "5 frames, but the ground truth gt.h5 has 8 frames");
  // An unfinished run is evaluated on the frames it completed.
  Pair killed = MakePair(8, 5, Eigen::Vector3d::Zero());
  killed.results.complete = false;
  const Evaluation partial = Evaluate(killed.results, killed.gt, {});
  EXPECT_EQ(partial.NumFrames(), 5);
  EXPECT_EQ(partial.num_ground_truth_frames, 8);
  EXPECT_FALSE(partial.results_complete);
  EXPECT_EQ(ToJson(partial)["results_complete"], false);
  // But never with more frames than the truth.
  Pair more = MakePair(3, 5, Eigen::Vector3d::Zero());
  more.results.complete = false;
  more.results.frame_indices = {0, 1, 2, 3, 4};
  EXPECT_NE(ErrorOf([&] { Evaluate(more.results, more.gt, {}, "run.h5", "gt.h5"); })
                .message()
                .find("5 frames, but the ground truth gt.h5 has 3 frames"),
            std::string::npos);
}

TEST(Evaluate, UnknownOrRepeatedFramesAndOtherDofsAreErrors) {
  Pair p = MakePair(4, 4, Eigen::Vector3d::Zero());
  p.results.frame_indices[2] = 17;
  EXPECT_NE(ErrorOf([&] { Evaluate(p.results, p.gt, {}, "run.h5", "gt.h5"); })
                .message()
                .find("frame 17 (row 2) is not in the ground truth gt.h5"),
            std::string::npos);
  p = MakePair(4, 4, Eigen::Vector3d::Zero());
  p.results.frame_indices[2] = p.results.frame_indices[1];
  EXPECT_NE(ErrorOf([&] { Evaluate(p.results, p.gt, {}); }).message().find("appears twice"),
            std::string::npos);
  p = MakePair(4, 4, Eigen::Vector3d::Zero());
  p.results.dof_names[1] = "global_ry";
  const InputError e = ErrorOf([&] { Evaluate(p.results, p.gt, {}, "run.h5", "gt.h5"); });
  EXPECT_EQ(e.file(), "run.h5");
  EXPECT_NE(e.message().find("DOF layout differs from that of the ground truth gt.h5"),
            std::string::npos)
      << e.message();
  EXPECT_NE(e.message().find("'global_ry' against 'global_ty'"), std::string::npos);
  p = MakePair(4, 4, Eigen::Vector3d::Zero());
  MetricsOptions bad;
  bad.pck_threshold_px = 0;
  EXPECT_THROW(Evaluate(p.results, p.gt, bad), InputError);
}

TEST(Evaluate, TrackWithSpansOfDifferentLengthsIsAnInternalError) {
  Pair p = MakePair(4, 4, Eigen::Vector3d::Zero());
  p.results.joints2d.pop_back();
  EXPECT_THROW(Evaluate(p.results, p.gt, {}), InternalError);
}

}  // namespace
}  // namespace conetrack::eval
