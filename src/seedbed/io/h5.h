// A small RAII layer over the HDF5 C API (1.10+): files, groups, numeric and string datasets,
// attributes and extendible time series. Everything the engine writes (snapshots, sensor series,
// checkpoints) and every tool that reads results goes through it.
//
// Conventions
// - Paths are HDF5 link paths: relative to the group they are used on ("roller/force"), or
//   absolute from the file root ("/sensors/roller/force").
// - Matrices are row-major: element (r, c) of a rows x cols matrix is data[r * cols + c]; an
//   N x 3 position matrix is x0 y0 z0 x1 y1 z1 ...
// - Numeric element types are double, int64, int32 and uint8 (the `H5Number` concept). Reading
//   converts between integer widths and between float widths as HDF5 does, but never between
//   integer and floating point, and a value that does not fit the requested type (300 read as
//   uint8) is an error rather than silently clipped.
// - Strings are UTF-8, stored as variable-length (default) or fixed-length; both read back.
// - Creating a dataset that already exists is an error (HDF5 cannot reclaim the space of a
//   replaced dataset); call Delete() first if replacing is intended. Setting an attribute that
//   exists replaces it.
//
// Failures throw seedbed::Error naming the file and the object path, for example
//   "pass.h5: /sensors/roller/force: dataset not found"
//   "bed.h5: not an HDF5 file or truncated (HDF5: truncated file ...)"
// The HDF5 library's own automatic error printing is switched off the first time this layer is
// used. HDF5 (Debian's serial build) is not thread-safe: use these classes from one thread.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iterator>
#include <optional>
#include <ranges>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace seedbed::io {

template <class T>
concept H5Number = std::same_as<T, double> || std::same_as<T, std::int64_t> ||
    std::same_as<T, std::int32_t> || std::same_as<T, std::uint8_t>;

enum class NumberType { kFloat64, kInt64, kInt32, kUInt8 };

template <H5Number T>
constexpr NumberType NumberTypeOf() {
  if constexpr (std::same_as<T, double>) return NumberType::kFloat64;
  if constexpr (std::same_as<T, std::int64_t>) return NumberType::kInt64;
  if constexpr (std::same_as<T, std::int32_t>) return NumberType::kInt32;
  if constexpr (std::same_as<T, std::uint8_t>) return NumberType::kUInt8;
}

// A contiguous range of H5Number elements (std::vector<double>, std::span<const int32_t>, ...).
template <class R>
concept NumberRange = std::ranges::contiguous_range<R> && std::ranges::sized_range<R> &&
    H5Number<std::remove_cv_t<std::ranges::range_value_t<R>>>;

template <class R>
using RangeElement = std::remove_cv_t<std::ranges::range_value_t<R>>;

// Row-major array of any rank; shape {} is a scalar holding one value.
template <class T>
struct Array {
  std::vector<std::size_t> shape;
  std::vector<T> data;
};

// Row-major rows x cols matrix.
template <class T>
struct Matrix {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<T> data;
  T& operator()(std::size_t r, std::size_t c) { return data[r * cols + c]; }
  const T& operator()(std::size_t r, std::size_t c) const { return data[r * cols + c]; }
};

enum class StringLayout { kVariable, kFixed };

// Stored element type of a dataset, as far as seedbed cares.
struct ElementType {
  enum class Class { kInteger, kFloat, kString, kOther };
  Class type_class = Class::kOther;
  std::size_t size = 0;  // bytes per element (fixed-length strings: the string length)
  bool is_signed = false;
};

struct DatasetOptions {
  // 0 stores contiguously; 1..9 stores gzip-compressed chunks (chunked along the first axis).
  int gzip_level = 0;
};

// Owns one HDF5 identifier (file, group, dataset, attribute, dataspace, datatype, property list)
// and releases it on destruction. Movable, not copyable.
class Handle {
 public:
  Handle() = default;
  explicit Handle(std::int64_t id) : id_(id) {}
  ~Handle();
  Handle(Handle&& other) noexcept : id_(other.id_) { other.id_ = -1; }
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  std::int64_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Releases the identifier now; returns false if HDF5 reported an error while closing.
  bool Close();

 private:
  std::int64_t id_ = -1;
};

// Something with attributes: a group, a file's root group or a dataset.
class Object {
 public:
  const std::string& FileName() const { return file_; }
  // Absolute path inside the file ("/" for the root group).
  const std::string& Path() const { return path_; }
  std::int64_t id() const { return handle_.get(); }

  bool HasAttribute(std::string_view name) const;
  std::vector<std::string> AttributeNames() const;
  void SetAttribute(std::string_view name, double value);
  void SetAttribute(std::string_view name, std::int64_t value);
  void SetAttribute(std::string_view name, int value) {
    SetAttribute(name, static_cast<std::int64_t>(value));
  }
  void SetAttribute(std::string_view name, std::string_view value);
  void SetAttribute(std::string_view name, const char* value) {
    SetAttribute(name, std::string_view(value));
  }
  void SetAttribute(std::string_view name, std::span<const double> values);
  void SetAttribute(std::string_view name, std::span<const std::int64_t> values);
  void SetAttribute(std::string_view name, const std::vector<std::string>& values,
                    StringLayout layout = StringLayout::kVariable);
  // T is double, std::int64_t, std::string, or std::vector of those. A one-element array
  // attribute reads as a scalar and a scalar reads as a one-element vector.
  template <class T>
  T Attribute(std::string_view name) const;

 protected:
  Object(Handle handle, std::string file, std::string path)
      : handle_(std::move(handle)), file_(std::move(file)), path_(std::move(path)) {}
  ~Object() = default;
  Object(Object&&) noexcept = default;
  Object& operator=(Object&&) noexcept = default;
  // Absolute path of `relative` below this object, normalised ("/a/b").
  std::string Resolve(std::string_view relative) const;

  Handle handle_;
  std::string file_;
  std::string path_;
};

class Dataset : public Object {
 public:
  std::vector<std::size_t> Shape() const;
  ElementType Type() const;
  // Current and maximum first-axis extent (maximum is unlimited for series: SIZE_MAX).
  std::size_t MaxRows() const;

 private:
  friend class Group;
  template <H5Number T>
  friend class Series;
  Dataset(Handle handle, std::string file, std::string path)
      : Object(std::move(handle), std::move(file), std::move(path)) {}
};

class Group : public Object {
 public:
  // Creates the group and any missing intermediate groups; Error if `path` already exists.
  Group CreateGroup(std::string_view path);
  // Opens the group, creating it (and intermediate groups) if missing.
  Group RequireGroup(std::string_view path);
  Group OpenGroup(std::string_view path) const;
  Dataset OpenDataset(std::string_view path) const;

  // True if every link along `path` exists (false, not an error, if an intermediate is missing).
  bool Exists(std::string_view path) const;
  bool IsGroup(std::string_view path) const;
  bool IsDataset(std::string_view path) const;
  // Names of the direct children, sorted.
  std::vector<std::string> Children() const;
  // Unlinks a group or dataset (its space is reclaimed only by rewriting the file).
  void Delete(std::string_view path);

  // Numeric datasets. Intermediate groups are created. `values` is any contiguous range of an
  // H5Number type; for matrices and arrays its size must equal the product of the shape.
  template <NumberRange R>
  Dataset WriteVector(std::string_view path, const R& values, const DatasetOptions& options = {}) {
    return WriteRaw(path, NumberTypeOf<RangeElement<R>>(), std::ranges::data(values),
                    {std::ranges::size(values)}, std::ranges::size(values), options);
  }
  template <NumberRange R>
  Dataset WriteMatrix(std::string_view path, const R& values, std::size_t rows, std::size_t cols,
                      const DatasetOptions& options = {}) {
    return WriteRaw(path, NumberTypeOf<RangeElement<R>>(), std::ranges::data(values), {rows, cols},
                    std::ranges::size(values), options);
  }
  template <NumberRange R>
  Dataset WriteArray(std::string_view path, const R& values, const std::vector<std::size_t>& shape,
                     const DatasetOptions& options = {}) {
    return WriteRaw(path, NumberTypeOf<RangeElement<R>>(), std::ranges::data(values), shape,
                    std::ranges::size(values), options);
  }
  template <H5Number T>
  Dataset WriteScalar(std::string_view path, T value) {
    return WriteRaw(path, NumberTypeOf<T>(), &value, {}, 1, {});
  }

  // Reads with shape checks: a 1-D dataset (of `expected_size` elements if given), a 2-D dataset
  // (with the expected number of columns / rows if given), any rank, or a scalar (rank 0, or
  // any shape holding exactly one element).
  template <H5Number T>
  std::vector<T> ReadVector(std::string_view path,
                            std::optional<std::size_t> expected_size = std::nullopt) const;
  template <H5Number T>
  Matrix<T> ReadMatrix(std::string_view path,
                       std::optional<std::size_t> expected_cols = std::nullopt,
                       std::optional<std::size_t> expected_rows = std::nullopt) const;
  template <H5Number T>
  Array<T> ReadArray(std::string_view path) const;
  template <H5Number T>
  T ReadScalar(std::string_view path) const;

  // UTF-8 string datasets: a scalar string, or a 1-D list of strings.
  Dataset WriteString(std::string_view path, std::string_view value,
                      StringLayout layout = StringLayout::kVariable);
  Dataset WriteStrings(std::string_view path, const std::vector<std::string>& values,
                       StringLayout layout = StringLayout::kVariable);
  std::string ReadString(std::string_view path) const;
  std::vector<std::string> ReadStrings(std::string_view path) const;

 protected:
  friend class H5File;
  template <H5Number T>
  friend class Series;
  Group(Handle handle, std::string file, std::string path)
      : Object(std::move(handle), std::move(file), std::move(path)) {}

  Dataset WriteRaw(std::string_view path, NumberType type, const void* data,
                   const std::vector<std::size_t>& shape, std::size_t count,
                   const DatasetOptions& options);
  void ReadRaw(const Dataset& dataset, NumberType type, void* out) const;
  // Opens the parent group of `path` (creating intermediates) and returns it with the leaf name.
  Group ParentFor(std::string_view path, std::string* leaf);
};

// An HDF5 file; the object itself is the root group.
class H5File : public Group {
 public:
  // Creates a new file, truncating any existing one.
  static H5File Create(const std::string& path);
  static H5File OpenRead(const std::string& path);
  static H5File OpenReadWrite(const std::string& path);

  H5File(H5File&&) noexcept = default;
  H5File& operator=(H5File&&) noexcept = default;
  ~H5File();

  bool Writable() const { return writable_; }
  // Writes buffered data to disk.
  void Flush();
  // Flushes and closes, reporting any failure (the destructor closes silently). Objects opened
  // from this file must be destroyed first; otherwise Error (the file would stay open).
  void Close();

 private:
  friend void WriteH5Atomically(const std::string& path, const std::function<void(H5File&)>& write);
  H5File(Handle handle, std::string file, bool writable)
      : Group(std::move(handle), std::move(file), "/"), writable_(writable) {}
  bool writable_ = false;
};

// Writes an HDF5 file atomically: `write` fills a new file at "<path>.tmp-<pid>", which is closed,
// synced and renamed over `path` only if `write` returns normally. On any failure the temporary
// file is removed, the exception propagates, and an earlier file at `path` is left untouched.
void WriteH5Atomically(const std::string& path, const std::function<void(H5File&)>& write);

// An extendible, chunked dataset of rows of fixed shape (`row_shape` {} for scalars, {3} for a
// force vector, {N, 3} for N positions), growing along its first axis. Used for sensor time
// series and H5MD time-dependent elements. Each Append writes through to the file (HDF5's chunk
// cache buffers the I/O); Series::Open reattaches to an existing series to continue a run.
template <H5Number T>
class Series {
 public:
  struct Options {
    std::size_t chunk_rows = 0;  // rows per chunk; 0 picks about 64 KiB per chunk
    int gzip_level = 0;          // 0 = uncompressed, 1..9 = gzip
  };

  static Series Create(Group& parent, std::string_view path,
                       const std::vector<std::size_t>& row_shape, const Options& options);
  static Series Create(Group& parent, std::string_view path,
                       const std::vector<std::size_t>& row_shape = {}) {
    return Create(parent, path, row_shape, Options{});
  }
  // Opens an existing series; Error if it is not an extendible dataset of a matching type class.
  static Series Open(const Group& parent, std::string_view path);

  std::size_t Rows() const { return rows_; }
  const std::vector<std::size_t>& RowShape() const { return row_shape_; }
  // Number of elements in one row (1 for a scalar series).
  std::size_t RowSize() const { return row_size_; }

  void Append(T value);
  // `row` must hold RowSize() elements.
  void AppendRow(std::span<const T> row);
  // `rows` holds a whole number of rows, back to back.
  void AppendRows(std::span<const T> rows);
  // Shrinks (or grows, with zero fill) the series to `rows` rows; used on restart to drop rows
  // written after the checkpoint.
  void Resize(std::size_t rows);

  std::vector<T> ReadRows(std::size_t first, std::size_t count) const;
  std::vector<T> ReadAll() const { return ReadRows(0, rows_); }

  Dataset& dataset() { return dataset_; }
  const Dataset& dataset() const { return dataset_; }

 private:
  Series(Dataset dataset, std::vector<std::size_t> row_shape, std::size_t rows);
  void Write(const T* data, std::size_t rows);

  Dataset dataset_;
  std::vector<std::size_t> row_shape_;
  std::size_t row_size_ = 1;
  std::size_t rows_ = 0;
};

}  // namespace seedbed::io
