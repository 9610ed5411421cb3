#include "io/checkpoint_file.hpp"

#include <system_error>

#include "io/checkpoint.hpp"

namespace dem::io {

namespace fs = std::filesystem;
using core::InputError;
using core::str;
using h5::Handle;

namespace {

// HDF5 prints its error stack to stderr by default; here every failure becomes a message of ours.
struct QuietHdf5 {
  QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};

// The innermost HDF5 error (the cause) of a failed call.
std::string h5_cause(const std::string& call) {
  try {
    h5::throw_h5(call);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return call;
}

std::string type_name(hid_t type) {
  const H5T_class_t c = H5Tget_class(type);
  const std::size_t bytes = H5Tget_size(type);
  if (c == H5T_FLOAT) return str("float", 8 * bytes);
  if (c == H5T_INTEGER)
    return str(H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int", 8 * bytes);
  if (c == H5T_STRING) return "string";
  return "other";
}

}  // namespace

CheckpointFile::CheckpointFile(const fs::path& path, bool allow_incomplete)
    : where_(str("checkpoint ", path.string())) {
  static const QuietHdf5 quiet;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(where_ + ": no such file");
  if (!fs::is_regular_file(path, ec)) throw InputError(where_ + ": not a regular file");
  if (fs::file_size(path, ec) == 0) throw InputError(where_ + ": the file is empty (0 bytes)");
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 <= 0)
    throw InputError(where_ + ": not an HDF5 file (damaged, or not a checkpoint)");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0)
    throw InputError(str(where_, ": cannot be opened (truncated or damaged): ",
                         h5_cause("H5Fopen")));
  if (H5Aexists(file_, "format") <= 0 || string_attribute("/", "format") != kCheckpointFormat)
    throw InputError(str(where_, ": not a geogrid-dem checkpoint (no root attribute format = '",
                         kCheckpointFormat, "')"));
  const std::int64_t schema = int_attribute("/", "schema_version");
  if (schema != kCheckpointSchema)
    throw InputError(str(where_, ": schema version ", schema, "; this dem reads version ",
                         kCheckpointSchema));
  complete_ = H5Aexists(file_, "complete") > 0 && int_attribute("/", "complete") == 1;
  if (!complete_ && !allow_incomplete)
    throw InputError(where_ + ": incomplete (no complete mark: the write was cut short)");
}

CheckpointFile::~CheckpointFile() {
  if (file_ >= 0) H5Fclose(file_);
}

bool CheckpointFile::has(const std::string& object) const {
  // Each link on the path must exist before the next can be asked for.
  std::size_t at = 0;
  while ((at = object.find('/', at + 1)) != std::string::npos)
    if (H5Lexists(file_, object.substr(0, at).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file_, object.c_str(), H5P_DEFAULT) > 0;
}

namespace {

Handle open_attribute(hid_t file, const std::string& where, const std::string& object,
                      const char* name) {
  if (H5Aexists_by_name(file, object.c_str(), name, H5P_DEFAULT) <= 0)
    throw InputError(str(where, ": attribute ", name, " of ", object, " is missing"));
  return Handle(H5Aopen_by_name(file, object.c_str(), name, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                str("H5Aopen ", object, " ", name));
}

template <typename T>
T numeric_attribute(hid_t file, const std::string& where, const std::string& object,
                    const char* name, H5T_class_t wanted, hid_t memory) {
  Handle a = open_attribute(file, where, object, name);
  Handle type(H5Aget_type(a.get()), H5Tclose, "H5Aget_type");
  Handle space(H5Aget_space(a.get()), H5Sclose, "H5Aget_space");
  if (H5Tget_class(type.get()) != wanted || H5Sget_simple_extent_npoints(space.get()) != 1)
    throw InputError(str(where, ": attribute ", name, " of ", object, " is a ",
                         type_name(type.get()), ", not one ",
                         wanted == H5T_FLOAT ? "float64" : "integer"));
  T value{};
  h5::check(H5Aread(a.get(), memory, &value), str("H5Aread ", name));
  return value;
}

}  // namespace

std::int64_t CheckpointFile::int_attribute(const std::string& object, const char* name) const {
  return numeric_attribute<std::int64_t>(file_, where_, object, name, H5T_INTEGER,
                                         H5T_NATIVE_INT64);
}

double CheckpointFile::double_attribute(const std::string& object, const char* name) const {
  return numeric_attribute<double>(file_, where_, object, name, H5T_FLOAT, H5T_NATIVE_DOUBLE);
}

std::string CheckpointFile::string_attribute(const std::string& object, const char* name) const {
  Handle a = open_attribute(file_, where_, object, name);
  Handle type(H5Aget_type(a.get()), H5Tclose, "H5Aget_type");
  if (H5Tget_class(type.get()) != H5T_STRING)
    throw InputError(str(where_, ": attribute ", name, " of ", object, " is not a string"));
  if (H5Tis_variable_str(type.get()) > 0) {  // as h5py writes them
    char* text = nullptr;
    h5::check(H5Aread(a.get(), type.get(), &text), str("H5Aread ", name));
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  std::string value(H5Tget_size(type.get()), '\0');
  h5::check(H5Aread(a.get(), type.get(), value.data()), str("H5Aread ", name));
  return value.substr(0, value.find('\0'));
}

std::vector<std::string> CheckpointFile::lines_attribute(const std::string& object,
                                                         const char* name) const {
  const std::string text = string_attribute(object, name);
  std::vector<std::string> lines;
  if (text.empty()) return lines;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

std::int64_t CheckpointFile::checked_rows(hid_t dataset, const std::string& name,
                                          int width) const {
  Handle space(H5Dget_space(dataset), H5Sclose, "H5Dget_space " + name);
  const int dims = H5Sget_simple_extent_ndims(space.get());
  hsize_t extent[2] = {0, 0};
  if (dims == 1 || dims == 2) H5Sget_simple_extent_dims(space.get(), extent, nullptr);
  const bool ok = width == 1 ? dims == 1 : dims == 2 && extent[1] == static_cast<hsize_t>(width);
  if (!ok)
    throw InputError(str(where_, ": dataset /", name, " has the wrong shape (", dims,
                         " dimensions; expected ", width == 1 ? "N" : str("N×", width), ")"));
  return static_cast<std::int64_t>(extent[0]);
}

std::int64_t CheckpointFile::rows(const std::string& dataset, int width) const {
  if (!has(dataset)) throw InputError(str(where_, ": dataset /", dataset, " is missing"));
  Handle d(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT), H5Dclose, "H5Dopen2 " + dataset);
  return checked_rows(d.get(), dataset, width);
}

template <typename T>
std::vector<T> CheckpointFile::read(const std::string& name, h5::Type type, int width,
                                    std::int64_t rows) const {
  if (!has(name)) throw InputError(str(where_, ": dataset /", name, " is missing"));
  Handle d(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose, "H5Dopen2 " + name);
  Handle file_type(H5Dget_type(d.get()), H5Tclose, "H5Dget_type " + name);
  const H5T_class_t wanted = type == h5::Type::kFloat64 ? H5T_FLOAT : H5T_INTEGER;
  if (H5Tget_class(file_type.get()) != wanted || H5Tget_size(file_type.get()) != sizeof(T))
    throw InputError(str(where_, ": dataset /", name, " holds ", type_name(file_type.get()),
                         ", expected ", type_name(h5::file_type(type))));
  const std::int64_t n = checked_rows(d.get(), name, width);
  if (rows >= 0 && n != rows)
    throw InputError(str(where_, ": dataset /", name, " has ", n, " rows, expected ", rows,
                         " (short or inconsistent dataset)"));
  std::vector<T> values(static_cast<std::size_t>(n) * width);
  if (n > 0 && H5Dread(d.get(), h5::memory_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                       values.data()) < 0)
    throw InputError(str(where_, ": dataset /", name, " cannot be read (damaged): ",
                         h5_cause("H5Dread")));
  return values;
}

std::vector<double> CheckpointFile::doubles(const std::string& d, int w, std::int64_t r) const {
  return read<double>(d, h5::Type::kFloat64, w, r);
}
std::vector<std::int64_t> CheckpointFile::int64s(const std::string& d, int w,
                                                 std::int64_t r) const {
  return read<std::int64_t>(d, h5::Type::kInt64, w, r);
}
std::vector<std::int32_t> CheckpointFile::int32s(const std::string& d, int w,
                                                 std::int64_t r) const {
  return read<std::int32_t>(d, h5::Type::kInt32, w, r);
}
std::vector<std::uint8_t> CheckpointFile::uint8s(const std::string& d, int w,
                                                 std::int64_t r) const {
  return read<std::uint8_t>(d, h5::Type::kUint8, w, r);
}

namespace {

struct Visit {
  std::vector<CheckpointFile::DatasetInfo>* out;
};

herr_t visit_object(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  if (info->type != H5O_TYPE_DATASET) return 0;
  auto* v = static_cast<Visit*>(data);
  CheckpointFile::DatasetInfo d;
  d.path = str("/", name);
  const hid_t set = H5Dopen2(root, name, H5P_DEFAULT);
  if (set < 0) return -1;
  const hid_t type = H5Dget_type(set), space = H5Dget_space(set);
  d.type = type_name(type);
  hsize_t extent[8] = {};
  const int dims = H5Sget_simple_extent_ndims(space);
  if (dims > 0 && dims <= 8) H5Sget_simple_extent_dims(space, extent, nullptr);
  for (int k = 0; k < dims && k < 8; ++k) d.shape.push_back(static_cast<std::int64_t>(extent[k]));
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(set);
  v->out->push_back(std::move(d));
  return 0;
}

}  // namespace

std::vector<CheckpointFile::DatasetInfo> CheckpointFile::datasets() const {
  std::vector<DatasetInfo> out;
  Visit v{&out};
  if (H5Ovisit2(file_, H5_INDEX_NAME, H5_ITER_INC, visit_object, &v, H5O_INFO_BASIC) < 0)
    throw InputError(str(where_, ": cannot list its datasets (damaged): ", h5_cause("H5Ovisit2")));
  return out;
}

}  // namespace dem::io
