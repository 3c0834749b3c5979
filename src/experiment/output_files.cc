#include "conetrack/experiment/output_files.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstring>
#include <fstream>

#include "conetrack/core/error.h"

namespace conetrack::experiment {

std::filesystem::path DirectoryOf(const std::filesystem::path& file) {
  return file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
}

std::filesystem::path Beside(const std::filesystem::path& file, const std::string& suffix) {
  return file.parent_path() / (file.stem().string() + suffix);
}

OutputFiles::OutputFiles(const std::filesystem::path& dir) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(dir.string(), 0,
                     fmt::format("cannot create the output directory ({})",
                                 ec ? ec.message() : "a file of that name exists"));
  if (access(dir.c_str(), W_OK) != 0)
    throw InputError(dir.string(), 0,
                     fmt::format("cannot write to the output directory ({})", std::strerror(errno)));
}

OutputFiles::~OutputFiles() {
  if (committed_) return;
  for (const auto& f : files_) {
    std::error_code ec;
    std::filesystem::remove(f, ec);
  }
}

std::filesystem::path OutputFiles::Add(const std::string& name) {
  files_.push_back(dir_ / name);
  return files_.back();
}

}  // namespace conetrack::experiment
