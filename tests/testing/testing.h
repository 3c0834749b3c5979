// Shared helpers for conetrack's tests.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "conetrack/core/error.h"

namespace conetrack::testing {

// The shared data directory (CONETRACK_DATA, else the build's default).
std::filesystem::path DataDir();

// Path of a shared data file; the calling test is skipped, with a message
// naming the file, only when it is absent (CI always has the data).
#define CONETRACK_REQUIRE_DATA(var, relative)                                      \
  const std::filesystem::path var = ::conetrack::testing::DataDir() / (relative); \
  if (!std::filesystem::exists(var)) GTEST_SKIP() << "shared data file absent: " << var

// The source checkout (for models/ and the like).
std::filesystem::path SourceDir();

// The built `conetrack` executable.
std::filesystem::path ConetrackBinary();

// A fresh empty directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// `path` in single quotes for a shell command line.
std::string Quoted(const std::filesystem::path& path);

// The shell command line that runs the built `conetrack` with `args`.
std::string ConetrackCommand(const std::string& args);

// The InputError that `f` throws; records a test failure if it throws none.
InputError ErrorOf(const std::function<void()>& f);

// Runs a shell command; returns its exit status and captures stdout+stderr.
struct CommandResult {
  int exit_code = -1;
  std::string output;
};
CommandResult RunCommand(const std::string& command);

// Writes `text` to `path` (creating parent directories).
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace conetrack::testing
