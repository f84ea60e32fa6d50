#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hymesh/error.hpp"
#include "hymesh/fv_geometry.hpp"
#include "hymesh/gradient.hpp"
#include "solver_test_meshes.hpp"

using namespace hymesh;

namespace {

// A linear primitive field, different in each variable, so that a mix-up of variables or of
// the x and y components shows.
Primitive linear_state(Vec2 x) {
  return {1.0 + 0.3 * x.x - 0.2 * x.y, 0.5 - 0.7 * x.x + 0.1 * x.y, -0.25 + 0.4 * x.x + 0.9 * x.y,
          2.0 + 1.5 * x.x - 0.6 * x.y};
}
const PrimitiveGradient kLinearGradient{Vec2{0.3, -0.2}, Vec2{-0.7, 0.1}, Vec2{0.4, 0.9},
                                        Vec2{1.5, -0.6}};

struct Sampled {
  std::vector<Primitive> W;
  std::vector<Primitive> face_W;
};

Sampled sample(const FvGeometry& g, Primitive (*field)(Vec2)) {
  Sampled s;
  for (Index c = 0; c < g.num_cells(); ++c) s.W.push_back(field(g.centroid[c]));
  s.face_W.resize(static_cast<std::size_t>(g.num_faces()));
  for (Index f = g.faces.num_interior; f < g.num_faces(); ++f) s.face_W[f] = field(g.face_center[f]);
  return s;
}

std::vector<PrimitiveGradient> gradients(const FvGeometry& g, const Sampled& s, GradientStencil st,
                                         const std::vector<char>& skip = {}) {
  const LsqGradient lsq = build_lsq_gradient(g, st, skip);
  std::vector<PrimitiveGradient> grad(static_cast<std::size_t>(g.num_cells()));
  compute_gradients(lsq, s.W, s.face_W, grad);
  return grad;
}

// Least squares reproduces a linear field exactly whatever the weights, as long as the stencil
// spans two directions: every cell, both stencils.
void expect_exact_for_linear(const Mesh& mesh, const std::string& what) {
  const FvGeometry g = build_fv_geometry(mesh);
  const Sampled s = sample(g, linear_state);
  for (GradientStencil st : {GradientStencil::node, GradientStencil::face}) {
    const auto grad = gradients(g, s, st);
    for (Index c = 0; c < g.num_cells(); ++c)
      for (int v = 0; v < 4; ++v) {
        EXPECT_NEAR(grad[c][v].x, kLinearGradient[v].x, 1e-12) << what << " cell " << c;
        EXPECT_NEAR(grad[c][v].y, kLinearGradient[v].y, 1e-12) << what << " cell " << c;
      }
  }
}

}  // namespace

TEST(Gradient, ExactForLinearFieldsOnTriangles) { expect_exact_for_linear(test::triangle_mesh(), "triangles"); }
TEST(Gradient, ExactForLinearFieldsOnQuads) { expect_exact_for_linear(test::quad_mesh(), "quads"); }
TEST(Gradient, ExactForLinearFieldsOnPolygonsWithHangingNodes) {
  expect_exact_for_linear(test::polygon_mesh(), "polygons");
}
TEST(Gradient, ExactForLinearFieldsOnHybridMeshes) { expect_exact_for_linear(test::hybrid_mesh(), "hybrid"); }

// The node stencil of an interior cell holds every cell sharing a node; the face stencil only the
// face neighbours. On a structured quad grid: 8 and 4 cells, and a boundary cell adds its
// boundary faces as stencil points.
TEST(Gradient, StencilsHoldTheNodeOrFaceNeighbours) {
  RectangleGrid grid;
  grid.nx = grid.ny = 4;
  const FvGeometry g = build_fv_geometry(rectangle_quads(grid));
  const LsqGradient node = build_lsq_gradient(g, GradientStencil::node);
  const LsqGradient face = build_lsq_gradient(g, GradientStencil::face);
  const Index interior = 1 * 4 + 1, corner = 0;
  EXPECT_EQ(node.offsets[interior + 1] - node.offsets[interior], 8);
  EXPECT_EQ(face.offsets[interior + 1] - face.offsets[interior], 4);
  // Corner cell: 3 cells around its nodes plus its 2 boundary faces; 2 cells plus 2 faces.
  EXPECT_EQ(node.offsets[corner + 1] - node.offsets[corner], 5);
  EXPECT_EQ(face.offsets[corner + 1] - face.offsets[corner], 4);
  int boundary_entries = 0;
  for (Index k = face.offsets[corner]; k < face.offsets[corner + 1]; ++k)
    if (face.neighbour[k] < 0) {
      ++boundary_entries;
      const Index f = -(face.neighbour[k] + 1);
      EXPECT_GE(f, g.faces.num_interior);
      EXPECT_EQ(g.faces.left[f], corner);
    }
  EXPECT_EQ(boundary_entries, 2);
}

// Skipping a marker's faces drops exactly those faces from the stencils, and the fit stays exact
// for linear fields (the cell neighbours still span two directions).
TEST(Gradient, SkippedMarkersLeaveTheStencilsAndLinearFieldsStayExact) {
  const Mesh mesh = test::triangle_mesh();
  const FvGeometry g = build_fv_geometry(mesh);
  std::vector<char> skip(g.markers.size(), 0);
  const int bottom = mesh.find_marker("bottom");
  ASSERT_GE(bottom, 0);
  skip[static_cast<std::size_t>(bottom)] = 1;
  const LsqGradient lsq = build_lsq_gradient(g, GradientStencil::node, skip);
  const LsqGradient all = build_lsq_gradient(g, GradientStencil::node);
  Index bottom_faces = 0;
  for (Index f = g.faces.num_interior; f < g.num_faces(); ++f) bottom_faces += g.faces.marker[f] == bottom;
  for (Index k = 0; k < static_cast<Index>(lsq.neighbour.size()); ++k)
    if (lsq.neighbour[k] < 0) {
      EXPECT_NE(g.faces.marker[-(lsq.neighbour[k] + 1)], bottom);
    }
  EXPECT_EQ(all.neighbour.size() - lsq.neighbour.size(), static_cast<std::size_t>(bottom_faces));

  Sampled s = sample(g, linear_state);
  // Garbage on the skipped faces must not reach any gradient.
  for (Index f = g.faces.num_interior; f < g.num_faces(); ++f)
    if (g.faces.marker[f] == bottom) s.face_W[f] = {1e6, -1e6, 1e6, -1e6};
  const auto grad = gradients(g, s, GradientStencil::node, skip);
  for (Index c = 0; c < g.num_cells(); ++c)
    for (int v = 0; v < 4; ++v) {
      EXPECT_NEAR(grad[c][v].x, kLinearGradient[v].x, 1e-12) << c;
      EXPECT_NEAR(grad[c][v].y, kLinearGradient[v].y, 1e-12) << c;
    }
}

// For a smooth non-linear field the error of the fit falls like h (first order at least).
TEST(Gradient, ErrorFallsWithTheMeshSizeForASmoothField) {
  const auto field = [](Vec2 x) {
    return Primitive{1.0 + 0.2 * std::sin(3.0 * x.x) * std::cos(2.0 * x.y), 0.0, 0.0, 1.0};
  };
  double err[2] = {0.0, 0.0};
  for (int level = 0; level < 2; ++level) {
    const FvGeometry g = build_fv_geometry(test::triangle_mesh(level == 0 ? 8 : 16));
    const Sampled s = sample(g, +field);
    const auto grad = gradients(g, s, GradientStencil::node);
    for (Index c = 0; c < g.num_cells(); ++c) {
      const Vec2 x = g.centroid[c];
      const Vec2 exact{0.6 * std::cos(3.0 * x.x) * std::cos(2.0 * x.y),
                       -0.4 * std::sin(3.0 * x.x) * std::sin(2.0 * x.y)};
      err[level] = std::max(err[level], norm(grad[c][0] - exact));
    }
  }
  EXPECT_GT(err[0], 0.0);
  EXPECT_LT(err[1], 0.6 * err[0]);
}

TEST(Gradient, StencilNamesRoundTripAndBadNamesAreErrors) {
  for (GradientStencil s : {GradientStencil::node, GradientStencil::face})
    EXPECT_EQ(parse_gradient_stencil(gradient_stencil_name(s), "x"), s);
  try {
    parse_gradient_stencil("vertex", "flow.toml:3");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("flow.toml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vertex"), std::string::npos) << e.what();
  }
}

// A row of quads with every boundary face skipped: each face stencil lies on one line, the fit
// is not posed, and the cells get zero coefficients (first order there) instead of a blow-up.
TEST(Gradient, CollinearStencilsGiveZeroCoefficients) {
  RectangleGrid grid;
  grid.nx = 4;
  grid.ny = 1;
  const FvGeometry g = build_fv_geometry(rectangle_quads(grid));
  const std::vector<char> skip(g.markers.size(), 1);
  const LsqGradient lsq = build_lsq_gradient(g, GradientStencil::face, skip);
  ASSERT_EQ(lsq.neighbour.size(), 6u);  // 1 + 2 + 2 + 1 cell neighbours, no face
  for (const Vec2 c : lsq.coef) EXPECT_EQ(c, (Vec2{0.0, 0.0}));
  // With the boundary faces kept the same cells have a well-posed fit.
  const LsqGradient kept = build_lsq_gradient(g, GradientStencil::face);
  double total = 0.0;
  for (const Vec2 c : kept.coef) total += norm(c);
  EXPECT_GT(total, 0.0);
}
