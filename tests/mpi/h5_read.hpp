// Reading HDF5 files back in the MPI tests (one rank, serial HDF5 C API): a whole dataset with its
// dimensions, a scalar attribute. Failures are Catch2 CHECKs, so a missing dataset fails the test
// instead of throwing.
#pragma once
#include <hdf5.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

namespace dem::testing {

template <typename T>
struct Dataset {
  std::vector<hsize_t> dims;
  std::vector<T> values;
};

template <typename T>
Dataset<T> read_dataset(hid_t file, const std::string& name, hid_t mem_type) {
  INFO("dataset /" << name);
  Dataset<T> out;
  const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  CHECK(set >= 0);
  if (set < 0) return out;
  const hid_t space = H5Dget_space(set);
  CHECK(space >= 0);
  out.dims.resize(static_cast<std::size_t>(std::max(H5Sget_simple_extent_ndims(space), 0)));
  CHECK(H5Sget_simple_extent_dims(space, out.dims.data(), nullptr) >= 0);
  out.values.resize(
      std::accumulate(out.dims.begin(), out.dims.end(), hsize_t{1}, std::multiplies<hsize_t>()));
  if (!out.values.empty())
    CHECK(H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()) >= 0);
  CHECK(H5Sclose(space) >= 0);
  CHECK(H5Dclose(set) >= 0);
  return out;
}

template <typename T>
T read_attribute(hid_t file, const char* name, hid_t mem_type) {
  T value{};
  const hid_t attribute = H5Aopen(file, name, H5P_DEFAULT);
  CHECK(attribute >= 0);
  if (attribute < 0) return value;
  CHECK(H5Aread(attribute, mem_type, &value) >= 0);
  CHECK(H5Aclose(attribute) >= 0);
  return value;
}

// The dataset holds exactly `values`, shaped rows x width (1-D when width is 1), bit for bit.
template <typename T>
void check_dataset(hid_t file, const std::string& name, hid_t mem_type, std::size_t width,
                   const std::vector<T>& values) {
  INFO("dataset /" << name);
  const Dataset<T> read = read_dataset<T>(file, name, mem_type);
  const auto rows = static_cast<hsize_t>(values.size() / width);
  CHECK(read.dims == (width == 1 ? std::vector<hsize_t>{rows} : std::vector<hsize_t>{rows, width}));
  CHECK(read.values == values);
}

}  // namespace dem::testing
