#include "conetrack/io/h5_store.h"

#include <H5Cpp.h>
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <type_traits>

#include "conetrack/core/error.h"
#include "file_util.h"

namespace conetrack::io {
namespace {

// The library prints its error stack to stderr by default; conetrack reports
// errors as exceptions instead.
void SilenceHdf5() {
  static const bool silenced = [] {
    H5::Exception::dontPrint();
    return true;
  }();
  (void)silenced;
}

// The innermost message on HDF5's error stack (e.g. "unable to open file:
// ... errno = 2, error message = 'No such file or directory'"), else the
// C++ wrapper's message.
std::string Hdf5Error(const H5::Exception& e) {
  std::string innermost;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* error, void* data) -> herr_t {
        if (n == 0 && error->desc) *static_cast<std::string*>(data) = error->desc;
        return 0;
      },
      &innermost);
  return innermost.empty() ? e.getDetailMsg() : innermost;
}

// "/a/b" for "a/b", "/a/b" or "/a/b/"; "/" for "" and "/".
std::string Absolute(const std::string& path) {
  std::string out = path.empty() || path[0] != '/' ? "/" + path : path;
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  return out;
}

H5::FileAccPropList LatestFormat() {
  H5::FileAccPropList fapl;
  fapl.setLibverBounds(H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  return fapl;
}

H5::StrType Utf8String() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

hsize_t Product(const std::vector<hsize_t>& dims) {
  return std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<>());
}

std::vector<hsize_t> ToDims(const std::vector<int64_t>& shape) {
  std::vector<hsize_t> dims;
  for (int64_t s : shape) {
    CONETRACK_CHECK(s >= 0, "negative dataset dimension {}", s);
    dims.push_back(static_cast<hsize_t>(s));
  }
  return dims;
}

const H5::PredType& FileType(H5Type type) {
  return type == H5Type::kFloat64 ? H5::PredType::IEEE_F64LE : H5::PredType::STD_I64LE;
}
const H5::PredType& MemType(H5Type type) {
  return type == H5Type::kFloat64 ? H5::PredType::NATIVE_DOUBLE : H5::PredType::NATIVE_INT64;
}

void WriteAttribute(H5::H5Object& object, const std::string& name, const H5Value& value) {
  if (object.attrExists(name)) object.removeAttr(name);
  const H5::DataSpace scalar(H5S_SCALAR);
  const auto array_space = [](size_t n) {
    const hsize_t dims[1] = {n};
    return H5::DataSpace(1, dims);
  };
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>) {
          const H5::StrType type = Utf8String();
          object.createAttribute(name, type, scalar).write(type, v);
        } else if constexpr (std::is_same_v<T, double>) {
          object.createAttribute(name, H5::PredType::IEEE_F64LE, scalar)
              .write(H5::PredType::NATIVE_DOUBLE, &v);
        } else if constexpr (std::is_same_v<T, int64_t>) {
          object.createAttribute(name, H5::PredType::STD_I64LE, scalar)
              .write(H5::PredType::NATIVE_INT64, &v);
        } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
          const H5::StrType type = Utf8String();
          H5::Attribute a = object.createAttribute(name, type, array_space(v.size()));
          std::vector<const char*> pointers;
          for (const std::string& s : v) pointers.push_back(s.c_str());
          if (!v.empty()) a.write(type, pointers.data());
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          H5::Attribute a =
              object.createAttribute(name, H5::PredType::IEEE_F64LE, array_space(v.size()));
          if (!v.empty()) a.write(H5::PredType::NATIVE_DOUBLE, v.data());
        } else {
          static_assert(std::is_same_v<T, std::vector<int64_t>>);
          H5::Attribute a =
              object.createAttribute(name, H5::PredType::STD_I64LE, array_space(v.size()));
          if (!v.empty()) a.write(H5::PredType::NATIVE_INT64, v.data());
        }
      },
      value);
}

// Calls f(H5::H5Object&) on the group or dataset at `path` ("/" is the root).
template <typename F>
void WithObject(const H5::H5File& file, const std::string& path, F&& f) {
  if (path == "/") {
    H5::Group root = file.openGroup("/");
    f(static_cast<H5::H5Object&>(root));
    return;
  }
  const H5O_type_t type = file.childObjType(path);
  if (type == H5O_TYPE_GROUP) {
    H5::Group group = file.openGroup(path);
    f(static_cast<H5::H5Object&>(group));
  } else if (type == H5O_TYPE_DATASET) {
    H5::DataSet dataset = file.openDataSet(path);
    f(static_cast<H5::H5Object&>(dataset));
  } else {
    throw H5::Exception("WithObject", "not a group or dataset: " + path);
  }
}

bool LinkExists(const H5::H5File& file, const std::string& path) {
  if (path == "/") return true;
  // Every prefix must exist for H5Lexists to answer for the last component.
  size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(file.getId(), path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file.getId(), path.c_str(), H5P_DEFAULT) > 0;
}

void EnsureParentGroups(H5::H5File& file, const std::string& path) {
  size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string::npos) {
    const std::string prefix = path.substr(0, pos);
    if (!LinkExists(file, prefix)) file.createGroup(prefix);
  }
}

struct RowDataset {
  H5::DataSet dataset;
  std::vector<hsize_t> row_dims;
  hsize_t row_size = 1;
  H5Type type = H5Type::kFloat64;
  hsize_t rows = 0;
};

}  // namespace

struct H5Writer::Impl {
  H5::H5File file;
  std::map<std::string, RowDataset> row_datasets;
};

H5Writer::H5Writer(const std::filesystem::path& path) : path_(path) {
  SilenceHdf5();
  internal::CheckParentDirectory(path_, "HDF5 file");
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec))
    throw InputError(path_.string(), 0, "cannot create HDF5 file: it is a directory");
  auto impl = std::make_unique<Impl>();
  errno = 0;
  try {
    impl->file =
        H5::H5File(path_.string(), H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, LatestFormat());
  } catch (const H5::Exception& e) {
    // The operating system's reason (permission denied, disk full, ...) when there is one.
    const int os_error = errno;
    throw InputError(path_.string(), 0,
                     fmt::format("cannot create HDF5 file: {}",
                                 os_error != 0 ? std::strerror(os_error) : Hdf5Error(e)));
  }
  impl_ = std::move(impl);
  SetAttribute("/", "status", std::string("incomplete"));
}

H5Writer::~H5Writer() {
  if (!impl_) return;
  try {
    impl_->row_datasets.clear();
    impl_->file.close();
  } catch (const H5::Exception&) {
  }
}

void H5Writer::SetAttribute(const std::string& object, const std::string& name,
                            const H5Value& value) {
  CONETRACK_CHECK(impl_, "H5Writer used after Close");
  CONETRACK_CHECK(!swmr_, "attribute '{}' set after StartSwmr (HDF5 SWMR writers cannot)", name);
  try {
    WithObject(impl_->file, Absolute(object),
               [&](H5::H5Object& o) { WriteAttribute(o, name, value); });
  } catch (const H5::Exception& e) {
    throw InputError(
        path_.string(), 0,
        fmt::format("cannot write attribute '{}' of '{}': {}", name, object, Hdf5Error(e)));
  }
}

void H5Writer::SetAttributes(const std::string& object, const H5Attributes& attributes) {
  for (const H5Attribute& a : attributes) SetAttribute(object, a.name, a.value);
}

void H5Writer::CreateGroup(const std::string& path) {
  CONETRACK_CHECK(impl_, "H5Writer used after Close");
  CONETRACK_CHECK(!swmr_, "group '{}' created after StartSwmr (HDF5 SWMR writers cannot)", path);
  const std::string p = Absolute(path);
  try {
    EnsureParentGroups(impl_->file, p);
    if (!LinkExists(impl_->file, p)) impl_->file.createGroup(p);
  } catch (const H5::Exception& e) {
    throw InputError(path_.string(), 0,
                     fmt::format("cannot create group '{}': {}", path, Hdf5Error(e)));
  }
}

namespace {

template <typename T>
void WriteFixed(H5::H5File& file, const std::string& path, const std::vector<int64_t>& shape,
                std::span<const T> data, H5Type type) {
  const std::vector<hsize_t> dims = ToDims(shape);
  CONETRACK_CHECK(Product(dims) == data.size(), "dataset '{}': {} values for {} elements", path,
                  data.size(), Product(dims));
  EnsureParentGroups(file, path);
  const H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  H5::DataSet dataset = file.createDataSet(path, FileType(type), space);
  if (!data.empty()) dataset.write(data.data(), MemType(type));
}

}  // namespace

void H5Writer::WriteDataset(const std::string& path, const std::vector<int64_t>& shape,
                            std::span<const double> data, const H5Attributes& attributes) {
  CONETRACK_CHECK(impl_ && !swmr_, "dataset '{}' written after StartSwmr or Close", path);
  try {
    WriteFixed(impl_->file, Absolute(path), shape, data, H5Type::kFloat64);
  } catch (const H5::Exception& e) {
    throw InputError(path_.string(), 0,
                     fmt::format("cannot write dataset '{}': {}", path, Hdf5Error(e)));
  }
  SetAttributes(path, attributes);
}

void H5Writer::WriteDataset(const std::string& path, const std::vector<int64_t>& shape,
                            std::span<const int64_t> data, const H5Attributes& attributes) {
  CONETRACK_CHECK(impl_ && !swmr_, "dataset '{}' written after StartSwmr or Close", path);
  try {
    WriteFixed(impl_->file, Absolute(path), shape, data, H5Type::kInt64);
  } catch (const H5::Exception& e) {
    throw InputError(path_.string(), 0,
                     fmt::format("cannot write dataset '{}': {}", path, Hdf5Error(e)));
  }
  SetAttributes(path, attributes);
}

void H5Writer::AddRowDataset(const std::string& path, const std::vector<int64_t>& row_shape,
                             H5Type type, const H5Attributes& attributes) {
  CONETRACK_CHECK(impl_ && !swmr_, "row dataset '{}' added after StartSwmr or Close", path);
  const std::string p = Absolute(path);
  CONETRACK_CHECK(!impl_->row_datasets.count(p), "row dataset '{}' added twice", p);
  RowDataset r;
  r.row_dims = ToDims(row_shape);
  r.row_size = Product(r.row_dims);
  r.type = type;
  CONETRACK_CHECK(r.row_size > 0, "row dataset '{}' has empty rows", p);
  // Chunks of whole rows, about 32 KiB each.
  const hsize_t rows_per_chunk = std::clamp<hsize_t>(32768 / (8 * r.row_size), 1, 1024);
  std::vector<hsize_t> dims = {0}, max_dims = {H5S_UNLIMITED}, chunk = {rows_per_chunk};
  for (hsize_t d : r.row_dims) {
    dims.push_back(d);
    max_dims.push_back(d);
    chunk.push_back(d);
  }
  try {
    EnsureParentGroups(impl_->file, p);
    const H5::DataSpace space(static_cast<int>(dims.size()), dims.data(), max_dims.data());
    H5::DSetCreatPropList dcpl;
    dcpl.setChunk(static_cast<int>(chunk.size()), chunk.data());
    r.dataset = impl_->file.createDataSet(p, FileType(type), space, dcpl);
  } catch (const H5::Exception& e) {
    throw InputError(path_.string(), 0,
                     fmt::format("cannot create dataset '{}': {}", path, Hdf5Error(e)));
  }
  impl_->row_datasets.emplace(p, std::move(r));
  SetAttributes(p, attributes);
}

void H5Writer::StartSwmr() {
  CONETRACK_CHECK(impl_, "H5Writer used after Close");
  if (swmr_) return;
  try {
    impl_->file.flush(H5F_SCOPE_LOCAL);
  } catch (const H5::Exception& e) {
    throw InputError(path_.string(), 0, fmt::format("cannot flush HDF5 file: {}", Hdf5Error(e)));
  }
  if (H5Fstart_swmr_write(impl_->file.getId()) < 0)
    throw InputError(path_.string(), 0, "cannot switch the HDF5 file to SWMR writing");
  swmr_ = true;
}

void H5Writer::Append(const std::string& path, const void* row, size_t size, H5Type type) {
  CONETRACK_CHECK(impl_, "H5Writer used after Close");
  const auto it = impl_->row_datasets.find(Absolute(path));
  CONETRACK_CHECK(it != impl_->row_datasets.end(), "no row dataset '{}'", path);
  RowDataset& r = it->second;
  CONETRACK_CHECK(r.type == type, "row dataset '{}' appended with another type", path);
  CONETRACK_CHECK(size == r.row_size, "row dataset '{}': row of {} values, expected {}", path, size,
                  r.row_size);
  if (!swmr_) StartSwmr();
  std::vector<hsize_t> dims = {r.rows + 1}, start = {r.rows}, count = {1};
  for (hsize_t d : r.row_dims) {
    dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  try {
    r.dataset.extend(dims.data());
    H5::DataSpace file_space = r.dataset.getSpace();
    file_space.selectHyperslab(H5S_SELECT_SET, count.data(), start.data());
    const H5::DataSpace memory_space(static_cast<int>(count.size()), count.data());
    r.dataset.write(row, MemType(type), memory_space, file_space);
  } catch (const H5::Exception& e) {
    throw InputError(path_.string(), 0,
                     fmt::format("cannot append to dataset '{}': {}", path, Hdf5Error(e)));
  }
  ++r.rows;
}

void H5Writer::AppendRow(const std::string& path, std::span<const double> row) {
  Append(path, row.data(), row.size(), H5Type::kFloat64);
}

void H5Writer::AppendRow(const std::string& path, std::span<const int64_t> row) {
  Append(path, row.data(), row.size(), H5Type::kInt64);
}

int64_t H5Writer::NumRows(const std::string& path) const {
  CONETRACK_CHECK(impl_, "H5Writer used after Close");
  const auto it = impl_->row_datasets.find(Absolute(path));
  CONETRACK_CHECK(it != impl_->row_datasets.end(), "no row dataset '{}'", path);
  return static_cast<int64_t>(it->second.rows);
}

void H5Writer::Flush() {
  CONETRACK_CHECK(impl_, "H5Writer used after Close");
  try {
    impl_->file.flush(H5F_SCOPE_LOCAL);
  } catch (const H5::Exception& e) {
    throw InputError(path_.string(), 0, fmt::format("cannot flush HDF5 file: {}", Hdf5Error(e)));
  }
}

void H5Writer::Close() {
  if (!impl_) return;
  const bool was_swmr = swmr_;
  try {
    if (!was_swmr) {
      SetAttribute("/", "status", std::string("complete"));
      impl_->row_datasets.clear();
      impl_->file.close();
    } else {
      // SWMR writers cannot change attributes: close, reopen normally, mark.
      impl_->row_datasets.clear();
      impl_->file.close();
      H5::H5File file(path_.string(), H5F_ACC_RDWR, H5::FileCreatPropList::DEFAULT, LatestFormat());
      H5::Group root = file.openGroup("/");
      WriteAttribute(root, "status", std::string("complete"));
      root.close();
      file.close();
    }
  } catch (const H5::Exception& e) {
    impl_.reset();
    throw InputError(path_.string(), 0, fmt::format("cannot close HDF5 file: {}", Hdf5Error(e)));
  }
  impl_.reset();
  swmr_ = false;
}

// ---------------------------------------------------------------------------

struct H5Reader::Impl {
  H5::H5File file;
};

H5Reader::H5Reader(const std::filesystem::path& path) : path_(path) {
  SilenceHdf5();
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec))
    throw InputError(path_.string(), 0, "cannot open HDF5 file: no such file");
  if (H5Fis_hdf5(path_.string().c_str()) <= 0)
    throw InputError(path_.string(), 0, "cannot open HDF5 file: not an HDF5 file");
  auto impl = std::make_unique<Impl>();
  try {
    impl->file = H5::H5File(path_.string(), H5F_ACC_RDONLY);
  } catch (const H5::Exception& first) {
    // A file whose SWMR writer died is still flagged as open for writing;
    // SWMR readers may open it.
    const std::string first_error = Hdf5Error(first);
    try {
      impl->file = H5::H5File(path_.string(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ,
                              H5::FileCreatPropList::DEFAULT, LatestFormat());
      recovered_ = true;
    } catch (const H5::Exception&) {
      throw InputError(path_.string(), 0, fmt::format("cannot open HDF5 file: {}", first_error));
    }
  }
  impl_ = std::move(impl);
}

H5Reader::~H5Reader() {
  if (!impl_) return;
  try {
    impl_->file.close();
  } catch (const H5::Exception&) {
  }
}

bool H5Reader::Exists(const std::string& object) const {
  return LinkExists(impl_->file, Absolute(object));
}

bool H5Reader::HasAttribute(const std::string& object, const std::string& name) const {
  if (!Exists(object)) return false;
  bool found = false;
  try {
    WithObject(impl_->file, Absolute(object), [&](H5::H5Object& o) { found = o.attrExists(name); });
  } catch (const H5::Exception&) {
    return false;
  }
  return found;
}

namespace {

std::string AttributeName(const std::string& object, const std::string& name) {
  const std::string o = Absolute(object);
  return o == "/" ? "root attribute '" + name + "'"
                  : fmt::format("attribute '{}' of '{}'", name, o);
}

// Calls f(H5::Attribute&); InputError when the attribute is missing.
template <typename F>
void WithAttribute(const H5Reader& reader, const H5::H5File& file, const std::string& object,
                   const std::string& name, F&& f) {
  if (!reader.HasAttribute(object, name))
    throw InputError(reader.path().string(), 0,
                     fmt::format("missing {}", AttributeName(object, name)));
  try {
    WithObject(file, Absolute(object), [&](H5::H5Object& o) {
      H5::Attribute a = o.openAttribute(name);
      f(a);
    });
  } catch (const H5::Exception& e) {
    throw InputError(reader.path().string(), 0,
                     fmt::format("cannot read {}: {}", AttributeName(object, name), Hdf5Error(e)));
  }
}

[[noreturn]] void WrongKind(const H5Reader& reader, const std::string& object,
                            const std::string& name, const char* expected) {
  throw InputError(reader.path().string(), 0,
                   fmt::format("{} must be {}", AttributeName(object, name), expected));
}

std::vector<std::string> ReadStrings(const H5::Attribute& a) {
  const H5::StrType type = a.getStrType();
  const hssize_t n = a.getSpace().getSimpleExtentNpoints();
  std::vector<std::string> out;
  if (n <= 0) return out;
  if (type.isVariableStr()) {
    std::vector<char*> pointers(static_cast<size_t>(n), nullptr);
    a.read(type, pointers.data());
    for (char* p : pointers) out.emplace_back(p ? p : "");
    H5Dvlen_reclaim(type.getId(), a.getSpace().getId(), H5P_DEFAULT, pointers.data());
  } else {
    const size_t size = type.getSize();
    std::vector<char> buffer(size * static_cast<size_t>(n));
    a.read(type, buffer.data());
    for (hssize_t i = 0; i < n; ++i) {
      const char* s = buffer.data() + i * size;
      out.emplace_back(s, strnlen(s, size));
    }
  }
  return out;
}

}  // namespace

std::string H5Reader::StringAttribute(const std::string& object, const std::string& name) const {
  std::vector<std::string> values;
  bool scalar = false;
  WithAttribute(*this, impl_->file, object, name, [&](H5::Attribute& a) {
    if (a.getTypeClass() != H5T_STRING) return;
    scalar = a.getSpace().getSimpleExtentNpoints() == 1;
    values = ReadStrings(a);
  });
  if (!scalar || values.size() != 1) WrongKind(*this, object, name, "a string");
  return values[0];
}

std::vector<std::string> H5Reader::StringArrayAttribute(const std::string& object,
                                                        const std::string& name) const {
  std::vector<std::string> values;
  bool ok = false;
  WithAttribute(*this, impl_->file, object, name, [&](H5::Attribute& a) {
    if (a.getTypeClass() != H5T_STRING) return;
    ok = true;
    values = ReadStrings(a);
  });
  if (!ok) WrongKind(*this, object, name, "an array of strings");
  return values;
}

std::vector<double> H5Reader::NumberArrayAttribute(const std::string& object,
                                                   const std::string& name) const {
  std::vector<double> values;
  bool ok = false;
  WithAttribute(*this, impl_->file, object, name, [&](H5::Attribute& a) {
    const H5T_class_t c = a.getTypeClass();
    if (c != H5T_FLOAT && c != H5T_INTEGER) return;
    ok = true;
    values.resize(static_cast<size_t>(a.getSpace().getSimpleExtentNpoints()));
    if (!values.empty()) a.read(H5::PredType::NATIVE_DOUBLE, values.data());
  });
  if (!ok) WrongKind(*this, object, name, "numbers");
  return values;
}

double H5Reader::NumberAttribute(const std::string& object, const std::string& name) const {
  const std::vector<double> values = NumberArrayAttribute(object, name);
  if (values.size() != 1) WrongKind(*this, object, name, "a single number");
  return values[0];
}

int64_t H5Reader::IntAttribute(const std::string& object, const std::string& name) const {
  int64_t value = 0;
  bool ok = false;
  WithAttribute(*this, impl_->file, object, name, [&](H5::Attribute& a) {
    if (a.getTypeClass() != H5T_INTEGER || a.getSpace().getSimpleExtentNpoints() != 1) return;
    ok = true;
    a.read(H5::PredType::NATIVE_INT64, &value);
  });
  if (!ok) WrongKind(*this, object, name, "an integer");
  return value;
}

namespace {

H5::DataSet OpenDataset(const H5Reader& reader, const H5::H5File& file, const std::string& path) {
  const std::string p = Absolute(path);
  if (!LinkExists(file, p) || file.childObjType(p) != H5O_TYPE_DATASET)
    throw InputError(reader.path().string(), 0, fmt::format("missing dataset '{}'", p));
  return file.openDataSet(p);
}

template <typename T>
std::vector<T> ReadRows(const H5Reader& reader, const H5::H5File& file, const std::string& path,
                        int64_t max_rows, H5T_class_t expected_class,
                        const H5::PredType& mem_type) {
  try {
    H5::DataSet dataset = OpenDataset(reader, file, path);
    if (dataset.getTypeClass() != expected_class)
      throw InputError(
          reader.path().string(), 0,
          fmt::format("dataset '{}' must hold {}", Absolute(path),
                      expected_class == H5T_FLOAT ? "floating-point numbers" : "integers"));
    H5::DataSpace file_space = dataset.getSpace();
    const int rank = file_space.getSimpleExtentNdims();
    std::vector<hsize_t> dims(static_cast<size_t>(std::max(rank, 0)));
    if (rank > 0) file_space.getSimpleExtentDims(dims.data());
    if (rank > 0 && max_rows >= 0)
      dims[0] = std::min<hsize_t>(dims[0], static_cast<hsize_t>(max_rows));
    std::vector<T> out(static_cast<size_t>(Product(dims)));
    if (out.empty()) return out;
    if (rank > 0) {
      const std::vector<hsize_t> start(dims.size(), 0);
      file_space.selectHyperslab(H5S_SELECT_SET, dims.data(), start.data());
      const H5::DataSpace memory_space(rank, dims.data());
      dataset.read(out.data(), mem_type, memory_space, file_space);
    } else {
      dataset.read(out.data(), mem_type);
    }
    return out;
  } catch (const H5::Exception& e) {
    throw InputError(reader.path().string(), 0,
                     fmt::format("cannot read dataset '{}': {}", Absolute(path), Hdf5Error(e)));
  }
}

}  // namespace

std::vector<int64_t> H5Reader::Shape(const std::string& dataset) const {
  try {
    H5::DataSpace space = OpenDataset(*this, impl_->file, dataset).getSpace();
    const int rank = space.getSimpleExtentNdims();
    std::vector<hsize_t> dims(static_cast<size_t>(std::max(rank, 0)));
    if (rank > 0) space.getSimpleExtentDims(dims.data());
    return std::vector<int64_t>(dims.begin(), dims.end());
  } catch (const H5::Exception& e) {
    throw InputError(path_.string(), 0,
                     fmt::format("cannot read dataset '{}': {}", Absolute(dataset), Hdf5Error(e)));
  }
}

std::vector<double> H5Reader::ReadDoubles(const std::string& dataset, int64_t max_rows) const {
  return ReadRows<double>(*this, impl_->file, dataset, max_rows, H5T_FLOAT,
                          H5::PredType::NATIVE_DOUBLE);
}

std::vector<int64_t> H5Reader::ReadInt64s(const std::string& dataset, int64_t max_rows) const {
  return ReadRows<int64_t>(*this, impl_->file, dataset, max_rows, H5T_INTEGER,
                           H5::PredType::NATIVE_INT64);
}

std::vector<std::string> H5Reader::RowDatasets(const std::string& group) const {
  std::vector<std::string> names;
  const std::string g = Absolute(group);
  try {
    H5::Group parent = impl_->file.openGroup(g);
    for (hsize_t i = 0; i < parent.getNumObjs(); ++i) {
      const std::string name = parent.getObjnameByIdx(i);
      if (parent.childObjType(name) != H5O_TYPE_DATASET) continue;
      H5::DataSpace space = parent.openDataSet(name).getSpace();
      const int rank = space.getSimpleExtentNdims();
      if (rank < 1) continue;
      std::vector<hsize_t> dims(static_cast<size_t>(rank)), max_dims(static_cast<size_t>(rank));
      space.getSimpleExtentDims(dims.data(), max_dims.data());
      if (max_dims[0] == H5S_UNLIMITED) names.push_back(name);
    }
  } catch (const H5::Exception& e) {
    throw InputError(path_.string(), 0, fmt::format("cannot list group '{}': {}", g, Hdf5Error(e)));
  }
  return names;
}

int64_t H5Reader::CompleteRows(const std::string& group) const {
  const std::vector<std::string> names = RowDatasets(group);
  if (names.empty()) return 0;
  int64_t rows = std::numeric_limits<int64_t>::max();
  const std::string g = Absolute(group);
  for (const std::string& name : names)
    rows = std::min(rows, Shape(g == "/" ? "/" + name : g + "/" + name).front());
  return rows;
}

}  // namespace conetrack::io
