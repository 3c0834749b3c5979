// A small HDF5 layer (on the HDF5 1.10 C++ API) for conetrack's output files:
// attributes, fixed datasets and extendible row datasets written frame by
// frame, so that a killed process leaves every completed frame readable.
//
// Writing protocol (H5Writer):
//   1. Construction creates the file (truncating it) with the latest file
//      format (libver latest = 1.10) and sets the root attribute
//      status = "incomplete".
//   2. Set attributes, write fixed datasets, create groups and row datasets.
//      HDF5 1.10 lets a SWMR writer neither create objects nor change
//      attributes, so everything is created here.
//   3. StartSwmr() (or the first AppendRow) switches the file to SWMR
//      (single-writer / multiple-reader) mode, H5Fstart_swmr_write. From then
//      on HDF5 orders its metadata writes so that the file on disk is
//      consistent at every moment.
//   4. AppendRow adds one row to a row dataset; Flush() (call it once per
//      frame, after the frame's last AppendRow) pushes the rows to the file.
//   5. Close() closes the file, reopens it read-write (no longer SWMR) and sets
//      status = "complete". The destructor closes without marking complete.
// A row dataset has shape [N, row_shape...], maximum [unlimited, ...], and
// chunks of whole rows. The rows a killed writer had flushed are all readable;
// rows it had not flushed may be missing, and row datasets of one group may
// differ in length by the frame in progress: readers take the minimum
// (H5Reader::CompleteRows). Flushes reach the operating system, not the disk:
// this protects against the process dying, not against power loss.
//
// A file left by a killed writer is still marked as open for SWMR writing.
// H5Reader opens it anyway (in SWMR-read mode); h5py needs
//   h5py.File(path, "r", swmr=True)
// (or run `h5clear -s path` once). Files that were closed open normally.
//
// Strings are variable-length UTF-8 (h5py reads them as str); numbers are
// float64 or int64; arrays are C order (row-major), as numpy.
// Errors on files (cannot create: directory missing or not writable; cannot
// open; missing object; wrong type) are InputError naming the file. Misuse
// (an attribute after StartSwmr, a row of the wrong size) is an InternalError.
// Not thread-safe: use one H5Writer or H5Reader from one thread at a time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace conetrack::io {

enum class H5Type { kFloat64, kInt64 };

using H5Value = std::variant<std::string, double, int64_t, std::vector<std::string>,
                             std::vector<double>, std::vector<int64_t>>;
struct H5Attribute {
  std::string name;
  H5Value value;
};
using H5Attributes = std::vector<H5Attribute>;

class H5Writer {
 public:
  explicit H5Writer(const std::filesystem::path& path);
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // `object` is "/" (the root), a group or a dataset path such as "camera" or
  // "/camera/camera_matrix". Before StartSwmr only.
  void SetAttribute(const std::string& object, const std::string& name, const H5Value& value);
  void SetAttributes(const std::string& object, const H5Attributes& attributes);
  void CreateGroup(const std::string& path);

  // A fixed dataset of `shape` (C order data, product of shape values).
  void WriteDataset(const std::string& path, const std::vector<int64_t>& shape,
                    std::span<const double> data, const H5Attributes& attributes = {});
  void WriteDataset(const std::string& path, const std::vector<int64_t>& shape,
                    std::span<const int64_t> data, const H5Attributes& attributes = {});

  // An extendible row dataset [0, row_shape...]; row_shape may be empty ([N]).
  void AddRowDataset(const std::string& path, const std::vector<int64_t>& row_shape, H5Type type,
                     const H5Attributes& attributes = {});

  void StartSwmr();
  bool swmr() const { return swmr_; }

  // Appends one row (product of row_shape values, C order).
  void AppendRow(const std::string& path, std::span<const double> row);
  void AppendRow(const std::string& path, std::span<const int64_t> row);
  int64_t NumRows(const std::string& path) const;

  // Writes every appended row to the file (H5Fflush).
  void Flush();
  // Marks the file complete and closes it. Throws InputError on failure.
  void Close();
  bool is_open() const { return impl_ != nullptr; }

 private:
  struct Impl;
  void Append(const std::string& path, const void* row, size_t size, H5Type type);

  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
  bool swmr_ = false;
};

class H5Reader {
 public:
  // Opens read-only; a file left open by a killed SWMR writer is opened in
  // SWMR-read mode (recovered() is then true). Throws InputError.
  explicit H5Reader(const std::filesystem::path& path);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  const std::filesystem::path& path() const { return path_; }
  bool recovered() const { return recovered_; }

  bool Exists(const std::string& object) const;
  bool HasAttribute(const std::string& object, const std::string& name) const;
  // Attribute readers; HDF5 converts between numeric types. Throw InputError
  // naming the file, object and attribute when missing or of another kind.
  std::string StringAttribute(const std::string& object, const std::string& name) const;
  double NumberAttribute(const std::string& object, const std::string& name) const;
  int64_t IntAttribute(const std::string& object, const std::string& name) const;
  std::vector<std::string> StringArrayAttribute(const std::string& object,
                                                const std::string& name) const;
  std::vector<double> NumberArrayAttribute(const std::string& object,
                                           const std::string& name) const;

  std::vector<int64_t> Shape(const std::string& dataset) const;
  // The first `max_rows` rows (all when -1), C order.
  std::vector<double> ReadDoubles(const std::string& dataset, int64_t max_rows = -1) const;
  std::vector<int64_t> ReadInt64s(const std::string& dataset, int64_t max_rows = -1) const;

  // Names of the row datasets (extendible first dimension) directly in `group`.
  std::vector<std::string> RowDatasets(const std::string& group) const;
  // The number of rows present in every row dataset of `group` (the minimum);
  // 0 when it has none.
  int64_t CompleteRows(const std::string& group) const;

 private:
  struct Impl;
  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
  bool recovered_ = false;
};

}  // namespace conetrack::io
