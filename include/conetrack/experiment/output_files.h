// Output files of a command that must not look valid when the command fails:
// each is registered before it is written, and unless Commit() is called the
// destructor removes them (an error or exception mid-way leaves nothing
// half-written behind). A killed process cannot clean up; for that the HDF5
// files carry status = "incomplete" until closed.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace conetrack::experiment {

// `file`'s directory, "." for a bare file name.
std::filesystem::path DirectoryOf(const std::filesystem::path& file);
// The file beside `file` named by its stem and `suffix`: out/r.h5, "_errors.csv"
// -> out/r_errors.csv.
std::filesystem::path Beside(const std::filesystem::path& file, const std::string& suffix);

class OutputFiles {
 public:
  // Creates `dir` if needed and checks that a file can be created in it;
  // throws InputError naming the directory otherwise.
  explicit OutputFiles(const std::filesystem::path& dir);
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // dir / name, registered for removal on failure.
  std::filesystem::path Add(const std::string& name);
  void Commit() { committed_ = true; }

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> files_;
  bool committed_ = false;
};

}  // namespace conetrack::experiment
