// Training and evaluation of the learned likelihoods (histogram_model.h)
// from labelled images and synthetic sequences (Sidenbladh & Black,
// "Learning the statistics of people in images and video", IJCV 54(1/2),
// 2003, Sec. 4-6; the `conetrack train-likelihood` and `evaluate-likelihood`
// commands). No file I/O: the tools read images, labels and sequences and
// pass them in.
//
// Limbs from joint labels (LspLimbs). The 8 limbs of the LSP joint set, each
// side: upper arm shoulder -> elbow, forearm elbow -> wrist, thigh hip ->
// knee, shin knee -> ankle, when both joints are visible. Optionally
// (LimbOptions::torso_and_head, off by default) the torso hip-midpoint ->
// neck and the head neck -> head_top: their image outlines fit a cone badly
// (the torso's width depends on the view, the head's outline is hair and
// face), which is why the default leaves them out, as the paper's limb
// statistics do. Widths: the body model's part (2 radius_proximal,
// 2 radius_distal, mm) scaled by the limb's image length over the part's
// length (px / mm), i.e. a limb seen side-on at the model's proportions.
//
// Width refinement (RefineWidth, optional). The labels give the axis, not the
// width; the model's proportions can be off by tens of percent for a given
// person and view. The refinement tries the width scales k in
// [min_scale, max_scale] at `step` (the model width times k) and keeps the
// one with the largest mean |f_e| over both boundaries' samples and all edge
// scales: the pair of boundaries on the strongest edges. Ties go to the scale
// nearest 1.
//
// Samples per image (CollectImageSamples), with the responses of the cues
// (limb2d.h EdgeResponses, RidgeResponses):
//   - on-edge: f_e at the boundary samples, at every edge scale; signed with
//     the normal pointing out of the limb, i.e. +f_e on the first boundary of
//     BoundarySamples (offset +w/2 along (sin theta, -cos theta), the normal
//     f_e differentiates along) and -f_e on the second. Kept both signed (for
//     the signed/absolute decision: with this sign a limb brighter than its
//     background has a negative outward derivative) and as |f_e| (the model).
//   - off-edge: |f_e| at points uniform in the features' region with
//     orientations uniform in [0, 2 pi), off_per_on times as many as the
//     image's on-edge points (every scale at every point).
//   - on-ridge: f_r at the axis samples, each at its matched ridge scale
//     (MatchedRidgeScale of the limb's width there).
//   - off-ridge: f_r at uniform points and orientations, with widths drawn
//     uniformly from the image's on-ridge sample widths (so the off
//     distribution over scales follows the on one), at the matched scale;
//     off_per_on times as many.
// All randomness from the caller's Rng (one per image index: deterministic
// for a seed whatever the order the images are processed in).
//
// Flow (CollectFlowSamples, CollectStaticDifferences; FlowCue::Responses):
//   - on: the differences of the body at the true pose t with its true pose
//     t - 1 (motion compensated: brightness constancy holds on the limbs);
//   - off (a): the same body at t with a wrong previous body: the t - 1 pose
//     displaced by a random 3D offset (uniform direction, length uniform in
//     [min_offset_mm, max_offset_mm]) and Normal(0, dof_noise_rad) on every
//     revolute DOF (clamped to the limits): the wrong motion;
//   - off (b): temporal differences of a static-camera video at uniform
//     points, levels[l](x) - previous_levels[l](x) at the same position
//     (the background, zero motion);
//   - off (c), optional (FlowSampleOptions::background_per_on > 0): the same
//     differences on the training sequence's own background, at uniform
//     points that the true body covers at neither t nor t - 1 (its
//     footprints, dilated). A particle whose limb lies on the background at
//     t and at t - 1 gets this difference from the cue; a rendered frame's
//     background repeats up to its sensor noise, a compressed static video's
//     nearly exactly (77% of vtest's level-0 differences within 0.35 grey
//     levels of 0, a render's about a third), so (b) alone leaves the
//     rendered background's small differences looking like a correctly
//     compensated limb's.
//
// Evaluation (evaluate-likelihood). PerturbLimb moves a limb by a shift of
// length uniform in [min_shift_px, max_shift_px] in a uniform direction and
// rotates it by an angle uniform in [min_angle, max_angle] of random sign
// about its midpoint. PairedAuc is the ROC area of the Mann-Whitney statistic
// over the pairs (true, perturbed) of the same limb: P(true > perturbed) +
// 0.5 P(true == perturbed).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/camera/camera.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/core/options.h"
#include "conetrack/core/random.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/likelihood/flow_cue.h"
#include "conetrack/likelihood/histogram_model.h"
#include "conetrack/likelihood/limb2d.h"

namespace conetrack::likelihood {

// The visible labelled joints of one image by LSP name (io/joint_labels.h
// kLspJointNames), px.
using JointPositions2d = std::map<std::string, Eigen::Vector2d, std::less<>>;

struct LimbOptions {
  bool torso_and_head = false;  // also the torso and the head (header comment)
  double min_length_px = 4.0;   // shorter limbs are skipped, > 0
  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  void Check() const;
};

struct NamedLimb {
  std::string name;  // the body model's part name, e.g. "left_forearm"
  Limb2d limb;
};

// The limbs of an image whose two joints are visible (header comment), in a
// fixed order (right arm, left arm, right leg, left leg; torso, head). The
// model must have the parts (InputError naming the missing one).
std::vector<NamedLimb> LspLimbs(const JointPositions2d& joints, const body::BodyModel& model,
                                const LimbOptions& options);

struct WidthRefinement {
  double min_scale = 0.6;  // > 0
  double max_scale = 1.6;  // >= min_scale
  double step = 0.05;      // > 0
  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  void Check() const;
};
// The best width scale k (header comment) and the limb with both widths
// multiplied by k; a limb none of whose samples lies in the region is kept.
double BestWidthScale(const image::FrameFeatures& frame, const Limb2d& limb,
                      const LimbSampling& sampling, const WidthRefinement& refinement);
Limb2d RefineWidth(const image::FrameFeatures& frame, const Limb2d& limb,
                   const LimbSampling& sampling, const WidthRefinement& refinement);

struct SampleOptions {
  LimbSampling sampling;
  bool refine_width = false;
  WidthRefinement refinement;
  double off_per_on = 1.0;  // off samples per on sample, > 0
  // The fields' table (core/options.h): sampling and refinement as sections.
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

// Responses collected for training, per scale index of the frame's features
// (edge: FrameFeatures::scales; ridge: ridge_sigmas; flow: pyramid levels).
struct TrainingSamples {
  std::vector<std::vector<float>> edge_on, edge_off;  // |f_e|
  std::vector<std::vector<float>> edge_on_signed;     // outward-signed f_e
  std::vector<std::vector<float>> ridge_on, ridge_off;
  std::vector<std::vector<float>> flow_on, flow_off_wrong_motion, flow_off_static;
  std::vector<std::vector<float>> flow_off_background;  // off (c), header comment
  int num_images = 0;
  int num_limbs = 0;
  int num_flow_frames = 0;
  // Appends `other`'s samples scale by scale (sizes grow as needed).
  void Append(const TrainingSamples& other);
};

// The on/off edge and ridge samples of one image (header comment). `frame`
// must have ridge scales; the limbs are refined first if asked.
TrainingSamples CollectImageSamples(const image::FrameFeatures& frame,
                                    const std::vector<Limb2d>& limbs, const SampleOptions& options,
                                    Rng& rng);

struct FlowSampleOptions {
  double min_offset_mm = 50.0;   // > 0
  double max_offset_mm = 200.0;  // >= min
  double dof_noise_rad = 0.15;   // >= 0, sd on revolute DOFs
  double static_per_on = 1.0;    // static-video samples per on sample, >= 0
  double static_shift_px = 0.0;  // >= 0, CollectStaticDifferences' max_shift_px
  // Sequence-background samples (off (c)) per on sample of the frame, >= 0;
  // 0 draws none (and no random numbers).
  double background_per_on = 0.0;
  // >= 0: the footprints are dilated by background_margin_px 2^(L-1) px of
  // level 0 for L levels (a coarser level's pyramid smoothing spreads the
  // body further), besides the renderer's motion blur.
  double background_margin_px = 3.0;
  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  void Check() const;
};

// The on and wrong-motion off flow samples of one synthetic frame t >= 1,
// and its background samples when options.background_per_on > 0
// (CollectBackgroundDifferences): `frame` must hold levels and
// previous_levels; poses are of `model`. `flow_cue_options` sets the cue's
// sampling (FlowCueOptions, flow_cue.h).
void CollectFlowSamples(const camera::Camera& camera, std::shared_ptr<const body::BodyModel> model,
                        const Eigen::VectorXd& pose_t, const Eigen::VectorXd& pose_previous,
                        const image::FrameFeatures& frame, const FlowCueOptions& flow_cue_options,
                        const FlowSampleOptions& options, Rng& rng, TrainingSamples* samples);
// `count` static differences per level at uniform points x of level 0:
// I_t(x) - I_{t-1}(x + m) from GreyPyramid levels of two consecutive frames
// of a static camera. m = 0 (max_shift_px = 0, the default: the same point
// in both frames) or a displacement of uniform direction and length
// U(0, max_shift_px) px of level 0 (scaled with the level): the difference
// the flow cue computes when it carries a point of a static background by a
// wrong motion (the cue scores the motion-compensated difference, and at
// m = 0 a static scene's pixels repeat exactly, which a rendered sequence's
// do not). A point whose x + m leaves a level is dropped at that level.
void CollectStaticDifferences(const std::vector<cv::Mat>& levels,
                              const std::vector<cv::Mat>& previous_levels, int count, Rng& rng,
                              TrainingSamples* samples, double max_shift_px = 0.0);
// Off (c): `count` differences per level, as CollectStaticDifferences with
// m = 0, into samples->flow_off_background, at uniform points x of level 0
// outside `body_mask` (CV_8U of level 0's size, non-zero on the body; see
// BodyMask). Points are drawn until `count` are found or 50 count draws
// are spent (a frame the body nearly fills gives fewer).
void CollectBackgroundDifferences(const std::vector<cv::Mat>& levels,
                                  const std::vector<cv::Mat>& previous_levels,
                                  const cv::Mat& body_mask, int count, Rng& rng,
                                  TrainingSamples* samples);
// CV_8U, `size`, 255 on the footprints (camera::FootprintPolygon) of every
// part in front of the camera of each body in `bodies`, dilated by
// `margin_px` (a disc), 0 elsewhere.
cv::Mat BodyMask(const camera::Camera& camera,
                 const std::vector<const camera::ProjectedBody*>& bodies, cv::Size size,
                 double margin_px);

struct LearnOptions {
  // Edge |f_e|: [0, 150], asinh c = 2, 64 bins; ridge signed f_r
  // [-150, 150]; flow grey-level differences [-255, 255].
  BinOptions edge_bins{0.0, 150.0, 2.0, 64};
  BinOptions ridge_bins{-150.0, 150.0, 2.0, 64};
  BinOptions flow_bins{-255.0, 255.0, 2.0, 64};
  SmoothingOptions smoothing;
  // In [0, 1): the share of the flow's on samples that are wrong-motion
  // samples, p_on = (1 - e) p_true_motion + e p_wrong_motion: an outlier
  // process in the on distribution (in the spirit of the robust likelihood
  // of Sidenbladh, Black & Fleet, ECCV 2000), for a limb that is where the pose
  // says but whose previous pose, the particle's ancestor's, is wrong. It
  // bounds the penalty of a large difference at about log(e / share of
  // wrong motion among the off samples). The wrong-motion samples are
  // taken at even strides, e / (1 - e) per true-motion sample
  // (FlowOnSamples).
  double flow_on_outliers = 0.0;
  // The fields' table (core/options.h): the bins and the smoothing as sections.
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

// The flow samples that LearnModel learns at pyramid `level`: on, with
// `outliers` (LearnOptions::flow_on_outliers) of wrong-motion samples mixed
// in; off, the wrong-motion, static-video and sequence-background samples
// together.
std::vector<float> FlowOnSamples(const TrainingSamples& samples, size_t level, double outliers);
std::vector<float> FlowOffSamples(const TrainingSamples& samples, size_t level);

// One histogram per cue and scale that has samples (edge at edge_sigmas,
// ridge at ridge_sigmas, flow at levels 0..; flow off = wrong motion, static
// and sequence background together). manifest_json is left "{}" (the tool writes it).
LikelihoodModel LearnModel(const TrainingSamples& samples, const std::vector<double>& edge_sigmas,
                           const std::vector<double>& ridge_sigmas, const LearnOptions& options);

// Statistics of signed responses: the fraction > 0 and the sample skewness
// E[(x - mean)^3] / sd^3 (0 for fewer than 3 samples or sd 0).
struct SignedStatistics {
  int64_t count = 0;
  double fraction_positive = 0.0;
  double mean = 0.0;
  double skewness = 0.0;
};
SignedStatistics ComputeSignedStatistics(const std::vector<float>& values);

struct PerturbOptions {
  double min_shift_px = 5.0;                                     // >= 0
  double max_shift_px = 20.0;                                    // >= min
  double min_angle_rad = 10.0 * 3.14159265358979323846 / 180.0;  // >= 0
  double max_angle_rad = 30.0 * 3.14159265358979323846 / 180.0;  // >= min
  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  void Check() const;
};
// The limb shifted and rotated about its midpoint (header comment).
Limb2d PerturbLimb(const Limb2d& limb, const PerturbOptions& options, Rng& rng);

// Accumulates the Mann-Whitney AUC over (true, perturbed) pairs of one limb.
class PairedAuc {
 public:
  // One true score against the scores of its perturbations.
  void Add(double true_score, const std::vector<double>& perturbed_scores);
  int64_t num_pairs() const { return pairs_; }
  // P(true > perturbed) + 0.5 P(tie); NaN without pairs.
  double Auc() const;

 private:
  int64_t pairs_ = 0;
  double wins_ = 0.0;  // wins + 0.5 ties
};

}  // namespace conetrack::likelihood
