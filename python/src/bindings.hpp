#pragma once
// The parts of the Python module `hymesh`, one file each: meshes and their arrays (py_mesh.cpp),
// cases and meshing (py_case.cpp), the solver (py_solve.cpp), the adaptation loop
// (py_adapt.cpp), and what they share here.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "hymesh/mesh.hpp"

namespace hymesh::python {

namespace py = pybind11;

// A report as Python objects: objects become dicts, arrays lists, null None.
py::object to_python(const nlohmann::json& j);
// The JSON file a command wrote, as Python objects.
py::object read_report(const std::filesystem::path& file);

// A numpy array over memory that `owner` keeps alive: no copy, and the array's base is `owner`,
// so the C++ object lives as long as any view of it. Read-only unless `writable`.
template <class T>
py::array view(const py::object& owner, const T* data, std::vector<py::ssize_t> shape,
               std::vector<py::ssize_t> strides, bool writable) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  if (!writable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

// The Python Mesh object of a MeshData the module made (meshing, reading, solving).
py::object mesh_object(std::shared_ptr<MeshData> data);
// The cell fields of `data` as views owned by `owner`: name -> (cells,) or (cells, components).
py::dict field_views(const py::object& owner, const MeshData& data, bool writable);

// Where a long call's lines go: Python's print when `verbose`, else nowhere.
std::function<void(std::string_view)> line_sink(bool verbose);

// A path argument: str or os.PathLike.
std::filesystem::path to_path(const py::handle& h);

void register_mesh(py::module_& m);
void register_case(py::module_& m);
void register_solve(py::module_& m);
void register_adapt(py::module_& m);

}  // namespace hymesh::python
