// A fixed amount of the tracker's per-particle work, for instruction counts
// under valgrind --tool=callgrind (repeatable on a loaded machine, unlike wall
// time): `conetrack_eval_profile N` evaluates N perturbed poses once each on
// one thread, exactly as `conetrack bench` (a) does (forward kinematics,
// camera::ProjectBody, Likelihood::Evaluate), in EvaluatePoses, so that
//   valgrind --tool=callgrind --toggle-collect='*EvaluatePoses*' conetrack_eval_profile 200
// counts those alone (divide by N for one evaluation). `... N P` then also
// runs P particles of Tracker::Step over 3 frames (in RunTracker), and
// `... N 0 R` repeats the evaluations R more times and prints the best wall
// time per evaluation (a quick A/B figure; bench.cc gives the reported ones).
//
// The likelihood is TrackerOptions' default (the edge cue with the
// placeholder model) unless the first argument is --learned: then it is
// `conetrack bench`'s default, the learned edge, ridge and flow cues of the
// shipped model (models/likelihood/default.h5), with bench (a)'s features
// (what the cues ask for) and its previous frame and body for the flow cue
// (frame 0 and its true pose): `conetrack_eval_profile --learned 200` under
// callgrind as above counts one three-cue evaluation in 1/200 of the total.
//
// Build it with -DCONETRACK_NATIVE=OFF for valgrind: 3.19 cannot decode some
// of the AVX code of a -march=native build. It can run -march=x86-64-v3
// (-DCONETRACK_NATIVE=OFF -DCMAKE_CXX_FLAGS=-march=x86-64-v3), which takes
// the AVX2 paths of the native build (the cues' HiddenAlong and gathers);
// without AVX2 those run scalar fallbacks with other instruction counts.
//
// Google Benchmark's iteration counts vary from run to run, and the other
// binaries load OpenCV's image codecs, whose libhwy initialiser uses RDTSCP,
// which valgrind 3.19 cannot execute; this one renders its scene in memory
// over a plain grey background (the bench scene otherwise: 640 x 480, the
// shipped body walking, sensor noise 2) and is linked --as-needed, so it loads
// neither the codecs nor videoio.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string_view>
#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/core/random.h"
#include "conetrack/core/timing.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/likelihood_model_io.h"
#include "conetrack/likelihood/likelihood.h"
#include "conetrack/prior/motion_prior.h"
#include "conetrack/synth/appearance.h"
#include "conetrack/synth/renderer.h"
#include "conetrack/synth/scene.h"
#include "conetrack/synth/walking.h"
#include "conetrack/tracker/tracker.h"

namespace conetrack {
namespace {

struct Scene {
  std::shared_ptr<const body::BodyModel> model;
  camera::Camera camera;
  std::vector<body::BodyPose> poses;
  std::vector<cv::Mat> frames;
};

Scene MakeScene(int num_frames) {
  const auto render_model = std::make_shared<const body::BodyModel>(
      io::ReadBodyModel(CONETRACK_PROFILE_BODY_MODEL));
  Scene scene;
  scene.model = std::make_shared<const body::BodyModel>(render_model->WithoutOptionalParts());
  const synth::WalkingGait gait(render_model, synth::WalkingOptions{});
  const std::vector<body::BodyPose> render_poses = gait.Sequence(30.0, num_frames);
  synth::SequenceCameraOptions camera_options;
  camera_options.width = 640;
  camera_options.height = 480;
  scene.camera = synth::CameraForSequence(render_poses, camera_options);
  const cv::Mat background = synth::FitBackground(cv::Mat(), 640, 480);
  synth::RenderOptions render;
  render.noise_sigma = 2.0;
  const synth::Appearance appearance = synth::Appearance::Default(*render_model);
  for (int i = 0; i < num_frames; ++i) {
    scene.frames.push_back(synth::Render(scene.camera, *render_model,
                                         body::ForwardKinematics(render_poses[i]), background,
                                         appearance, render, 1000 + i)
                               .image);
    scene.poses.emplace_back(scene.model, render_poses[i].values());
  }
  return scene;
}

[[gnu::noinline]] double EvaluatePoses(const Scene& scene, const likelihood::Likelihood& likelihood,
                                       const image::FrameFeatures& features,
                                       const camera::ProjectedBody* previous,
                                       const Eigen::MatrixXd& poses, int64_t* samples) {
  std::vector<Eigen::Isometry3d> frames;
  camera::ProjectedBody projected;
  double sum = 0;
  for (int i = 0; i < poses.cols(); ++i) {
    body::ForwardKinematics(*scene.model, poses.col(i), &frames);
    camera::ProjectBody(scene.camera, *scene.model, frames, &projected);
    const likelihood::CueScore score =
        likelihood.Evaluate(likelihood::CueContext{scene.camera, projected, previous, features});
    sum += score.log_ratio;
    *samples += score.num_samples;
  }
  return sum;
}

[[gnu::noinline]] double RunTracker(const Scene& scene, const tracker::TrackerOptions& defaults,
                                    int particles) {
  tracker::TrackerOptions options = defaults;
  options.num_particles = particles;
  tracker::Tracker tracker(scene.model, scene.camera, options);
  tracker.Initialize(scene.poses[0]);
  double sum = 0;
  for (const cv::Mat& frame : scene.frames) sum += tracker.Step(frame).map_log_likelihood;
  return sum;
}

// bench (a)'s likelihood: the learned edge, ridge and flow cues.
likelihood::LikelihoodOptions LearnedLikelihood() {
  likelihood::LikelihoodOptions options;
  options.cues = {{"edge", 1.0}, {"ridge", 1.0}, {"flow", 1.0}};
  options.model = std::make_shared<const likelihood::LikelihoodModel>(
      io::ReadLikelihoodModel(CONETRACK_PROFILE_LIKELIHOOD_MODEL));
  return options;
}

int Main(int argc, char** argv) {
  const bool learned = argc > 1 && std::string_view(argv[1]) == "--learned";
  if (learned) {
    --argc;
    ++argv;
  }
  const int n = argc > 1 ? std::atoi(argv[1]) : 200;
  const int particles = argc > 2 ? std::atoi(argv[2]) : 0;
  const Scene scene = MakeScene(3);
  tracker::TrackerOptions options;
  if (learned) options.likelihood = LearnedLikelihood();
  const likelihood::Likelihood likelihood(options.likelihood);
  // The features of frame 1 in the ROI the tracker uses there.
  tracker::Tracker roi_tracker(scene.model, scene.camera, options);
  roi_tracker.Initialize(scene.poses[0]);
  roi_tracker.Step(scene.frames[0]);
  image::FeatureOptions feature_options;
  feature_options.sigmas = options.feature_sigmas;
  if (learned) {
    feature_options.second_order = false;  // the cues ask for what they read
    likelihood.AddFeatureNeeds(&feature_options);
  }
  feature_options.roi = roi_tracker.Step(scene.frames[1]).roi;
  image::FrameFeatures features =
      image::ComputeFrameFeatures(tracker::ToGrey(scene.frames[1]), feature_options);
  // The flow cue's previous frame and body, as in bench (a).
  const camera::ProjectedBody previous_body = camera::ProjectBody(
      scene.camera, *scene.model, body::ForwardKinematics(scene.poses[0]));
  const camera::ProjectedBody* previous = nullptr;
  if (likelihood.NeedsPreviousFrame()) {
    features.previous_levels =
        image::GreyPyramid(tracker::ToGrey(scene.frames[0]), feature_options.pyramid_levels,
                           feature_options.pyramid_sigma);
    previous = &previous_body;
  }
  // One propagation of the prior from the true pose, as in `conetrack bench`.
  const auto prior = prior::MotionPrior::Create(options.prior, scene.model);
  Rng init_rng(1, {0});
  const Eigen::VectorXd latent = prior->Init(scene.poses[1], init_rng);
  Eigen::MatrixXd poses(scene.model->NumDofs(), n);
  for (int i = 0; i < n; ++i) {
    Rng rng(1, {1, static_cast<uint64_t>(i)});
    poses.col(i) = prior->ToPose(prior->Propagate(latent, rng)).values();
  }
  int64_t samples = 0;
  const double sum = EvaluatePoses(scene, likelihood, features, previous, poses, &samples);
  std::printf("%d evaluations, %.1f samples each, log-ratio sum %.17g\n", n,
              double(samples) / n, sum);
  const int repetitions = argc > 3 ? std::atoi(argv[3]) : 0;
  double best_ns = 0;
  for (int r = 0; r < repetitions; ++r) {
    int64_t ignored = 0;
    Timer timer;
    EvaluatePoses(scene, likelihood, features, previous, poses, &ignored);
    const double ns = 1e9 * timer.Seconds() / n;
    best_ns = r == 0 ? ns : std::min(best_ns, ns);
  }
  if (repetitions > 0)
    std::printf("best of %d: %.0f ns per evaluation (%.2f ns per sample), one thread\n",
                repetitions, best_ns, best_ns * n / double(samples));
  if (particles > 0)
    std::printf("tracker, %d particles: MAP log-likelihood sum %.17g\n", particles,
                RunTracker(scene, options, particles));
  return 0;
}

}  // namespace
}  // namespace conetrack

int main(int argc, char** argv) { return conetrack::Main(argc, argv); }
