// Sends per-rank vectors of plain records between ranks (byte copies): to neighbours over a
// distributed-graph communicator, or all-to-all. Used by the halo (ghosts, migration) and by the
// checkpoint writer (records routed to the rank that writes their part of the file).
#pragma once
#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "core/errors.hpp"
#include "parallel/mpi_check.hpp"

namespace dem::par {

// Sends per-rank vectors of T (out[r] for rank r) and returns what arrived, in rank order.
// With a neighbourhood (a distributed-graph communicator whose sources = destinations = `peers`,
// increasing) only the peers exchange (MPI_Neighbor_alltoall(v)); out[r] must be empty for every
// other rank. Without one (graph == MPI_COMM_NULL) every rank exchanges with every rank.
// known_counts (per rank, in records): what will arrive, when the caller knows it (ghost updates
// follow the send lists of the last exchange): the count messages are then skipped.
template <typename T>
std::vector<T> exchange(MPI_Comm comm, MPI_Comm graph, const std::vector<int>& peers,
                        const std::vector<std::vector<T>>& out, std::vector<int>* arrived_counts,
                        std::int64_t* bytes, std::int64_t* messages,
                        const std::vector<int>* known_counts = nullptr) {
  const int size = static_cast<int>(out.size());
  std::vector<int> ranks;
  if (graph == MPI_COMM_NULL) {
    ranks.resize(size);
    for (int r = 0; r < size; ++r) ranks[r] = r;
  } else {
    ranks = peers;
  }
  const int n = static_cast<int>(ranks.size());
  std::vector<int> send_counts(n), recv_counts(n), send_displs(n), recv_displs(n);
  std::size_t total_out = 0;
  for (const auto& o : out) {
    total_out += o.size() * sizeof(T);
    // MPI counts are int: refuse rather than overflow (a checkpoint of > ~10M bodies per rank).
    DEM_CHECK(total_out <= static_cast<std::size_t>(INT32_MAX),
              "record exchange: more than 2 GiB to send from one rank");
  }
  for (int k = 0; k < n; ++k) send_counts[k] = static_cast<int>(out[ranks[k]].size() * sizeof(T));
  if (known_counts) {
    for (int k = 0; k < n; ++k)
      recv_counts[k] = (*known_counts)[ranks[k]] * static_cast<int>(sizeof(T));
  } else if (graph == MPI_COMM_NULL) {
    check_mpi(MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm),
              "MPI_Alltoall(counts)");
  } else {
    check_mpi(MPI_Neighbor_alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT,
                                    graph),
              "MPI_Neighbor_alltoall(counts)");
  }
  std::vector<char> send_buf, recv_buf;
  int total_send = 0, total_recv = 0;
  std::int64_t wide_recv = 0;
  for (int k = 0; k < n; ++k) wide_recv += recv_counts[k];
  DEM_CHECK(wide_recv <= INT32_MAX, "record exchange: more than 2 GiB to receive on one rank");
  for (int k = 0; k < n; ++k) {
    send_displs[k] = total_send;
    recv_displs[k] = total_recv;
    total_send += send_counts[k];
    total_recv += recv_counts[k];
    if (send_counts[k] > 0) ++*messages;
  }
  DEM_CHECK(static_cast<std::size_t>(total_send) == total_out,
            "halo exchange: data for a rank outside the neighbourhood");
  *bytes += total_send;
  send_buf.resize(total_send);
  recv_buf.resize(total_recv);
  for (int k = 0; k < n; ++k)
    if (send_counts[k] > 0)
      std::memcpy(send_buf.data() + send_displs[k],
                  static_cast<const void*>(out[ranks[k]].data()), send_counts[k]);
  if (graph == MPI_COMM_NULL) {
    check_mpi(MPI_Alltoallv(send_buf.data(), send_counts.data(), send_displs.data(), MPI_BYTE,
                            recv_buf.data(), recv_counts.data(), recv_displs.data(), MPI_BYTE,
                            comm),
              "MPI_Alltoallv");
  } else {
    check_mpi(MPI_Neighbor_alltoallv(send_buf.data(), send_counts.data(), send_displs.data(),
                                     MPI_BYTE, recv_buf.data(), recv_counts.data(),
                                     recv_displs.data(), MPI_BYTE, graph),
              "MPI_Neighbor_alltoallv");
  }
  std::vector<T> in(total_recv / sizeof(T));
  // The records are plain data (doubles, integers, Eigen fixed-size vectors of doubles).
  if (total_recv > 0) std::memcpy(static_cast<void*>(in.data()), recv_buf.data(), total_recv);
  if (arrived_counts) {
    arrived_counts->assign(size, 0);
    for (int k = 0; k < n; ++k)
      (*arrived_counts)[ranks[k]] = recv_counts[k] / static_cast<int>(sizeof(T));
  }
  return in;
}

}  // namespace dem::par
