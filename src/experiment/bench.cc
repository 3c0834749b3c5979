// The benchmark of experiment/bench.h.
#include "conetrack/experiment/bench.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <thread>

#include "conetrack/body/kinematics.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/random.h"
#include "conetrack/core/timing.h"
#include "conetrack/experiment/resources.h"
#include "conetrack/experiment/run_settings.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/video_source.h"
#include "conetrack/likelihood/likelihood.h"
#include "conetrack/likelihood/throughput.h"
#include "conetrack/prior/motion_prior.h"
#include "conetrack/synth/appearance.h"
#include "conetrack/synth/renderer.h"
#include "conetrack/synth/scene.h"
#include "conetrack/synth/walking.h"
#include "conetrack/tracker/island_tracker.h"
#include "conetrack/tracker/tracker.h"

namespace conetrack::experiment {
namespace {

using nlohmann::json;

// The performance targets (README): on 2 cores; evaluations per second with
// the edge cue alone (the tracking issue) and with edge, ridge and flow (the
// learned likelihood issue).
constexpr double kTargetEvalsPerSecond = 250000.0;
constexpr double kTargetEvalsPerSecondAllCues = 100000.0;
constexpr double kTargetFrameMs = 33.0;  // at 1000 particles
constexpr int kTargetFrameParticles = 1000;
constexpr double kTargetNsPerSample = 5.0;

// One run's inputs: the options, the settings and the tracker options made
// of them (every run's but num_particles and seed).
struct BenchArgs : BenchOptions {
  std::string config;
  tracker::TrackingSettings settings;
  tracker::TrackerOptions options;
};

struct Scene {
  std::shared_ptr<const body::BodyModel> render_model;  // with hands and feet
  std::shared_ptr<const body::BodyModel> model;         // the parts a tracker uses
  camera::Camera camera;
  std::vector<body::BodyPose> poses;  // of `model`
  std::vector<cv::Mat> frames;        // CV_8UC3
  std::vector<cv::Mat> grey;          // CV_8UC1
  std::string background;
};

// "500,1000" -> {500, 1000}; InputError naming the flag otherwise.
std::vector<int> ParseParticleCounts(const std::string& text) {
  std::vector<int> counts;
  for (const std::string& item : SplitCommas(text)) {
    const double x = ParseNumber(item, "--particles-list entries");
    if (x != std::floor(x) || std::abs(x) > 1e9)
      throw InputError(fmt::format("--particles-list entries must be whole numbers (got '{}')", item));
    counts.push_back(static_cast<int>(x));
  }
  return counts;
}

// VmHWM (peak resident set) or VmRSS of this process, kB; -1 if unknown.
long ProcStatusKb(const std::string& key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(key + ":", 0) == 0) return std::atol(line.c_str() + key.size() + 1);
  }
  return -1;
}

// The 1-minute load average (/proc/loadavg); -1 if unknown. Other work on the
// machine takes cores from the OpenMP loops (their spinning barriers then wait
// for preempted threads), so the figures are only comparable on an idle machine.
double LoadAverage() {
  std::ifstream loadavg("/proc/loadavg");
  double load = -1;
  loadavg >> load;
  return loadavg ? load : -1.0;
}

Scene MakeScene(const BenchArgs& args) {
  Scene scene;
  scene.render_model =
      std::make_shared<const body::BodyModel>(io::ReadBodyModel(DefaultBodyModelPath()));
  if (args.settings.body == tracker::kGroundTruthBody)
    scene.model = scene.render_model;
  else
    scene.model = std::make_shared<const body::BodyModel>(
        args.settings.body.empty() ? scene.render_model->WithoutOptionalParts()
                                   : io::ReadBodyModel(args.settings.body));
  // The walk is the shipped body's; a configured body must move the same DOFs.
  if (scene.model->DofNames() != scene.render_model->DofNames())
    throw InputError(fmt::format(
        "{}: body '{}' has other DOFs than the walk's body (models/body/sidenbladh.yaml: {} DOFs)",
        args.config, args.settings.body, scene.render_model->NumDofs()));
  const synth::WalkingGait gait(scene.render_model, synth::WalkingOptions{});
  const std::vector<body::BodyPose> render_poses = gait.Sequence(30.0, args.frames);
  synth::SequenceCameraOptions camera_options;
  camera_options.width = 640;
  camera_options.height = 480;
  scene.camera = synth::CameraForSequence(render_poses, camera_options);
  cv::Mat background_frame;
  scene.background = "plain grey";
  if (const auto video = FindDataFile("video/vtest.avi"); !video.empty()) {
    io::VideoSourceOptions options;
    options.num_frames = 1;
    io::VideoSource source(video, options);
    if (source.Read(&background_frame)) scene.background = video.string();
  }
  const cv::Mat background = synth::FitBackground(background_frame, 640, 480);
  synth::RenderOptions render;
  render.noise_sigma = 2.0;
  const synth::Appearance appearance = synth::Appearance::Default(*scene.render_model);
  for (int i = 0; i < args.frames; ++i) {
    const auto world_from_part = body::ForwardKinematics(render_poses[i]);
    scene.frames.push_back(synth::Render(scene.camera, *scene.render_model, world_from_part,
                                         background, appearance, render, 1000 + i)
                               .image);
    scene.grey.push_back(tracker::ToGrey(scene.frames.back()));
    scene.poses.emplace_back(scene.model, render_poses[i].values());
  }
  return scene;
}

// The poses of one propagation of the prior from the true pose of frame 1:
// the spread of the tracker's particles on the frame after an initialisation.
Eigen::MatrixXd PropagatedPoses(const BenchArgs& args, const Scene& scene) {
  const int n = args.eval_particles;
  const auto prior = prior::MotionPrior::Create(args.options.prior, scene.model);
  Rng init_rng(args.seed, {0});
  const Eigen::VectorXd latent = prior->Init(scene.poses[1], init_rng);
  Eigen::MatrixXd poses(scene.model->NumDofs(), n);
  for (int i = 0; i < n; ++i) {
    Rng rng(args.seed, {1, static_cast<uint64_t>(i)});
    poses.col(i) = prior->ToPose(prior->Propagate(latent, rng)).values();
  }
  return poses;
}

// Frame 1's features in `roi` as the likelihood reads them, with frame 0's
// levels when it reads the previous frame.
image::FrameFeatures LikelihoodFeatures(const BenchArgs& args, const Scene& scene,
                                        const likelihood::Likelihood& likelihood,
                                        const cv::Rect& roi) {
  image::FeatureOptions feature_options;
  feature_options.sigmas = args.options.feature_sigmas;
  feature_options.second_order = false;  // the cues ask for what they read
  likelihood.AddFeatureNeeds(&feature_options);
  feature_options.roi = roi;
  image::FrameFeatures features = image::ComputeFrameFeatures(scene.grey[1], feature_options);
  if (likelihood.NeedsPreviousFrame())
    features.previous_levels = image::GreyPyramid(scene.grey[0], feature_options.pyramid_levels,
                                                  feature_options.pyramid_sigma);
  return features;
}

// (a) Likelihood evaluations per second on perturbed poses around frame 1's.
json BenchLikelihood(const BenchArgs& args, const Scene& scene, const cv::Rect& roi) {
  const body::BodyModel& model = *scene.model;
  const likelihood::Likelihood likelihood(args.options.likelihood);
  const image::FrameFeatures features = LikelihoodFeatures(args, scene, likelihood, roi);
  // The flow cue's previous body: frame 0's true pose (the tracker passes
  // each particle's ancestor; the cost is the same).
  const camera::ProjectedBody previous_body =
      camera::ProjectBody(scene.camera, model, body::ForwardKinematics(scene.poses[0]));
  const camera::ProjectedBody* previous =
      likelihood.NeedsPreviousFrame() ? &previous_body : nullptr;
  const Eigen::MatrixXd poses = PropagatedPoses(args, scene);
  const int n = args.eval_particles;
  const int threads = omp_get_max_threads();
  const likelihood::ThroughputResult measured = likelihood::MeasureThroughput(
      likelihood, scene.camera, model, poses, features, previous, args.min_time_s);
  spdlog::debug("likelihood checksum {}", measured.likelihood_only.checksum);

  const auto rates = [threads](const likelihood::Throughput& t) {
    const double s = t.seconds;
    return json{{"evaluations", t.evaluations},
                {"samples", t.samples},
                {"seconds", s},
                {"evals_per_s", t.evaluations / s},
                {"mean_samples_per_eval", double(t.samples) / double(t.evaluations)},
                {"ns_per_sample", 1e9 * s / double(t.samples)},
                {"ns_per_sample_per_thread", 1e9 * threads * s / double(t.samples)}};
  };
  json result = rates(measured.full);
  result["particles"] = n;
  result["threads"] = threads;
  result["cues"] = likelihood.CueNames();
  result["likelihood_only"] = rates(measured.likelihood_only);
  return result;
}

// Mean wall time of ComputeFrameFeatures (ms), repeated for >= min_time.
double FeatureMs(const cv::Mat& grey, const image::FeatureOptions& options, double min_time_s,
                 int* repetitions) {
  int n = 0;
  Timer timer;
  do {
    const image::FrameFeatures features = image::ComputeFrameFeatures(grey, options);
    if (features.scales.empty()) throw InternalError("no feature scales");
    ++n;
  } while (timer.Seconds() < min_time_s);
  *repetitions = n;
  return 1e3 * timer.Seconds() / n;
}

// (b) Feature computation on the tracker's ROI and on the whole image.
json BenchFeatures(const BenchArgs& args, const Scene& scene, const cv::Rect& roi) {
  image::FeatureOptions feature_options;
  feature_options.sigmas = args.options.feature_sigmas;
  feature_options.second_order = false;
  likelihood::Likelihood(args.options.likelihood).AddFeatureNeeds(&feature_options);
  feature_options.roi = roi;
  int roi_reps = 0, whole_reps = 0;
  const double roi_ms = FeatureMs(scene.grey[1], feature_options, args.min_time_s / 2, &roi_reps);
  feature_options.roi = cv::Rect();
  const double whole_ms =
      FeatureMs(scene.grey[1], feature_options, args.min_time_s / 2, &whole_reps);
  return json{{"roi", {roi.x, roi.y, roi.width, roi.height}},
              {"roi_ms", roi_ms},
              {"roi_repetitions", roi_reps},
              {"whole_image", {scene.camera.width(), scene.camera.height()}},
              {"whole_image_ms", whole_ms},
              {"whole_image_repetitions", whole_reps},
              {"sigmas", feature_options.sigmas},
              {"ridge_sigmas", feature_options.ridge_sigmas},
              {"pyramid_levels", feature_options.pyramid_levels},
              {"second_order", feature_options.second_order}};
}

tracker::TrackerOptions TrackerOptionsFor(const BenchArgs& args, int particles) {
  tracker::TrackerOptions options = args.options;
  options.num_particles = particles;
  options.seed = args.seed;
  return options;
}

// The ROI the tracker computes the features in on frame 1.
cv::Rect TrackerRoi(const BenchArgs& args, const Scene& scene) {
  tracker::Tracker tracker(scene.model, scene.camera, TrackerOptionsFor(args, args.eval_particles));
  tracker.Initialize(scene.poses[0]);
  tracker.Step(scene.frames[0]);
  return tracker.Step(scene.frames[1]).roi;
}

// (c) Tracker steps over the frames. Frame 0 has one likelihood layer (the
// particles are at the initial pose), so the step statistics are of frames 1..
json BenchTracker(const BenchArgs& args, const Scene& scene, int particles) {
  const tracker::TrackerOptions options = TrackerOptionsFor(args, particles);
  tracker::IslandTracker tracker(scene.model, scene.camera, options);
  tracker.Initialize(scene.poses[0]);
  double step_sum = 0, step_max = 0, features_sum = 0, particles_sum = 0, samples_sum = 0;
  double computed_sum = 0, reinit_ms_sum = 0;
  int first_evaluations = 0, evaluations = -1, reinit_frames = 0, reinit_searches = 0;
  bool evaluations_constant = true;
  for (int f = 0; f < static_cast<int>(scene.frames.size()); ++f) {
    Timer timer;
    const tracker::StepResult r = tracker.Step(scene.frames[f]);
    const double ms = 1e3 * timer.Seconds();
    if (f == 0) {
      first_evaluations = r.evaluations;
      continue;
    }
    if (evaluations >= 0 && r.evaluations != evaluations) evaluations_constant = false;
    evaluations = r.evaluations;
    step_sum += ms;
    step_max = std::max(step_max, ms);
    // The frames on which the re-initialiser searched (--config with reinit).
    if (!r.reinit_events.empty()) {
      ++reinit_frames;
      reinit_searches += static_cast<int>(r.reinit_events.size());
      reinit_ms_sum += ms;
    }
    features_sum += r.features_ms;
    particles_sum += r.particles_ms;
    samples_sum += r.mean_samples;
    computed_sum += r.computed_evaluations;
  }
  const int steps = static_cast<int>(scene.frames.size()) - 1;
  return json{{"particles", particles},
              {"frames", steps + 1},
              {"timed_frames", steps},
              {"islands", tracker.NumIslands()},
              {"layers_per_frame", tracker.island(0).LayersPerFrame()},
              {"step_ms_mean", step_sum / steps},
              {"step_ms_max", step_max},
              {"features_ms_mean", features_sum / steps},
              {"particles_ms_mean", particles_sum / steps},
              {"evaluations_per_frame", evaluations},
              {"computed_evaluations_per_frame_mean", computed_sum / steps},
              {"evaluations_constant", evaluations_constant},
              {"first_frame_evaluations", first_evaluations},
              {"mean_samples_per_eval", samples_sum / steps},
              {"reinit_frames", reinit_frames},
              {"reinit_searches", reinit_searches},
              {"reinit_frame_ms_mean", reinit_frames > 0 ? json(reinit_ms_sum / reinit_frames)
                                                         : json(nullptr)},
              {"other_frame_ms_mean", reinit_frames < steps
                                          ? json((step_sum - reinit_ms_sum) / (steps - reinit_frames))
                                          : json(nullptr)},
              {"peak_rss_kb", ProcStatusKb("VmHWM")}};
}

// Frame k of a run of any length over the rendered frames, back and forth
// (0, 1, ..., F-1, F-2, ..., 1, 0, 1, ...) so that the motion stays continuous.
int PingPong(int k, int num_frames) {
  if (num_frames == 1) return 0;
  const int period = 2 * (num_frames - 1);
  const int m = k % period;
  return m < num_frames ? m : period - m;
}

// --memory-frames: 2000 particles over N frames; VmHWM at frames 10, N/2, N.
json BenchMemory(const BenchArgs& args, const Scene& scene) {
  const int particles = 2000;
  const int n = args.memory_frames;
  tracker::IslandTracker tracker(scene.model, scene.camera, TrackerOptionsFor(args, particles));
  tracker.Initialize(scene.poses[0]);
  std::vector<int> checkpoints = {std::min(10, n), std::max(1, n / 2), n};
  std::sort(checkpoints.begin(), checkpoints.end());
  checkpoints.erase(std::unique(checkpoints.begin(), checkpoints.end()), checkpoints.end());
  json samples = json::array();
  const int num_frames = static_cast<int>(scene.frames.size());
  for (int k = 0; k < n; ++k) {
    tracker.Step(scene.frames[PingPong(k, num_frames)]);
    if (std::find(checkpoints.begin(), checkpoints.end(), k + 1) != checkpoints.end()) {
      samples.push_back(json{{"frame", k + 1},
                             {"vm_hwm_kb", ProcStatusKb("VmHWM")},
                             {"vm_rss_kb", ProcStatusKb("VmRSS")}});
      spdlog::info("memory run: frame {} of {}, VmHWM {} kB", k + 1, n, ProcStatusKb("VmHWM"));
    }
  }
  return json{{"particles", particles}, {"frames", n}, {"checkpoints", samples}};
}

json Targets(const json& result) {
  json targets = json::object();
  const double evals = result["likelihood"]["evals_per_s"];
  const double ns = result["likelihood"]["ns_per_sample"];
  const bool edge_only = result["likelihood"]["cues"] == json::array({"edge"});
  const double target = edge_only ? kTargetEvalsPerSecond : kTargetEvalsPerSecondAllCues;
  targets["evals_per_s"] = {{"target", target}, {"value", evals}, {"met", evals >= target}};
  targets["ns_per_sample"] = {
      {"target", kTargetNsPerSample}, {"value", ns}, {"met", ns <= kTargetNsPerSample}};
  for (const json& run : result["tracker"]) {
    if (run["particles"] == kTargetFrameParticles) {
      const double ms = run["step_ms_mean"];
      targets["frame_ms_at_1000"] = {
          {"target", kTargetFrameMs}, {"value", ms}, {"met", ms <= kTargetFrameMs}};
    }
  }
  return targets;
}

void PrintMachineAndScene(const json& r, std::FILE* out) {
  const json& m = r["machine"];
  std::fprintf(out, "conetrack %s bench, %s\n", r["conetrack_version"].get<std::string>().c_str(),
              r["date_utc"].get<std::string>().c_str());
  std::fprintf(out, "machine: %d hardware threads, OpenMP max threads %d (used %d), load average %.2f\n",
              m["hardware_threads"].get<int>(), m["omp_max_threads"].get<int>(),
              m["threads_used"].get<int>(), m["load_average_1min"].get<double>());
  if (m["load_average_1min"].get<double>() > 0.5)
    std::fprintf(out, "  (the machine was busy: the figures are below what an idle one gives)\n");
  const json& s = r["scene"];
  std::fprintf(out, "scene: %dx%d synthetic walk, %d frames, background %s, %d parts / %d DOFs tracked\n",
              s["width"].get<int>(), s["height"].get<int>(), s["frames"].get<int>(),
              s["background"].get<std::string>().c_str(), s["parts"].get<int>(),
              s["dofs"].get<int>());
}

void PrintLikelihoodAndFeatures(const json& r, std::FILE* out) {
  const json& l = r["likelihood"];
  const json& lo = l["likelihood_only"];
  std::fprintf(out, "\n(a) likelihood evaluations (%d perturbed poses, %d threads, cue %s)\n",
              l["particles"].get<int>(), l["threads"].get<int>(), l["cues"].dump().c_str());
  std::fprintf(out, "  %-28s %12s %14s %10s %16s\n", "", "evals/s", "samples/eval", "ns/sample",
              "ns/sample*thread");
  std::fprintf(out, "  %-28s %12.0f %14.1f %10.2f %16.2f\n", "FK + projection + likelihood",
              l["evals_per_s"].get<double>(), l["mean_samples_per_eval"].get<double>(),
              l["ns_per_sample"].get<double>(), l["ns_per_sample_per_thread"].get<double>());
  std::fprintf(out, "  %-28s %12.0f %14.1f %10.2f %16.2f\n", "likelihood only",
              lo["evals_per_s"].get<double>(), lo["mean_samples_per_eval"].get<double>(),
              lo["ns_per_sample"].get<double>(), lo["ns_per_sample_per_thread"].get<double>());

  const json& f = r["features"];
  std::fprintf(out, "\n(b) features per frame (sigmas %s)\n", f["sigmas"].dump().c_str());
  std::fprintf(out, "  tracker ROI %dx%d at (%d, %d): %8.2f ms\n", f["roi"][2].get<int>(),
              f["roi"][3].get<int>(), f["roi"][0].get<int>(), f["roi"][1].get<int>(),
              f["roi_ms"].get<double>());
  std::fprintf(out, "  whole image %dx%d:          %8.2f ms\n", f["whole_image"][0].get<int>(),
              f["whole_image"][1].get<int>(), f["whole_image_ms"].get<double>());
}

void PrintTracker(const json& r, std::FILE* out) {
  const json& s = r["scene"];
  const std::string config = s["config"].get<std::string>();
  std::fprintf(out, 
      "\n(c) tracker step (%s, %d partition passes, %d island(s) of the particles, "
      "prior %s; frames 1.. timed; frame 0 has one layer)\n",
      config.empty() ? "default options" : ("options of " + config).c_str(),
      s["partition_passes"].get<int>(), s.value("islands", 1),
      s["prior"].get<std::string>().c_str());
  std::fprintf(out, "  %9s %10s %10s %12s %13s %11s %9s %13s %13s\n", "particles", "mean ms", "max ms",
              "features ms", "particles ms", "evals/frame", "computed", "samples/eval",
              "peak RSS MB");
  for (const json& t : r["tracker"]) {
    std::fprintf(out, "  %9d %10.2f %10.2f %12.2f %13.2f %11d %9.0f %13.1f %13.1f\n",
                t["particles"].get<int>(), t["step_ms_mean"].get<double>(),
                t["step_ms_max"].get<double>(), t["features_ms_mean"].get<double>(),
                t["particles_ms_mean"].get<double>(), t["evaluations_per_frame"].get<int>(),
                t["computed_evaluations_per_frame_mean"].get<double>(),
                t["mean_samples_per_eval"].get<double>(), t["peak_rss_kb"].get<double>() / 1024.0);
  }
  for (const json& t : r["tracker"]) {
    if (t.value("reinit_frames", 0) == 0) continue;
    std::fprintf(out, "  %d particles: %d frames with a re-initialisation search (%d searches), "
                      "%.2f ms mean step on them, %.2f ms on the others\n",
                 t["particles"].get<int>(), t["reinit_frames"].get<int>(),
                 t["reinit_searches"].get<int>(), t["reinit_frame_ms_mean"].get<double>(),
                 t["other_frame_ms_mean"].is_null() ? 0.0 : t["other_frame_ms_mean"].get<double>());
  }
}

void PrintMemoryAndTargets(const json& r, std::FILE* out) {
  const std::string config = r["scene"]["config"].get<std::string>();
  if (r.contains("memory")) {
    const json& mem = r["memory"];
    std::fprintf(out, "\nmemory: %d particles over %d frames\n", mem["particles"].get<int>(),
                mem["frames"].get<int>());
    for (const json& c : mem["checkpoints"]) {
      std::fprintf(out, "  after frame %6d: VmHWM %8.1f MB, VmRSS %8.1f MB\n", c["frame"].get<int>(),
                  c["vm_hwm_kb"].get<double>() / 1024.0, c["vm_rss_kb"].get<double>() / 1024.0);
    }
  }
  std::fprintf(out, "\ntargets%s\n", config.empty() ? "" : " (set for the default settings)");
  const json& t = r["targets"];
  const auto line = [&](const char* key, const char* label, const char* op, const char* unit) {
    if (!t.contains(key)) return;
    std::fprintf(out, "  %-34s %s %10.2f %-8s measured %10.2f  %s\n", label, op,
                t[key]["target"].get<double>(), unit, t[key]["value"].get<double>(),
                t[key]["met"].get<bool>() ? "met" : "NOT MET");
  };
  line("evals_per_s", "evaluations per second (2 cores)", ">=", "evals/s");
  line("frame_ms_at_1000", "frame step at 1000 particles", "<=", "ms");
  line("ns_per_sample", "ns per sample (wall / samples)", "<=", "ns");
}


json RunBenchWith(const BenchArgs& args, int omp_default_threads) {
  json result;
  result["conetrack_version"] = Version();
  result["date_utc"] = UtcNowIso8601();
  result["machine"] = {{"hardware_threads", static_cast<int>(std::thread::hardware_concurrency())},
                       {"omp_max_threads", omp_default_threads},
                       {"threads_used", omp_get_max_threads()},
                       {"load_average_1min", LoadAverage()}};

  spdlog::info("rendering {} frames of a synthetic 640x480 walk", args.frames);
  const Scene scene = MakeScene(args);
  result["scene"] = {{"width", scene.camera.width()},
                     {"height", scene.camera.height()},
                     {"frames", args.frames},
                     {"background", scene.background},
                     {"parts", scene.model->NumParts()},
                     {"dofs", scene.model->NumDofs()},
                     {"partition_passes", args.options.partition_passes},
                     {"islands", args.options.islands},
                     {"prior", args.settings.tracker.prior.type},
                     {"likelihood_model", args.settings.tracker.likelihood.model_path},
                     {"config", args.config}};

  const cv::Rect roi = TrackerRoi(args, scene);
  spdlog::info("likelihood evaluations on {} poses ({} threads)", args.eval_particles,
               omp_get_max_threads());
  result["likelihood"] = BenchLikelihood(args, scene, roi);
  spdlog::info("feature computation");
  result["features"] = BenchFeatures(args, scene, roi);
  result["tracker"] = json::array();
  for (const int particles : args.particles_list) {
    spdlog::info("tracker: {} particles over {} frames", particles, args.frames);
    result["tracker"].push_back(BenchTracker(args, scene, particles));
  }
  if (args.memory_frames > 0) {
    spdlog::info("memory: 2000 particles over {} frames", args.memory_frames);
    result["memory"] = BenchMemory(args, scene);
  }
  result["targets"] = Targets(result);

  return result;
}

}  // namespace

void BenchOptions::VisitFields(OptionVisitor& v) {
  v.Text(
      "particles_list", "Particle counts of the tracker runs (c), comma separated",
      [this] { return fmt::format("{}", fmt::join(particles_list, ",")); },
      [this](const std::string& text) { particles_list = ParseParticleCounts(text); });
  v.Integer("frames", &frames, Range::AtLeast(2), "Frames rendered and tracked");
  v.Integer("threads", &threads, Range::AtLeast(0), "OpenMP threads; 0 = OpenMP's default");
  v.Number("min_time", &min_time_s, Range::AtLeast(0),
           "Minimum duration of each timing loop of (a) and of (b) in total (s)");
  v.Integer("eval_particles", &eval_particles, Range::Closed(1, 1000000),
            "Poses evaluated per pass in (a)");
  v.Integer("memory_frames", &memory_frames, Range::AtLeast(0),
            "Frames of the memory run at 2000 particles; 0 = skip");
  v.Seed("seed", &seed, "Seed of the tracker and the perturbed poses");
}

void BenchOptions::Check() const {
  if (particles_list.empty()) throw InputError("--particles-list is empty");
  for (const int p : particles_list)
    if (p < 1 || p > 1000000)
      throw InputError(fmt::format("--particles-list entries must be in [1, 1000000] (got {})", p));
  CheckFieldsOf(*this);
}

json RunBench(const BenchOptions& options, const tracker::TrackingSettings& settings,
              const std::string& config) {
  options.Check();
  const int omp_default_threads = omp_get_max_threads();
  if (options.threads > 0) omp_set_num_threads(options.threads);
  BenchArgs args{options, config, settings, MakeTrackerOptions(settings)};
  return RunBenchWith(args, omp_default_threads);
}

void PrintBenchTable(const json& r, std::FILE* out) {
  PrintMachineAndScene(r, out);
  PrintLikelihoodAndFeatures(r, out);
  PrintTracker(r, out);
  PrintMemoryAndTargets(r, out);
}

}  // namespace conetrack::experiment
