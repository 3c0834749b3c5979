// The tracking run of experiment/track_job.h.
#include "conetrack/experiment/track_job.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "conetrack/body/kinematics.h"
#include "conetrack/body/limb_chains.h"
#include "conetrack/core/error.h"
#include "conetrack/core/progress.h"
#include "conetrack/experiment/overlay.h"
#include "conetrack/experiment/resources.h"
#include "conetrack/experiment/run_settings.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/camera_io.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/options_yaml.h"
#include "conetrack/io/pose_io.h"
#include "conetrack/io/results.h"
#include "conetrack/io/video_source.h"
#include "conetrack/tracker/island_tracker.h"

namespace conetrack::experiment {
namespace {

namespace fs = std::filesystem;

bool IsHdf5(const fs::path& path) {
  return path.extension() == ".h5" || path.extension() == ".hdf5";
}

// The start of the track: the pose at the first frame and the one before it
// (equal when unknown: the particles then start at rest).
struct InitialState {
  std::shared_ptr<const body::BodyModel> model;
  body::BodyPose previous;
  body::BodyPose pose;
};

InitialState ReadInitialState(const TrackJob& args) {
  if (!fs::exists(args.init))
    throw InputError(args.init.string(), 0, "initial pose file does not exist");
  const bool truth_body = args.settings.body == tracker::kGroundTruthBody;
  std::shared_ptr<const body::BodyModel> model;
  if (!args.settings.body.empty() && !truth_body) {
    model = std::make_shared<const body::BodyModel>(io::ReadBodyModel(args.settings.body));
  }
  if (IsHdf5(args.init)) {
    const io::GroundTruth gt = io::ReadGroundTruth(args.init);
    const int frame = args.init_frame >= 0 ? args.init_frame : args.first_frame;
    if (frame >= gt.NumFrames())
      throw InputError(args.init.string(), 0,
                       fmt::format("--init-frame {} is not a frame of the ground truth (it has {})",
                                   frame, gt.NumFrames()));
    if (truth_body) model = gt.body_model;
    if (!model)
      model = std::make_shared<const body::BodyModel>(gt.body_model->WithoutOptionalParts());
    if (model->NumDofs() != gt.poses.cols())
      throw InputError(args.init.string(), 0,
                       fmt::format("the ground truth has {} DOFs, the body model {}",
                                   gt.poses.cols(), model->NumDofs()));
    const body::BodyPose pose(model, gt.poses.row(frame).transpose());
    // The velocity of the first two frames, carried back one frame (and
    // clamped: a joint at its stop cannot have come from beyond it).
    const int next = std::min(frame + 1, gt.NumFrames() - 1);
    const body::BodyPose after(model, gt.poses.row(next).transpose());
    return {model, pose.Plus(-after.Minus(pose)).Clamped(), pose};
  }
  if (truth_body)
    throw InputError(
        args.init.string(), 0,
        fmt::format("--body {} needs a ground-truth file (.h5) as --init, not a pose file",
                    tracker::kGroundTruthBody));
  if (!model)
    model = std::make_shared<const body::BodyModel>(
        io::ReadBodyModel(DefaultBodyModelPath()).WithoutOptionalParts());
  const body::BodyPose pose = io::ReadPose(args.init, model);
  return {model, pose, pose};
}

// The results' `config`: the inputs and the settings, the trained prior by
// the file it was read from.
std::string ConfigYaml(const TrackJob& a, const tracker::TrackerOptions& o) {
  tracker::TrackingSettings settings = a.settings;
  settings.tracker.prior.model_path = o.prior.model_path;
  settings.tracker.reinit.detector = o.reinit.detector;  // a trained model's weights, as used
  TrackInputs inputs{a.video.string(), a.camera.string(), a.init.string(),
                     a.init_frame,     a.first_frame,     a.frames};
  return io::OptionsYaml([&](OptionVisitor& v) {
    inputs.VisitFields(v);
    settings.VisitFields(v);
  });
}

// The failure detector on the overlay: a chain judged lost has a magenta
// ring at its end joint (wrist, ankle), and a search its result line:
// "reinit right_arm: -512 -> -431 (100 particles)" ("no gain" when none
// was injected), top left.
void DrawReinit(const tracker::IslandTracker& tracker, const tracker::StepResult& r,
                cv::Mat* image) {
  const std::vector<body::LimbChain>* chains = tracker.reinit_chains();
  for (size_t c = 0; chains != nullptr && c < r.reinit_judgements.size() && c < chains->size();
       ++c) {
    if (!r.reinit_judgements[c].lost) continue;
    const Eigen::Vector2d p = r.mean_joints_px.col((*chains)[c].end_joint);
    if (p.allFinite())
      cv::circle(*image, cv::Point2d(p.x(), p.y()), 12, cv::Scalar(255, 0, 255), 2, cv::LINE_AA);
  }
  int line = 0;
  for (const reinit::ReinitEvent& e : r.reinit_events) {
    const std::string text = e.injected > 0
                                 ? fmt::format("reinit {}: {:.0f} -> {:.0f} ({} particles)",
                                               e.chain, e.score_before, e.score_after, e.injected)
                                 : fmt::format("reinit {}: no gain", e.chain);
    cv::putText(*image, text, cv::Point(8, 20 + 18 * line++), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
  }
}

void DrawEstimate(const tracker::IslandTracker& tracker, const tracker::StepResult& r,
                  bool particles, cv::Mat* image) {
  if (particles) {
    const int n = tracker.particles().size();
    const int step = std::max(1, n / 50);
    for (int i = 0; i < n; i += step) {
      for (int j = 0; j < body::kNumJoints; ++j) {
        const auto& p = tracker.projected(i).joints_px.col(j);
        cv::circle(*image, cv::Point2d(p.x(), p.y()), 1, cv::Scalar(255, 200, 0), cv::FILLED);
      }
    }
  }
  const camera::ProjectedBody body = camera::ProjectBody(
      tracker.camera(), tracker.model(),
      body::ForwardKinematics(body::BodyPose(tracker.shared_model(), r.estimate.mean_pose)));
  for (const camera::ProjectedCone& part : body.parts) {
    if (!part.in_front || !part.has_boundaries) continue;
    for (const camera::ConeBoundary& b : part.boundaries) {
      cv::line(*image, cv::Point2d(b.start_px.x(), b.start_px.y()),
               cv::Point2d(b.end_px.x(), b.end_px.y()), cv::Scalar(0, 220, 255), 1, cv::LINE_AA);
    }
  }
  DrawSkeleton(image, r.mean_joints_px);
  DrawReinit(tracker, r, image);
}

void WriteCsvHeader(std::ofstream& csv) {
  csv << "frame";
  for (std::string_view name : body::kJointNames) {
    for (const char* axis : {"x_mm", "y_mm", "z_mm", "u_px", "v_px"})
      csv << ',' << name << '_' << axis;
  }
  csv << ",ess,log_likelihood\n";
}

}  // namespace

void TrackJob::Check() const {
  const TrackJob& args = *this;
  if (args.frames < 0) throw InputError(fmt::format("--frames must be >= 0 (got {})", args.frames));
  if (args.first_frame < 0)
    throw InputError(fmt::format("--first-frame must be >= 0 (got {})", args.first_frame));
  if (args.init_frame < -1)
    throw InputError(fmt::format("--init-frame must be >= 0 (got {})", args.init_frame));
}

namespace {

io::VideoSource OpenVideo(const TrackJob& args, const camera::Camera& camera) {
  io::VideoSourceOptions video_options;
  video_options.first_frame = args.first_frame;
  video_options.num_frames = args.frames > 0 ? args.frames : -1;
  video_options.fps_for_images = args.fps;
  io::VideoSource video(args.video, video_options);
  if (video.width() != camera.width() || video.height() != camera.height())
    throw InputError(
        args.camera.string(), 0,
        fmt::format("the camera's image is {}x{}, but the video {} is {}x{}", camera.width(),
                    camera.height(), args.video.string(), video.width(), video.height()));
  return video;
}

io::ResultsMetadata MetadataOf(const TrackJob& args, const tracker::TrackerOptions& options,
                               const tracker::IslandTracker& tracker, double fps) {
  io::ResultsMetadata metadata;
  metadata.fps = fps;
  metadata.config_yaml = ConfigYaml(args, options);
  metadata.video = args.video.string();
  metadata.seed = options.seed;
  metadata.num_particles = tracker.NumParticles();
  metadata.prior = options.prior.type;
  metadata.cues = tracker.likelihood().CueNames();
  metadata.save_particles = args.save_particles;
  if (const std::vector<body::LimbChain>* chains = tracker.reinit_chains()) {
    for (const body::LimbChain& chain : *chains) metadata.reinit_chains.push_back(chain.name);
    metadata.reinit_features.assign(reinit::kChainFeatureNames.begin(),
                                    reinit::kChainFeatureNames.end());
  }
  return metadata;
}

// The detector's judgements and the searches of the frame, as the results
// file's /reinit rows (chains: the metadata's; NaN for a chain not watched).
void AddReinitRows(const tracker::StepResult& r, const std::vector<std::string>& chains,
                   io::ResultsFrame* row) {
  const auto c = static_cast<int>(chains.size());
  const auto f = static_cast<int>(reinit::kChainFeatureNames.size());
  row->reinit_features = Eigen::MatrixXd::Constant(f, c, std::nan(""));
  row->reinit_probability = Eigen::VectorXd::Constant(c, std::nan(""));
  row->reinit_lost.assign(c, 0);
  for (int k = 0; k < c && k < static_cast<int>(r.reinit_judgements.size()); ++k) {
    const reinit::ChainJudgement& j = r.reinit_judgements[k];
    if (!j.watched) continue;
    row->reinit_features.col(k) = j.features.Vector();
    row->reinit_probability[k] = j.probability;
    row->reinit_lost[k] = j.lost ? 1 : 0;
  }
  for (const reinit::ReinitEvent& e : r.reinit_events) {
    const auto at = std::find(chains.begin(), chains.end(), e.chain);
    CONETRACK_CHECK(at != chains.end(), "reinit event of unknown chain {}", e.chain);
    row->reinit_events.push_back({0, at - chains.begin(), e.probability, e.score_before,
                                  e.score_after, e.evaluations, e.injected});
  }
}

io::ResultsFrame RowOf(const tracker::StepResult& r, int frame_index,
                       const std::vector<std::string>& reinit_chains) {
  io::ResultsFrame row;
  row.frame_index = frame_index;
  row.mean_pose = r.estimate.mean_pose;
  row.map_pose = r.estimate.map_pose;
  row.joints3d = r.estimate.mean_joints;
  row.joints2d = r.mean_joints_px;
  row.joint_spread = r.estimate.joint_spread;
  row.ess = r.estimate.ess;
  row.log_likelihood = r.map_log_likelihood;
  const bool reinitialised = std::any_of(r.reinit_events.begin(), r.reinit_events.end(),
                                         [](const reinit::ReinitEvent& e) { return e.injected > 0; });
  row.flags = (r.degenerate ? int64_t{io::kFlagDegenerateWeights} : 0) |
              (r.resampled ? int64_t{io::kFlagResampled} : 0) |
              (reinitialised ? int64_t{io::kFlagReinitialised} : 0);
  if (!reinit_chains.empty()) AddReinitRows(r, reinit_chains, &row);
  return row;
}

void WriteCsvRow(const io::ResultsFrame& row, std::ofstream& csv) {
  csv << row.frame_index;
  for (int j = 0; j < body::kNumJoints; ++j) {
    csv << ',' << row.joints3d(0, j) << ',' << row.joints3d(1, j) << ',' << row.joints3d(2, j)
        << ',' << row.joints2d(0, j) << ',' << row.joints2d(1, j);
  }
  csv << ',' << row.ess << ',' << row.log_likelihood << '\n';
}

// The optional outputs beside the results file: the overlay and the CSV.
struct SideOutputs {
  io::VideoWriter overlay;
  std::ofstream csv;
  SideOutputs(const TrackJob& args, double fps, const camera::Camera& camera) {
    if (!args.overlay.empty())
      overlay.Open(args.overlay, fps, cv::Size(camera.width(), camera.height()));
    if (!args.csv.empty()) {
      csv.open(args.csv);
      if (!csv) throw InputError(args.csv.string(), 0, "cannot create the CSV file");
      WriteCsvHeader(csv);
    }
  }
  void Write(const TrackJob& args, const tracker::IslandTracker& tracker,
             const tracker::StepResult& r, const io::ResultsFrame& row, const cv::Mat& frame) {
    if (overlay.is_open()) {
      cv::Mat image = frame.channels() == 3 ? frame.clone() : cv::Mat();
      if (image.empty()) cv::cvtColor(frame, image, cv::COLOR_GRAY2BGR);
      DrawEstimate(tracker, r, args.overlay_particles, &image);
      overlay.Write(image);
    }
    if (csv.is_open()) WriteCsvRow(row, csv);
  }
};

}  // namespace

void RunTrackJob(const TrackJob& args) {
  args.Check();
  const tracker::TrackerOptions options = MakeTrackerOptions(args.settings);  // option errors first
  const InitialState init = ReadInitialState(args);
  const camera::Camera camera = io::ReadCamera(args.camera);
  io::VideoSource video = OpenVideo(args, camera);
  tracker::IslandTracker tracker(init.model, camera, options);
  try {
    tracker.Initialize(init.previous, init.pose);
  } catch (const InputError& e) {
    throw InputError(args.init.string(), 0, e.what());
  }
  if (!args.out.parent_path().empty()) fs::create_directories(args.out.parent_path());
  const double fps = video.fps() > 0 ? video.fps() : args.fps;
  const io::ResultsMetadata metadata = MetadataOf(args, options, tracker, fps);
  io::ResultsWriter results(args.out, camera, *init.model, metadata);
  SideOutputs side(args, fps, camera);
  Progress progress("track", video.NumFrames(), "frames");
  cv::Mat frame;
  int frame_index = 0;
  while (video.Read(&frame, &frame_index)) {
    const tracker::StepResult r = tracker.Step(frame);
    io::ResultsFrame row = RowOf(r, frame_index, metadata.reinit_chains);
    if (args.save_particles) {
      row.particle_poses = &tracker.particles().poses;
      row.log_weights = &tracker.particles().log_weights;
    }
    results.AppendFrame(row);
    if (r.degenerate)
      spdlog::warn("frame {}: degenerate weights (no finite likelihood)", frame_index);
    for (const reinit::ReinitEvent& e : r.reinit_events)
      spdlog::info("frame {}: {} judged lost (P {:.2f}); search of {} evaluations: log ratio "
                   "{:.1f} -> {:.1f}, {} particles replaced",
                   frame_index, e.chain, e.probability, e.evaluations, e.score_before,
                   e.score_after, e.injected);
    side.Write(args, tracker, r, row, frame);
    progress.Tick(1, fmt::format("ESS {:.0f}/{}", r.estimate.ess, tracker.NumParticles()));
  }
  progress.Finish();
  if (results.num_frames() == 0) throw InputError(args.video.string(), 0, "no frames to track");
  results.Close();
  spdlog::info("results: {} ({} frames)", args.out.string(), results.num_frames());
  if (!args.overlay.empty()) spdlog::info("overlay: {}", args.overlay.string());
  if (!args.csv.empty()) spdlog::info("joints CSV: {}", args.csv.string());
}

void TrackInputs::VisitFields(OptionVisitor& v) {
  TextField(v, "video", &video, "The video tracked", true);
  TextField(v, "camera", &camera, "Its camera calibration", true);
  TextField(v, "init", &init, "The initial pose's file", true);
  v.Integer("init_frame", &init_frame, Range::AtLeast(-1), "Frame of a ground-truth init");
  v.Integer("first_frame", &first_frame, Range::AtLeast(0), "First frame tracked");
  v.Integer("frames", &frames, Range::AtLeast(0), "Frames tracked; 0 = all");
}

}  // namespace conetrack::experiment
