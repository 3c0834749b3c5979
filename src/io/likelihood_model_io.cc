#include "conetrack/io/likelihood_model_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "conetrack/core/error.h"
#include "conetrack/io/h5_store.h"

namespace conetrack::io {

namespace {

constexpr char kFormat[] = "conetrack.likelihood";
constexpr int64_t kVersion = 1;

std::string GroupOf(const likelihood::CueHistogram& h) {
  return fmt::format("{}/scale_{:g}", h.cue, h.scale);
}

std::vector<double> ToVector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

void WriteLikelihoodModel(const std::filesystem::path& path,
                          const likelihood::LikelihoodModel& model) {
  H5Writer writer(path);
  std::vector<std::string> groups;
  for (const likelihood::CueHistogram& h : model.histograms) {
    h.CheckConsistent();
    const std::string group = GroupOf(h);
    for (const std::string& seen : groups)
      CONETRACK_CHECK(seen != group, "likelihood model: histogram {} appears twice", group);
    groups.push_back(group);
  }
  writer.SetAttribute("/", "format", std::string(kFormat));
  writer.SetAttribute("/", "version", kVersion);
  writer.SetAttribute("/", "manifest", model.manifest_json);
  writer.SetAttribute("/", "histograms", groups);
  std::vector<std::string> cues;
  for (const likelihood::CueHistogram& h : model.histograms) {
    if (std::find(cues.begin(), cues.end(), h.cue) == cues.end()) {
      cues.push_back(h.cue);
      writer.CreateGroup(fmt::format("/{}", h.cue));
    }
    const std::string group = fmt::format("/{}", GroupOf(h));
    writer.CreateGroup(group);
    writer.SetAttributes(group, {{"cue", h.cue},
                                 {"scale", h.scale},
                                 {"num_on", static_cast<int64_t>(std::llround(h.count_on.sum()))},
                                 {"num_off", static_cast<int64_t>(std::llround(h.count_off.sum()))}});
    const int64_t b = h.num_bins();
    writer.WriteDataset(group + "/bin_edges", {b + 1}, h.bin_edges);
    writer.WriteDataset(group + "/count_on", {b}, ToVector(h.count_on));
    writer.WriteDataset(group + "/count_off", {b}, ToVector(h.count_off));
    writer.WriteDataset(group + "/p_on", {b}, ToVector(h.p_on));
    writer.WriteDataset(group + "/p_off", {b}, ToVector(h.p_off));
    writer.WriteDataset(group + "/log_ratio", {b}, ToVector(h.log_ratio));
  }
  writer.Close();
}

likelihood::LikelihoodModel ReadLikelihoodModel(const std::filesystem::path& path) {
  const H5Reader reader(path);
  const std::string name = path.string();
  if (!reader.HasAttribute("/", "format") || reader.StringAttribute("/", "format") != kFormat)
    throw InputError(fmt::format("{}: not a conetrack likelihood model (root attribute format "
                                 "must be \"{}\")",
                                 name, kFormat));
  const int64_t version = reader.IntAttribute("/", "version");
  if (version != kVersion)
    throw InputError(fmt::format("{}: likelihood model version {} (this build reads {})", name,
                                 version, kVersion));
  likelihood::LikelihoodModel model;
  model.manifest_json = reader.StringAttribute("/", "manifest");
  for (const std::string& group : reader.StringArrayAttribute("/", "histograms")) {
    const std::string object = fmt::format("/{}", group);
    if (!reader.Exists(object))
      throw InputError(fmt::format("{}: histogram group {} is listed but missing", name, object));
    likelihood::CueHistogram h;
    h.cue = reader.StringAttribute(object, "cue");
    h.scale = reader.NumberAttribute(object, "scale");
    h.bin_edges = reader.ReadDoubles(object + "/bin_edges");
    h.count_on = ToEigen(reader.ReadDoubles(object + "/count_on"));
    h.count_off = ToEigen(reader.ReadDoubles(object + "/count_off"));
    h.p_on = ToEigen(reader.ReadDoubles(object + "/p_on"));
    h.p_off = ToEigen(reader.ReadDoubles(object + "/p_off"));
    h.log_ratio = ToEigen(reader.ReadDoubles(object + "/log_ratio"));
    const Eigen::Index b = static_cast<Eigen::Index>(h.bin_edges.size()) - 1;
    bool ok = b >= 2;
    for (const Eigen::VectorXd* v : {&h.count_on, &h.count_off, &h.p_on, &h.p_off, &h.log_ratio})
      ok = ok && v->size() == b && v->allFinite();
    for (Eigen::Index i = 0; ok && i < b; ++i)
      ok = std::isfinite(h.bin_edges[i]) && h.bin_edges[i] < h.bin_edges[i + 1];
    if (!ok)
      throw InputError(fmt::format("{}: histogram {}: need B + 1 >= 3 finite increasing bin edges "
                                   "and B finite values in each of count_on, count_off, p_on, "
                                   "p_off, log_ratio",
                                   name, object));
    model.histograms.push_back(std::move(h));
  }
  return model;
}

}  // namespace conetrack::io
