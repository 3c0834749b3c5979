#include "conetrack/io/h5_store.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <functional>

#include "conetrack/core/error.h"
#include "testing/testing.h"

namespace conetrack::io {
namespace {

using conetrack::testing::ErrorOf;

using conetrack::testing::TempDir;
using conetrack::testing::WriteTextFile;

TEST(H5Store, WritesAndReadsAttributesDatasetsAndRows) {
  TempDir dir;
  const std::filesystem::path path = dir / "store.h5";
  const std::vector<double> matrix = {1.5, -2.25, 3, 1e-300, 4e300, 0.1};
  const std::vector<int64_t> ids = {7, -8, 9000000000LL, 0};
  {
    H5Writer w(path);
    w.SetAttribute("/", "title", std::string("a tëst"));
    w.SetAttribute("/", "pi", 3.141592653589793);
    w.SetAttribute("/", "count", int64_t{42});
    w.SetAttribute("/", "names", std::vector<std::string>{"a", "", "long name"});
    w.SetAttribute("/", "values", std::vector<double>{1, 2.5});
    w.SetAttribute("/", "none", std::vector<std::string>{});
    w.CreateGroup("group/nested");
    w.WriteDataset("group/matrix", {2, 3}, std::span<const double>(matrix),
                   {{"units", std::string("mm")}});
    w.WriteDataset("ids", {4}, std::span<const int64_t>(ids));
    w.AddRowDataset("rows", {2}, H5Type::kFloat64, {{"units", std::string("px")}});
    w.AddRowDataset("group/frame", {}, H5Type::kInt64);
    for (int i = 0; i < 3; ++i) {
      const double row[2] = {i + 0.5, -i / 3.0};
      w.AppendRow("rows", std::span<const double>(row, 2));
      const int64_t frame = 10 * i;
      w.AppendRow("group/frame", std::span<const int64_t>(&frame, 1));
      w.Flush();
    }
    EXPECT_TRUE(w.swmr());
    EXPECT_EQ(w.NumRows("rows"), 3);
    w.Close();
    EXPECT_FALSE(w.is_open());
  }
  const H5Reader r(path);
  EXPECT_FALSE(r.recovered());
  EXPECT_EQ(r.StringAttribute("/", "status"), "complete");
  EXPECT_EQ(r.StringAttribute("/", "title"), "a tëst");
  EXPECT_EQ(r.NumberAttribute("/", "pi"), 3.141592653589793);
  EXPECT_EQ(r.IntAttribute("/", "count"), 42);
  EXPECT_EQ(r.NumberAttribute("/", "count"), 42.0);
  EXPECT_EQ(r.StringArrayAttribute("/", "names"), (std::vector<std::string>{"a", "", "long name"}));
  EXPECT_EQ(r.NumberArrayAttribute("/", "values"), (std::vector<double>{1, 2.5}));
  EXPECT_TRUE(r.StringArrayAttribute("/", "none").empty());
  EXPECT_EQ(r.StringAttribute("group/matrix", "units"), "mm");
  EXPECT_TRUE(r.Exists("group/nested"));
  EXPECT_FALSE(r.Exists("group/other"));
  EXPECT_FALSE(r.Exists("nothing/at/all"));
  EXPECT_EQ(r.Shape("group/matrix"), (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(r.ReadDoubles("group/matrix"), matrix);
  EXPECT_EQ(r.ReadInt64s("ids"), ids);
  EXPECT_EQ(r.Shape("rows"), (std::vector<int64_t>{3, 2}));
  EXPECT_EQ(r.ReadDoubles("rows"), (std::vector<double>{0.5, -0.0, 1.5, -1 / 3.0, 2.5, -2 / 3.0}));
  EXPECT_EQ(r.ReadDoubles("rows", 1), (std::vector<double>{0.5, -0.0}));
  EXPECT_EQ(r.ReadInt64s("group/frame"), (std::vector<int64_t>{0, 10, 20}));
  EXPECT_EQ(r.RowDatasets("/"), (std::vector<std::string>{"rows"}));
  EXPECT_EQ(r.CompleteRows("group"), 3);
  EXPECT_EQ(r.CompleteRows("group/nested"), 0);
}

TEST(H5Store, CompleteRowsIsTheMinimumOverAGroup) {
  TempDir dir;
  H5Writer w(dir / "rows.h5");
  w.AddRowDataset("a", {3}, H5Type::kFloat64);
  w.AddRowDataset("b", {1}, H5Type::kInt64);
  const double a[3] = {1, 2, 3};
  const int64_t b = 5;
  for (int i = 0; i < 4; ++i) w.AppendRow("a", std::span<const double>(a, 3));
  for (int i = 0; i < 2; ++i) w.AppendRow("b", std::span<const int64_t>(&b, 1));
  w.Close();
  const H5Reader r(dir / "rows.h5");
  EXPECT_EQ(r.CompleteRows("/"), 2);
  EXPECT_EQ(r.Shape("a")[0], 4);
}

TEST(H5Store, WithoutCloseTheFileStaysIncomplete) {
  TempDir dir;
  {
    H5Writer w(dir / "open.h5");
    w.AddRowDataset("x", {1}, H5Type::kFloat64);
    const double v = 1;
    w.AppendRow("x", std::span<const double>(&v, 1));
  }
  const H5Reader r(dir / "open.h5");
  EXPECT_EQ(r.StringAttribute("/", "status"), "incomplete");
  EXPECT_EQ(r.CompleteRows("/"), 1);
  {
    H5Writer w(dir / "never_swmr.h5");
    w.Close();
  }
  EXPECT_EQ(H5Reader(dir / "never_swmr.h5").StringAttribute("/", "status"), "complete");
}

TEST(H5Store, MisuseIsAnInternalError) {
  TempDir dir;
  H5Writer w(dir / "misuse.h5");
  w.AddRowDataset("x", {2}, H5Type::kFloat64);
  const double one = 1;
  EXPECT_THROW(w.AppendRow("x", std::span<const double>(&one, 1)), InternalError);
  EXPECT_THROW(w.AppendRow("y", std::span<const double>(&one, 1)), InternalError);
  const int64_t i = 1;
  const double two[2] = {1, 2};
  EXPECT_THROW(w.AppendRow("x", std::span<const int64_t>(&i, 1)), InternalError);
  w.AppendRow("x", std::span<const double>(two, 2));
  // SWMR writers cannot create objects or attributes.
  EXPECT_THROW(w.SetAttribute("/", "late", 1.0), InternalError);
  EXPECT_THROW(w.AddRowDataset("late", {1}, H5Type::kFloat64), InternalError);
  EXPECT_THROW(w.CreateGroup("late"), InternalError);
}

TEST(H5Store, FileErrorsNameThePath) {
  TempDir dir;
  InputError e = ErrorOf([&] { H5Writer w(dir / "missing_dir" / "x.h5"); });
  EXPECT_EQ(e.file(), (dir / "missing_dir" / "x.h5").string());
  EXPECT_NE(e.message().find("does not exist"), std::string::npos) << e.what();
  WriteTextFile(dir / "file", "x");
  e = ErrorOf([&] { H5Writer w(dir / "file" / "x.h5"); });
  EXPECT_EQ(e.file(), (dir / "file" / "x.h5").string());
  std::filesystem::create_directory(dir / "a_directory.h5");
  e = ErrorOf([&] { H5Writer w(dir / "a_directory.h5"); });
  EXPECT_EQ(e.file(), (dir / "a_directory.h5").string());
  EXPECT_NE(e.message().find("cannot create HDF5 file"), std::string::npos) << e.what();

  e = ErrorOf([&] { H5Reader r(dir / "nope.h5"); });
  EXPECT_NE(e.message().find("no such file"), std::string::npos) << e.what();
  WriteTextFile(dir / "text.h5", "not hdf5");
  e = ErrorOf([&] { H5Reader r(dir / "text.h5"); });
  EXPECT_EQ(e.file(), (dir / "text.h5").string());
  EXPECT_NE(e.message().find("not an HDF5 file"), std::string::npos) << e.what();

  {
    H5Writer w(dir / "ok.h5");
    w.SetAttribute("/", "number", 1.5);
    w.Close();
  }
  const H5Reader r(dir / "ok.h5");
  e = ErrorOf([&] { r.ReadDoubles("pose"); });
  EXPECT_NE(e.message().find("missing dataset '/pose'"), std::string::npos) << e.what();
  e = ErrorOf([&] { r.StringAttribute("/", "format"); });
  EXPECT_NE(e.message().find("missing root attribute 'format'"), std::string::npos) << e.what();
  e = ErrorOf([&] { r.StringAttribute("/", "number"); });
  EXPECT_NE(e.message().find("root attribute 'number' must be a string"), std::string::npos)
      << e.what();
  e = ErrorOf([&] { r.IntAttribute("/", "number"); });
  EXPECT_NE(e.message().find("must be an integer"), std::string::npos) << e.what();
}

// A directory the writer may not write to: read-only for a normal user; for
// root (who may write anywhere) a child process that drops to 'nobody'.
TEST(H5Store, UnwritableDirectoryFails) {
  TempDir dir;
  std::filesystem::create_directory(dir / "read_only");
  std::filesystem::permissions(dir / "read_only", std::filesystem::perms::owner_read |
                                                      std::filesystem::perms::owner_exec |
                                                      std::filesystem::perms::group_read |
                                                      std::filesystem::perms::others_read |
                                                      std::filesystem::perms::others_exec);
  const std::filesystem::path path = dir / "read_only" / "x.h5";
  const auto try_create = [&]() -> std::string {
    try {
      H5Writer w(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  std::string message;
  if (geteuid() != 0) {
    message = try_create();
  } else {
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      close(fds[0]);
      if (setgid(65534) != 0 || setuid(65534) != 0) _exit(2);
      const std::string m = try_create();
      if (write(fds[1], m.data(), m.size()) < 0) _exit(3);
      _exit(0);
    }
    close(fds[1]);
    char buffer[1024];
    ssize_t n = 0;
    while ((n = read(fds[0], buffer, sizeof(buffer))) > 0)
      message.append(buffer, static_cast<size_t>(n));
    close(fds[0]);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "could not drop privileges";
  }
  EXPECT_EQ(message.rfind(path.string() + ": cannot create HDF5 file: Permission denied", 0), 0u)
      << message;
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace conetrack::io
