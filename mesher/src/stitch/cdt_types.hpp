#pragma once
// The CGAL constrained Delaunay triangulation the stitch works on: vertices carry their id and
// target spacing, faces their side of the fronts and the repair transaction that made them.
// Included by stitch_cdt.cpp only, the one translation unit that compiles CGAL
// (mesher/CMakeLists.txt): the pieces live in their own files, the compile stays one.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "hymesh/index.hpp"
#include "hymesh/vec2.hpp"

namespace hymesh::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VertexInfo {
  Index id = -1;
  double h = 0.0;  // target spacing at the vertex (the size field)
};
struct FaceInfo {
  signed char side = 0;  // +1 in the gap, -1 outside, 0 not yet known
  bool kept = false;     // a front corner's own triangle, which refinement leaves alone
  unsigned stamp = 0;    // the repair transaction that made the face (0: none)
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Fronts must not cross, overlap or touch: with this tag CGAL throws instead of constructing
// intersection points (which would split a front edge).
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;
using Point = K::Point_2;
using VH = Cdt::Vertex_handle;
using FH = Cdt::Face_handle;

inline Vec2 vec(const Point& p) { return {p.x(), p.y()}; }
inline Vec2 vec(VH v) { return vec(v->point()); }

}  // namespace
}  // namespace hymesh::detail
