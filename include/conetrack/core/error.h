// Errors and invariant checks (ARCHITECTURE.md, convention 5).
//
// - CONETRACK_CHECK(cond, fmt, args...) guards invariants inside the library:
//   a failure is a bug in conetrack, reported with the source location.
// - InputError reports bad input at an io or tools boundary: it carries the
//   file, the line (0 when unknown), the field and what was expected, so that
//   a command can print one line such as
//     models/body/x.yaml:12: part 'left_shin': radius_distal must be > 0 (got -3)
#pragma once

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace conetrack {

// Base of every exception conetrack throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A broken invariant: a bug in conetrack, not in the user's input.
class InternalError : public Error {
 public:
  using Error::Error;
};

// Bad input: a file that is missing, unreadable, malformed or out of range.
class InputError : public Error {
 public:
  // `file` may be empty (input that did not come from a file, e.g. a flag);
  // `line` is 1-based, 0 when unknown.
  InputError(std::string file, int line, std::string message);
  explicit InputError(std::string message) : InputError("", 0, std::move(message)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string message_;
};

// The same error with a file (and line) attached, for errors raised by code
// that does not know which file it is reading.
InputError WithFile(const InputError& e, const std::string& file, int line = 0);

namespace internal {
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition,
                              const std::string& message);
}  // namespace internal

}  // namespace conetrack

#define CONETRACK_CHECK(condition, ...)                                               \
  do {                                                                                \
    if (!(condition)) [[unlikely]] {                                                  \
      ::conetrack::internal::CheckFailed(__FILE__, __LINE__, #condition,              \
                                         ::fmt::format("" __VA_ARGS__));              \
    }                                                                                 \
  } while (false)
