#include "conetrack/core/logging.h"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <string>

namespace conetrack {

void SetupLogging(std::string_view level) {
  auto logger = spdlog::stderr_color_mt("conetrack");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(std::string(level)));
  spdlog::set_default_logger(logger);
}

}  // namespace conetrack
