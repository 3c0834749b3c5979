// conetrack sample-prior: K samples of N frames drawn from a motion prior
// from one start (prior/prior_samples.h), drawn as a strip image or a video
// (synth/sample_sheet.h).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/core/error.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/pose_io.h"
#include "conetrack/io/trial_list.h"
#include "conetrack/io/video_source.h"
#include "conetrack/prior/prior_samples.h"
#include "conetrack/synth/sample_sheet.h"
#include "option_flags.h"
#include "conetrack/experiment/output_files.h"
#include "prior_args.h"
#include "conetrack/experiment/run_settings.h"

namespace conetrack::tools {
namespace {

namespace fs = std::filesystem;

struct SamplePriorArgs {
  experiment::PriorChoice prior;
  fs::path config;  // --config: the priors' noise levels (track.h ReadConfigSettings)
  fs::path start;
  int start_frame = 1;
  fs::path asf;
  double amc_fps = 120.0;
  prior::PriorSamplesOptions sampling;
  synth::SampleSheetOptions sheet;
  int every = 0;
  double fps = 30.0;
  fs::path out;
};

bool HasExtension(const fs::path& path, std::initializer_list<const char*> extensions) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* e : extensions)
    if (ext == e) return true;
  return false;
}

// The start: the body model, the pose at the start and the one a frame before
// (equal for a pose file: then Init, not InitMoving).
struct Start {
  std::shared_ptr<const body::BodyModel> model;
  body::BodyPose previous;
  body::BodyPose pose;
  bool moving = false;
  std::string description;
};

Start ReadStart(const SamplePriorArgs& args) {
  if (!fs::exists(args.start))
    throw InputError(args.start.string(), 0, "--start: the start file does not exist");
  const auto check_frame = [&](int frames) {
    if (args.start_frame < 1 || args.start_frame >= frames)
      throw InputError(args.start.string(), 0,
                       fmt::format("--start-frame must be in [1, {}] (the file has {} frames; "
                                   "frame F - 1 gives the velocity), got {}",
                                   frames - 1, frames, args.start_frame));
  };
  if (HasExtension(args.start, {".yaml", ".yml", ".json"})) {
    auto model = std::make_shared<const body::BodyModel>(io::ReadBodyModel(experiment::DefaultBodyModelPath()));
    const body::BodyPose pose = io::ReadPose(args.start, model);
    const std::vector<std::string> violations = pose.LimitViolations();
    if (!violations.empty())
      throw InputError(
          args.start.string(), 0,
          fmt::format("--start: the pose is outside the model's limits: {}", violations.front()));
    return {model, pose, pose, false, args.start.string() + " (at rest)"};
  }
  if (HasExtension(args.start, {".h5", ".hdf5"})) {
    const io::GroundTruth gt = io::ReadGroundTruth(args.start);
    check_frame(gt.NumFrames());
    const int f = args.start_frame;
    return {gt.body_model, body::BodyPose(gt.body_model, gt.poses.row(f - 1).transpose()),
            body::BodyPose(gt.body_model, gt.poses.row(f).transpose()), true,
            fmt::format("{} frame {}", args.start.string(), f)};
  }
  if (HasExtension(args.start, {".amc", ".bvh"})) {
    auto model = std::make_shared<const body::BodyModel>(io::ReadBodyModel(experiment::DefaultBodyModelPath()));
    const io::TrialList list = io::ReadTrialList(args.start, args.amc_fps, args.asf);
    const prior::MotionTrial trial = experiment::LoadTrial(list.held_out.front(), *model, 30.0);
    check_frame(trial.NumFrames());
    const int f = args.start_frame;
    return {model, body::BodyPose(model, trial.poses[f - 1]), body::BodyPose(model, trial.poses[f]),
            true, fmt::format("{} frame {} (retargeted at 30 Hz)", args.start.string(), f)};
  }
  throw InputError(args.start.string(), 0,
                   "--start: expected a pose file (.yaml, .yml, .json), a ground truth (.h5) or a "
                   "motion file (.amc, .bvh)");
}

void RunSamplePrior(const SamplePriorArgs& args) {
  const int n = args.sampling.frames;
  if (args.every < 0 || args.every > n)
    throw InputError(fmt::format(
        "--every must be in [1, --frames = {}], or 0 for about 8 columns (got {})", n, args.every));
  if (!(args.fps > 0)) throw InputError(fmt::format("--fps must be > 0 (got {})", args.fps));
  if (!(args.amc_fps > 0))
    throw InputError(fmt::format("--amc-fps must be > 0 (got {})", args.amc_fps));
  const bool strip = HasExtension(args.out, {".png"});
  if (!strip && !HasExtension(args.out, {".avi", ".mp4", ".mkv"}))
    throw InputError(
        fmt::format("--out: expected a strip image (.png) or a video (.avi, .mp4, .mkv), got '{}'",
                    args.out.string()));

  const prior::MotionPriorOptions options =
      experiment::MakePriorOptions(args.prior, experiment::ReadConfigSettings(args.config).tracker.prior);
  const Start start = ReadStart(args);
  const std::unique_ptr<prior::MotionPrior> prior =
      prior::MotionPrior::Create(options, start.model);
  const synth::SampleSheet sheet(
      prior::DrawPriorSamples(*prior, start.moving ? std::optional(start.previous) : std::nullopt,
                              start.pose, args.sampling),
      start.pose, args.sheet);

  experiment::OutputFiles outputs(experiment::DirectoryOf(args.out));
  const fs::path out = outputs.Add(args.out.filename().string());
  if (strip) {
    const int every = args.every > 0 ? args.every : std::max(1, (n + 7) / 8);
    const std::vector<int> columns = sheet.StripColumns(every);
    const cv::Mat image = sheet.Strip(columns);
    if (!cv::imwrite(out.string(), image))
      throw InputError(out.string(), 0, "--out: cannot write the PNG file");
    spdlog::info("{}: {} samples (rows) x {} columns (frames 0..{} every {}), {}x{} px, from {}",
                 out.string(), args.sampling.samples, columns.size(), columns.back(), every,
                 image.cols, image.rows, start.description);
  } else {
    io::VideoWriter writer;
    writer.Open(out, args.fps, sheet.VideoSize());
    for (int f = 1; f <= n; ++f)
      writer.Write(sheet.VideoFrame(
          f, fmt::format("{} prior, frame {}/{}", std::string(prior->Name()), f, n)));
    writer.Close();
    spdlog::info("{}: {} frames of {} samples ({}x{} grid), {}x{} px, from {}", out.string(), n,
                 args.sampling.samples, sheet.GridColumns(), sheet.GridRows(),
                 sheet.VideoSize().width, sheet.VideoSize().height, start.description);
  }
  outputs.Commit();
}

}  // namespace

void AddSamplePriorCommand(CLI::App& app) {
  auto args = std::make_shared<SamplePriorArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sample-prior",
      "Draw K samples of N frames from a motion prior, all from one start, to see what the\n"
      "prior believes (like the samples from the example-based prior in Sidenbladh, Black &\n"
      "Sigal, ECCV 2002). The start is a pose file (Init; the constant-velocity prior then\n"
      "starts at rest) or frame F of a ground truth .h5 or of a motion file (.amc/.bvh,\n"
      "retargeted at 30 Hz), frame F-1 giving the velocity (InitMoving). Each sample has its\n"
      "own fixed side camera (from the start pose's right) that keeps all its frames in view,\n"
      "so forward motion shows as displacement to the right; left parts are blue, right parts\n"
      "red, the ground line is the sample's lowest point. A .png is a strip: one row per\n"
      "sample (labelled 1..K on the left), one column every E frames from frame 0 (labelled\n"
      "'f 0', 'f E', ... on top); column 'f 0' is the start pose, the same pose in every row\n"
      "(the reference). Its size is (36 + columns x tile width) x (22 + K x tile height) px.\n"
      "A .avi/.mp4/.mkv is a video of frames 1..N, each a grid of the K samples (labelled\n"
      "1..K). Deterministic for a seed, whatever the number of threads.\n"
      "Example: conetrack sample-prior --prior constant-velocity --amc-fps 30\n"
      "  --start $CONETRACK_DATA/mocap/cmu_amc/35/walk30_00.amc --start-frame 10\n"
      "  --frames 60 --samples 10 --out samples.png");
  AddPriorOptions(cmd, &args->prior);
  AddPriorConfigOption(cmd, &args->config);
  cmd->add_option(
         "--start", args->start,
         "Start: a pose file (.yaml/.json), a ground truth .h5 or a motion file (.amc/.bvh)")
      ->required();
  cmd->add_option("--start-frame", args->start_frame,
                  "F, the start frame of a .h5 or motion file (>= 1; F-1 gives the velocity)")
      ->capture_default_str();
  cmd->add_option("--asf", args->asf,
                  "Skeleton of an .amc start (default: the only .asf beside it)");
  cmd->add_option("--amc-fps", args->amc_fps,
                  "Frame rate of an .amc start (CMU: 120, walk30_*: 30)")
      ->capture_default_str();
  auto sampling = std::make_shared<OptionFlags>(), sheet = std::make_shared<OptionFlags>();
  sampling->AddAll(cmd, FieldsOf(args->sampling));
  cmd->get_option("--frames")->required();
  cmd->add_option("--every", args->every,
                  "E, frames between the strip's columns 0, E, 2E, ... <= N (0: ceil(N / 8), 8 or "
                  "9 columns)")
      ->capture_default_str();
  sheet->AddAll(cmd, FieldsOf(args->sheet));
  cmd->add_option("--fps", args->fps, "Frame rate of a video --out")->capture_default_str();
  cmd->add_option("--out", args->out, "Strip image (.png) or video (.avi, .mp4, .mkv)")->required();
  cmd->callback([args, sampling, sheet] {
    sampling->Apply(FieldsOf(args->sampling));
    sheet->Apply(FieldsOf(args->sheet));
    RunSamplePrior(*args);
  });
}

}  // namespace conetrack::tools
