#include "testing/testing.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>

namespace conetrack::testing {
namespace {

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

}  // namespace

std::filesystem::path DataDir() {
  if (std::string d = Env("CONETRACK_DATA"); !d.empty()) return d;
  return CONETRACK_TEST_DATA_DEFAULT;
}

std::filesystem::path SourceDir() {
  std::string d = Env("CONETRACK_SOURCE_DIR");
  return d.empty() ? std::filesystem::path(CONETRACK_TEST_SOURCE_DIR) : std::filesystem::path(d);
}

std::filesystem::path ConetrackBinary() {
  std::string b = Env("CONETRACK_BINARY");
  return b.empty() ? std::filesystem::path(CONETRACK_TEST_BINARY) : std::filesystem::path(b);
}

TempDir::TempDir() {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    path_ = std::filesystem::temp_directory_path() /
            ("conetrack_test_" + std::to_string(rd()) + std::to_string(attempt));
    if (std::filesystem::create_directory(path_)) return;
  }
  throw std::runtime_error("could not create a temporary directory");
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

InputError ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("");
}

std::string Quoted(const std::filesystem::path& path) {
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "'" + std::string.
  std::string quoted(1, '\'');
  quoted += path.string();
  quoted += '\'';
  return quoted;
}

std::string ConetrackCommand(const std::string& args) {
  std::string command = Quoted(ConetrackBinary());
  command += ' ';
  command += args;
  return command;
}

CommandResult RunCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) result.output.append(buf.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

void WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

}  // namespace conetrack::testing
