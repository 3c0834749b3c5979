// The results of a tracking run (HDF5), written frame by frame so that a
// killed run leaves every completed frame readable (h5_store.h). The
// companion of ground_truth.h: the same camera and body_model groups, the
// same /pose, /joints3d and /joints2d layouts, so that eval::Evaluate can
// compare the two directly.
//
// Layout, format_version 1 (N frames, D DOFs, P particles, 15 HumanEva
// joints in body::kJointNames order; strings are variable-length UTF-8):
//
//   /                          attributes:
//     format            str      "conetrack.results"
//     format_version    int64    1
//     conetrack_version str      version of the writer
//     created           str      ISO 8601 UTC, e.g. "2025-01-31T12:00:00Z"
//     status            str      "complete", or "incomplete" if the writer did not finish
//     fps               float64  frames per second of the input
//     config            str      the tracking options (YAML text)
//     video             str      the input video path, as given
//     seed              int64    the seed of the run (a uint64 stored bit for bit)
//     num_particles     int64    P
//     prior             str      the motion prior, e.g. "constant_velocity"
//     cues              [k] str  the likelihood cues, e.g. ["edge"]
//   /pose           [N, D]     float64  weighted-mean pose (on the manifold, tracker/estimates.h);
//                                       attrs dof_names [D] str, dof_units [D] str ("rad"/"mm")
//   /map_pose       [N, D]     float64  pose of the highest-weight (MAP) particle
//   /joints3d       [N, 15, 3] float64  joints of the mean pose, world mm; attrs
//                                       joint_names [15] str, units = "mm", frame = "world"
//   /joints2d       [N, 15, 2] float64  their projections (px, u right, v down, (0, 0) the
//                                       centre of the top-left pixel); attrs joint_names,
//                                       units = "px"
//   /joint_spread   [N, 15]    float64  per joint, the weighted RMS distance (mm) of the
//                                       particles' joint from the mean joint; attrs
//                                       joint_names, units = "mm"
//   /ess            [N]        float64  effective sample size 1 / sum w_i^2 (normalised w)
//   /log_likelihood [N]        float64  log-likelihood of the MAP particle
//   /flags          [N]        int64    ResultFlag bits (1 degenerate weights, 2 resampled)
//   /frame_index    [N]        int64    index of each frame in the input video
//   /particles                 group, only when the particles were saved:
//     pose          [N, P, D]  float64  every particle's pose after the frame's update
//     log_weights   [N, P]     float64  their (unnormalised) log-weights
//   /reinit                    group, only when the run's failure detector ran (reinit
//                              auto or detect; C limb chains, F detector features);
//                              attrs chains [C] str (body::LimbChains order, torso
//                              first), features [F] str (reinit::kChainFeatureNames):
//     features      [N, C, F]  float64  the detector's features of each chain (NaN: not watched)
//     probability   [N, C]     float64  its P(lost | features) (NaN: not watched)
//     lost          [N, C]     int64    1 where the k-of-n rule judged the chain lost
//     events                   group of [E] row datasets, one row per search:
//                              frame_index int64, chain int64 (index in chains),
//                              probability, score_before, score_after float64 (log
//                              ratios of the whole body without flow), evaluations
//                              int64, injected int64 (particles replaced; 0: none)
//   /camera                    group, as in ground_truth.h
//   /body_model                group, as in ground_truth.h
//
// The row datasets (every [N, ...] dataset above) are extendible (chunked,
// unlimited first dimension). After a kill they may differ in length by the
// frame in progress; readers use the shortest (ReadResults does, over / and
// /particles). In Python:
//
//   import h5py
//   with h5py.File("results.h5", "r", swmr=True) as f:  # swmr=True also opens killed runs
//       n = min(d.shape[0] for d in f.values() if isinstance(d, h5py.Dataset))
//       if "particles" in f: n = min([n] + [d.shape[0] for d in f["particles"].values()])
//       mean = f["pose"][:n]; joints = f["joints3d"][:n]; status = f.attrs["status"]
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/camera/camera.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/h5_store.h"

namespace conetrack::io {

inline constexpr const char* kResultsFormat = "conetrack.results";
inline constexpr int64_t kResultsFormatVersion = 1;

// Bits of ResultsFrame::flags.
enum ResultFlag : int64_t {
  kFlagDegenerateWeights = 1,  // every particle had (near) zero weight this frame
  kFlagResampled = 2,          // the particle set was resampled this frame
  kFlagReinitialised = 4,      // a lost limb chain's search replaced particles (reinit/)
};

// What produced the results, stored as root attributes.
struct ResultsMetadata {
  double fps = 0.0;               // frames per second of the input; > 0
  std::string config_yaml;        // the track options, YAML text
  std::string video;              // input path as given
  uint64_t seed = 0;              // the run's seed
  int num_particles = 0;          // P; > 0
  std::string prior;              // e.g. "constant_velocity"
  std::vector<std::string> cues;  // e.g. {"edge"}
  bool save_particles = false;    // write /particles/pose and /particles/log_weights
  // Non-empty: write /reinit, every frame's ResultsFrame::reinit_* sized to these.
  std::vector<std::string> reinit_chains;
  std::vector<std::string> reinit_features;
};

// One search of the re-initialiser (reinit/reinitializer.h ReinitEvent).
struct ResultsReinitEvent {
  int64_t frame_index = 0;  // set by ReadResults (AppendFrame takes the frame's)
  int64_t chain = 0;        // index in reinit_chains
  double probability = 0, score_before = 0, score_after = 0;
  int64_t evaluations = 0;
  int64_t injected = 0;
};

// One frame's estimate.
struct ResultsFrame {
  int64_t frame_index = 0;
  Eigen::VectorXd mean_pose;                         // D values (mm / radians)
  Eigen::VectorXd map_pose;                          // D values
  body::Joints3d joints3d = body::Joints3d::Zero();  // joints of the mean pose (world mm)
  Joints2d joints2d = Joints2d::Zero();              // their projections (px)
  Eigen::Matrix<double, body::kNumJoints, 1> joint_spread =
      Eigen::Matrix<double, body::kNumJoints, 1>::Zero();  // mm
  double ess = 0;                                          // effective sample size, in [1, P]
  double log_likelihood = 0;                               // log-likelihood of the MAP particle
  int64_t flags = 0;                                       // ResultFlag bits
  // Required iff ResultsMetadata::reinit_chains is non-empty (C chains, F features).
  Eigen::MatrixXd reinit_features;     // F x C
  Eigen::VectorXd reinit_probability;  // C
  std::vector<int64_t> reinit_lost;    // C, 0 or 1
  std::vector<ResultsReinitEvent> reinit_events;
  // Required iff ResultsMetadata::save_particles (not owned; read during
  // AppendFrame only).
  const Eigen::MatrixXd* particle_poses = nullptr;  // D x P
  const Eigen::VectorXd* log_weights = nullptr;     // P
};

class ResultsWriter {
 public:
  // Creates the file with everything but the frames and switches it to SWMR
  // writing. Throws InputError naming the path when it cannot be created, or
  // when fps is not > 0 or num_particles not > 0.
  ResultsWriter(const std::filesystem::path& path, const camera::Camera& camera,
                const body::BodyModel& body_model, const ResultsMetadata& metadata);

  // Appends one frame and flushes it to the file. Poses of the wrong size, or
  // missing or misshapen particles when save_particles, are an InternalError
  // (CONETRACK_CHECK).
  void AppendFrame(const ResultsFrame& frame);
  // Marks the file complete and closes it.
  void Close();

  int64_t num_frames() const { return num_frames_; }

 private:
  std::unique_ptr<H5Writer> writer_;
  int num_dofs_;
  int num_particles_;
  bool save_particles_;
  int64_t reinit_chains_ = 0, reinit_features_ = 0;
  int64_t num_frames_ = 0;
};

// A results file as read back. Row i of every per-frame member is frame
// frame_indices[i].
struct Results {
  // The ResultsMetadata fields; save_particles is whether /particles is present.
  double fps = 0.0;
  std::string config_yaml;
  std::string video;
  uint64_t seed = 0;
  int num_particles = 0;
  std::string prior;
  std::vector<std::string> cues;
  bool save_particles = false;
  std::string status;  // "complete" or "incomplete"
  std::string conetrack_version;
  std::string created;
  std::vector<std::string> dof_names;
  std::vector<std::string> dof_units;
  Eigen::MatrixXd mean_poses;  // N x D
  Eigen::MatrixXd map_poses;   // N x D
  std::vector<body::Joints3d> joints3d;
  std::vector<Joints2d> joints2d;
  Eigen::MatrixXd joint_spread;    // N x 15, mm
  Eigen::VectorXd ess;             // N
  Eigen::VectorXd log_likelihood;  // N
  std::vector<int64_t> flags;
  std::vector<int64_t> frame_indices;
  camera::Camera camera;
  std::shared_ptr<const body::BodyModel> body_model;
  // Only when save_particles: per frame, D x P poses and P log-weights.
  std::vector<Eigen::MatrixXd> particle_poses;
  std::vector<Eigen::VectorXd> log_weights;
  // Only when the file has /reinit (else empty): per frame F x C features,
  // N x C probabilities and verdicts, and the events of the frames read.
  std::vector<std::string> reinit_chains;
  std::vector<std::string> reinit_features;
  std::vector<Eigen::MatrixXd> reinit_feature_rows;
  Eigen::MatrixXd reinit_probability;
  Eigen::MatrixXd reinit_lost;  // 0 or 1
  std::vector<ResultsReinitEvent> reinit_events;

  int NumFrames() const { return static_cast<int>(frame_indices.size()); }
  bool complete() const { return status == "complete"; }
};

// Reads a results file, also one left incomplete by a killed writer (its
// completed frames). Throws InputError naming the file for a missing file,
// another format or version, missing or malformed contents.
Results ReadResults(const std::filesystem::path& path);

// Only the `config` attribute of a results file (its format checked), without
// reading the frames (or the particles) in it.
std::string ReadResultsConfig(const std::filesystem::path& path);

}  // namespace conetrack::io
