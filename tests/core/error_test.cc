#include "conetrack/core/error.h"

#include <gtest/gtest.h>

namespace conetrack {
namespace {

TEST(InputError, MessageNamesFileLineAndProblem) {
  const InputError e("body.yaml", 12, "radius must be > 0 (got -3)");
  EXPECT_STREQ(e.what(), "body.yaml:12: radius must be > 0 (got -3)");
  EXPECT_EQ(e.file(), "body.yaml");
  EXPECT_EQ(e.line(), 12);
  EXPECT_STREQ(InputError("cam.yaml", 0, "missing").what(), "cam.yaml: missing");
  EXPECT_STREQ(InputError("no file").what(), "no file");
}

TEST(InputError, WithFileAddsTheFileOnlyWhenMissing) {
  EXPECT_STREQ(WithFile(InputError("bad value"), "x.yaml", 3).what(), "x.yaml:3: bad value");
  EXPECT_STREQ(WithFile(InputError("a.yaml", 1, "bad"), "x.yaml", 3).what(), "a.yaml:1: bad");
}

TEST(Check, ThrowsInternalErrorWithConditionAndMessage) {
  try {
    CONETRACK_CHECK(1 + 1 == 3, "arithmetic is {}", "broken");
    FAIL() << "no throw";
  } catch (const InternalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("1 + 1 == 3"), std::string::npos);
    EXPECT_NE(what.find("arithmetic is broken"), std::string::npos);
    EXPECT_NE(what.find("error_test.cc"), std::string::npos);
  }
  EXPECT_NO_THROW(CONETRACK_CHECK(true));
}

}  // namespace
}  // namespace conetrack
