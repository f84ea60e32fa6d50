#pragma once
// The solver over MPI ranks: which rank this process is, and one rank's view of a partitioned
// mesh (its Subdomain) with the communication the Newton-Krylov solver needs on it: the halo
// exchange of per-cell values, sums and minima over ranks, the gather of a whole-mesh field,
// and the global numbering of the Krylov unknowns.
//
// Every rank holds the whole mesh (the mesher is serial and fast, and a 2-D mesh is small beside
// the solver's data) and solves its part of it: the solver's memory (Jacobian, Krylov vectors,
// workspaces) is per part. MPI is
// PETSc's world communicator (petsc_krylov.hpp starts it); mpi.h stays out of this header.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hymesh/gas.hpp"
#include "hymesh/partition.hpp"
#include "hymesh/subdomain.hpp"

namespace hymesh {

// The process's rank and the world's size. A process not started by an MPI launcher (no
// OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK in its environment) is rank 0 of 1, without
// starting MPI just to ask; one that was has MPI (and PETSc) started by the first call.
int world_size();
int world_rank();

// Aborts every rank with `code` (MPI_Abort) after an error on this one, so that no rank waits
// forever in a collective call its failed peer will never make. Returns only on one rank.
void abort_world(int code);

// Rank 0's mesh on every rank (the mesher runs on rank 0 only; the others wait here). Collective;
// does nothing on one process.
void broadcast_mesh(Mesh& mesh);

class RankDomain {
 public:
  // Collective: every rank passes the same partition of the same whole mesh, and its own
  // subdomain of it (build_subdomain with its world_rank()).
  RankDomain(Subdomain sub, const CellPartition& partition);
  ~RankDomain();
  RankDomain(const RankDomain&) = delete;
  RankDomain& operator=(const RankDomain&) = delete;

  const Subdomain& sub() const { return sub_; }
  int rank() const { return sub_.rank; }
  int size() const { return parts_; }
  Index global_cells() const { return global_cells_; }

  // The halo cells' values set from their owners' (per_cell values per local cell). Collective.
  void exchange(std::span<double> values, int per_cell);
  void exchange(std::span<Conserved> U);

  // Over all ranks; every rank gets the same result. Collective.
  double sum(double x);
  void sum(std::span<double> x);
  double min(double x);
  Index sum(Index x);
  // The smallest global cell index among the ranks' (kNoCell for none) and its rank.
  std::pair<Index, int> first_cell(Index global_cell);
  // `text` of rank `root`, on every rank.
  std::string broadcast(const std::string& text, int root);
  // The owned cells' values of every rank, into the whole mesh's cell order, on every rank.
  void gather(std::span<const Conserved> local, std::vector<Conserved>& whole);

  // PETSc's global block row of every local cell: each rank's owned cells are a contiguous
  // range, in its local order.
  const std::vector<Index>& global_row() const { return global_row_; }

  // Time spent in communication (exchanges, reductions, gathers) on this rank.
  double communication_s() const { return comm_s_; }

 private:
  struct Halo;
  Subdomain sub_;
  int parts_ = 1;
  Index global_cells_ = 0;
  std::vector<Index> global_row_;
  std::unique_ptr<Halo> halo_;
  double comm_s_ = 0.0;
};

}  // namespace hymesh
