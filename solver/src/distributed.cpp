#include "hymesh/distributed.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>

#include "hymesh/petsc_krylov.hpp"

namespace hymesh {

namespace {

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

void check_mpi(int code, const char* call) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + call + " failed");
}

// Seconds spent in the enclosing scope, added to a counter.
class Stopwatch {
 public:
  explicit Stopwatch(double& total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
  ~Stopwatch() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  Stopwatch(const Stopwatch&) = delete;
  Stopwatch& operator=(const Stopwatch&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

namespace {

// MPI_Comm_size or MPI_Comm_rank of the world; `alone` for a process no launcher started.
int query_world(int (*query)(MPI_Comm, int*), int alone) {
  if (!launched_by_mpi()) return alone;
  ensure_petsc();
  int value = alone;
  query(MPI_COMM_WORLD, &value);
  return value;
}

}  // namespace

int world_size() { return query_world(MPI_Comm_size, 1); }
int world_rank() { return query_world(MPI_Comm_rank, 0); }

void abort_world(int code) {
  if (world_size() > 1) MPI_Abort(MPI_COMM_WORLD, code);
}

namespace {

// A vector's size, then its bytes, from rank 0. T is a trivially copyable element.
template <class T>
void broadcast_vector(std::vector<T>& v, int rank) {
  unsigned long long n = v.size();
  check_mpi(MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
  if (rank != 0) v.resize(static_cast<std::size_t>(n));
  // In pieces of at most 1 GiB: MPI counts are ints.
  constexpr std::size_t kPiece = std::size_t{1} << 30;
  auto* bytes = reinterpret_cast<unsigned char*>(v.data());
  const std::size_t total = v.size() * sizeof(T);
  for (std::size_t at = 0; at < total; at += kPiece)
    check_mpi(MPI_Bcast(bytes + at, static_cast<int>(std::min(kPiece, total - at)), MPI_BYTE, 0, MPI_COMM_WORLD),
              "MPI_Bcast");
}

}  // namespace

void broadcast_mesh(Mesh& mesh) {
  if (world_size() <= 1) return;
  const int rank = world_rank();
  broadcast_vector(mesh.points, rank);
  broadcast_vector(mesh.cell_offsets, rank);
  broadcast_vector(mesh.cell_nodes, rank);
  broadcast_vector(mesh.cell_region, rank);
  broadcast_vector(mesh.boundary, rank);
  // Marker names: their lengths, then their characters.
  std::vector<unsigned long long> lengths;
  std::vector<char> chars;
  if (rank == 0)
    for (const std::string& m : mesh.markers) {
      lengths.push_back(m.size());
      chars.insert(chars.end(), m.begin(), m.end());
    }
  broadcast_vector(lengths, rank);
  broadcast_vector(chars, rank);
  if (rank != 0) {
    mesh.markers.clear();
    std::size_t at = 0;
    for (unsigned long long n : lengths) {
      mesh.markers.emplace_back(chars.data() + at, static_cast<std::size_t>(n));
      at += static_cast<std::size_t>(n);
    }
  }
}

// Per neighbouring rank: the owned cells it needs (send) and the halo cells it owns (receive),
// as local cell numbers, in the same order on both sides (increasing global cell number).
struct RankDomain::Halo {
  std::vector<int> neighbour;
  std::vector<Index> send_offsets{0}, send_cells, recv_offsets{0}, recv_cells;
  std::vector<double> send_buffer, recv_buffer;
  std::vector<MPI_Request> requests;
};

RankDomain::RankDomain(Subdomain sub, const CellPartition& partition)
    : sub_(std::move(sub)), parts_(partition.parts), halo_(std::make_unique<Halo>()) {
  const Index nc = static_cast<Index>(partition.part.size());
  global_cells_ = nc;
  // Global rows: rank q's owned cells in increasing global order, after ranks 0 .. q-1's.
  std::vector<Index> first(static_cast<std::size_t>(parts_) + 1, 0), row_of_cell(static_cast<std::size_t>(nc));
  for (int q = 0; q < parts_; ++q) first[q + 1] = first[q] + partition.cells_per_part[q];
  std::vector<Index> next(first.begin(), first.end() - 1);
  for (Index c = 0; c < nc; ++c) row_of_cell[c] = next[partition.part[c]]++;
  const Index nl = sub_.geometry.num_cells();
  global_row_.resize(nl);
  for (Index c = 0; c < nl; ++c) global_row_[c] = row_of_cell[sub_.global_cell[c]];

  // What this rank receives: its halo cells grouped by owner (within a ring they are in global
  // order; across rings, sorted here).
  Halo& h = *halo_;
  std::vector<std::vector<Index>> wanted(static_cast<std::size_t>(parts_));
  std::vector<Index> halo(nl - sub_.num_owned);
  for (Index c = sub_.num_owned; c < nl; ++c) halo[c - sub_.num_owned] = c;
  std::sort(halo.begin(), halo.end(), [&](Index a, Index b) { return sub_.global_cell[a] < sub_.global_cell[b]; });
  for (Index c : halo) wanted[sub_.owner[c]].push_back(c);
  std::vector<int> recv_count(static_cast<std::size_t>(parts_)), send_count(static_cast<std::size_t>(parts_));
  for (int q = 0; q < parts_; ++q) recv_count[q] = static_cast<int>(wanted[q].size());
  check_mpi(MPI_Alltoall(recv_count.data(), 1, MPI_INT, send_count.data(), 1, MPI_INT, MPI_COMM_WORLD),
            "MPI_Alltoall");
  // Tell each owner which of its cells (global numbers) are wanted.
  std::vector<int> rdispl(static_cast<std::size_t>(parts_) + 1, 0), sdispl(static_cast<std::size_t>(parts_) + 1, 0);
  for (int q = 0; q < parts_; ++q) {
    rdispl[q + 1] = rdispl[q] + recv_count[q];
    sdispl[q + 1] = sdispl[q] + send_count[q];
  }
  std::vector<Index> asked(static_cast<std::size_t>(rdispl[parts_])), asked_of_me(static_cast<std::size_t>(sdispl[parts_]));
  for (int q = 0; q < parts_; ++q)
    for (int i = 0; i < recv_count[q]; ++i) asked[rdispl[q] + i] = sub_.global_cell[wanted[q][i]];
  check_mpi(MPI_Alltoallv(asked.data(), recv_count.data(), rdispl.data(), MPI_INT32_T, asked_of_me.data(),
                          send_count.data(), sdispl.data(), MPI_INT32_T, MPI_COMM_WORLD),
            "MPI_Alltoallv");
  const auto owned_begin = sub_.global_cell.begin(), owned_end = owned_begin + sub_.num_owned;
  for (int q = 0; q < parts_; ++q) {
    if (recv_count[q] == 0 && send_count[q] == 0) continue;
    h.neighbour.push_back(q);
    for (int i = 0; i < send_count[q]; ++i) {
      const Index G = asked_of_me[sdispl[q] + i];
      const auto it = std::lower_bound(owned_begin, owned_end, G);
      if (it == owned_end || *it != G) throw std::logic_error("RankDomain: a rank asked for a cell it does not own");
      h.send_cells.push_back(static_cast<Index>(it - owned_begin));
    }
    h.send_offsets.push_back(static_cast<Index>(h.send_cells.size()));
    h.recv_cells.insert(h.recv_cells.end(), wanted[q].begin(), wanted[q].end());
    h.recv_offsets.push_back(static_cast<Index>(h.recv_cells.size()));
  }
  h.requests.resize(2 * h.neighbour.size());
  // Ranks that meshed or partitioned differently would exchange the wrong cells silently.
  if (sum(sub_.num_owned) != nc)
    throw std::logic_error("RankDomain: the ranks' owned cells do not add up to the mesh's: they hold different "
                           "meshes or partitions");
}

RankDomain::~RankDomain() = default;

void RankDomain::exchange(std::span<double> values, int per_cell) {
  Stopwatch t(comm_s_);
  Halo& h = *halo_;
  const std::size_t k = static_cast<std::size_t>(per_cell);
  h.send_buffer.resize(h.send_cells.size() * k);
  h.recv_buffer.resize(h.recv_cells.size() * k);
  for (std::size_t i = 0; i < h.send_cells.size(); ++i)
    std::copy_n(values.data() + k * static_cast<std::size_t>(h.send_cells[i]), k, h.send_buffer.data() + k * i);
  const std::size_t nn = h.neighbour.size();
  for (std::size_t j = 0; j < nn; ++j) {
    const int rn = static_cast<int>(k) * (h.recv_offsets[j + 1] - h.recv_offsets[j]);
    const int sn = static_cast<int>(k) * (h.send_offsets[j + 1] - h.send_offsets[j]);
    MPI_Irecv(h.recv_buffer.data() + k * h.recv_offsets[j], rn, MPI_DOUBLE, h.neighbour[j], 17, MPI_COMM_WORLD,
              &h.requests[j]);
    MPI_Isend(h.send_buffer.data() + k * h.send_offsets[j], sn, MPI_DOUBLE, h.neighbour[j], 17, MPI_COMM_WORLD,
              &h.requests[nn + j]);
  }
  check_mpi(MPI_Waitall(static_cast<int>(h.requests.size()), h.requests.data(), MPI_STATUSES_IGNORE),
            "MPI_Waitall (halo exchange)");
  for (std::size_t i = 0; i < h.recv_cells.size(); ++i)
    std::copy_n(h.recv_buffer.data() + k * i, k, values.data() + k * static_cast<std::size_t>(h.recv_cells[i]));
}

void RankDomain::exchange(std::span<Conserved> U) {
  exchange(std::span<double>(U.data()->data(), 4 * U.size()), 4);
}

double RankDomain::sum(double x) {
  Stopwatch t(comm_s_);
  double y = 0.0;
  check_mpi(MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
  return y;
}

void RankDomain::sum(std::span<double> x) {
  Stopwatch t(comm_s_);
  check_mpi(MPI_Allreduce(MPI_IN_PLACE, x.data(), static_cast<int>(x.size()), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD),
            "MPI_Allreduce");
}

double RankDomain::min(double x) {
  Stopwatch t(comm_s_);
  double y = 0.0;
  check_mpi(MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce");
  return y;
}

Index RankDomain::sum(Index x) {
  Stopwatch t(comm_s_);
  Index y = 0;
  check_mpi(MPI_Allreduce(&x, &y, 1, MPI_INT32_T, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
  return y;
}

std::pair<Index, int> RankDomain::first_cell(Index global_cell) {
  Stopwatch t(comm_s_);
  struct {
    int cell, rank;
  } in{global_cell == kNoCell ? static_cast<int>(global_cells_) : global_cell, sub_.rank}, out{};
  check_mpi(MPI_Allreduce(&in, &out, 1, MPI_2INT, MPI_MINLOC, MPI_COMM_WORLD), "MPI_Allreduce");
  if (out.cell >= global_cells_) return {kNoCell, -1};
  return {out.cell, out.rank};
}

std::string RankDomain::broadcast(const std::string& text, int root) {
  Stopwatch t(comm_s_);
  int n = static_cast<int>(text.size());
  check_mpi(MPI_Bcast(&n, 1, MPI_INT, root, MPI_COMM_WORLD), "MPI_Bcast");
  std::string out = sub_.rank == root ? text : std::string(static_cast<std::size_t>(n), '\0');
  check_mpi(MPI_Bcast(out.data(), n, MPI_CHAR, root, MPI_COMM_WORLD), "MPI_Bcast");
  return out;
}

void RankDomain::gather(std::span<const Conserved> local, std::vector<Conserved>& whole) {
  Stopwatch t(comm_s_);
  const int no = static_cast<int>(sub_.num_owned);
  std::vector<int> counts(static_cast<std::size_t>(parts_)), displ(static_cast<std::size_t>(parts_) + 1, 0);
  check_mpi(MPI_Allgather(&no, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Allgather");
  for (int q = 0; q < parts_; ++q) displ[q + 1] = displ[q] + counts[q];
  std::vector<Index> cells(static_cast<std::size_t>(displ[parts_]));
  check_mpi(MPI_Allgatherv(sub_.global_cell.data(), no, MPI_INT32_T, cells.data(), counts.data(), displ.data(),
                           MPI_INT32_T, MPI_COMM_WORLD),
            "MPI_Allgatherv");
  std::vector<Conserved> values(cells.size());
  for (int q = 0; q < parts_; ++q) {
    counts[q] *= 4;
    displ[q] *= 4;
  }
  check_mpi(MPI_Allgatherv(local.data(), 4 * no, MPI_DOUBLE, values.data(), counts.data(), displ.data(), MPI_DOUBLE,
                           MPI_COMM_WORLD),
            "MPI_Allgatherv");
  whole.resize(static_cast<std::size_t>(global_cells_));
  for (std::size_t i = 0; i < cells.size(); ++i) whole[cells[i]] = values[i];
}

}  // namespace hymesh
