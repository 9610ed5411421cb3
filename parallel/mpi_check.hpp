// Thin wrapper that turns a failed MPI call into an exception naming the call.
#pragma once
#include <mpi.h>

#include <string>

#include "core/errors.hpp"

namespace dem::par {

inline void check_mpi(int rc, const char* call) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw core::RuntimeFault(core::str("MPI call ", call, " failed: ", std::string(text, len)));
}

}  // namespace dem::par
