#include "file_util.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "conetrack/core/error.h"

namespace conetrack::io::internal {

std::string ReadTextFile(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(path.string(), 0, fmt::format("cannot open {}: no such file", what));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string(), 0, fmt::format("cannot open {}: it is a directory", what));
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path.string(), 0,
                     fmt::format("cannot open {}: {}", what, std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), 0, fmt::format("cannot read {}", what));
  return text.str();
}

void CheckParentDirectory(const std::filesystem::path& path, const std::string& what) {
  const std::filesystem::path parent = path.parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec))
    throw InputError(
        path.string(), 0,
        std::filesystem::exists(parent, ec)
            ? fmt::format("cannot write {}: '{}' is not a directory", what, parent.string())
            : fmt::format("cannot write {}: directory '{}' does not exist", what, parent.string()));
}

void WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  CheckParentDirectory(path, "file");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    throw InputError(path.string(), 0, fmt::format("cannot write file: {}", std::strerror(errno)));
  out << text;
  out.close();
  if (!out) throw InputError(path.string(), 0, "cannot write file (write failed)");
}

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string FormatNumber(double x) { return fmt::format("{}", x); }

int LineOfText(const std::string& text, const std::string& needle) {
  const size_t pos = text.find(needle);
  if (pos == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

}  // namespace conetrack::io::internal
