#include "seedbed/io/h5.h"

#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>

#include "seedbed/core/error.h"
#include "seedbed/io/atomic_file.h"

namespace seedbed::io {

static_assert(std::is_same_v<hid_t, std::int64_t>, "Handle stores hid_t as int64");
static_assert(std::is_same_v<hsize_t, unsigned long long> || sizeof(hsize_t) == 8);

namespace fs = std::filesystem;

namespace {

void EnsureInit() {
  static std::once_flag once;
  std::call_once(once, [] {
    H5open();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  });
}

herr_t InnermostError(unsigned n, const H5E_error2_t* err, void* data) {
  if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(data) = err->desc;
  return 0;
}

// The innermost message on HDF5's error stack, as " (HDF5: ...)", or "".
std::string Hdf5Detail() {
  std::string desc;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, InnermostError, &desc);
  H5Eclear2(H5E_DEFAULT);
  return desc.empty() ? std::string() : StrCat(" (HDF5: ", desc, ")");
}

template <class... Args>
[[noreturn]] void FailAt(const std::string& file, const std::string& path, const Args&... what) {
  const std::string detail = Hdf5Detail();
  Fail(file, ": ", path, ": ", what..., detail);
}

hid_t MemoryType(NumberType type) {
  switch (type) {
    case NumberType::kFloat64:
      return H5T_NATIVE_DOUBLE;
    case NumberType::kInt64:
      return H5T_NATIVE_INT64;
    case NumberType::kInt32:
      return H5T_NATIVE_INT32;
    case NumberType::kUInt8:
      return H5T_NATIVE_UINT8;
  }
  throw InternalError("unknown NumberType");
}

hid_t FileType(NumberType type) {
  switch (type) {
    case NumberType::kFloat64:
      return H5T_IEEE_F64LE;
    case NumberType::kInt64:
      return H5T_STD_I64LE;
    case NumberType::kInt32:
      return H5T_STD_I32LE;
    case NumberType::kUInt8:
      return H5T_STD_U8LE;
  }
  throw InternalError("unknown NumberType");
}

const char* TypeName(NumberType type) {
  switch (type) {
    case NumberType::kFloat64:
      return "double";
    case NumberType::kInt64:
      return "int64";
    case NumberType::kInt32:
      return "int32";
    case NumberType::kUInt8:
      return "uint8";
  }
  return "?";
}

std::size_t ElementSize(NumberType type) {
  switch (type) {
    case NumberType::kFloat64:
    case NumberType::kInt64:
      return 8;
    case NumberType::kInt32:
      return 4;
    case NumberType::kUInt8:
      return 1;
  }
  return 0;
}

// Values that do not fit the memory type abort the read instead of being clipped.
H5T_conv_ret_t RejectLossyConversion(H5T_conv_except_t except, hid_t, hid_t, void*, void*, void*) {
  switch (except) {
    case H5T_CONV_EXCEPT_RANGE_HI:
    case H5T_CONV_EXCEPT_RANGE_LOW:
    case H5T_CONV_EXCEPT_TRUNCATE:
      return H5T_CONV_ABORT;
    default:
      return H5T_CONV_UNHANDLED;
  }
}

Handle StrictTransfer() {
  Handle dxpl(H5Pcreate(H5P_DATASET_XFER));
  H5Pset_type_conv_cb(dxpl.get(), RejectLossyConversion, nullptr);
  return dxpl;
}

std::string ShapeText(const std::vector<std::size_t>& shape) {
  if (shape.empty()) return "scalar";
  std::string text;
  for (std::size_t i = 0; i < shape.size(); ++i) text += StrCat(i ? " x " : "", shape[i]);
  return text;
}

std::size_t Product(const std::vector<std::size_t>& shape) {
  std::size_t n = 1;
  for (std::size_t d : shape) n *= d;
  return n;
}

std::vector<hsize_t> ToHsize(const std::vector<std::size_t>& v) {
  return std::vector<hsize_t>(v.begin(), v.end());
}

Handle MakeSpace(const std::vector<std::size_t>& shape) {
  if (shape.empty()) return Handle(H5Screate(H5S_SCALAR));
  const auto dims = ToHsize(shape);
  return Handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
}

std::vector<std::size_t> SpaceShape(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank <= 0) return {};
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return std::vector<std::size_t>(dims.begin(), dims.end());
}

Handle LinkCreateIntermediate() {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8);
  return lcpl;
}

Handle StringType(StringLayout layout, std::size_t fixed_size) {
  Handle type(H5Tcopy(H5T_C_S1));
  if (layout == StringLayout::kVariable) {
    H5Tset_size(type.get(), H5T_VARIABLE);
  } else {
    H5Tset_size(type.get(), std::max<std::size_t>(fixed_size, 1));
    H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  }
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

// Reads all strings of a dataset or attribute (`is_attribute` picks H5Aread / H5Dread).
std::vector<std::string> ReadStringData(hid_t obj, bool is_attribute, const std::string& file,
                                        const std::string& what) {
  Handle ftype(is_attribute ? H5Aget_type(obj) : H5Dget_type(obj));
  Handle space(is_attribute ? H5Aget_space(obj) : H5Dget_space(obj));
  if (!ftype.valid() || !space.valid()) FailAt(file, what, "cannot read the datatype");
  if (H5Tget_class(ftype.get()) != H5T_STRING) FailAt(file, what, "is not a string");
  const hssize_t npoints = H5Sget_simple_extent_npoints(space.get());
  const auto n = static_cast<std::size_t>(std::max<hssize_t>(npoints, 0));
  std::vector<std::string> out;
  out.reserve(n);
  if (n == 0) return out;
  const H5T_cset_t cset = H5Tget_cset(ftype.get());
  if (H5Tis_variable_str(ftype.get()) > 0) {
    Handle mtype(H5Tcopy(H5T_C_S1));
    H5Tset_size(mtype.get(), H5T_VARIABLE);
    H5Tset_cset(mtype.get(), cset);
    std::vector<char*> ptrs(n, nullptr);
    const herr_t rc = is_attribute
                          ? H5Aread(obj, mtype.get(), ptrs.data())
                          : H5Dread(obj, mtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data());
    if (rc < 0) FailAt(file, what, "cannot read strings");
    for (char* p : ptrs) out.emplace_back(p != nullptr ? p : "");
#if H5_VERSION_GE(1, 12, 0)
    H5Treclaim(mtype.get(), space.get(), H5P_DEFAULT, ptrs.data());
#else
    H5Dvlen_reclaim(mtype.get(), space.get(), H5P_DEFAULT, ptrs.data());
#endif
    return out;
  }
  const std::size_t size = H5Tget_size(ftype.get());
  const H5T_str_t pad = H5Tget_strpad(ftype.get());
  Handle mtype(H5Tcopy(H5T_C_S1));
  H5Tset_size(mtype.get(), size);
  H5Tset_strpad(mtype.get(), pad);
  H5Tset_cset(mtype.get(), cset);
  std::vector<char> buf(n * size);
  const herr_t rc = is_attribute
                        ? H5Aread(obj, mtype.get(), buf.data())
                        : H5Dread(obj, mtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  if (rc < 0) FailAt(file, what, "cannot read strings");
  for (std::size_t i = 0; i < n; ++i) {
    const char* begin = buf.data() + i * size;
    std::size_t len = 0;
    while (len < size && begin[len] != '\0') ++len;
    if (pad == H5T_STR_SPACEPAD) {
      while (len > 0 && begin[len - 1] == ' ') --len;
    }
    out.emplace_back(begin, len);
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Handle

Handle::~Handle() { Close(); }

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    Close();
    id_ = other.id_;
    other.id_ = -1;
  }
  return *this;
}

bool Handle::Close() {
  if (id_ < 0) return true;
  const hid_t id = id_;
  id_ = -1;
  herr_t rc = 0;
  switch (H5Iget_type(id)) {
    case H5I_FILE:
      rc = H5Fclose(id);
      break;
    case H5I_GROUP:
      rc = H5Gclose(id);
      break;
    case H5I_DATASET:
      rc = H5Dclose(id);
      break;
    case H5I_ATTR:
      rc = H5Aclose(id);
      break;
    case H5I_DATASPACE:
      rc = H5Sclose(id);
      break;
    case H5I_DATATYPE:
      rc = H5Tclose(id);
      break;
    case H5I_GENPROP_LST:
      rc = H5Pclose(id);
      break;
    case H5I_BADID:
      return false;
    default:
      rc = H5Idec_ref(id) < 0 ? -1 : 0;
      break;
  }
  return rc >= 0;
}

// ---------------------------------------------------------------------------------------------
// Object: paths and attributes

std::string Object::Resolve(std::string_view relative) const {
  std::string joined =
      relative.starts_with('/') ? std::string(relative) : StrCat(path_, "/", relative);
  std::string out;
  std::size_t i = 0;
  while (i < joined.size()) {
    while (i < joined.size() && joined[i] == '/') ++i;
    const std::size_t j = joined.find('/', i);
    const std::size_t end = j == std::string::npos ? joined.size() : j;
    if (end > i) {
      const std::string_view part(joined.data() + i, end - i);
      if (part == "." || part == "..") {
        Fail(file_, ": ", joined, ": '.' and '..' are not allowed in HDF5 paths here");
      }
      out += '/';
      out += part;
    }
    i = end;
  }
  return out.empty() ? std::string("/") : out;
}

bool Object::HasAttribute(std::string_view name) const {
  return H5Aexists(id(), std::string(name).c_str()) > 0;
}

namespace {

herr_t CollectAttributeName(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

}  // namespace

std::vector<std::string> Object::AttributeNames() const {
  std::vector<std::string> names;
  hsize_t index = 0;
  if (H5Aiterate2(id(), H5_INDEX_NAME, H5_ITER_INC, &index, CollectAttributeName, &names) < 0) {
    FailAt(file_, path_, "cannot list attributes");
  }
  return names;
}

namespace {

void WriteAttribute(const Object& obj, std::string_view name, hid_t file_type, hid_t mem_type,
                    const std::vector<std::size_t>& shape, const void* data) {
  const std::string n(name);
  const std::string what = StrCat(obj.Path(), " attribute '", n, "'");
  if (H5Aexists(obj.id(), n.c_str()) > 0 && H5Adelete(obj.id(), n.c_str()) < 0) {
    FailAt(obj.FileName(), what, "cannot replace");
  }
  Handle space = MakeSpace(shape);
  Handle acpl(H5Pcreate(H5P_ATTRIBUTE_CREATE));
  H5Pset_char_encoding(acpl.get(), H5T_CSET_UTF8);
  Handle attr(H5Acreate2(obj.id(), n.c_str(), file_type, space.get(), acpl.get(), H5P_DEFAULT));
  if (!attr.valid()) FailAt(obj.FileName(), what, "cannot create");
  if (Product(shape) > 0 && H5Awrite(attr.get(), mem_type, data) < 0) {
    FailAt(obj.FileName(), what, "cannot write");
  }
}

template <class T>
std::vector<T> ReadNumericAttribute(const Object& obj, std::string_view name, NumberType type) {
  const std::string n(name);
  const std::string what = StrCat(obj.Path(), " attribute '", n, "'");
  if (H5Aexists(obj.id(), n.c_str()) <= 0) FailAt(obj.FileName(), what, "not found");
  Handle attr(H5Aopen(obj.id(), n.c_str(), H5P_DEFAULT));
  if (!attr.valid()) FailAt(obj.FileName(), what, "cannot open");
  Handle ftype(H5Aget_type(attr.get()));
  const H5T_class_t cls = H5Tget_class(ftype.get());
  const bool want_float = type == NumberType::kFloat64;
  if ((want_float && cls != H5T_FLOAT) || (!want_float && cls != H5T_INTEGER)) {
    FailAt(obj.FileName(), what, "is not ", want_float ? "a floating-point" : "an integer",
           " value");
  }
  Handle space(H5Aget_space(attr.get()));
  const hssize_t npoints = H5Sget_simple_extent_npoints(space.get());
  std::vector<T> values(static_cast<std::size_t>(std::max<hssize_t>(npoints, 0)));
  if (!values.empty() && H5Aread(attr.get(), MemoryType(type), values.data()) < 0) {
    FailAt(obj.FileName(), what, "cannot read as ", TypeName(type));
  }
  return values;
}

std::vector<std::string> ReadStringAttribute(const Object& obj, std::string_view name) {
  const std::string n(name);
  const std::string what = StrCat(obj.Path(), " attribute '", n, "'");
  if (H5Aexists(obj.id(), n.c_str()) <= 0) FailAt(obj.FileName(), what, "not found");
  Handle attr(H5Aopen(obj.id(), n.c_str(), H5P_DEFAULT));
  if (!attr.valid()) FailAt(obj.FileName(), what, "cannot open");
  return ReadStringData(attr.get(), true, obj.FileName(), what);
}

template <class T>
T Single(const Object& obj, std::string_view name, std::vector<T> values) {
  if (values.size() != 1) {
    Fail(obj.FileName(), ": ", obj.Path(), " attribute '", name, "': holds ", values.size(),
         " values, expected one");
  }
  return std::move(values.front());
}

}  // namespace

void Object::SetAttribute(std::string_view name, double value) {
  WriteAttribute(*this, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &value);
}
void Object::SetAttribute(std::string_view name, std::int64_t value) {
  WriteAttribute(*this, name, H5T_STD_I64LE, H5T_NATIVE_INT64, {}, &value);
}
void Object::SetAttribute(std::string_view name, std::string_view value) {
  const std::string s(value);
  const char* ptr = s.c_str();
  Handle type = StringType(StringLayout::kVariable, 0);
  WriteAttribute(*this, name, type.get(), type.get(), {}, &ptr);
}
void Object::SetAttribute(std::string_view name, std::span<const double> values) {
  WriteAttribute(*this, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {values.size()}, values.data());
}
void Object::SetAttribute(std::string_view name, std::span<const std::int64_t> values) {
  WriteAttribute(*this, name, H5T_STD_I64LE, H5T_NATIVE_INT64, {values.size()}, values.data());
}
void Object::SetAttribute(std::string_view name, const std::vector<std::string>& values,
                          StringLayout layout) {
  if (layout == StringLayout::kVariable) {
    std::vector<const char*> ptrs;
    ptrs.reserve(values.size());
    for (const auto& v : values) ptrs.push_back(v.c_str());
    Handle type = StringType(StringLayout::kVariable, 0);
    WriteAttribute(*this, name, type.get(), type.get(), {values.size()}, ptrs.data());
    return;
  }
  std::size_t size = 1;
  for (const auto& v : values) size = std::max(size, v.size());
  std::vector<char> buf(values.size() * size, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::memcpy(buf.data() + i * size, values[i].data(), values[i].size());
  }
  Handle type = StringType(StringLayout::kFixed, size);
  WriteAttribute(*this, name, type.get(), type.get(), {values.size()}, buf.data());
}

template <class T>
T Object::Attribute(std::string_view name) const {
  if constexpr (std::is_same_v<T, std::vector<double>>) {
    return ReadNumericAttribute<double>(*this, name, NumberType::kFloat64);
  } else if constexpr (std::is_same_v<T, std::vector<std::int64_t>>) {
    return ReadNumericAttribute<std::int64_t>(*this, name, NumberType::kInt64);
  } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
    return ReadStringAttribute(*this, name);
  } else {
    return Single(*this, name, Attribute<std::vector<T>>(name));
  }
}

template double Object::Attribute<double>(std::string_view) const;
template std::int64_t Object::Attribute<std::int64_t>(std::string_view) const;
template std::string Object::Attribute<std::string>(std::string_view) const;
template std::vector<double> Object::Attribute<std::vector<double>>(std::string_view) const;
template std::vector<std::int64_t> Object::Attribute<std::vector<std::int64_t>>(
    std::string_view) const;
template std::vector<std::string> Object::Attribute<std::vector<std::string>>(
    std::string_view) const;

// ---------------------------------------------------------------------------------------------
// Dataset

std::vector<std::size_t> Dataset::Shape() const {
  Handle space(H5Dget_space(id()));
  if (!space.valid()) FailAt(file_, path_, "cannot read the shape");
  return SpaceShape(space.get());
}

std::size_t Dataset::MaxRows() const {
  Handle space(H5Dget_space(id()));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank <= 0) return 1;
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), maxdims(dims.size());
  H5Sget_simple_extent_dims(space.get(), dims.data(), maxdims.data());
  if (maxdims[0] == H5S_UNLIMITED) return std::numeric_limits<std::size_t>::max();
  return static_cast<std::size_t>(maxdims[0]);
}

ElementType Dataset::Type() const {
  Handle type(H5Dget_type(id()));
  ElementType out;
  if (!type.valid()) return out;
  out.size = H5Tget_size(type.get());
  switch (H5Tget_class(type.get())) {
    case H5T_INTEGER:
      out.type_class = ElementType::Class::kInteger;
      out.is_signed = H5Tget_sign(type.get()) == H5T_SGN_2;
      break;
    case H5T_FLOAT:
      out.type_class = ElementType::Class::kFloat;
      out.is_signed = true;
      break;
    case H5T_STRING:
      out.type_class = ElementType::Class::kString;
      break;
    default:
      break;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Group

bool Group::Exists(std::string_view path) const {
  const std::string abs = Resolve(path);
  if (abs == "/") return true;
  std::size_t pos = 0;
  while (true) {
    pos = abs.find('/', pos + 1);
    const std::string prefix = abs.substr(0, pos);
    if (H5Lexists(id(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) break;
  }
  return H5Oexists_by_name(id(), abs.c_str(), H5P_DEFAULT) > 0;
}

namespace {

H5I_type_t ObjectType(hid_t loc, const std::string& abs) {
  Handle obj(H5Oopen(loc, abs.c_str(), H5P_DEFAULT));
  if (!obj.valid()) return H5I_BADID;
  return H5Iget_type(obj.get());
}

}  // namespace

bool Group::IsGroup(std::string_view path) const {
  return Exists(path) && ObjectType(id(), Resolve(path)) == H5I_GROUP;
}

bool Group::IsDataset(std::string_view path) const {
  return Exists(path) && ObjectType(id(), Resolve(path)) == H5I_DATASET;
}

Group Group::CreateGroup(std::string_view path) {
  const std::string abs = Resolve(path);
  if (Exists(abs)) Fail(file_, ": ", abs, ": already exists");
  Handle lcpl = LinkCreateIntermediate();
  Handle g(H5Gcreate2(id(), abs.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!g.valid()) FailAt(file_, abs, "cannot create group");
  return Group(std::move(g), file_, abs);
}

Group Group::RequireGroup(std::string_view path) {
  const std::string abs = Resolve(path);
  if (Exists(abs)) return OpenGroup(abs);
  return CreateGroup(abs);
}

Group Group::OpenGroup(std::string_view path) const {
  const std::string abs = Resolve(path);
  if (!Exists(abs)) Fail(file_, ": ", abs, ": group not found");
  if (ObjectType(id(), abs) != H5I_GROUP) Fail(file_, ": ", abs, ": is not a group");
  Handle g(H5Gopen2(id(), abs.c_str(), H5P_DEFAULT));
  if (!g.valid()) FailAt(file_, abs, "cannot open group");
  return Group(std::move(g), file_, abs);
}

Dataset Group::OpenDataset(std::string_view path) const {
  const std::string abs = Resolve(path);
  if (!Exists(abs)) Fail(file_, ": ", abs, ": dataset not found");
  if (ObjectType(id(), abs) != H5I_DATASET) Fail(file_, ": ", abs, ": is not a dataset");
  Handle d(H5Dopen2(id(), abs.c_str(), H5P_DEFAULT));
  if (!d.valid()) FailAt(file_, abs, "cannot open dataset");
  return Dataset(std::move(d), file_, abs);
}

std::vector<std::string> Group::Children() const {
  H5G_info_t info;
  if (H5Gget_info(id(), &info) < 0) FailAt(file_, path_, "cannot list the group");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) FailAt(file_, path_, "cannot list the group");
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(len));
    names.push_back(std::move(name));
  }
  std::sort(names.begin(), names.end());
  return names;
}

void Group::Delete(std::string_view path) {
  const std::string abs = Resolve(path);
  if (!Exists(abs)) Fail(file_, ": ", abs, ": not found");
  if (H5Ldelete(id(), abs.c_str(), H5P_DEFAULT) < 0) FailAt(file_, abs, "cannot delete");
}

Dataset Group::WriteRaw(std::string_view path, NumberType type, const void* data,
                        const std::vector<std::size_t>& shape, std::size_t count,
                        const DatasetOptions& options) {
  const std::string abs = Resolve(path);
  if (count != Product(shape)) {
    Fail(file_, ": ", abs, ": ", count, " values given for shape ", ShapeText(shape), " (",
         Product(shape), " values)");
  }
  if (options.gzip_level < 0 || options.gzip_level > 9) {
    Fail(file_, ": ", abs, ": gzip level ", options.gzip_level, " is not in 0..9");
  }
  if (Exists(abs)) Fail(file_, ": ", abs, ": already exists");
  Handle space = MakeSpace(shape);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  if (options.gzip_level > 0 && !shape.empty() && count > 0) {
    std::vector<hsize_t> chunk = ToHsize(shape);
    const std::size_t row_bytes = ElementSize(type) * (count / shape[0]);
    chunk[0] = std::clamp<hsize_t>((1u << 20) / std::max<std::size_t>(row_bytes, 1), 1, shape[0]);
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options.gzip_level));
  }
  Handle lcpl = LinkCreateIntermediate();
  Handle d(H5Dcreate2(id(), abs.c_str(), FileType(type), space.get(), lcpl.get(), dcpl.get(),
                      H5P_DEFAULT));
  if (!d.valid()) FailAt(file_, abs, "cannot create dataset");
  if (count > 0 && H5Dwrite(d.get(), MemoryType(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    FailAt(file_, abs, "cannot write dataset");
  }
  return Dataset(std::move(d), file_, abs);
}

namespace {

void CheckClass(const Dataset& d, NumberType type) {
  const ElementType stored = d.Type();
  const bool want_float = type == NumberType::kFloat64;
  const bool ok = want_float ? stored.type_class == ElementType::Class::kFloat
                             : stored.type_class == ElementType::Class::kInteger;
  if (!ok) {
    const char* found = stored.type_class == ElementType::Class::kFloat     ? "floating-point"
                        : stored.type_class == ElementType::Class::kInteger ? "integer"
                        : stored.type_class == ElementType::Class::kString  ? "string"
                                                                            : "non-numeric";
    Fail(d.FileName(), ": ", d.Path(), ": stored as ", found, " data, cannot be read as ",
         TypeName(type));
  }
}

}  // namespace

void Group::ReadRaw(const Dataset& d, NumberType type, void* out) const {
  CheckClass(d, type);
  Handle dxpl = StrictTransfer();
  if (H5Dread(d.id(), MemoryType(type), H5S_ALL, H5S_ALL, dxpl.get(), out) < 0) {
    FailAt(file_, d.Path(), "cannot read as ", TypeName(type),
           " (file truncated or corrupt, or a value out of range)");
  }
}

template <H5Number T>
Array<T> Group::ReadArray(std::string_view path) const {
  const Dataset d = OpenDataset(path);
  Array<T> out;
  out.shape = d.Shape();
  out.data.resize(Product(out.shape));
  if (!out.data.empty()) ReadRaw(d, NumberTypeOf<T>(), out.data.data());
  return out;
}

template <H5Number T>
std::vector<T> Group::ReadVector(std::string_view path,
                                 std::optional<std::size_t> expected_size) const {
  const Dataset d = OpenDataset(path);
  const auto shape = d.Shape();
  if (shape.size() != 1) {
    Fail(file_, ": ", d.Path(), ": expected a 1-D dataset, found shape ", ShapeText(shape));
  }
  if (expected_size && shape[0] != *expected_size) {
    Fail(file_, ": ", d.Path(), ": has ", shape[0], " elements, expected ", *expected_size);
  }
  std::vector<T> out(shape[0]);
  if (!out.empty()) ReadRaw(d, NumberTypeOf<T>(), out.data());
  return out;
}

template <H5Number T>
Matrix<T> Group::ReadMatrix(std::string_view path, std::optional<std::size_t> expected_cols,
                            std::optional<std::size_t> expected_rows) const {
  const Dataset d = OpenDataset(path);
  const auto shape = d.Shape();
  if (shape.size() != 2) {
    Fail(file_, ": ", d.Path(), ": expected a 2-D dataset, found shape ", ShapeText(shape));
  }
  if (expected_cols && shape[1] != *expected_cols) {
    Fail(file_, ": ", d.Path(), ": has ", shape[1], " columns, expected ", *expected_cols);
  }
  if (expected_rows && shape[0] != *expected_rows) {
    Fail(file_, ": ", d.Path(), ": has ", shape[0], " rows, expected ", *expected_rows);
  }
  Matrix<T> out;
  out.rows = shape[0];
  out.cols = shape[1];
  out.data.resize(out.rows * out.cols);
  if (!out.data.empty()) ReadRaw(d, NumberTypeOf<T>(), out.data.data());
  return out;
}

template <H5Number T>
T Group::ReadScalar(std::string_view path) const {
  const Dataset d = OpenDataset(path);
  const auto shape = d.Shape();
  if (Product(shape) != 1) {
    Fail(file_, ": ", d.Path(), ": expected a single value, found shape ", ShapeText(shape));
  }
  T value{};
  ReadRaw(d, NumberTypeOf<T>(), &value);
  return value;
}

#define SEEDBED_H5_INSTANTIATE(T)                                                            \
  template Array<T> Group::ReadArray<T>(std::string_view) const;                             \
  template std::vector<T> Group::ReadVector<T>(std::string_view, std::optional<std::size_t>) \
      const;                                                                                 \
  template Matrix<T> Group::ReadMatrix<T>(std::string_view, std::optional<std::size_t>,      \
                                          std::optional<std::size_t>) const;                 \
  template T Group::ReadScalar<T>(std::string_view) const;
SEEDBED_H5_INSTANTIATE(double)
SEEDBED_H5_INSTANTIATE(std::int64_t)
SEEDBED_H5_INSTANTIATE(std::int32_t)
SEEDBED_H5_INSTANTIATE(std::uint8_t)
#undef SEEDBED_H5_INSTANTIATE

Dataset Group::WriteString(std::string_view path, std::string_view value, StringLayout layout) {
  const std::string abs = Resolve(path);
  if (Exists(abs)) Fail(file_, ": ", abs, ": already exists");
  const std::string s(value);
  Handle type = StringType(layout, s.size());
  Handle space(H5Screate(H5S_SCALAR));
  Handle lcpl = LinkCreateIntermediate();
  Handle d(
      H5Dcreate2(id(), abs.c_str(), type.get(), space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!d.valid()) FailAt(file_, abs, "cannot create dataset");
  herr_t rc;
  if (layout == StringLayout::kVariable) {
    const char* ptr = s.c_str();
    rc = H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &ptr);
  } else {
    std::string padded = s;
    padded.resize(std::max<std::size_t>(s.size(), 1), '\0');
    rc = H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data());
  }
  if (rc < 0) FailAt(file_, abs, "cannot write dataset");
  return Dataset(std::move(d), file_, abs);
}

Dataset Group::WriteStrings(std::string_view path, const std::vector<std::string>& values,
                            StringLayout layout) {
  const std::string abs = Resolve(path);
  if (Exists(abs)) Fail(file_, ": ", abs, ": already exists");
  std::size_t longest = 0;
  for (const auto& v : values) longest = std::max(longest, v.size());
  Handle type = StringType(layout, longest);
  Handle space = MakeSpace({values.size()});
  Handle lcpl = LinkCreateIntermediate();
  Handle d(
      H5Dcreate2(id(), abs.c_str(), type.get(), space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!d.valid()) FailAt(file_, abs, "cannot create dataset");
  herr_t rc = 0;
  if (values.empty()) {
    rc = 0;
  } else if (layout == StringLayout::kVariable) {
    std::vector<const char*> ptrs;
    for (const auto& v : values) ptrs.push_back(v.c_str());
    rc = H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data());
  } else {
    const std::size_t size = std::max<std::size_t>(longest, 1);
    std::vector<char> buf(values.size() * size, '\0');
    for (std::size_t i = 0; i < values.size(); ++i) {
      std::memcpy(buf.data() + i * size, values[i].data(), values[i].size());
    }
    rc = H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  }
  if (rc < 0) FailAt(file_, abs, "cannot write dataset");
  return Dataset(std::move(d), file_, abs);
}

std::string Group::ReadString(std::string_view path) const {
  const Dataset d = OpenDataset(path);
  auto values = ReadStringData(d.id(), false, file_, d.Path());
  if (values.size() != 1) {
    Fail(file_, ": ", d.Path(), ": holds ", values.size(), " strings, expected one");
  }
  return std::move(values.front());
}

std::vector<std::string> Group::ReadStrings(std::string_view path) const {
  const Dataset d = OpenDataset(path);
  if (d.Shape().size() > 1) {
    Fail(file_, ": ", d.Path(), ": expected a 1-D list of strings, found shape ",
         ShapeText(d.Shape()));
  }
  return ReadStringData(d.id(), false, file_, d.Path());
}

// ---------------------------------------------------------------------------------------------
// H5File

H5File::~H5File() = default;

H5File H5File::Create(const std::string& path) {
  EnsureInit();
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!f.valid()) {
    const std::string detail = Hdf5Detail();
    const fs::path parent = fs::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !fs::is_directory(parent, ec)) {
      Fail(path, ": cannot create: directory '", parent.string(), "' does not exist");
    }
    Fail(path, ": cannot create HDF5 file", detail);
  }
  return H5File(std::move(f), path, true);
}

namespace {

Handle OpenExisting(const std::string& path, unsigned flags) {
  EnsureInit();
  std::error_code ec;
  if (!fs::exists(path, ec)) Fail(path, ": no such file");
  if (!fs::is_regular_file(path, ec)) Fail(path, ": not a regular file");
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 == 0) Fail(path, ": not an HDF5 file or truncated");
  if (is_hdf5 < 0) Fail(path, ": cannot be read", Hdf5Detail());
  Handle f(H5Fopen(path.c_str(), flags, H5P_DEFAULT));
  if (!f.valid()) Fail(path, ": not an HDF5 file or truncated", Hdf5Detail());
  return f;
}

}  // namespace

H5File H5File::OpenRead(const std::string& path) {
  return H5File(OpenExisting(path, H5F_ACC_RDONLY), path, false);
}

H5File H5File::OpenReadWrite(const std::string& path) {
  return H5File(OpenExisting(path, H5F_ACC_RDWR), path, true);
}

void H5File::Flush() {
  if (H5Fflush(id(), H5F_SCOPE_GLOBAL) < 0) FailAt(file_, "/", "cannot flush the file");
}

void H5File::Close() {
  if (!handle_.valid()) return;
  const ssize_t open = H5Fget_obj_count(id(), H5F_OBJ_ALL | H5F_OBJ_LOCAL);
  if (open > 1) {
    Fail(file_, ": cannot close: ", open - 1,
         " object(s) of this file are still open (destroy groups, datasets and series first)");
  }
  if (writable_) Flush();
  if (!handle_.Close()) Fail(file_, ": error while closing the file", Hdf5Detail());
}

void WriteH5Atomically(const std::string& path, const std::function<void(H5File&)>& write) {
  AtomicFile atomic(path);
  {
    EnsureInit();
    Handle f(H5Fcreate(atomic.TempPath().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!f.valid()) Fail(path, ": cannot create '", atomic.TempPath(), "'", Hdf5Detail());
    // Messages name the target file; the temporary is an implementation detail.
    H5File file(std::move(f), path, true);
    write(file);
    file.Close();
  }
  atomic.Commit();
}

// ---------------------------------------------------------------------------------------------
// Series

template <H5Number T>
Series<T>::Series(Dataset dataset, std::vector<std::size_t> row_shape, std::size_t rows)
    : dataset_(std::move(dataset)), row_shape_(std::move(row_shape)), rows_(rows) {
  row_size_ = Product(row_shape_);
}

template <H5Number T>
Series<T> Series<T>::Create(Group& parent, std::string_view path,
                            const std::vector<std::size_t>& row_shape, const Options& options) {
  const std::string abs = parent.Resolve(path);
  const std::string& file = parent.FileName();
  const std::size_t row_size = Product(row_shape);
  if (row_size == 0) Fail(file, ": ", abs, ": row shape ", ShapeText(row_shape), " is empty");
  if (options.gzip_level < 0 || options.gzip_level > 9) {
    Fail(file, ": ", abs, ": gzip level ", options.gzip_level, " is not in 0..9");
  }
  if (parent.Exists(abs)) Fail(file, ": ", abs, ": already exists");
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk;
  const std::size_t chunk_rows = options.chunk_rows > 0
                                     ? options.chunk_rows
                                     : std::max<std::size_t>(1, 65536 / (row_size * sizeof(T)));
  chunk.push_back(chunk_rows);
  for (std::size_t d : row_shape) {
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(d);
  }
  const int rank = static_cast<int>(dims.size());
  Handle space(H5Screate_simple(rank, dims.data(), maxdims.data()));
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.get(), rank, chunk.data());
  if (options.gzip_level > 0) {
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options.gzip_level));
  }
  Handle lcpl = LinkCreateIntermediate();
  // A chunk of one row (a snapshot frame) is always written whole: no chunk cache (HDF5 would
  // keep up to 1 MB of every such dataset in memory until the file closes).
  Handle dapl(H5Pcreate(H5P_DATASET_ACCESS));
  if (chunk_rows == 1) {
    H5Pset_chunk_cache(dapl.get(), H5D_CHUNK_CACHE_NSLOTS_DEFAULT, 0, H5D_CHUNK_CACHE_W0_DEFAULT);
  }
  Handle d(H5Dcreate2(parent.id(), abs.c_str(), FileType(NumberTypeOf<T>()), space.get(),
                      lcpl.get(), dcpl.get(), dapl.get()));
  if (!d.valid()) FailAt(file, abs, "cannot create series");
  return Series(Dataset(std::move(d), file, abs), row_shape, 0);
}

template <H5Number T>
Series<T> Series<T>::Open(const Group& parent, std::string_view path) {
  Dataset d = parent.OpenDataset(path);
  CheckClass(d, NumberTypeOf<T>());
  const auto shape = d.Shape();
  if (shape.empty() || d.MaxRows() != std::numeric_limits<std::size_t>::max()) {
    Fail(d.FileName(), ": ", d.Path(), ": is not an extendible series (shape ", ShapeText(shape),
         ")");
  }
  std::vector<std::size_t> row_shape(shape.begin() + 1, shape.end());
  if (Product(row_shape) == 0) Fail(d.FileName(), ": ", d.Path(), ": series rows are empty");
  return Series(std::move(d), row_shape, shape[0]);
}

template <H5Number T>
void Series<T>::Write(const T* data, std::size_t rows) {
  if (rows == 0) return;
  std::vector<hsize_t> dims{rows_ + rows}, start{rows_}, count{rows};
  for (std::size_t d : row_shape_) {
    dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  const std::string& file = dataset_.FileName();
  if (H5Dset_extent(dataset_.id(), dims.data()) < 0) FailAt(file, dataset_.Path(), "cannot grow");
  Handle fspace(H5Dget_space(dataset_.id()));
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
  if (H5Dwrite(dataset_.id(), MemoryType(NumberTypeOf<T>()), mspace.get(), fspace.get(),
               H5P_DEFAULT, data) < 0) {
    FailAt(file, dataset_.Path(), "cannot append");
  }
  rows_ += rows;
}

template <H5Number T>
void Series<T>::Append(T value) {
  if (row_size_ != 1) {
    Fail(dataset_.FileName(), ": ", dataset_.Path(), ": rows hold ", row_size_,
         " values; Append(value) is for scalar series");
  }
  Write(&value, 1);
}

template <H5Number T>
void Series<T>::AppendRow(std::span<const T> row) {
  if (row.size() != row_size_) {
    Fail(dataset_.FileName(), ": ", dataset_.Path(), ": row of ", row.size(), " values, expected ",
         row_size_, " (", ShapeText(row_shape_), ")");
  }
  Write(row.data(), 1);
}

template <H5Number T>
void Series<T>::AppendRows(std::span<const T> rows) {
  if (rows.size() % row_size_ != 0) {
    Fail(dataset_.FileName(), ": ", dataset_.Path(), ": ", rows.size(),
         " values are not a whole number of rows of ", row_size_);
  }
  Write(rows.data(), rows.size() / row_size_);
}

template <H5Number T>
void Series<T>::Resize(std::size_t rows) {
  std::vector<hsize_t> dims{rows};
  for (std::size_t d : row_shape_) dims.push_back(d);
  if (H5Dset_extent(dataset_.id(), dims.data()) < 0) {
    FailAt(dataset_.FileName(), dataset_.Path(), "cannot resize to ", rows, " rows");
  }
  rows_ = rows;
}

template <H5Number T>
std::vector<T> Series<T>::ReadRows(std::size_t first, std::size_t count) const {
  if (first > rows_ || count > rows_ - first) {
    Fail(dataset_.FileName(), ": ", dataset_.Path(), ": rows ", first, "..", first + count,
         " requested, the series has ", rows_);
  }
  std::vector<T> out(count * row_size_);
  if (count == 0) return out;
  std::vector<hsize_t> start{first}, cnt{count};
  for (std::size_t d : row_shape_) {
    start.push_back(0);
    cnt.push_back(d);
  }
  Handle fspace(H5Dget_space(dataset_.id()));
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, cnt.data(), nullptr);
  Handle mspace(H5Screate_simple(static_cast<int>(cnt.size()), cnt.data(), nullptr));
  Handle dxpl = StrictTransfer();
  if (H5Dread(dataset_.id(), MemoryType(NumberTypeOf<T>()), mspace.get(), fspace.get(), dxpl.get(),
              out.data()) < 0) {
    FailAt(dataset_.FileName(), dataset_.Path(), "cannot read rows ", first, "..", first + count,
           " (file truncated or corrupt, or a value out of range)");
  }
  return out;
}

template class Series<double>;
template class Series<std::int64_t>;
template class Series<std::int32_t>;
template class Series<std::uint8_t>;

}  // namespace seedbed::io
