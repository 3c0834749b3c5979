#include "conetrack/io/failure_model_io.h"

#include <fmt/format.h>

#include <cmath>

#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/timing.h"
#include "conetrack/io/h5_store.h"
#include "h5_common.h"

namespace conetrack::io {
namespace {
constexpr const char* kFormat = "conetrack.failure_model";
constexpr int64_t kVersion = 1;
}  // namespace

void WriteFailureModel(const std::filesystem::path& path, const FailureModelFile& file) {
  CONETRACK_CHECK(file.model.weights.size() == static_cast<int>(file.features.size()),
                  "failure model: {} weights for {} features", file.model.weights.size(),
                  file.features.size());
  H5Writer writer(path);
  writer.SetAttributes("/", {{"format", std::string(kFormat)},
                             {"format_version", kVersion},
                             {"conetrack_version", std::string(Version())},
                             {"created", UtcNowIso8601()},
                             {"features", file.features},
                             {"bias", file.model.bias},
                             {"lost_mm", file.lost_mm},
                             {"manifest", file.manifest_json}});
  const Eigen::VectorXd& w = file.model.weights;
  writer.WriteDataset("weights", {w.size()},
                      std::span<const double>(w.data(), static_cast<size_t>(w.size())));
  writer.Close();
}

FailureModelFile ReadFailureModel(const std::filesystem::path& path) {
  const H5Reader reader(path);
  internal::CheckFormat(reader, kFormat, kVersion, "failure model");
  FailureModelFile file;
  file.features = reader.StringArrayAttribute("/", "features");
  file.model.bias = reader.NumberAttribute("/", "bias");
  file.lost_mm = reader.NumberAttribute("/", "lost_mm");
  file.manifest_json = reader.StringAttribute("/", "manifest");
  const std::vector<double> w = reader.ReadDoubles("weights");
  if (w.size() != file.features.size())
    throw InputError(
        path.string(), 0,
        fmt::format("failure model: {} weights for {} features", w.size(), file.features.size()));
  file.model.weights = Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<int>(w.size()));
  if (!file.model.weights.allFinite() || !std::isfinite(file.model.bias))
    throw InputError(path.string(), 0, "failure model: a weight or the bias is not finite");
  return file;
}

}  // namespace conetrack::io
