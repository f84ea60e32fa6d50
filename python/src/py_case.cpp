// hymesh.Case and hymesh.mesh_case: a case read from its case.toml, or made in Python from the
// TOML settings and loops given as numpy arrays, meshed as `hymesh mesh` meshes it
// (mesh_case.hpp).
#include <cmath>
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "hymesh/case_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/mesh_case.hpp"
#include "hymesh/output_folder.hpp"

namespace hymesh::python {

namespace {

using Points = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A loop from an (N, 2) array; `where` names it in messages, each point by its row.
RawLoop raw_loop(const Points& points, const std::vector<std::string>& segment_names, const std::string& where) {
  if (points.ndim() != 2 || points.shape(1) != 2)
    throw InputError(where, "the loop must be an array of shape (N, 2)");
  const auto p = points.unchecked<2>();
  if (p.shape(0) < 3) throw InputError(where, fmt::format("a loop needs 3 points or more, got {}", p.shape(0)));
  if (!segment_names.empty() && static_cast<py::ssize_t>(segment_names.size()) != p.shape(0))
    throw InputError(where, fmt::format("{} segment names for {} points (one per segment from each point)",
                                        segment_names.size(), p.shape(0)));
  RawLoop l;
  for (py::ssize_t i = 0; i < p.shape(0); ++i) {
    if (!std::isfinite(p(i, 0)) || !std::isfinite(p(i, 1)))
      throw InputError(fmt::format("{} row {}", where, i), "the point is not finite");
    l.points.push_back({p(i, 0), p(i, 1)});
    l.lines.push_back(static_cast<long>(i));
  }
  l.segment_names = segment_names.empty() ? std::vector<std::string>(l.points.size()) : segment_names;
  return l;
}

void add_body(Case& c, const Points& points, const std::string& name, const std::string& boundary,
              double first_height, double growth, double scale, double rotation_deg, std::array<double, 2> translation,
              const std::vector<std::string>& segment_names) {
  for (const CaseBody& b : c.bodies)
    if (b.name == name) throw InputError(fmt::format("body '{}'", name), "the case has a body of that name");
  if (!(first_height >= 0.0)) throw InputError(fmt::format("body '{}'", name), "first_height must be >= 0");
  if (!(growth > 0.0)) throw InputError(fmt::format("body '{}'", name), "growth must be > 0");
  CaseBody b;
  b.name = name;
  b.file = fmt::format("array of body '{}'", name);
  b.boundary = boundary;
  b.first_height = first_height;
  b.growth = growth;
  b.scale = scale;
  b.rotation_deg = rotation_deg;
  b.translation = {translation[0], translation[1]};
  b.loop = raw_loop(points, segment_names, b.file.string());
  c.bodies.push_back(std::move(b));
}

void set_outer_loop(Case& c, const Points& points, const std::string& boundary,
                    const std::vector<std::string>& segment_names) {
  c.outer.kind = OuterBoundary::Kind::file;
  c.outer.file = "array of the outer boundary";
  c.outer.boundary = boundary;
  c.outer.loop = raw_loop(points, segment_names, c.outer.file.string());
}

py::list bodies(const Case& c) {
  py::list l;
  for (const CaseBody& b : c.bodies)
    l.append(py::dict(py::arg("name") = b.name, py::arg("file") = b.file.string(), py::arg("boundary") = b.boundary,
                      py::arg("first_height") = b.first_height, py::arg("growth") = b.growth,
                      py::arg("scale") = b.scale, py::arg("rotation_deg") = b.rotation_deg,
                      py::arg("translation") = py::make_tuple(b.translation.x, b.translation.y),
                      py::arg("in_memory") = b.loop.has_value()));
  return l;
}

struct MeshResult {
  py::object mesh;
  py::object report;
  std::vector<std::string> files;
};

MeshResult run_mesh_case(const py::object& case_or_path, const py::object& out, const std::string& stage,
                         const std::string& form, bool steiner, bool front_sources, bool pictures,
                         const std::string& report_name, bool verbose) {
  check_output_folder(to_path(out));
  MeshCaseOptions o;
  o.stage = stage;
  o.form = form;
  o.steiner = steiner;
  o.front_sources = front_sources;
  o.pictures = pictures;
  o.report_name = report_name;
  o.on_line = line_sink(verbose);
  o.on_stage = line_sink(verbose);
  MeshedCase r = py::isinstance<Case>(case_or_path)
                     ? mesh_case(case_or_path.cast<const Case&>(), to_path(out), o)
                     : mesh_case(to_path(case_or_path), to_path(out), o);
  MeshResult result;
  auto data = std::make_shared<MeshData>();
  data->mesh = std::move(r.result.mesh);
  data->metadata = std::move(r.metadata);
  result.mesh = mesh_object(std::move(data));
  result.report = to_python(r.report_json);
  for (const auto& f : r.report_json["files"]) result.files.push_back(f.get<std::string>());
  result.files.push_back(r.report.string());
  return result;
}

}  // namespace

void register_case(py::module_& m) {
  py::class_<Case, std::shared_ptr<Case>> c(m, "Case", R"(A case: geometry, mesh settings, zoom windows.

hymesh.read_case(path) reads a case.toml; Case.from_toml(text, folder) parses settings given as
text (paths relative to folder); add_body and set_outer_loop give loops as (N, 2) arrays.)");
  c.def_static("from_toml",
               [](const std::string& text, const py::object& folder) {
                 return std::make_shared<Case>(parse_case_settings(text, to_path(folder) / "case.toml"));
               },
               py::arg("text"), py::arg("folder") = ".", "a case from the text of a case.toml (schema: cases/README.md); the bodies may come later (add_body)");
  c.def_property("name", [](const Case& x) { return x.name; }, [](Case& x, const std::string& n) { x.name = n; });
  c.def_property_readonly("file", [](const Case& x) { return x.file.string(); });
  c.def_property_readonly("bodies", &bodies, "the bodies' settings (a copy)");
  c.def("add_body", &add_body, py::arg("points"), py::arg("name"), py::arg("boundary") = "wall",
        py::arg("first_height") = 0.0, py::arg("growth") = 0.2, py::arg("scale") = 1.0, py::arg("rotation_deg") = 0.0,
        py::arg("translation") = std::array<double, 2>{0.0, 0.0}, py::arg("segment_names") = std::vector<std::string>{},
        "a body from an (N, 2) array of its loop's points (closed implicitly), placed as a [[body]] is; "
        "segment_names (one per point) name each segment's marker, else `boundary`");
  c.def("set_outer_loop", &set_outer_loop, py::arg("points"), py::arg("boundary") = "farfield",
        py::arg("segment_names") = std::vector<std::string>{},
        "the outer boundary from an (N, 2) array, as an [outer] of type file");
  c.def("__repr__", [](const Case& x) { return fmt::format("<hymesh.Case '{}', {} bodies>", x.name, x.bodies.size()); });
  m.def("read_case", [](const py::object& p) { return std::make_shared<Case>(read_case(to_path(p))); }, py::arg("path"),
        "a case folder (its case.toml) or a .toml file");

  py::class_<MeshResult>(m, "MeshResult", "what mesh_case made: the mesh, the report (a dict), the files written")
      .def_readonly("mesh", &MeshResult::mesh)
      .def_readonly("report", &MeshResult::report)
      .def_readonly("files", &MeshResult::files);
  m.def("mesh_case", &run_mesh_case, py::arg("case"), py::arg("out"), py::arg("stage") = "full",
        py::arg("form") = "", py::arg("steiner") = true, py::arg("front_sources") = true, py::arg("pictures") = true,
        py::arg("report_name") = "report.json", py::arg("verbose") = false,
        "mesh a case (a path or a Case) into the folder `out` as `hymesh mesh CASE -o OUT` does: the mesh in "
        "the case's formats, pictures, report.json");
}

}  // namespace hymesh::python
