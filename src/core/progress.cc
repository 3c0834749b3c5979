#include "conetrack/core/progress.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace conetrack {
namespace {

constexpr double kTtyPeriodSeconds = 0.2;  // redraw rate of the bar
constexpr double kLogPeriodSeconds = 5.0;  // line rate when not on a terminal

std::string FormatDuration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, (s / 60) % 60);
  return fmt::format("{}m{:02}s", s / 60, s % 60);
}

}  // namespace

Progress::Progress(std::string label, int64_t total, std::string unit)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() {
  if (!finished_) Finish();
}

double Progress::Rate() const {
  const double t =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return t > 0 ? done_ / t : 0.0;
}

std::string Progress::Line(const std::string& status) const {
  const double rate = Rate();
  std::string line;
  if (total_ > 0) {
    const double frac = std::clamp(static_cast<double>(done_) / total_, 0.0, 1.0);
    constexpr int kWidth = 24;
    const int filled = static_cast<int>(frac * kWidth);
    line = fmt::format("{} [{}{}] {}/{} {} {:5.1f}% {:.2f} {}/s", label_, std::string(filled, '#'),
                       std::string(kWidth - filled, '.'), done_, total_, unit_, 100 * frac, rate,
                       unit_);
    if (rate > 0 && done_ < total_) line += " ETA " + FormatDuration((total_ - done_) / rate);
  } else {
    line = fmt::format("{} {} {} {:.2f} {}/s", label_, done_, unit_, rate, unit_);
  }
  if (!status.empty()) line += "  " + status;
  return line;
}

void Progress::Print(const std::string& status, bool final) {
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s%s", Line(status).c_str(), final ? "\n" : "");
    std::fflush(stderr);
  } else {
    spdlog::info("{}", Line(status));
  }
}

void Progress::Tick(int64_t n, const std::string& status) {
  done_ += n;
  last_status_ = status;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since >= (tty_ ? kTtyPeriodSeconds : kLogPeriodSeconds)) {
    last_print_ = now;
    Print(status, false);
  }
}

void Progress::Finish() {
  if (finished_) return;
  finished_ = true;
  Print(last_status_.empty() ? std::string("done") : last_status_ + "  done", true);
}

}  // namespace conetrack
