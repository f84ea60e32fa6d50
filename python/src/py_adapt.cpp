// hymesh.adapt: the adaptation loop as `hymesh adapt` runs it (adapt_run.hpp), its report.json as
// a dict.
#include <omp.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "hymesh/adapt_run.hpp"
#include "hymesh/error.hpp"
#include "hymesh/output_folder.hpp"
#include "hymesh/steady_solver.hpp"

namespace hymesh::python {

namespace {

// {"table.key": value} as the files' keys set from outside (case_override.hpp), typed by the
// Python value; `origin` in messages is the Python name.
std::vector<CaseOverride> overrides_of(const py::dict& d) {
  std::vector<CaseOverride> o;
  for (const auto& [k, v] : d) {
    const std::string name = py::str(k);
    const auto dot = name.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == name.size())
      throw InputError(name, "an override is named TABLE.KEY, e.g. \"adapt.cycles\"");
    const std::string table = name.substr(0, dot), key = name.substr(dot + 1), origin = "overrides['" + name + "']";
    if (py::isinstance<py::bool_>(v))
      o.push_back(CaseOverride::boolean(table, key, v.cast<bool>(), origin));
    else if (py::isinstance<py::int_>(v))
      o.push_back(CaseOverride::integer(table, key, v.cast<long long>(), origin));
    else if (py::isinstance<py::float_>(v))
      o.push_back(CaseOverride::number(table, key, v.cast<double>(), origin));
    else if (py::isinstance<py::str>(v))
      o.push_back(CaseOverride::string(table, key, v.cast<std::string>(), origin));
    else if (py::isinstance<py::sequence>(v))
      o.push_back(CaseOverride::numbers(table, key, v.cast<std::vector<double>>(), origin));
    else
      throw InputError(origin, "a bool, number, string or list of numbers");
  }
  return o;
}

py::object run_adapt(const py::object& case_path, const py::object& out, const py::object& flow,
                     std::optional<int> cycles, std::optional<int> iterations,
                     std::optional<std::vector<double>> complexities, std::vector<int> uniform,
                     const py::dict& overrides, bool pictures, int threads, bool verbose) {
  check_output_folder(to_path(out));
  py::dict all;
  if (cycles) all["adapt.cycles"] = *cycles;
  if (iterations) all["flow.iterations"] = *iterations;
  if (complexities) all["adapt.complexities"] = *complexities;
  for (const auto& [k, v] : overrides) all[k] = v;
  AdaptCaseSource source{to_path(case_path), flow.is_none() ? std::filesystem::path() : to_path(flow),
                         overrides_of(all), !uniform.empty()};
  AdaptRunOptions run;
  run.out = to_path(out);
  run.plan.uniform_levels = std::move(uniform);
  run.pictures = pictures;
  const auto sink = line_sink(verbose);
  run.on_line = [sink](const std::string& line) { sink(line); };
  if (threads > 0) omp_set_num_threads(threads);
  try {
    run_adapt_files(source, run);
  } catch (const NotConvergedError&) {
    // The report is written and says which cycles did not converge; the caller reads it there.
  }
  return read_report(run.out / "report.json");
}

}  // namespace

void register_adapt(py::module_& m) {
  m.def("adapt", &run_adapt, py::arg("case"), py::arg("out"), py::arg("flow") = py::none(),
        py::arg("cycles") = py::none(), py::arg("iterations") = py::none(), py::arg("complexities") = py::none(),
        py::arg("uniform") = std::vector<int>{}, py::arg("overrides") = py::dict(), py::arg("pictures") = true,
        py::arg("threads") = 0, py::arg("verbose") = false,
        "run the adaptation loop as `hymesh adapt CASE -o OUT` does (cycles -> [adapt] cycles, iterations -> "
        "[flow] iterations, complexities -> [adapt] complexities, overrides {'TABLE.KEY': value} any other "
        "key; uniform as --uniform); returns OUT/report.json as a dict. A cycle that did not converge is in "
        "the report, not raised; a diverged one raises RuntimeError.");
}

}  // namespace hymesh::python
