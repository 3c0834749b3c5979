// conetrack: 3D human body tracking in monocular video with a body of
// truncated cones. This file is the command table only.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>

#include "command.h"
#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/logging.h"
#include "conetrack/core/memory.h"

int main(int argc, char** argv) {
  conetrack::KeepFreedMemoryForReuse();  // core/memory.h: features reuse their buffers
  CLI::App app{
      "conetrack: Bayesian 3D human body tracking in monocular video with a body of truncated\n"
      "cones (after Sidenbladh, Black & Fleet, ECCV 2000). Run 'conetrack COMMAND --help' for a\n"
      "command's options. Shared data is found through $CONETRACK_DATA (now: " +
      conetrack::DataDir().string() + ")."};
  app.set_version_flag("--version", std::string("conetrack ") + conetrack::Version());
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->capture_default_str();
  app.require_subcommand(1);
  app.parse_complete_callback([&] { conetrack::SetupLogging(log_level); });
  conetrack::tools::AddSynthCommand(app);
  conetrack::tools::AddTrackCommand(app);
  conetrack::tools::AddEvaluateCommand(app);
  conetrack::tools::AddDemoCommand(app);
  conetrack::tools::AddBenchCommand(app);
  conetrack::tools::AddRetargetCommand(app);
  conetrack::tools::AddMocapInfoCommand(app);
  conetrack::tools::AddExportCommand(app);
  conetrack::tools::AddTrainLikelihoodCommand(app);
  conetrack::tools::AddEvaluateLikelihoodCommand(app);
  conetrack::tools::AddSearchErrorsCommand(app);
  conetrack::tools::AddTrainPriorCommand(app);
  conetrack::tools::AddEvaluatePriorCommand(app);
  conetrack::tools::AddSamplePriorCommand(app);
  conetrack::tools::AddTrainFailureCommand(app);
  conetrack::tools::AddEvaluateFailureCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const conetrack::Error& e) {
    const std::string command = app.get_subcommands().empty() ? "conetrack"
                                    : "conetrack " + app.get_subcommands().front()->get_name();
    std::fprintf(stderr, "%s: error: %s\n", command.c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conetrack: unexpected error: %s\n", e.what());
    return 3;
  }
  return 0;
}
