#include "conetrack/core/data_path.h"

#include <cstdlib>

#ifndef CONETRACK_DEFAULT_DATA
#define CONETRACK_DEFAULT_DATA "../shared/data"
#endif
#ifndef CONETRACK_VERSION
#define CONETRACK_VERSION "unknown"
#endif

namespace conetrack {

std::filesystem::path DataDir() {
  if (const char* env = std::getenv("CONETRACK_DATA"); env != nullptr && *env != '\0') return env;
  return CONETRACK_DEFAULT_DATA;
}

std::filesystem::path FindDataFile(const std::filesystem::path& relative) {
  const std::filesystem::path p = DataDir() / relative;
  std::error_code ec;
  return std::filesystem::exists(p, ec) ? p : std::filesystem::path();
}

const char* Version() { return CONETRACK_VERSION; }

}  // namespace conetrack
