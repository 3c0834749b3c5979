#include "text_reader.h"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "conetrack/core/error.h"

namespace conetrack::mocap::internal {
namespace {

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

// std::from_chars rejects a leading '+', which some writers emit.
std::string_view WithoutPlus(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  return token;
}

}  // namespace

TextFile::TextFile(const std::filesystem::path& path, const std::string& what)
    : name_(path.string()) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(name_, 0, fmt::format("cannot open {}: no such file", what));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(name_, 0, fmt::format("cannot open {}: it is a directory", what));
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(name_, 0, fmt::format("cannot open {}: {}", what, std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(name_, 0, fmt::format("cannot read {}", what));
  text_ = std::move(text).str();
  const std::string_view all(text_);
  size_t start = 0;
  while (start < all.size()) {
    size_t end = all.find('\n', start);
    if (end == std::string_view::npos) end = all.size();
    std::string_view line = all.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines_.push_back(line);
    start = end + 1;
  }
}

void SplitWords(std::string_view line, std::vector<std::string_view>* words) {
  words->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !IsSpace(line[i])) ++i;
    if (i > start) words->push_back(line.substr(start, i - start));
  }
}

bool IsBlankOrComment(std::string_view line) {
  for (char c : line) {
    if (IsSpace(c)) continue;
    return c == '#';
  }
  return true;
}

double ParseNumber(std::string_view token, const std::string& file, int line,
                   std::string_view what) {
  const std::string_view t = WithoutPlus(token);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(value))
    throw InputError(file, line, fmt::format("{}: expected a number, got '{}'", what, token));
  return value;
}

double ParseLimit(std::string_view token, const std::string& file, int line,
                  std::string_view what) {
  const std::string lower = Lower(WithoutPlus(token));
  if (lower == "inf") return HUGE_VAL;
  if (lower == "-inf") return -HUGE_VAL;
  return ParseNumber(token, file, line, what);
}

bool IsInteger(std::string_view token) {
  long value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return !token.empty() && ec == std::errc() && end == token.data() + token.size();
}

long ParseInteger(std::string_view token, const std::string& file, int line,
                  std::string_view what) {
  long value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (token.empty() || ec != std::errc() || end != token.data() + token.size())
    throw InputError(file, line, fmt::format("{}: expected an integer, got '{}'", what, token));
  return value;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

}  // namespace conetrack::mocap::internal
