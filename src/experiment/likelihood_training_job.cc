#include "conetrack/experiment/likelihood_training_job.h"

#include <omp.h>
#include <spdlog/spdlog.h>

#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/progress.h"
#include "conetrack/core/timing.h"
#include "conetrack/experiment/output_files.h"
#include "conetrack/experiment/resources.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/likelihood_model_io.h"
#include "conetrack/io/video_source.h"
#include "conetrack/likelihood/training_report.h"

namespace conetrack::experiment {
namespace {

namespace fs = std::filesystem;

// The flow samples of one synthetic sequence directory.
void CollectSequence(const fs::path& dir, int index, const LikelihoodTrainingJob& args,
                     const std::vector<std::vector<cv::Mat>>& static_pyramids,
                     likelihood::TrainingSamples* samples) {
  const likelihood::TrainingRunOptions& o = args.options;
  const io::GroundTruth gt = io::ReadGroundTruth(dir / "groundtruth.h5");
  io::VideoSourceOptions video_options;
  video_options.grayscale = true;
  io::VideoSource video(dir / "video.avi", video_options);
  const double pyramid_sigma = image::FeatureOptions().pyramid_sigma;
  std::vector<cv::Mat> previous;
  cv::Mat grey;
  for (int row = 0; video.Read(&grey); ++row) {
    if (row >= gt.NumFrames())
      throw InputError(
          (dir / "video.avi").string(), 0,
          fmt::format("the video has more frames than groundtruth.h5 ({})", gt.NumFrames()));
    image::FrameFeatures frame;
    frame.image_size = grey.size();
    frame.levels = image::GreyPyramid(grey, o.flow_levels, pyramid_sigma);
    if (row >= 1 && row % o.flow_frame_step == 0) {
      frame.previous_levels = previous;
      likelihood::CollectSequenceFlowSamples(gt.camera, gt.body_model,
                                             gt.poses.row(row).transpose(),
                                             gt.poses.row(row - 1).transpose(), frame,
                                             static_pyramids, o.flow, o.seed, index, row, samples);
    }
    previous = std::move(frame.levels);
  }
}

// Pyramids of the first frames of a static-camera video.
std::vector<std::vector<cv::Mat>> StaticPyramids(const fs::path& video_path, int levels) {
  io::VideoSourceOptions options;
  options.grayscale = true;
  options.num_frames = 60;
  io::VideoSource video(video_path, options);
  std::vector<std::vector<cv::Mat>> pyramids;
  cv::Mat grey;
  const double sigma = image::FeatureOptions().pyramid_sigma;
  while (video.Read(&grey)) pyramids.push_back(image::GreyPyramid(grey, levels, sigma));
  if (pyramids.size() < 2)
    throw InputError(video_path.string(), 0, "a static video needs at least 2 frames");
  return pyramids;
}

// The static-camera video (--static-video, default the shared vtest.avi),
// checked with the --sequences directories.
fs::path CheckedStaticVideo(const LikelihoodTrainingJob& args) {
  for (const fs::path& dir : args.sequences)
    for (const char* name : {"groundtruth.h5", "video.avi"})
      if (!fs::exists(dir / name))
        throw InputError((dir / name).string(), 0,
                         "missing: --sequences takes directories "
                         "written by 'conetrack synth'");
  fs::path static_video = args.static_video;
  if (static_video.empty()) static_video = DataDir() / "video" / "vtest.avi";
  if (!args.sequences.empty() && !fs::exists(static_video))
    throw InputError(static_video.string(), 0, "static-camera video not found (--static-video)");
  return static_video;
}

// The edge and ridge samples of every image of `range`, in parallel.
likelihood::TrainingSamples CollectImages(const LabelledRange& range, const body::BodyModel& model,
                                          const likelihood::TrainingRunOptions& o) {
  const int n = static_cast<int>(range.images.size());
  std::vector<likelihood::TrainingSamples> per_image(n);
  std::vector<std::string> errors(n);
  {
    Progress progress("images", n, "images");
#pragma omp parallel for schedule(dynamic, 4)
    for (int i = 0; i < n; ++i) {
      try {
        per_image[i] = likelihood::CollectLabelledImageSamples(
            ImageFeatures(range.images[i], o.edge_sigmas, o.ridge_sigmas), range.images[i].joints,
            model, o.limbs, o.samples, o.seed, range.images[i].number);
      } catch (const Error& e) {
        errors[i] = e.what();
      }
#pragma omp critical(train_progress)
      progress.Tick();
    }
  }
  for (const std::string& e : errors)
    if (!e.empty()) throw InputError(e);
  likelihood::TrainingSamples samples;
  for (const likelihood::TrainingSamples& s : per_image) samples.Append(s);
  return samples;
}

// The flow samples of every --sequences directory into *samples; their
// directories and frames used, for the manifest.
nlohmann::json CollectSequences(const LikelihoodTrainingJob& args, const fs::path& static_video,
                                likelihood::TrainingSamples* samples) {
  nlohmann::json sequences = nlohmann::json::array();
  if (args.sequences.empty()) {
    spdlog::warn("no --sequences: the model has no flow histograms");
    return sequences;
  }
  const auto pyramids = StaticPyramids(static_video, args.options.flow_levels);
  Progress progress("sequences", static_cast<int64_t>(args.sequences.size()), "sequences");
  for (size_t i = 0; i < args.sequences.size(); ++i) {
    const int before = samples->num_flow_frames;
    CollectSequence(args.sequences[i], static_cast<int>(i), args, pyramids, samples);
    sequences.push_back(
        {{"dir", args.sequences[i].string()}, {"frames_used", samples->num_flow_frames - before}});
    progress.Tick();
  }
  return sequences;
}

// The library's training report with what only the command knows: the
// files, the command line, the version, the date, the time taken.
nlohmann::json Manifest(const LikelihoodTrainingJob& args, const LabelledRange& range,
                        const body::BodyModel& model, const likelihood::TrainingSamples& samples,
                        const nlohmann::json& sequences, const fs::path& static_video,
                        double seconds) {
  const likelihood::TrainingRunOptions& o = args.options;
  nlohmann::json manifest = nlohmann::json::parse(
      likelihood::TrainingReportJson(samples, o.edge_sigmas, o.ridge_sigmas, o.samples, o.learn));
  manifest["command_line"] = args.command_line;
  manifest["conetrack_version"] = Version();
  manifest["created"] = UtcNowIso8601();
  manifest["labels"] = args.labels.string();
  manifest["images_dir"] = range.images_dir.string();
  manifest["image_range"] = {
      {"first", args.first}, {"count", args.count}, {"last", args.first + args.count - 1}};
  manifest["num_images"] = samples.num_images;
  manifest["num_limbs"] = samples.num_limbs;
  manifest["body_model"] = model.name();
  manifest["sequences"] = sequences;
  manifest["static_video"] = args.sequences.empty() ? "" : static_video.string();
  manifest["num_flow_frames"] = samples.num_flow_frames;
  manifest["seed"] = o.seed;
  likelihood::TrainingRunOptions copy = o;  // the table's fields, as their YAML text reads
  for (const OptionInfo& f : ListFields(FieldsOf(copy)))
    if (f.kind != "seed")
      manifest["options"][f.path] =
          nlohmann::json::parse(f.kind == "numbers" ? "[" + f.value + "]" : f.value);
  if (args.sequences.empty()) manifest["options"]["flow_levels"] = 0;
  manifest["options"]["refine_width"] = o.samples.refine_width;
  manifest["options"]["torso_and_head"] = o.limbs.torso_and_head;
  manifest["seconds"] = seconds;
  return manifest;
}

}  // namespace

LikelihoodTrainingResult RunLikelihoodTraining(const LikelihoodTrainingJob& args) {
  args.options.Check();
  const LabelledRange range = ReadLabelledRange(args.labels, args.images, args.first, args.count);
  const body::BodyModel model =
      io::ReadBodyModel(args.body.empty() ? DefaultBodyModelPath() : args.body);
  const fs::path static_video = CheckedStaticVideo(args);

  // Output locations are checked before the long work.
  const auto directory = [](const fs::path& p) {
    return p.parent_path().empty() ? fs::path(".") : p.parent_path();
  };
  OutputFiles model_output(directory(args.out));
  model_output.Add(args.out.filename().string());

  const Timer timer;
  likelihood::TrainingSamples samples = CollectImages(range, model, args.options);
  const nlohmann::json sequences = CollectSequences(args, static_video, &samples);

  likelihood::LikelihoodModel trained = likelihood::LearnModel(
      samples, args.options.edge_sigmas, args.options.ridge_sigmas, args.options.learn);

  const double seconds = timer.Seconds();
  nlohmann::json manifest =
      Manifest(args, range, model, samples, sequences, static_video, seconds);
  trained.manifest_json = manifest.dump();

  io::WriteLikelihoodModel(args.out, trained);
  std::vector<std::string> plots;
  if (!args.plots.empty()) plots = PlotLikelihoodModel(args.out, args.plots);
  model_output.Commit();

  return {samples.num_images, samples.num_limbs, samples.num_flow_frames, std::move(trained),
          manifest, plots, seconds};
}

}  // namespace conetrack::experiment
