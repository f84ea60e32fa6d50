// The Python module `hymesh`: the libraries' meshes, cases, solver and adaptation loop, with
// numpy views (no copies) of the meshes' points, cells and boundary and of the solutions' fields,
// and every report as the dict of the JSON the program writes. docs/python.md shows its use.
#include <fstream>
#include <iterator>

#include "bindings.hpp"
#include "hymesh/error.hpp"
#include "hymesh/steady_solver.hpp"

namespace hymesh::python {

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
    case nlohmann::json::value_t::discarded: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::binary: return py::bytes(std::string(j.get_binary().begin(), j.get_binary().end()));
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& x : j) l.append(to_python(x));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
  }
  return py::none();
}

py::object read_report(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "cannot open the report");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw InputError(file.string(), "the report is not JSON");
  return to_python(j);
}

std::function<void(std::string_view)> line_sink(bool verbose) {
  if (!verbose) return [](std::string_view) {};
  return [](std::string_view line) { py::print(std::string(line), py::arg("flush") = true); };
}

std::filesystem::path to_path(const py::handle& h) {
  return std::filesystem::path(py::str(py::module_::import("os").attr("fspath")(h)).cast<std::string>());
}

}  // namespace hymesh::python

PYBIND11_MODULE(hymesh, m) {
  namespace hp = hymesh::python;
  namespace py = pybind11;
  m.doc() =
      "hymesh: adaptive hybrid meshes and Euler solutions in 2D. Meshes (read_mesh, Mesh), cases (read_case, "
      "Case, mesh_case), the steady solver (solve) and the adaptation loop (adapt); docs/python.md.";
  // Bad input (a file, a case, a parameter) as the program reports it, "file:line: what is wrong".
  py::register_exception<hymesh::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<hymesh::NotConvergedError>(m, "NotConvergedError", PyExc_RuntimeError);
  hp::register_mesh(m);
  hp::register_case(m);
  hp::register_solve(m);
  hp::register_adapt(m);
}
