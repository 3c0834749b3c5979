// Private helpers of the mocap readers: a whole text file split into lines,
// whitespace tokenising, and strict number parsing with file:line errors.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace conetrack::mocap::internal {

class TextFile {
 public:
  // Reads the whole file. Throws InputError(path, 0, ...) naming `what`
  // ("ASF skeleton", ...) when it is missing, a directory or unreadable.
  TextFile(const std::filesystem::path& path, const std::string& what);

  const std::string& name() const { return name_; }
  int NumLines() const { return static_cast<int>(lines_.size()); }
  // Line `number` (1-based) without its line ending ("\n" or "\r\n").
  std::string_view Line(int number) const { return lines_[number - 1]; }

 private:
  std::string name_;
  std::string text_;
  std::vector<std::string_view> lines_;
};

// The whitespace-separated words of `line`, appended to `words` (cleared first).
void SplitWords(std::string_view line, std::vector<std::string_view>* words);

// True for a blank line or one whose first non-blank character is '#'.
bool IsBlankOrComment(std::string_view line);

// Parses `token` as a finite decimal number (an optional sign, digits,
// exponent). Throws InputError(file, line, "<what>: expected a number, got
// '<token>'").
double ParseNumber(std::string_view token, const std::string& file, int line,
                   std::string_view what);
// As ParseNumber, but also accepts inf, -inf (ASF limits).
double ParseLimit(std::string_view token, const std::string& file, int line, std::string_view what);
// Parses a decimal integer; throws InputError as ParseNumber.
long ParseInteger(std::string_view token, const std::string& file, int line, std::string_view what);
// True when `token` is a decimal integer.
bool IsInteger(std::string_view token);

// ASCII lower case.
std::string Lower(std::string_view s);

}  // namespace conetrack::mocap::internal
