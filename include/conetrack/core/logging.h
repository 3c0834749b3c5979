// Logging through spdlog. Library code logs with spdlog::info/warn/...; the
// tools call SetupLogging once from the command line's verbosity.
#pragma once

#include <spdlog/spdlog.h>

#include <string_view>

namespace conetrack {

// level: "trace", "debug", "info", "warn", "error", "off". Logs go to stderr
// so that stdout stays free for results (tables, JSON).
void SetupLogging(std::string_view level);

}  // namespace conetrack
