// Thin, checked wrappers over the MPI and HDF5 C APIs shared by the snapshot and checkpoint
// writers (DESIGN.md: every MPI and HDF5 return code is checked). A failed call throws
// std::runtime_error naming the call and, for HDF5, the outermost and innermost error record.
#pragma once
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1  // the deprecated C++ bindings warn under -Wextra
#endif
#include <hdf5.h>
#include <mpi.h>

#include <array>
#include <cstdint>
#include <string>
#include <utility>

#include "core/errors.hpp"

namespace dem::io::h5 {

void mpi_ok(int rc, const char* call);
[[noreturn]] void throw_h5(const std::string& call);

// For identifiers (hid_t), status codes (herr_t) and yes/no answers (htri_t): negative is failure.
template <typename Code>
Code check(Code code, const std::string& call) {
  if (code < 0) throw_h5(call);
  return code;
}

// Owns one HDF5 identifier. close() checks the return code; the destructor only closes what an
// exception left open, where a second error cannot be reported.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer, const std::string& call) : id_(check(id, call)), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) closer_(id_);
  }
  hid_t get() const { return id_; }
  void close(const std::string& call) {
    const hid_t id = std::exchange(id_, H5I_INVALID_HID);
    check(closer_(id), call);
  }

 private:
  hid_t id_;
  Closer closer_;
};

// A file created collectively for MPI-IO (collective metadata writes) with dataset-transfer
// property lists for collective and for independent writes. close() checks every close; an
// exception closes quietly.
class ParallelFile {
 public:
  ParallelFile(MPI_Comm comm, const std::string& path);
  hid_t get() const { return file_.get(); }
  hid_t transfer() const { return transfer_.get(); }
  hid_t independent() const { return independent_.get(); }
  void close();

 private:
  std::string path_;
  Handle access_, file_, transfer_, independent_;
};

// Runs `work` on rank 0 and makes every rank throw the same error if it failed there
// (core::InputError stays an InputError).
template <typename Work>
void run_on_root(MPI_Comm comm, int rank, Work&& work) {
  enum : int { kOk = 0, kInput = 1, kRuntime = 2 };
  std::array<int, 2> header = {kOk, 0};
  std::string message;
  if (rank == 0) {
    try {
      work();
    } catch (const std::exception& error) {
      header[0] = dynamic_cast<const core::InputError*>(&error) != nullptr ? kInput : kRuntime;
      message = error.what();
    }
    header[1] = static_cast<int>(message.size());
  }
  mpi_ok(MPI_Bcast(header.data(), 2, MPI_INT, 0, comm), "MPI_Bcast (error header)");
  if (header[0] == kOk) return;
  message.resize(static_cast<std::size_t>(header[1]));
  mpi_ok(MPI_Bcast(message.data(), header[1], MPI_CHAR, 0, comm), "MPI_Bcast (error text)");
  if (header[0] == kInput) throw core::InputError(message);
  throw std::runtime_error(message);
}

// This rank's contiguous block of records in a file, and the file's length, in records: the
// offset is an exclusive scan of 64-bit counts in rank order.
struct Slab {
  std::int64_t total = 0, offset = 0, local = 0;
};
Slab find_slab(MPI_Comm comm, std::int64_t local);

// Element types of the datasets we write (little-endian in the file, native in memory).
enum class Type { kFloat64, kInt64, kInt32, kUint8 };
hid_t file_type(Type t);
hid_t memory_type(Type t);

// Collective: creates `name` (a path under `parent`) as total × width (1-D when width is 1) and
// every rank writes its slab from `data` (local × width values); a rank with no records selects
// nothing. transfer: a dataset-transfer property list (collective MPI-IO).
void write_slab(hid_t parent, hid_t transfer, const std::string& name, Type type, int width,
                const void* data, const Slab& slab);

// A dataset of total × width values (1-D when width is 1), created collectively; then each rank
// writes any row ranges of it, in as many calls as it likes (transfer: an independent one), so a
// rank can stream its slab through a small buffer. close() is collective.
class RowDataset {
 public:
  RowDataset(hid_t parent, const std::string& name, Type type, int width, std::int64_t total);
  void write(hid_t transfer, std::int64_t first_row, std::int64_t rows, const void* data);
  void close();

 private:
  std::string name_;
  Type type_;
  int width_;
  Handle space_, dataset_;
};

void write_attribute(hid_t object, const char* name, Type type, const void* value);
void write_string_attribute(hid_t object, const char* name, const std::string& value);

}  // namespace dem::io::h5
