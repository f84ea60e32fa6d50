#pragma once
// Small meshes built in code for the solver tests: perturbed quads, triangles, polygons with
// hanging nodes, and a hybrid quad/triangle mesh, all on [0, 1]^2 with one marker per side.
#include <cmath>

#include "hymesh/mesh_generators.hpp"

namespace hymesh::test {

// Moves interior nodes of a structured (nx+1)(ny+1) node grid by a smooth, non-trivial field
// (keeps every cell convex for amplitude < 0.25 h).
inline void perturb_interior(Mesh& m, int nx, int ny, double amplitude) {
  for (int j = 1; j < ny; ++j)
    for (int i = 1; i < nx; ++i) {
      Vec2& p = m.points[j * (nx + 1) + i];
      p.x += amplitude / nx * std::sin(12.9898 * i + 78.233 * j);
      p.y += amplitude / ny * std::cos(39.3468 * i + 11.135 * j);
    }
}

inline Mesh quad_mesh(int n = 8) {
  RectangleGrid g;
  g.nx = g.ny = n;
  Mesh m = rectangle_quads(g);
  perturb_interior(m, n, n, 0.2);
  return m;
}

inline Mesh triangle_mesh(int n = 8, Diagonal d = Diagonal::alternating) {
  RectangleGrid g;
  g.nx = g.ny = n;
  Mesh m = rectangle_triangles(g, d);
  perturb_interior(m, n, n, 0.2);
  return m;
}

// An n x n quad grid (n even) whose left half is coarsened: each 2x2 block of quads there becomes
// one cell listing every node on its outline, so cells beside fine quads carry hanging mid-edge
// nodes (pentagons, hexagons, up to octagons).
inline Mesh polygon_mesh(int n = 8) {
  RectangleGrid g;
  g.nx = g.ny = n;
  const Mesh q = rectangle_quads(g);
  Mesh m;
  m.points = q.points;
  m.boundary = q.boundary;
  m.markers = q.markers;
  const auto id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int J = 0; J < n; J += 2)
    for (int I = 0; I < n / 2; I += 2) {
      // Outline counter-clockwise; a mid-edge node is kept where the neighbour across is fine
      // (right side at the coarse/fine interface) or on the domain boundary, where the boundary
      // edges are the fine ones, and dropped where two coarse cells meet.
      std::vector<Index> nodes{id(I, J)};
      if (J == 0) nodes.push_back(id(I + 1, J));
      nodes.push_back(id(I + 2, J));
      if (I + 2 >= n / 2) nodes.push_back(id(I + 2, J + 1));
      nodes.push_back(id(I + 2, J + 2));
      if (J + 2 == n) nodes.push_back(id(I + 1, J + 2));
      nodes.push_back(id(I, J + 2));
      if (I == 0) nodes.push_back(id(I, J + 1));
      m.add_cell(nodes);
    }
  for (int j = 0; j < n; ++j)
    for (int i = n / 2; i < n; ++i) m.add_cell({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return m;
}

// Left half quads, right half triangles.
inline Mesh hybrid_mesh(int n = 8) {
  RectangleGrid g;
  g.nx = g.ny = n;
  const Mesh q = rectangle_quads(g);
  Mesh m;
  m.points = q.points;
  m.boundary = q.boundary;
  m.markers = q.markers;
  const auto id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (i < n / 2) {
        m.add_cell({a, b, c, d});
      } else {
        m.add_cell({a, b, c});
        m.add_cell({a, c, d});
      }
    }
  perturb_interior(m, n, n, 0.2);
  return m;
}

}  // namespace hymesh::test
