// ExampleBased: the example-based ("implicit") motion prior of Sidenbladh,
// Black & Sigal, "Implicit probabilistic models of human motion for synthesis
// and tracking" (ECCV 2002). Instead of a parametric model, p(x_t | x_{t-1})
// is represented by a database of short snippets of motion capture: a
// particle's recent history is matched against the database by an
// approximate probabilistic tree search over PCA coefficients of the
// snippets (snippet_tree.h; their "probabilistic database search"), one of
// the near matches is sampled with probability falling with its distance (a
// Gaussian kernel on the match distance, (3) below), and the particle
// continues as the snippet did, with a little noise. Equation numbers below
// are this file's own.
//
// Notation. D = model.NumDofs() (25 for sidenbladh.yaml); J = the joint DOFs,
// every DOF not of the root part (19), in model order; the root has three
// prismatic DOFs x, y, z (p, world mm) and the global rotation R (a rotation
// vector, body_pose.h). w = the window (frames of history, >= 2). The heading
// H(t) = Rz(psi_t), psi_t the yaw of R_t about world +z: the angle that turns
// +y (where the body faces at the zero pose) into the horizontal projection
// of R_t e_y, psi = atan2(-f_x, f_y) for f = R_t e_y.
//
// The tilt of R_t is t(t) = Log(H(t)^T R_t) (rad): the root's lean and roll
// with the heading taken out, so R_t = H(t) Exp(t(t)) exactly.
//
// Snippet feature of trial frame t (frames t-w+1 .. t; a snippet also needs
// t+1 for its continuation), F = |J| w + 9 entries:
//   x_t = [ q_J(t),
//           lambda (q_J(t)   - q_J(t-1)),   ...,   lambda (q_J(t-w+2) - q_J(t-w+1)),
//           mu H(t)^T (p(t) - p(t-1)),
//           t(t),
//           lambda Log(R_{t-1}^T R_t) ]                                        (1)
// the pose and its joint velocities over the window, the root's velocity in
// the heading frame (so a walk matches whichever way the person faces), and
// the root's tilt and angular velocity (so that an upright walker does not
// match, and then copy the root motion of, a snippet bent over a ball).
// lambda and mu are chosen from the data (TrainExampleModel) so that each
// velocity block has the total variance of the pose block:
//   lambda^2 tr Var(q_J(t) - q_J(t-1)) = tr Var(q_J(t)),
//   mu^2 tr Var(H^T dp) = tr Var(q_J(t))                                      (2)
// and are recorded in the model. Features are Euclidean; a distance of 0.1
// is about 0.1 rad of joint angle over the 19 joints.
//
// Continuation of snippet i (frame t of its trial):
//   dq_J,i = q_J(t+1) - q_J(t),      u_i = H(t)^T (p(t+1) - p(t))  (mm),
//   dpsi_i = wrap(psi(t+1) - psi(t)) (yaw step), dt_i = t(t+1) - t(t) (tilt
//   step), and its matched pose q_J,i = q_J(t) and tilt t_i = t(t) (entries of x_i).
//
// Search (snippet_tree.h). The features are projected onto their first d
// principal components, z = B^T (x - m) (B: F x d orthonormal, m: the mean);
// a kd-tree over the z_i is descended L times by the probabilistic rule and
// the snippets of the leaves reached are the candidates C. Each candidate is
// weighted on the full feature distance d_i = |x - x_i|:
//   pi_i ∝ exp(-(d_i^2 - d_min^2) / (2 sigma^2)),
//   sigma = kernel_floor + kernel_relative d_min                                (3)
// (d_min = min over C, so the nearest weighs 1 and the kernel widens where
// the database is sparse), and one i ~ pi is drawn.
//
// Latent state (LatentDim() = D w): the particle's pose and its recent history,
//   s = [q_t (D), v_1, ..., v_{w-1} (D each)],  v_k = q_{t-k+1} (-) q_{t-k}
// in the tangent space of body_pose.h (joint and translation differences;
// the rotation's v is the body-frame step Log(R_{t-k}^T R_{t-k+1})). The
// feature (1) of s uses v_k's joint entries, and v_1's translation (world
// mm/frame) rotated into H(q_t)^T. ToPose(s) = q_t.
//
// Propagate(s), for the drawn snippet i, with n_J ~ N(0, joint_noise^2 I),
// n_u ~ N(0, root_translation_noise^2 I), n_r ~ N(0, root_rotation_noise^2 I):
//   q_J'  = q_J + dq_J,i + beta (q_J,i - q_J) + n_J                            (4)
//   p'    = p + H(q_t) (u_i + n_u)
//   psi'  = psi + dpsi_i + n_psi,   t' = t + dt_i + beta (t_i - t) + n_t,
//   R'    = Rz(psi') Exp(t')                                                 (5)
// (n_t on the two horizontal tilt components, n_psi and n_t with sd
// root_rotation_noise). Copying body-frame rotation steps R' = R Exp(r_i)
// instead lets the root drift away from upright, since nothing pulls the
// orientation back: samples of a walk tumbled within a second.
// then each bounded joint is reflected into its limits (folded back as off a
// mirror, as ConstantVelocity's kReflect), and the history shifts:
// v_1' = q' (-) q_t, v_k' = v_{k-1}. With zero noise, a particle whose
// history equals snippet i's (and that draws i) lands exactly on its trial's
// next frame, whatever beta. If d_min > max_distance the database holds
// nothing like the particle's history and the step falls back to constant
// velocity: q' = q_t (+) (v_1 + n), with n the same noises per DOF, then the
// same limits and shift.
// Randomness: the search and the draw from rng.Derive({0}), the noise from
// rng.Derive({1}) (D normals, in DOF order), so the noise stream does not
// depend on how many descents the search took.
//
// Init(pose) = [pose, 0, ..., 0] (standing still). InitMoving(previous, pose)
// = [pose, v, ..., v], v = pose (-) previous. Diffuse moves q_t by
// N(0, dof_scales_k^2 spread_k^2) per DOF in the tangent space, spread_k the
// rms one-frame step of DOF k over the database (ExampleModel::step_spread),
// history kept, moved joints reflected into their limits.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/core/random.h"
#include "conetrack/prior/example_based_options.h"
#include "conetrack/prior/motion_prior.h"
#include "conetrack/prior/motion_trial.h"
#include "conetrack/prior/snippet_tree.h"

namespace conetrack::prior {

// The snippet database (written and read by io/example_prior_io.h).
struct ExampleModel {
  std::vector<std::string> dof_names;  // D, the body model's DOFs in order
  std::vector<int> joint_dofs;         // |J| DOF indices, increasing
  int window = 4;                      // w, frames of history
  double velocity_weight = 1.0;        // lambda of (1)
  double root_weight = 1.0;            // mu of (1), per mm/frame
  double fps = 30.0;                   // of the training trials
  // N x F features (1), N x |J| joint steps dq_J, N x 3 root translation
  // steps u (mm, heading frame), N x 4 root rotation steps [dpsi, dt] (rad:
  // yaw step, tilt step).
  Eigen::MatrixXd features;
  Eigen::MatrixXd joint_steps;
  Eigen::MatrixXd root_translation_steps;
  Eigen::MatrixXd root_rotation_steps;
  // Per snippet: the trial (index into trial_names) and its frame t.
  std::vector<int> trial_index;
  std::vector<int> frame_index;
  std::vector<std::string> trial_names;   // one per training trial
  std::vector<std::string> motion_types;  // one per training trial
  // PCA of the features: mean (F), orthonormal basis (F x d), the fraction
  // of the total variance the d components explain.
  Eigen::VectorXd pca_mean;
  Eigen::MatrixXd pca_basis;
  double explained_variance = 0.0;
  // Rms one-frame tangent-space step per DOF over the database (D; mm or rad).
  Eigen::VectorXd step_spread;
  std::string manifest_json;

  int NumSnippets() const { return static_cast<int>(features.rows()); }
  int FeatureDim() const { return static_cast<int>(features.cols()); }
  int NumJoints() const { return static_cast<int>(joint_dofs.size()); }
  int PcaDim() const { return static_cast<int>(pca_basis.cols()); }
  // Throws InputError (saying which member) when sizes disagree with each
  // other, an index is out of range, or a value is not finite.
  void CheckConsistent() const;
};

struct ExampleTrainOptions {
  // w: frames of history in a snippet (>= 2).
  int window = 4;
  // Every stride-th frame with a full window becomes a snippet (>= 1).
  int stride = 1;
  // PCA dimension d: a fixed number (>= 1, at most F), or 0 for the smallest
  // d whose components explain >= pca_variance of the total variance.
  int pca_dims = 0;
  double pca_variance = 0.95;  // (0, 1]
  // lambda and mu of (1); 0 = from the data by (2). >= 0.
  double velocity_weight = 0.0;
  double root_weight = 0.0;
  // Fewest snippets a database may have (>= 1).
  int min_snippets = 20;
  // Snippets with a joint moving faster than this (rad/frame, > 0) in their
  // window or continuation are left out: at 30 Hz 1 rad/frame is 30 rad/s,
  // beyond human joint speeds, so such a step is the retargeting's IK
  // jumping between solution branches (a shoulder twist flipping by ~3 rad:
  // 28 of the 9,054 snippets of priors/example_based.trials.yaml).
  double max_joint_step = 1.0;

  // The fields' table (core/options.h).
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field that is out of range.
  void Check() const;
};

// The snippets of every trial (all motion types) and their PCA. Throws
// InputError for bad options, trials of another DOF layout (pose size), of
// differing frame rates, with non-finite poses, a model whose root is not
// 3 prismatic DOFs and a rotation vector, or fewer than min_snippets snippets.
ExampleModel TrainExampleModel(const body::BodyModel& model, const std::vector<MotionTrial>& trials,
                               const ExampleTrainOptions& options);

class ExampleBased final : public MotionPrior {
 public:
  // The candidates of one search and the snippet drawn.
  struct Search {
    std::vector<int> leaves;       // leaves reached, in order
    std::vector<int> candidates;   // snippet indices
    std::vector<double> distance;  // full-feature distance d_i per candidate
    std::vector<double> weight;    // pi_i of (3), summing to 1
    double min_distance = 0.0;     // d_min
    int chosen = -1;               // the snippet drawn; -1: fallback (d_min > max_distance)
  };

  // Throws InputError for bad options, a model of other DOF names than the
  // examples', or an inconsistent `examples`; neither pointer may be null.
  // Builds the snippet tree over the projected features.
  ExampleBased(std::shared_ptr<const body::BodyModel> model,
               std::shared_ptr<const ExampleModel> examples, const ExampleBasedOptions& options);

  int LatentDim() const override { return num_dofs_ * window_; }
  // [pose, 0, ...]. Throws InputError if `pose` has another DOF layout or is
  // outside the limits (by more than 1e-9). rng is not used.
  Eigen::VectorXd Init(const body::BodyPose& pose, Rng& rng) const override;
  // [pose, v, ..., v], v = pose (-) previous; both checked as in Init.
  Eigen::VectorXd InitMoving(const body::BodyPose& previous, const body::BodyPose& pose,
                             Rng& rng) const override;
  Eigen::VectorXd Propagate(const Eigen::VectorXd& latent, Rng& rng) const override;
  Eigen::VectorXd Diffuse(const Eigen::VectorXd& latent, const Eigen::VectorXd& dof_scales,
                          Rng& rng) const override;
  body::BodyPose ToPose(const Eigen::VectorXd& latent) const override;
  std::string_view Name() const override { return "example"; }

  // [pose, velocities[0], ..., velocities[w-2]] (velocities[0] the latest).
  Eigen::VectorXd MakeLatent(const body::BodyPose& pose,
                             const std::vector<Eigen::VectorXd>& velocities) const;
  // The latent state of trial frame t built from frames t-w+1 .. t.
  Eigen::VectorXd LatentOfTrial(const MotionTrial& trial, int t) const;
  // The feature (1) of a latent state, and its PCA projection.
  Eigen::VectorXd Feature(const Eigen::VectorXd& latent) const;
  Eigen::VectorXd Project(const Eigen::VectorXd& feature) const;
  // The search and draw Propagate makes for a feature (randomness from rng).
  Search FindSnippet(const Eigen::VectorXd& feature, Rng& rng) const;

  const ExampleModel& examples() const { return *examples_; }
  const SnippetTree& tree() const { return tree_; }
  const ExampleBasedOptions& options() const { return options_; }

 private:
  void CheckPose(const body::BodyPose& pose) const;
  // q' from q, the step of snippet `chosen` (or the fallback) and the noise.
  Eigen::VectorXd Step(const Eigen::VectorXd& latent, const Search& search, Rng& rng) const;
  // Every bounded DOF of q folded into its limits.
  Eigen::VectorXd ReflectJoints(Eigen::VectorXd q) const;

  std::shared_ptr<const body::BodyModel> model_;
  std::shared_ptr<const ExampleModel> examples_;
  ExampleBasedOptions options_;
  int num_dofs_;
  int window_;
  std::vector<int> joints_;
  std::vector<int> translation_;  // the 3 root prismatic DOFs x, y, z
  int rotation_;                  // first rotation-vector DOF
  int tilt_column_;               // first column of the tilt t in the features (1)
  Eigen::VectorXd lower_, upper_;
  Eigen::VectorXd noise_sigma_;  // per DOF: joint, root translation or root rotation noise
  SnippetTree tree_;
};

}  // namespace conetrack::prior
