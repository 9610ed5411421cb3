#include "io/hdf5_util.hpp"

#include <stdexcept>

namespace dem::io::h5 {

using core::str;

void mpi_ok(int rc, const char* call) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  if (MPI_Error_string(rc, text, &length) != MPI_SUCCESS) length = 0;
  throw std::runtime_error(str(call, " failed: ", std::string(text, length)));
}

namespace {

// Keeps the outermost (API) and innermost (cause) record of the HDF5 error stack.
herr_t keep_h5_error(unsigned depth, const H5E_error2_t* record, void* client) {
  auto* ends = static_cast<std::pair<std::string, std::string>*>(client);
  const std::string text = str(record->func_name, ": ", record->desc);
  if (depth == 0) ends->first = text;
  ends->second = text;
  return 0;
}

}  // namespace

void throw_h5(const std::string& call) {
  std::pair<std::string, std::string> ends;
  if (H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, keep_h5_error, &ends) < 0) ends = {};
  std::string message = str(call, " failed");
  if (!ends.first.empty()) message += str(" (", ends.first, "; cause: ", ends.second, ")");
  throw std::runtime_error(message);
}

namespace {

hid_t mpio_access(MPI_Comm comm) {
  const hid_t access = check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate (file access)");
  if (H5Pset_fapl_mpio(access, comm, MPI_INFO_NULL) < 0 ||
      H5Pset_coll_metadata_write(access, true) < 0) {
    H5Pclose(access);
    throw_h5("H5Pset_fapl_mpio / H5Pset_coll_metadata_write");
  }
  return access;
}

hid_t mpio_transfer(H5FD_mpio_xfer_t mode) {
  const hid_t transfer = check(H5Pcreate(H5P_DATASET_XFER), "H5Pcreate (transfer)");
  if (H5Pset_dxpl_mpio(transfer, mode) < 0) {
    H5Pclose(transfer);
    throw_h5("H5Pset_dxpl_mpio");
  }
  return transfer;
}

}  // namespace

ParallelFile::ParallelFile(MPI_Comm comm, const std::string& path)
    : path_(path),
      access_(mpio_access(comm), H5Pclose, "H5Pcreate (file access)"),
      file_(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access_.get()), H5Fclose,
            "H5Fcreate " + path),
      transfer_(mpio_transfer(H5FD_MPIO_COLLECTIVE), H5Pclose, "H5Pcreate (transfer)"),
      independent_(mpio_transfer(H5FD_MPIO_INDEPENDENT), H5Pclose, "H5Pcreate (transfer)") {}

void ParallelFile::close() {
  independent_.close("H5Pclose (independent transfer)");
  transfer_.close("H5Pclose (transfer)");
  file_.close("H5Fclose " + path_);
  access_.close("H5Pclose (file access)");
}

Slab find_slab(MPI_Comm comm, std::int64_t local) {
  int rank = 0;
  mpi_ok(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  Slab slab{0, 0, local};
  mpi_ok(MPI_Exscan(&local, &slab.offset, 1, MPI_INT64_T, MPI_SUM, comm), "MPI_Exscan");
  if (rank == 0) slab.offset = 0;  // MPI leaves rank 0's result undefined
  mpi_ok(MPI_Allreduce(&local, &slab.total, 1, MPI_INT64_T, MPI_SUM, comm), "MPI_Allreduce");
  return slab;
}

hid_t file_type(Type t) {
  switch (t) {
    case Type::kFloat64: return H5T_IEEE_F64LE;
    case Type::kInt64: return H5T_STD_I64LE;
    case Type::kInt32: return H5T_STD_I32LE;
    case Type::kUint8: return H5T_STD_U8LE;
  }
  return H5T_IEEE_F64LE;
}

hid_t memory_type(Type t) {
  switch (t) {
    case Type::kFloat64: return H5T_NATIVE_DOUBLE;
    case Type::kInt64: return H5T_NATIVE_INT64;
    case Type::kInt32: return H5T_NATIVE_INT32;
    case Type::kUint8: return H5T_NATIVE_UINT8;
  }
  return H5T_NATIVE_DOUBLE;
}

void write_slab(hid_t parent, hid_t transfer, const std::string& name, Type type, int width,
                const void* data, const Slab& slab) {
  const int dims = width == 1 ? 1 : 2;
  const auto w = static_cast<hsize_t>(width);
  const std::array<hsize_t, 2> extent = {static_cast<hsize_t>(slab.total), w};
  const std::array<hsize_t, 2> start = {static_cast<hsize_t>(slab.offset), 0};
  const std::array<hsize_t, 2> count = {static_cast<hsize_t>(slab.local), w};
  Handle file_space(H5Screate_simple(dims, extent.data(), nullptr), H5Sclose,
                    "H5Screate_simple " + name);
  Handle dataset(H5Dcreate2(parent, name.c_str(), file_type(type), file_space.get(), H5P_DEFAULT,
                            H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose, "H5Dcreate2 " + name);
  if (slab.total > 0) {  // an empty dataset has no storage to write to (same on every rank)
    Handle mem_space(H5Screate_simple(dims, count.data(), nullptr), H5Sclose,
                     "H5Screate_simple (memory) " + name);
    if (slab.local > 0) {
      check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr,
                                count.data(), nullptr),
            "H5Sselect_hyperslab " + name);
    } else {
      check(H5Sselect_none(file_space.get()), "H5Sselect_none " + name);
      check(H5Sselect_none(mem_space.get()), "H5Sselect_none (memory) " + name);
    }
    static const std::int64_t kNothing = 0;  // HDF5 1.10 rejects a null buffer even when empty
    check(H5Dwrite(dataset.get(), memory_type(type), mem_space.get(), file_space.get(), transfer,
                   data != nullptr ? data : &kNothing),
          "H5Dwrite " + name);
    mem_space.close("H5Sclose (memory) " + name);
  }
  dataset.close("H5Dclose " + name);
  file_space.close("H5Sclose " + name);
}

namespace {

std::array<hsize_t, 2> rows_by(std::int64_t rows, int width) {
  return {static_cast<hsize_t>(rows), static_cast<hsize_t>(width)};
}

}  // namespace

RowDataset::RowDataset(hid_t parent, const std::string& name, Type type, int width,
                       std::int64_t total)
    : name_(name),
      type_(type),
      width_(width),
      space_(H5Screate_simple(width == 1 ? 1 : 2, rows_by(total, width).data(), nullptr), H5Sclose,
             "H5Screate_simple " + name),
      dataset_(H5Dcreate2(parent, name.c_str(), file_type(type), space_.get(), H5P_DEFAULT,
                          H5P_DEFAULT, H5P_DEFAULT),
               H5Dclose, "H5Dcreate2 " + name) {}

void RowDataset::write(hid_t transfer, std::int64_t first_row, std::int64_t rows,
                       const void* data) {
  if (rows == 0) return;
  const int dims = width_ == 1 ? 1 : 2;
  const std::array<hsize_t, 2> start = {static_cast<hsize_t>(first_row), 0};
  const std::array<hsize_t, 2> count = rows_by(rows, width_);
  Handle memory(H5Screate_simple(dims, count.data(), nullptr), H5Sclose,
                "H5Screate_simple (memory) " + name_);
  check(H5Sselect_hyperslab(space_.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        "H5Sselect_hyperslab " + name_);
  check(H5Dwrite(dataset_.get(), memory_type(type_), memory.get(), space_.get(), transfer, data),
        "H5Dwrite " + name_);
  memory.close("H5Sclose (memory) " + name_);
}

void RowDataset::close() {
  dataset_.close("H5Dclose " + name_);
  space_.close("H5Sclose " + name_);
}

void write_attribute(hid_t object, const char* name, Type type, const void* value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, str("H5Screate attribute ", name));
  Handle attribute(H5Acreate2(object, name, file_type(type), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, str("H5Acreate2 ", name));
  check(H5Awrite(attribute.get(), memory_type(type), value), str("H5Awrite ", name));
  attribute.close(str("H5Aclose ", name));
  space.close(str("H5Sclose attribute ", name));
}

void write_string_attribute(hid_t object, const char* name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy");
  check(H5Tset_size(type.get(), value.empty() ? 1 : value.size()), "H5Tset_size");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "H5Tset_strpad");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, str("H5Screate attribute ", name));
  Handle attribute(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, str("H5Acreate2 ", name));
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  check(H5Awrite(attribute.get(), type.get(), padded.data()), str("H5Awrite ", name));
  attribute.close(str("H5Aclose ", name));
  space.close(str("H5Sclose attribute ", name));
  type.close("H5Tclose");
}

}  // namespace dem::io::h5
