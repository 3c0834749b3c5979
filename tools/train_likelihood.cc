// conetrack train-likelihood: learns the edge, ridge and flow likelihood
// histograms (likelihood/training.h) from LSP-labelled images and synthetic
// sequences, and writes them as a likelihood model (io/likelihood_model_io.h).
#include <omp.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "command.h"
#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/progress.h"
#include "conetrack/core/timing.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/joint_labels.h"
#include "conetrack/io/likelihood_model_io.h"
#include "conetrack/io/video_source.h"
#include "conetrack/likelihood/training.h"
#include "conetrack/likelihood/training_report.h"
#include "option_flags.h"
#include "conetrack/experiment/output_files.h"

#ifndef CONETRACK_SCRIPTS_DIR
#define CONETRACK_SCRIPTS_DIR "scripts"
#endif

namespace conetrack::tools {

namespace fs = std::filesystem;

namespace {

struct TrainArgs {
  fs::path labels;
  fs::path images;  // empty: the labels file's directory
  int first = 1;
  int count = 2500;
  std::vector<fs::path> sequences;
  fs::path static_video;  // empty: $CONETRACK_DATA/video/vtest.avi
  fs::path out;
  fs::path plots;
  fs::path body;
  likelihood::TrainingRunOptions options;
  bool json = false;
  std::string command_line;
};

// The flow samples of one synthetic sequence directory.
void CollectSequence(const fs::path& dir, int index, const TrainArgs& args,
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
fs::path CheckedStaticVideo(const TrainArgs& args) {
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
nlohmann::json CollectSequences(const TrainArgs& args, const fs::path& static_video,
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

void PrintTable(const TrainArgs& args, const likelihood::TrainingSamples& samples,
                const likelihood::LikelihoodModel& trained, const nlohmann::json& manifest,
                const std::vector<std::string>& plots, double seconds) {
  std::printf("trained %s from %d images (%d limbs), %d flow frames, in %.1f s\n", args.out.c_str(),
              samples.num_images, samples.num_limbs, samples.num_flow_frames, seconds);
  std::printf("%-6s %8s %10s %10s\n", "cue", "scale", "on", "off");
  for (const likelihood::CueHistogram& h : trained.histograms)
    std::printf("%-6s %8g %10.0f %10.0f\n", h.cue.c_str(), h.scale, h.count_on.sum(),
                h.count_off.sum());
  for (const auto& s : manifest["signed_edge"]["statistics"])
    std::printf("signed edge at sigma %g: fraction > 0 = %.3f, skewness = %.3f (%lld samples)\n",
                s["scale"].get<double>(), s["fraction_positive"].get<double>(),
                s["skewness"].get<double>(), static_cast<long long>(s["count"].get<int64_t>()));
  for (const std::string& p : plots) std::printf("plot: %s\n", p.c_str());
}

// The library's training report with what only the command knows: the
// files, the command line, the version, the date, the time taken.
nlohmann::json Manifest(const TrainArgs& args, const LabelledRange& range,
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

void RunTrain(const TrainArgs& args) {
  args.options.Check();
  const LabelledRange range = ReadLabelledRange(args.labels, args.images, args.first, args.count);
  const body::BodyModel model =
      io::ReadBodyModel(args.body.empty() ? experiment::DefaultBodyModelPath() : args.body);
  const fs::path static_video = CheckedStaticVideo(args);

  // Output locations are checked before the long work.
  const auto directory = [](const fs::path& p) {
    return p.parent_path().empty() ? fs::path(".") : p.parent_path();
  };
  experiment::OutputFiles model_output(directory(args.out));
  model_output.Add(args.out.filename().string());

  const Timer timer;
  likelihood::TrainingSamples samples = CollectImages(range, model, args.options);
  const nlohmann::json sequences = CollectSequences(args, static_video, &samples);

  likelihood::LikelihoodModel trained = likelihood::LearnModel(
      samples, args.options.edge_sigmas, args.options.ridge_sigmas, args.options.learn);

  const double seconds = timer.Seconds();
  const nlohmann::json manifest =
      Manifest(args, range, model, samples, sequences, static_video, seconds);
  trained.manifest_json = manifest.dump();

  io::WriteLikelihoodModel(args.out, trained);
  std::vector<std::string> plots;
  if (!args.plots.empty()) plots = PlotLikelihoodModel(args.out, args.plots);
  model_output.Commit();

  if (args.json) {
    nlohmann::json j = manifest;
    j["out"] = args.out.string();
    j["plots"] = plots;
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    PrintTable(args, samples, trained, manifest, plots, seconds);
  }
}

}  // namespace

LabelledRange ReadLabelledRange(const fs::path& labels, const fs::path& images, int first,
                                int count) {
  if (first < 1) throw InputError(fmt::format("--first must be >= 1 (got {})", first));
  if (count < 1) throw InputError(fmt::format("--count must be >= 1 (got {})", count));
  const std::vector<io::LabelledImage> all = io::ReadJointLabels(labels);
  const int64_t last = static_cast<int64_t>(first) + count - 1;
  if (last > static_cast<int64_t>(all.size()))
    throw InputError(labels.string(), 0,
                     fmt::format("--first {} --count {} asks for images {}..{}, but the file "
                                 "labels {} images",
                                 first, count, first, last, all.size()));
  LabelledRange range;
  range.images_dir = images.empty() ? labels.parent_path() : images;
  if (range.images_dir.empty()) range.images_dir = ".";
  if (!fs::is_directory(range.images_dir))
    throw InputError(range.images_dir.string(), 0, "image directory not found (--images)");
  for (int i = first; i <= last; ++i) {
    const io::LabelledImage& l = all[i - 1];
    LabelledImageFile f;
    f.number = i;
    f.path = range.images_dir / l.image;
    for (int j = 0; j < io::kNumLspJoints; ++j)
      if (l.visible[j]) f.joints.emplace(std::string(io::kLspJointNames[j]), l.joints_px.col(j));
    range.images.push_back(std::move(f));
  }
  return range;
}

image::FrameFeatures ImageFeatures(const LabelledImageFile& file,
                                   const std::vector<double>& edge_sigmas,
                                   const std::vector<double>& ridge_sigmas) {
  const cv::Mat grey = cv::imread(file.path.string(), cv::IMREAD_GRAYSCALE);
  if (grey.empty()) throw InputError(file.path.string(), 0, "cannot read the image");
  image::FeatureOptions options;
  options.sigmas = edge_sigmas;
  options.ridge_sigmas = ridge_sigmas;
  options.second_order = false;
  return image::ComputeFrameFeatures(grey, options);
}

std::vector<std::string> PlotLikelihoodModel(const fs::path& model, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw InputError(dir.string(), 0, "cannot create the plot directory");
  const std::string output = experiment::RunPlotScript("plot_likelihood.py", {model, dir}, dir);
  // The script prints one written file per line.
  std::vector<std::string> files;
  size_t at = 0;
  while (at < output.size()) {
    const size_t end = std::min(output.find('\n', at), output.size());
    if (end > at) files.push_back(output.substr(at, end - at));
    at = end + 1;
  }
  return files;
}

void AddTrainLikelihoodCommand(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand(
      "train-likelihood",
      "Learn the likelihood histograms p_on / p_off of the edge, ridge and flow cues\n"
      "(Sidenbladh & Black, IJCV 2003; likelihood/training.h) and write them as a model HDF5.\n"
      "Edge and ridge: from LSP-labelled images (--labels joints.csv, images --first ..\n"
      "--first + --count - 1 in file order, 1-based): the 8 limbs whose two joints are visible,\n"
      "widths from the body model's radii scaled to the image length; on-edge |f_e| at the\n"
      "limb boundaries at every --edge-sigmas scale, off-edge at random points and\n"
      "orientations of the same image; on-ridge f_r on the limb axes at the ridge scale matched\n"
      "to the width, off-ridge at random points. Flow: from synthetic sequences ('conetrack\n"
      "synth' directories, --sequences): motion-compensated differences with the true\n"
      "previous pose (on), with a wrong previous pose and in a static-camera video (off);\n"
      "without --sequences the model has no flow histograms (a warning).\n"
      "Reports per cue and scale the sample counts and the statistics of the outward-signed\n"
      "edge responses (why the edge model is of |f_e|); the model's manifest records them.\n"
      "Example: conetrack train-likelihood --labels $CONETRACK_DATA/images/lspet/joints.csv\n"
      "  --count 2500 --sequences seq1 seq2 --out default.h5 --plots plots");
  cmd->add_option("--labels", args->labels, "Joint labels CSV (io/joint_labels.h)")->required();
  cmd->add_option("--images", args->images, "Image directory (default: the CSV's directory)");
  cmd->add_option("--first", args->first, "First image (1-based, in CSV order)")
      ->capture_default_str();
  cmd->add_option("--count", args->count, "Number of images")->capture_default_str();
  cmd->add_option("--sequences", args->sequences, "Synthetic sequence directories (for flow)");
  cmd->add_option("--static-video", args->static_video,
                  "Static-camera video for off-flow samples (default: "
                  "$CONETRACK_DATA/video/vtest.avi)");
  cmd->add_option("--out", args->out, "Model file to write (.h5)")->required();
  cmd->add_option("--plots", args->plots,
                  "Directory for one PNG per cue (scripts/plot_likelihood.py, /usr/bin/python3)");
  cmd->add_option("--body", args->body, "Body model YAML (default: models/body/sidenbladh.yaml)");
  auto flags = std::make_shared<OptionFlags>();
  flags->AddAll(cmd, FieldsOf(args->options), {"flow_static_shift_px"});
  flags->Add(cmd, FieldsOf(args->options), "--flow-static-shift", "flow_static_shift_px");
  cmd->add_flag("--refine-width", args->options.samples.refine_width,
                "Refine each limb's width (scale in [0.6, 1.6]) to the strongest boundary edges");
  cmd->add_flag("--torso-and-head", args->options.limbs.torso_and_head,
                "Also train on the torso (hip midpoint to neck) and the head (neck to head top)");
  cmd->add_flag("--json", args->json, "Print the manifest (with counts) as JSON");
  cmd->callback([args, cmd, flags] {
    TrainArgs a = *args;
    flags->Apply(FieldsOf(a.options));
    a.command_line = CommandLine(*cmd);
    RunTrain(a);
  });
}

std::string CommandLine(const CLI::App& cmd) {
  std::string line = "conetrack " + cmd.get_name();
  for (const CLI::Option* o : cmd.get_options()) {
    if (o->count() == 0 || o->get_name() == "--help") continue;
    line += " " + o->get_name();
    for (const std::string& r : o->results()) line += " " + r;
  }
  return line;
}

}  // namespace conetrack::tools
