#include "conetrack/core/error.h"

namespace conetrack {
namespace {

std::string Format(const std::string& file, int line, const std::string& message) {
  if (file.empty()) return message;
  if (line > 0) return fmt::format("{}:{}: {}", file, line, message);
  return fmt::format("{}: {}", file, message);
}

}  // namespace

InputError::InputError(std::string file, int line, std::string message)
    : Error(Format(file, line, message)),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)) {}

InputError WithFile(const InputError& e, const std::string& file, int line) {
  if (!e.file().empty()) return e;
  return InputError(file, line > 0 ? line : e.line(), e.message());
}

namespace internal {

void CheckFailed(const char* file, int line, const char* condition, const std::string& message) {
  throw InternalError(fmt::format("internal error at {}:{}: check '{}' failed{}{}", file, line,
                                  condition, message.empty() ? "" : ": ", message));
}

}  // namespace internal
}  // namespace conetrack
