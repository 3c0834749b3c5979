// conetrack mocap-info: reads a motion-capture file (ASF/AMC or BVH) and
// reports its frames, frame rate, duration, joints and the range of every
// channel (mocap/animation_file.h).
#include <cstdio>
#include <filesystem>
#include <string>

#include "command.h"
#include "conetrack/core/error.h"
#include "conetrack/mocap/animation_file.h"
#include "conetrack/mocap/animation_report.h"
#include "option_flags.h"

namespace conetrack::tools {
namespace {

namespace fs = std::filesystem;

struct MocapInfoArgs {
  fs::path file;
  mocap::MotionFileOptions options;  // --asf, --fps
  bool json = false;
};

void RunMocapInfo(const MocapInfoArgs& args) {
  args.options.Check();
  const mocap::Animation animation = mocap::ReadAnimationFile(args.file, args.options);
  if (args.json) {
    std::printf("%s\n", mocap::AnimationReportJson(animation).dump(2).c_str());
  } else {
    std::printf("%s", mocap::AnimationReportText(animation).c_str());
  }
}

}  // namespace

void AddMocapInfoCommand(CLI::App& app) {
  auto args = std::make_shared<MocapInfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "mocap-info",
      "Describe a motion-capture file: frames, frame rate, duration (frames / rate), the\n"
      "joints (name, parent, number of channels) and, for every channel, its minimum and\n"
      "maximum over the frames: angles in degrees as the file stores them, translations in mm.\n"
      "Formats, by extension:\n"
      "  .amc  Acclaim motion (CMU); its skeleton is --asf, or the only .asf file in the AMC's\n"
      "        directory. AMC does not record its rate: --fps (the shared walk30_*/jog30_* files\n"
      "        are 30 Hz, the other CMU files 120 Hz). Lengths: 1 ASF unit = 25.4 / (:units\n"
      "        length) mm.\n"
      "  .bvh  Biovision hierarchy, read in cm (the shared CMU BVH files); rate from Frame Time.\n"
      "Malformed input (a truncated file, a bone missing from the hierarchy, a value count\n"
      "that does not match the channels, a non-number) ends with one line naming the file,\n"
      "line and what was expected, and exit code 1.\n"
      "Example: conetrack mocap-info $CONETRACK_DATA/mocap/cmu_amc/35/walk30_00.amc --fps 30");
  cmd->add_option("FILE", args->file, "Motion file (.amc or .bvh)")->required();
  // Range errors from Check(), naming the field: "amc_fps must be > 0" (the tests pin it).
  auto flags = std::make_shared<OptionFlags>(/*check_ranges=*/false);
  flags->Add(cmd, FieldsOf(args->options), "--asf", "asf");
  flags->Add(cmd, FieldsOf(args->options), "--fps", "amc_fps");
  cmd->add_flag("--json", args->json,
                "Print JSON instead: {file, format, skeleton (AMC), frames, fps, duration_s,\n"
                "num_joints, joints: [{name, parent, num_channels}], channels: [{joint, channel,\n"
                "unit, min, max}]}");
  cmd->callback([args, flags] {
    flags->Apply(FieldsOf(args->options));
    RunMocapInfo(*args);
  });
}

}  // namespace conetrack::tools
