#include "conetrack/io/likelihood_model_io.h"

#include <gtest/gtest.h>

#include "conetrack/core/error.h"
#include "conetrack/io/h5_store.h"
#include "testing/testing.h"

namespace conetrack::io {
namespace {

using conetrack::testing::TempDir;

likelihood::LikelihoodModel SmallModel() {
  likelihood::LikelihoodModel model;
  model.manifest_json = R"({"images": [1, 2500], "note": "test"})";
  const std::vector<float> on = {1, 5, 9, 12, 30, 31, 70}, off = {0.1f, 0.3f, 1, 2, 2, 3, 8};
  for (double scale : {1.0, 2.0, 0.5}) {
    model.histograms.push_back(likelihood::LearnHistogram(
        "edge", scale, likelihood::MakeBinEdges({0, 100, 2, 16}), on, off, {}));
  }
  const std::vector<float> signed_on = {-20, -3, 4, 25}, signed_off = {-1, 0, 0.5f, 1};
  model.histograms.push_back(likelihood::LearnHistogram(
      "ridge", 4.0, likelihood::MakeBinEdges({-50, 50, 1, 20}), signed_on, signed_off, {}));
  model.histograms.push_back(likelihood::LearnHistogram(
      "flow", 1.0, likelihood::MakeBinEdges({-255, 255, 2, 24}), signed_on, signed_off, {}));
  return model;
}

TEST(LikelihoodModelIo, RoundTripIsExact) {
  TempDir dir;
  const likelihood::LikelihoodModel model = SmallModel();
  WriteLikelihoodModel(dir.path() / "model.h5", model);
  const likelihood::LikelihoodModel back = ReadLikelihoodModel(dir.path() / "model.h5");
  EXPECT_EQ(back.manifest_json, model.manifest_json);
  ASSERT_EQ(back.histograms.size(), model.histograms.size());
  for (std::size_t i = 0; i < model.histograms.size(); ++i) {
    const auto& a = model.histograms[i];
    const auto& b = back.histograms[i];
    EXPECT_EQ(b.cue, a.cue);
    EXPECT_EQ(b.scale, a.scale);
    EXPECT_EQ(b.bin_edges, a.bin_edges);
    EXPECT_EQ(b.count_on, a.count_on);
    EXPECT_EQ(b.count_off, a.count_off);
    EXPECT_EQ(b.p_on, a.p_on);
    EXPECT_EQ(b.p_off, a.p_off);
    EXPECT_EQ(b.log_ratio, a.log_ratio);
  }
  EXPECT_EQ(back.Scales("edge"), (std::vector<double>{0.5, 1, 2}));
  // The documented layout, as a reader without conetrack sees it.
  const H5Reader reader(dir.path() / "model.h5");
  EXPECT_EQ(reader.StringAttribute("/", "format"), "conetrack.likelihood");
  EXPECT_TRUE(reader.Exists("/edge/scale_0.5/log_ratio"));
  EXPECT_TRUE(reader.Exists("/ridge/scale_4/p_on"));
  EXPECT_EQ(reader.IntAttribute("/edge/scale_2", "num_on"), 7);
  EXPECT_EQ(reader.Shape("/flow/scale_1/bin_edges"), (std::vector<int64_t>{25}));
}

TEST(LikelihoodModelIo, BadFilesAreInputErrorsNamingTheFile) {
  TempDir dir;
  EXPECT_THROW(ReadLikelihoodModel(dir.path() / "missing.h5"), InputError);
  {
    H5Writer writer(dir.path() / "other.h5");
    writer.SetAttribute("/", "format", std::string("conetrack.results"));
    writer.Close();
  }
  try {
    ReadLikelihoodModel(dir.path() / "other.h5");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a conetrack likelihood model"), std::string::npos);
  }
  {
    // Sizes that disagree: 4 bin edges, 2 values.
    H5Writer writer(dir.path() / "bad.h5");
    writer.SetAttribute("/", "format", std::string("conetrack.likelihood"));
    writer.SetAttribute("/", "version", int64_t{1});
    writer.SetAttribute("/", "manifest", std::string("{}"));
    writer.SetAttribute("/", "histograms", std::vector<std::string>{"edge/scale_1"});
    writer.CreateGroup("/edge");
    writer.CreateGroup("/edge/scale_1");
    writer.SetAttributes("/edge/scale_1", {{"cue", std::string("edge")}, {"scale", 1.0}});
    const std::vector<double> edges = {0, 1, 2, 3}, two = {1, 1};
    writer.WriteDataset("/edge/scale_1/bin_edges", {4}, edges);
    for (const char* name : {"count_on", "count_off", "p_on", "p_off", "log_ratio"})
      writer.WriteDataset(std::string("/edge/scale_1/") + name, {2}, two);
    writer.Close();
  }
  try {
    ReadLikelihoodModel(dir.path() / "bad.h5");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.h5: histogram /edge/scale_1"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace conetrack::io
