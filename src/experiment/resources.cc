#include "conetrack/experiment/resources.h"

#include <fmt/format.h>

#include <array>
#include <cstdio>
#include <cstdlib>

#include "conetrack/core/error.h"

namespace conetrack::experiment {
namespace {

namespace fs = std::filesystem;

fs::path DirOf(const char* env_name, const char* built_in) {
  const char* env = std::getenv(env_name);
  return env && *env ? fs::path(env) : fs::path(built_in);
}

// `path` in single quotes for the shell (built piecewise: GCC 12 warns
// falsely with -Wrestrict on "'" + std::string).
std::string ShellQuoted(const fs::path& path) {
  std::string quoted(1, '\'');
  for (char c : path.string()) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  quoted += '\'';
  return quoted;
}

// The command's combined output and exit status.
std::pair<std::string, int> RunShell(const std::string& command, const fs::path& output,
                                     const std::string& python) {
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw InputError(output.string(), 0, "cannot run " + python);
  std::string text;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) text.append(buffer.data(), n);
  const int status = pclose(pipe);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return {text, status};
}

}  // namespace

fs::path DefaultBodyModelPath() {
  return DirOf("CONETRACK_MODELS", CONETRACK_MODELS_DIR) / "body" / "sidenbladh.yaml";
}

fs::path DefaultLikelihoodModelPath() {
  return DirOf("CONETRACK_MODELS", CONETRACK_MODELS_DIR) / "likelihood" / "default.h5";
}

fs::path LikelihoodModelPath(const std::string& model) {
  return model == "default" ? DefaultLikelihoodModelPath() : fs::path(model);
}

fs::path FailureModelPath(const std::string& model) {
  return model == "default"
             ? DirOf("CONETRACK_MODELS", CONETRACK_MODELS_DIR) / "failure" / "default.h5"
             : fs::path(model);
}

fs::path DefaultPriorModelPath(const std::string& type) {
  const fs::path dir = DirOf("CONETRACK_PRIORS", CONETRACK_PRIORS_DIR);
  if (type == "walking") return dir / "walking_pca.h5";
  if (type == "example") return dir / "example_based.h5";
  return {};
}

std::string RunPlotScript(const std::string& script_name, const std::vector<fs::path>& args,
                          const fs::path& output) {
  const fs::path script = DirOf("CONETRACK_SCRIPTS", CONETRACK_SCRIPTS_DIR) / script_name;
  if (!fs::exists(script)) throw InputError(script.string(), 0, "the plotting script is missing");
  const char* env = std::getenv("CONETRACK_PYTHON");
  const std::string python = env && *env ? env : "/usr/bin/python3";
  std::string command = python + " " + ShellQuoted(script);
  for (const fs::path& arg : args) command += " " + ShellQuoted(arg);
  command += " 2>&1";
  const auto [text, status] = RunShell(command, output, python);
  if (status == 0) return text;
  const size_t last_line = text.rfind('\n');
  std::string reason = last_line == std::string::npos ? text : text.substr(last_line + 1);
  if (reason.empty()) reason = fmt::format("exit status {}", status);
  throw InputError(output.string(), 0,
                   fmt::format("plotting with {} {} failed: {}", python, script.string(), reason));
}

}  // namespace conetrack::experiment
