#include "conetrack/io/failure_model_io.h"

#include <gtest/gtest.h>

#include "conetrack/core/error.h"
#include "conetrack/io/h5_store.h"
#include "testing/testing.h"

namespace conetrack::io {
namespace {

using conetrack::testing::TempDir;

FailureModelFile SmallModel() {
  FailureModelFile f;
  f.model.bias = -1.0 / 3.0;
  f.model.weights = Eigen::Vector3d(-4.25, 1e-7, 2.0 / 7.0);
  f.features = {"score_per_sample", "drop", "ess_fraction"};
  f.lost_mm = 120.5;
  f.manifest_json = R"({"runs": 2})";
  return f;
}

TEST(FailureModelIo, RoundTripIsExact) {
  TempDir dir;
  WriteFailureModel(dir / "m.h5", SmallModel());
  const FailureModelFile back = ReadFailureModel(dir / "m.h5");
  const FailureModelFile f = SmallModel();
  EXPECT_EQ(back.model.bias, f.model.bias);
  EXPECT_EQ(back.model.weights, f.model.weights);
  EXPECT_EQ(back.features, f.features);
  EXPECT_EQ(back.lost_mm, f.lost_mm);
  EXPECT_EQ(back.manifest_json, f.manifest_json);
}

TEST(FailureModelIo, OtherFilesAndMismatchedWeightsNameTheFile) {
  TempDir dir;
  {
    H5Writer w(dir / "other.h5");
    w.SetAttribute("/", "format", std::string("conetrack.results"));
    w.Close();
  }
  try {
    ReadFailureModel(dir / "other.h5");
    FAIL() << "read another format";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other.h5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadFailureModel(dir / "missing.h5"), InputError);
  FailureModelFile wrong = SmallModel();
  wrong.features.pop_back();
  EXPECT_THROW(WriteFailureModel(dir / "wrong.h5", wrong), InternalError);
}

}  // namespace
}  // namespace conetrack::io
