// Private file helpers of the io module.
#pragma once

#include <filesystem>
#include <string>

namespace conetrack::io::internal {

// The whole file as text. Throws InputError(path, 0, ...) naming `what`
// ("body model file", ...) when it is missing, a directory or unreadable.
std::string ReadTextFile(const std::filesystem::path& path, const std::string& what);

// Writes `text` to `path`; throws InputError naming the path when it cannot.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

// Throws InputError(path, 0, ...) unless the directory that will hold `path`
// exists (an empty parent means the working directory).
void CheckParentDirectory(const std::filesystem::path& path, const std::string& what);

// Lower-case extension with the dot (".yaml"), or "".
std::string LowerExtension(const std::filesystem::path& path);

// The shortest decimal text that reads back as exactly `x` (finite x).
std::string FormatNumber(double x);

// Line (1-based) of the first occurrence of `needle` in `text`, or 0.
int LineOfText(const std::string& text, const std::string& needle);

}  // namespace conetrack::io::internal
