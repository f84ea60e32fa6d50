#include "hymesh/agglomeration.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

#include "hymesh/error.hpp"

namespace hymesh {

namespace {

constexpr Index kFree = -1;

// Fills the couplings of g from its shared lengths and centroids.
void compute_couplings(CouplingGraph& g) {
  g.coupling.resize(g.cols.size());
  for (Index i = 0; i < g.nodes(); ++i)
    for (Index k = g.row_offsets[i]; k < g.row_offsets[i + 1]; ++k) {
      const double d = norm(g.centroid[g.cols[k]] - g.centroid[i]);
      // Coincident centroids (degenerate agglomerates) couple as strongly as anything can.
      g.coupling[k] = d > 0.0 ? g.shared_length[k] / d : std::numeric_limits<double>::max();
    }
}

// Grows one agglomerate from `seed` (free) into `members`, marking them with id.
void grow(const CouplingGraph& g, const AgglomerationOptions& o, Index seed, Index id, std::vector<Index>& owner,
          std::vector<Index>& members) {
  members.assign(1, seed);
  owner[seed] = id;
  double strongest = 0.0;
  for (Index k = g.row_offsets[seed]; k < g.row_offsets[seed + 1]; ++k) strongest = std::max(strongest, g.coupling[k]);
  while (static_cast<int>(members.size()) < o.target_size) {
    // The free neighbour with the largest coupling to the agglomerate so far.
    Index best = kFree;
    double best_w = 0.0;
    for (Index m : members)
      for (Index k = g.row_offsets[m]; k < g.row_offsets[m + 1]; ++k) {
        const Index n = g.cols[k];
        if (owner[n] != kFree) continue;
        double w = 0.0;
        for (Index q = g.row_offsets[n]; q < g.row_offsets[n + 1]; ++q)
          if (owner[g.cols[q]] == id) w += g.coupling[q];
        if (w > best_w || (w == best_w && best != kFree && n < best)) {
          best = n;
          best_w = w;
        }
      }
    if (best == kFree || best_w < o.strong_fraction * strongest) break;
    owner[best] = id;
    members.push_back(best);
  }
}

}  // namespace

void validate(const AgglomerationOptions& o) {
  if (o.target_size < 2) throw InputError("agglomeration options", "target_size must be at least 2");
  if (!(o.strong_fraction >= 0.0 && o.strong_fraction <= 1.0))
    throw InputError("agglomeration options", "strong_fraction must lie in [0, 1]");
  if (o.coarsest_nodes < 1) throw InputError("agglomeration options", "coarsest_nodes must be positive");
  if (o.max_levels < 1) throw InputError("agglomeration options", "max_levels must be positive");
}

CouplingGraph cell_coupling_graph(const FvGeometry& g) {
  CouplingGraph c;
  const Index nc = g.num_cells();
  c.area = g.area;
  c.centroid = g.centroid;
  c.row_offsets.assign(nc + 1, 0);
  for (Index f = 0; f < g.num_faces(); ++f)
    if (g.faces.right[f] != kNoCell) {
      ++c.row_offsets[g.faces.left[f] + 1];
      ++c.row_offsets[g.faces.right[f] + 1];
    }
  for (Index i = 0; i < nc; ++i) c.row_offsets[i + 1] += c.row_offsets[i];
  c.cols.resize(c.row_offsets[nc]);
  c.shared_length.resize(c.cols.size());
  std::vector<Index> fill(c.row_offsets.begin(), c.row_offsets.end() - 1);
  for (Index f = 0; f < g.num_faces(); ++f) {
    const Index l = g.faces.left[f], r = g.faces.right[f];
    if (r == kNoCell) continue;
    c.cols[fill[l]] = r;
    c.shared_length[fill[l]++] = g.length[f];
    c.cols[fill[r]] = l;
    c.shared_length[fill[r]++] = g.length[f];
  }
  compute_couplings(c);
  return c;
}

AgglomerationLevel agglomerate(const CouplingGraph& g, const AgglomerationOptions& o) {
  validate(o);
  const Index n = g.nodes();
  std::vector<Index> owner(n, kFree);
  std::vector<Index> members;
  // Seeds: free neighbours of the agglomerates made so far, in the order they were reached.
  std::deque<Index> front;
  Index next_unvisited = 0, id = 0;
  std::vector<Index> singles;
  while (true) {
    Index seed = kFree;
    while (!front.empty() && seed == kFree) {
      if (owner[front.front()] == kFree) seed = front.front();
      front.pop_front();
    }
    while (seed == kFree && next_unvisited < n) {
      if (owner[next_unvisited] == kFree) seed = next_unvisited;
      ++next_unvisited;
    }
    if (seed == kFree) break;
    grow(g, o, seed, id, owner, members);
    if (members.size() == 1) singles.push_back(seed);
    for (Index m : members)
      for (Index k = g.row_offsets[m]; k < g.row_offsets[m + 1]; ++k)
        if (owner[g.cols[k]] == kFree) front.push_back(g.cols[k]);
    ++id;
  }
  // A single cell joins the neighbouring agglomerate it couples to most strongly, where it has one.
  for (Index s : singles) {
    Index best = kFree;
    double best_w = -1.0;
    for (Index k = g.row_offsets[s]; k < g.row_offsets[s + 1]; ++k) {
      const Index a = owner[g.cols[k]];
      if (a != owner[s] && g.coupling[k] > best_w) {
        best = a;
        best_w = g.coupling[k];
      }
    }
    if (best != kFree) owner[s] = best;
  }
  // Number the agglomerates that are left densely, in order of their first cell.
  AgglomerationLevel level;
  std::vector<Index> dense(static_cast<std::size_t>(id), kFree);
  level.coarse_of.resize(n);
  for (Index i = 0; i < n; ++i) {
    Index& d = dense[owner[i]];
    if (d == kFree) d = level.coarse_nodes++;
    level.coarse_of[i] = d;
  }
  return level;
}

CouplingGraph coarsen(const CouplingGraph& g, const AgglomerationLevel& level) {
  const Index nc = level.coarse_nodes;
  CouplingGraph c;
  c.area.assign(nc, 0.0);
  c.centroid.assign(nc, Vec2{});
  for (Index i = 0; i < g.nodes(); ++i) {
    const Index I = level.coarse_of[i];
    c.area[I] += g.area[i];
    c.centroid[I] += g.area[i] * g.centroid[i];
  }
  for (Index I = 0; I < nc; ++I) c.centroid[I] = c.centroid[I] / c.area[I];
  // Members of each agglomerate (CSR), then each agglomerate's neighbours merged by a marker.
  std::vector<Index> offsets(nc + 1, 0), members(g.nodes());
  for (Index i = 0; i < g.nodes(); ++i) ++offsets[level.coarse_of[i] + 1];
  for (Index I = 0; I < nc; ++I) offsets[I + 1] += offsets[I];
  std::vector<Index> fill(offsets.begin(), offsets.end() - 1);
  for (Index i = 0; i < g.nodes(); ++i) members[fill[level.coarse_of[i]]++] = i;
  std::vector<Index> slot(nc, kFree);
  c.row_offsets.assign(1, 0);
  for (Index I = 0; I < nc; ++I) {
    const Index row_start = static_cast<Index>(c.cols.size());
    for (Index p = offsets[I]; p < offsets[I + 1]; ++p) {
      const Index i = members[p];
      for (Index k = g.row_offsets[i]; k < g.row_offsets[i + 1]; ++k) {
        const Index J = level.coarse_of[g.cols[k]];
        if (J == I) continue;
        if (slot[J] < row_start) {
          slot[J] = static_cast<Index>(c.cols.size());
          c.cols.push_back(J);
          c.shared_length.push_back(0.0);
        }
        c.shared_length[slot[J]] += g.shared_length[k];
      }
    }
    c.row_offsets.push_back(static_cast<Index>(c.cols.size()));
  }
  compute_couplings(c);
  return c;
}

std::vector<AgglomerationLevel> agglomeration_hierarchy(const CouplingGraph& finest, const AgglomerationOptions& o) {
  validate(o);
  std::vector<AgglomerationLevel> levels;
  CouplingGraph g = finest;
  while (g.nodes() > o.coarsest_nodes && static_cast<int>(levels.size()) < o.max_levels) {
    AgglomerationLevel level = agglomerate(g, o);
    if (1.5 * static_cast<double>(level.coarse_nodes) > static_cast<double>(g.nodes())) break;
    g = coarsen(g, level);
    levels.push_back(std::move(level));
  }
  return levels;
}

MultigridLevels preconditioner_levels(const FvGeometry& g, const std::string& preconditioner,
                                      std::vector<double> row_weights, const AgglomerationOptions& o) {
  if (preconditioner != "mg") return {};
  if (!row_weights.empty() && static_cast<Index>(row_weights.size()) != g.num_cells())
    throw std::logic_error("preconditioner_levels: one row weight per cell");
  return {agglomeration_hierarchy(cell_coupling_graph(g), o), std::move(row_weights)};
}

BlockCsr coarse_pattern(const BlockCsr& fine, const AgglomerationLevel& level) {
  const Index nc = level.coarse_nodes;
  std::vector<std::vector<Index>> rows(static_cast<std::size_t>(nc));
  for (Index i = 0; i < fine.rows(); ++i) {
    auto& row = rows[level.coarse_of[i]];
    for (Index p = fine.row_offsets[i]; p < fine.row_offsets[i + 1]; ++p) row.push_back(level.coarse_of[fine.cols[p]]);
  }
  BlockCsr c;
  c.row_offsets.assign(1, 0);
  c.diag.resize(nc);
  for (Index I = 0; I < nc; ++I) {
    auto& row = rows[I];
    row.push_back(I);
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    c.cols.insert(c.cols.end(), row.begin(), row.end());
    c.row_offsets.push_back(static_cast<Index>(c.cols.size()));
    std::vector<Index>().swap(row);
    c.diag[I] = c.find(I, I);
  }
  c.blocks.assign(c.cols.size(), Block4::Zero());
  return c;
}

void galerkin_sum(const BlockCsr& fine, const AgglomerationLevel& level, BlockCsr& coarse,
                  std::span<const double> row_weights) {
  if (coarse.rows() != level.coarse_nodes || fine.rows() != static_cast<Index>(level.coarse_of.size()) ||
      (!row_weights.empty() && static_cast<Index>(row_weights.size()) != fine.rows()))
    throw std::logic_error("galerkin_sum: the coarse matrix or the weights are not this level's");
  std::fill(coarse.blocks.begin(), coarse.blocks.end(), Block4::Zero());
  for (Index i = 0; i < fine.rows(); ++i) {
    const Index I = level.coarse_of[i];
    for (Index p = fine.row_offsets[i]; p < fine.row_offsets[i + 1]; ++p) {
      const Index q = coarse.find(I, level.coarse_of[fine.cols[p]]);
      if (row_weights.empty())
        coarse.blocks[q] += fine.blocks[p];
      else
        coarse.blocks[q] += row_weights[i] * fine.blocks[p];
    }
  }
}

}  // namespace hymesh
