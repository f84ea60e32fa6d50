#include "hymesh/partition.hpp"

#include <metis.h>

#include <algorithm>
#include <iterator>
#include <cmath>
#include <fmt/format.h>
#include <numeric>
#include <stdexcept>

#include "hymesh/error.hpp"

namespace hymesh {

namespace {

Index face_count(const FvGeometry& g, Index c) { return g.cell_face_offsets[c + 1] - g.cell_face_offsets[c]; }

// How strongly the two cells of each interior face are coupled, as METIS edge weights: the face
// length over the distance between the cells' centroids, in units of its median over the mesh.
// Across the long faces of a viscous layer's thin cells the coupling is hundreds of times the
// isotropic cells': a cut there splits the stiffest part of the Jacobian between two ranks'
// preconditioner blocks, while a cut along the short faces (running out from the wall through
// the layers) costs the preconditioner little. Capped at 1000 so that the weights stay far from
// METIS's integer range on any mesh.
std::vector<idx_t> face_coupling(const FvGeometry& g) {
  const Index ni = g.faces.num_interior;
  std::vector<double> ratio(static_cast<std::size_t>(ni));
  for (Index f = 0; f < ni; ++f)
    ratio[f] = g.length[f] / std::max(norm(g.centroid[g.faces.right[f]] - g.centroid[g.faces.left[f]]), 1e-300);
  std::vector<double> sorted = ratio;
  std::nth_element(sorted.begin(), sorted.begin() + ni / 2, sorted.end());
  const double median = ni > 0 ? sorted[ni / 2] : 1.0;
  std::vector<idx_t> w(static_cast<std::size_t>(g.num_faces()), 0);
  for (Index f = 0; f < ni; ++f) w[f] = static_cast<idx_t>(std::clamp(std::round(ratio[f] / median), 1.0, 1000.0));
  return w;
}

}  // namespace

CellPartition describe_partition(const FvGeometry& g, std::vector<int> part, int parts) {
  const Index nc = g.num_cells();
  if (static_cast<Index>(part.size()) != nc) throw std::invalid_argument("describe_partition: one part per cell");
  CellPartition p;
  p.parts = parts;
  p.cells_per_part.assign(static_cast<std::size_t>(parts), 0);
  std::vector<double> weight(static_cast<std::size_t>(parts), 0.0);
  for (Index c = 0; c < nc; ++c) {
    if (part[c] < 0 || part[c] >= parts)
      throw std::invalid_argument(fmt::format("describe_partition: cell {} in part {} of {}", c, part[c], parts));
    ++p.cells_per_part[part[c]];
    weight[part[c]] += static_cast<double>(face_count(g, c));
  }
  for (Index f = 0; f < g.faces.num_interior; ++f)
    if (part[g.faces.left[f]] != part[g.faces.right[f]]) ++p.edge_cut;
  const double total = std::accumulate(weight.begin(), weight.end(), 0.0);
  const double heaviest = *std::max_element(weight.begin(), weight.end());
  p.imbalance = total > 0.0 ? heaviest * parts / total : 1.0;
  p.part = std::move(part);
  return p;
}

std::vector<Index> halo_cells_per_part(const FvGeometry& g, const CellPartition& p, int rings) {
  const NodeCells node = build_node_cells(g);
  // (part, cell) pairs of each ring, sorted and unique; ring 0 holds only the cells that touch
  // another part, since the others cannot reach a halo.
  using Pairs = std::vector<std::pair<int, Index>>;
  Pairs ring;
  for (Index c = 0; c < g.num_cells(); ++c) {
    bool touches = false;
    for_each_node_neighbour(g, node, c, [&](Index d) { touches = touches || p.part[d] != p.part[c]; });
    if (touches) ring.emplace_back(p.part[c], c);
  }
  Pairs halo;
  for (int k = 1; k <= rings; ++k) {
    Pairs next;
    for (const auto& entry : ring) {
      // Named copies: clang 14 cannot capture structured bindings in a lambda.
      const int q = entry.first;
      for_each_node_neighbour(g, node, entry.second, [&](Index d) {
        if (p.part[d] != q) next.emplace_back(q, d);
      });
    }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    Pairs fresh;
    std::set_difference(next.begin(), next.end(), halo.begin(), halo.end(), std::back_inserter(fresh));
    Pairs merged;
    std::merge(halo.begin(), halo.end(), fresh.begin(), fresh.end(), std::back_inserter(merged));
    halo = std::move(merged);
    ring = std::move(fresh);
  }
  std::vector<Index> count(static_cast<std::size_t>(p.parts), 0);
  for (const auto& pc : halo) ++count[pc.first];
  return count;
}

CellPartition partition_cells(const FvGeometry& g, int parts) {
  const Index nc = g.num_cells();
  if (parts < 1) throw InputError("partition", fmt::format("{} parts asked for; at least 1", parts));
  if (parts > nc)
    throw InputError("partition",
                     fmt::format("{} ranks for a mesh of {} cells: every rank needs at least one cell", parts, nc));
  if (parts == 1) return describe_partition(g, std::vector<int>(static_cast<std::size_t>(nc), 0), 1);

  // The cell graph in METIS's CSR form: row c lists c's face neighbours.
  std::vector<idx_t> xadj(static_cast<std::size_t>(nc) + 1, 0), adjncy, adjwgt, vwgt(static_cast<std::size_t>(nc));
  adjncy.reserve(2 * static_cast<std::size_t>(g.faces.num_interior));
  const std::vector<idx_t> coupling = face_coupling(g);
  for (Index c = 0; c < nc; ++c) {
    for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k) {
      const Index f = g.cell_faces[k];
      if (g.faces.right[f] == kNoCell) continue;
      adjncy.push_back(g.faces.left[f] == c ? g.faces.right[f] : g.faces.left[f]);
      adjwgt.push_back(coupling[f]);
    }
    xadj[c + 1] = static_cast<idx_t>(adjncy.size());
    vwgt[c] = static_cast<idx_t>(face_count(g, c));
  }
  idx_t n = nc, ncon = 1, nparts = parts, objval = 0;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  // A fixed seed: every rank, and every run, gets the same partition.
  options[METIS_OPTION_SEED] = 1;
  options[METIS_OPTION_CONTIG] = 0;
  std::vector<idx_t> where(static_cast<std::size_t>(nc), 0);
  const int status = METIS_PartGraphKway(&n, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, adjwgt.data(),
                                         &nparts, nullptr, nullptr, options, &objval, where.data());
  if (status != METIS_OK)
    throw InputError("partition", fmt::format("METIS could not partition the cell graph of {} cells into {} parts "
                                              "(status {})",
                                              nc, parts, status));
  CellPartition p = describe_partition(g, std::vector<int>(where.begin(), where.end()), parts);
  for (int q = 0; q < parts; ++q)
    if (p.cells_per_part[q] == 0)
      throw InputError("partition", fmt::format("the mesh of {} cells cannot be cut into {} non-empty parts: part {} "
                                                "got no cell; use fewer ranks",
                                                nc, parts, q));
  return p;
}

}  // namespace hymesh
