#include "hymesh/flow_config.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <toml++/toml.h>

#include "hymesh/case_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/text_file.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/toml_reader.hpp"

namespace hymesh {

namespace {

// The shared checks plus what only [flow] needs.
struct Reader : TomlReader {
  int integer(const toml::table& t, std::string_view key, int fallback, int lo, int hi) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (!n->is_integer()) throw InputError(at(*n), fmt::format("'{}' must be an integer", key));
    const auto v = n->value<std::int64_t>().value();
    if (v < lo || v > hi) throw InputError(at(*n), fmt::format("'{}' must be in [{}, {}], got {}", key, lo, hi, v));
    return static_cast<int>(v);
  }
  std::optional<std::string> string(const toml::table& t, std::string_view key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) throw InputError(at(*n), fmt::format("'{}' must be a string", key));
    return n->value<std::string>().value();
  }
  Vec2 point(const toml::table& t, std::string_view key, Vec2 fallback) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
      throw InputError(at(*n), fmt::format("'{}' must be [x, y]", key));
    return {number_value((*a)[0]), number_value((*a)[1])};
  }
};

}  // namespace

FlowConfig parse_flow_config(const std::string& text, const std::filesystem::path& file,
                             std::span<const CaseOverride> overrides) {
  Reader r{{file.string()}};
  toml::table root;
  try {
    root = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file_line(file.string(), static_cast<long>(e.source().begin.line)),
                     std::string(e.description()));
  }
  const toml::table* flow = root["flow"].as_table();
  if (!flow) throw InputError(file.string(), "no [flow] table (the flow conditions for `hymesh solve`)");
  apply_overrides(root, overrides);
  FlowConfig c;
  c.file = file;
  r.allow(*flow,
          {"mach", "alpha_deg", "scheme", "flux", "entropy_fix", "order", "limiter", "limiter_threshold",
           "gradient_stencil", "wall_faces_in_gradient", "cfl", "rk_stages", "iterations", "tolerance",
           "linear_tolerance", "linear_iterations", "preconditioner", "ilu_levels", "chord", "moment_center",
           "vortex_correction", "boundary", "mesh"},
          "[flow]");
  c.mach = r.positive(*flow, "mach", 0.5);
  c.alpha_deg = r.number(*flow, "alpha_deg", 0.0);
  if (auto s = r.string(*flow, "scheme")) {
    if (*s == "newton_krylov")
      c.solver.scheme = TimeScheme::newton_krylov;
    else if (*s == "explicit")
      c.solver.scheme = TimeScheme::explicit_rk;
    else
      throw InputError(r.at(*flow->get("scheme")), fmt::format("scheme '{}': use newton_krylov or explicit", *s));
  }
  if (auto s = r.string(*flow, "flux")) {
    const auto f = flux_scheme_from_name(*s);
    if (!f) throw InputError(r.at(*flow->get("flux")), fmt::format("flux '{}': use roe, hllc or rusanov", *s));
    c.disc.flux.scheme = *f;
  }
  c.disc.flux.entropy_fix = r.number(*flow, "entropy_fix", c.disc.flux.entropy_fix);
  c.disc.order = r.integer(*flow, "order", 2, 1, 2);
  if (auto s = r.string(*flow, "limiter")) {
    if (*s == "venkatakrishnan")
      c.disc.limiter = true;
    else if (*s == "none")
      c.disc.limiter = false;
    else
      throw InputError(r.at(*flow->get("limiter")), fmt::format("limiter '{}': use venkatakrishnan or none", *s));
  }
  c.disc.limiter_threshold = r.positive(*flow, "limiter_threshold", c.disc.limiter_threshold);
  c.disc.wall_faces_in_gradient = r.boolean(*flow, "wall_faces_in_gradient", c.disc.wall_faces_in_gradient);
  if (auto s = r.string(*flow, "gradient_stencil"))
    c.disc.stencil = parse_gradient_stencil(*s, r.at(*flow->get("gradient_stencil")));
  // One key for the first CFL number of either scheme: the explicit scheme's fixed one, or
  // where Newton-Krylov's pseudo-time controller starts.
  if (c.solver.scheme == TimeScheme::explicit_rk)
    c.solver.cfl = r.positive(*flow, "cfl", c.solver.cfl);
  else
    c.solver.pseudo_time.cfl_initial = r.positive(*flow, "cfl", c.solver.pseudo_time.cfl_initial);
  c.solver.rk_stages = r.integer(*flow, "rk_stages", 3, 1, 3);
  c.solver.max_iterations = r.integer(*flow, "iterations", c.solver.max_iterations, 0, 100000000);
  c.solver.residual_drop_orders = r.positive(*flow, "tolerance", 10.0);
  c.solver.krylov.relative_tolerance = r.positive(*flow, "linear_tolerance", c.solver.krylov.relative_tolerance);
  c.solver.krylov.max_iterations = r.integer(*flow, "linear_iterations", c.solver.krylov.max_iterations, 1, 100000);
  // auto: the agglomeration multigrid on one process, ILU over MPI ranks (petsc_krylov.hpp).
  c.solver.krylov.preconditioner = "auto";
  if (auto s = r.string(*flow, "preconditioner")) {
    // The PETSc preconditioners that take the assembled block matrix as it is; any other PCType
    // can still be chosen through PETSC_OPTIONS (petsc_krylov.hpp).
    // mg is the agglomeration multigrid (agglomeration.hpp).
    static const std::vector<std::string> known{"auto", "ilu", "mg", "asm", "bjacobi", "jacobi", "sor", "lu", "none"};
    if (std::find(known.begin(), known.end(), *s) == known.end())
      throw InputError(r.at(*flow->get("preconditioner")),
                       fmt::format("preconditioner '{}': use auto, ilu, mg, asm, bjacobi, jacobi, sor, lu or none", *s));
    c.solver.krylov.preconditioner = *s;
    // The multigrid's Krylov smoothers need a flexible outer method (petsc_krylov.hpp).
    if (*s == "mg") c.solver.krylov.method = "fgmres";
  }
  c.solver.krylov.ilu_levels = r.integer(*flow, "ilu_levels", c.solver.krylov.ilu_levels, 0, 10);
  c.reference.chord = r.positive(*flow, "chord", 1.0);
  c.reference.moment_center = r.point(*flow, "moment_center", {0.25 * c.reference.chord, 0.0});
  c.vortex_correction = r.boolean(*flow, "vortex_correction", false);
  c.solver.forces = c.reference;

  const Primitive inf = freestream_state(c.mach, c.alpha_deg);
  if (const toml::node* bn = flow->get("boundary")) {
    const toml::table* bt = bn->as_table();
    if (!bt) throw InputError(r.at(*bn), "[flow.boundary] must be a table of marker names");
    for (auto&& [name, v] : *bt) {
      const toml::table* t = v.as_table();
      if (!t) throw InputError(r.at(v), fmt::format("[flow.boundary.{}] must be a table", name.str()));
      r.allow(*t,
              {"type", "vortex_correction", "mach", "alpha_deg", "total_pressure", "total_temperature",
               "direction_deg", "static_pressure"},
              fmt::format("[flow.boundary.{}]", name.str()));
      FlowBoundary fb;
      fb.marker = std::string(name.str());
      fb.where = r.at(v);
      const auto type = r.string(*t, "type");
      if (!type) throw InputError(r.at(v), fmt::format("[flow.boundary.{}] needs a type", name.str()));
      const auto kind = bc_kind_from_name(*type);
      if (!kind || *kind == BcKind::dirichlet)
        throw InputError(r.at(*t->get("type")),
                         fmt::format("boundary type '{}': use slip_wall, symmetry, farfield, supersonic_inflow, "
                                     "supersonic_outflow, subsonic_inflow or subsonic_outflow",
                                     *type));
      BoundaryCondition& bc = fb.bc;
      bc.kind = *kind;
      bc.state = freestream_state(r.positive(*t, "mach", c.mach), r.number(*t, "alpha_deg", c.alpha_deg));
      bc.vortex_correction = r.boolean(*t, "vortex_correction", c.vortex_correction);
      bc.vortex_center = c.reference.moment_center;
      bc.vortex_chord = c.reference.chord;
      // Total conditions of the free stream by default (T = p / rho: the gas constant is 1 here).
      const double t_inf = inf.p / inf.rho;
      const double k = 1.0 + 0.5 * kGm1 * c.mach * c.mach;
      bc.total_pressure = r.positive(*t, "total_pressure", inf.p * std::pow(k, kGamma / kGm1));
      bc.total_temperature = r.positive(*t, "total_temperature", t_inf * k);
      const double dir = r.number(*t, "direction_deg", c.alpha_deg) * std::numbers::pi / 180.0;
      bc.flow_direction = {std::cos(dir), std::sin(dir)};
      bc.static_pressure = r.positive(*t, "static_pressure", inf.p);
      c.boundaries.push_back(fb);
    }
  }
  if (const toml::node* mn = flow->get("mesh")) {
    const toml::table* t = mn->as_table();
    if (!t) throw InputError(r.at(*mn), "[flow.mesh] must be a table");
    r.allow(*t,
            {"generator", "airfoil", "points_per_side", "radial_cells", "farfield_radius", "wall_aspect", "nx",
             "ny", "ramp_angle_deg", "ramp_start", "length", "height", "triangles"},
            "[flow.mesh]");
    FlowMeshSpec m;
    m.where = r.at(*mn);
    m.generator = r.string(*t, "generator").value_or("");
    if (m.generator != "ogrid" && m.generator != "ramp")
      throw InputError(r.at(*mn), fmt::format("[flow.mesh] generator '{}': use ogrid or ramp", m.generator));
    m.airfoil = r.string(*t, "airfoil").value_or(m.airfoil);
    if (m.airfoil != "naca0012_sharp" && m.airfoil != "naca0012_blunt")
      throw InputError(r.at(*mn), fmt::format("airfoil '{}': use naca0012_sharp or naca0012_blunt", m.airfoil));
    m.points_per_side = r.integer(*t, "points_per_side", m.points_per_side, 4, 1 << 20);
    m.radial_cells = r.integer(*t, "radial_cells", m.radial_cells, 2, 1 << 20);
    m.farfield_radius = r.positive(*t, "farfield_radius", m.farfield_radius);
    m.wall_aspect = r.positive(*t, "wall_aspect", m.wall_aspect);
    m.nx = r.integer(*t, "nx", m.nx, 2, 1 << 20);
    m.ny = r.integer(*t, "ny", m.ny, 1, 1 << 20);
    m.ramp_angle_deg = r.positive(*t, "ramp_angle_deg", m.ramp_angle_deg);
    m.ramp_start = r.positive(*t, "ramp_start", m.ramp_start);
    m.length = r.positive(*t, "length", m.length);
    m.height = r.positive(*t, "height", m.height);
    m.triangles = r.boolean(*t, "triangles", m.triangles);
    c.mesh = m;
  }
  return c;
}

FlowConfig read_flow_config(const std::filesystem::path& path, std::span<const CaseOverride> overrides) {
  const std::filesystem::path file = case_file_of(path);
  return parse_flow_config(read_text_file(file, "case file"), file, overrides);
}

EulerProblem make_problem(const FlowConfig& config, const FvGeometry& geometry) {
  EulerProblem p;
  p.geometry = &geometry;
  p.disc = config.disc;
  p.reference = freestream_state(config.mach, config.alpha_deg);
  p.boundary.resize(geometry.markers.size());
  std::vector<bool> given(geometry.markers.size(), false);
  for (const FlowBoundary& fb : config.boundaries) {
    int id = -1;
    for (std::size_t m = 0; m < geometry.markers.size(); ++m)
      if (geometry.markers[m] == fb.marker) id = static_cast<int>(m);
    if (id < 0) {
      std::string list;
      for (const auto& m : geometry.markers) list += fmt::format("{}{}", list.empty() ? "" : ", ", m);
      throw InputError(fb.where, fmt::format("the mesh has no marker '{}' (it has: {})", fb.marker, list));
    }
    p.boundary[id] = fb.bc;
    given[id] = true;
  }
  // Markers that carry no boundary face (e.g. an unused name) need nothing.
  std::vector<bool> used(geometry.markers.size(), false);
  for (Index f = geometry.faces.num_interior; f < geometry.num_faces(); ++f) used[geometry.faces.marker[f]] = true;
  for (std::size_t m = 0; m < geometry.markers.size(); ++m)
    if (used[m] && !given[m])
      throw InputError(config.file.string(),
                       fmt::format("no [flow.boundary.{}] for the mesh's marker '{}'", geometry.markers[m],
                                   geometry.markers[m]));
  return p;
}

Mesh generate_flow_mesh(const FlowMeshSpec& spec) {
  if (spec.generator == "ogrid") {
    OgridOptions o;
    o.radial_cells = spec.radial_cells;
    o.farfield_radius = spec.farfield_radius;
    o.wall_aspect = spec.wall_aspect;
    const auto loop = naca0012_loop(spec.points_per_side, spec.airfoil == "naca0012_sharp");
    return ogrid(loop, o);
  }
  RampChannelOptions o;
  o.nx = spec.nx;
  o.ny = spec.ny;
  o.ramp_angle_deg = spec.ramp_angle_deg;
  o.ramp_start = spec.ramp_start;
  o.length = spec.length;
  o.height = spec.height;
  o.triangles = spec.triangles;
  return ramp_channel(o);
}

}  // namespace hymesh
