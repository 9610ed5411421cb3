// Reading side of a checkpoint file (used by read_checkpoint and `dem info`): opens it with every
// check a restart needs and reads datasets and attributes with their type and shape checked.
// Every problem is a core::InputError that names the file and the dataset or attribute.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/hdf5_util.hpp"

namespace dem::io {

class CheckpointFile {
 public:
  // Opens read-only and checks: exists, not empty, HDF5, opens (not truncated), format,
  // schema_version and (unless allow_incomplete) the complete mark.
  explicit CheckpointFile(const std::filesystem::path& path, bool allow_incomplete = false);
  ~CheckpointFile();
  CheckpointFile(const CheckpointFile&) = delete;
  CheckpointFile& operator=(const CheckpointFile&) = delete;

  const std::string& where() const { return where_; }  // "checkpoint FILE"
  bool complete() const { return complete_; }
  bool has(const std::string& object) const;            // a group or dataset path

  std::int64_t int_attribute(const std::string& object, const char* name) const;
  double double_attribute(const std::string& object, const char* name) const;
  std::string string_attribute(const std::string& object, const char* name) const;
  std::vector<std::string> lines_attribute(const std::string& object, const char* name) const;

  // Rows of a dataset (its first dimension), checking that it is 1-D (width 1) or rows × width.
  std::int64_t rows(const std::string& dataset, int width) const;
  // The whole dataset, checked for element kind and size, shape and (rows >= 0) row count.
  std::vector<double> doubles(const std::string& dataset, int width, std::int64_t rows) const;
  std::vector<std::int64_t> int64s(const std::string& dataset, int width, std::int64_t rows) const;
  std::vector<std::int32_t> int32s(const std::string& dataset, int width, std::int64_t rows) const;
  std::vector<std::uint8_t> uint8s(const std::string& dataset, int width, std::int64_t rows) const;

  // Datasets under the root, depth first: path, shape, element type ("float64", "int64", ...).
  struct DatasetInfo {
    std::string path, type;
    std::vector<std::int64_t> shape;
  };
  std::vector<DatasetInfo> datasets() const;

 private:
  template <typename T>
  std::vector<T> read(const std::string& dataset, h5::Type type, int width,
                      std::int64_t rows) const;
  std::int64_t checked_rows(hid_t dataset, const std::string& name, int width) const;
  hid_t file_ = H5I_INVALID_HID;
  std::string where_;
  bool complete_ = false;
};

}  // namespace dem::io
