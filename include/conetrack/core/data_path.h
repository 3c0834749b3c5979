// Where the shared development data lives: $CONETRACK_DATA if set, else
// ../shared/data beside the source checkout (ARCHITECTURE.md, "Data").
#pragma once

#include <filesystem>

namespace conetrack {

// The data directory (it may not exist; callers check).
std::filesystem::path DataDir();

// DataDir() / relative, or an empty path when that file does not exist.
std::filesystem::path FindDataFile(const std::filesystem::path& relative);

// The version string written into every output file.
const char* Version();

}  // namespace conetrack
