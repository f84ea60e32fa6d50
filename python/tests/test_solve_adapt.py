"""Solving and adapting from Python give the program's cells and forces."""
import numpy as np
import pytest

import hymesh
from conftest import read_json, run_program

# Few iterations: the comparison is of the same arithmetic, not of converged figures. One thread
# in both, so that the reductions add in the same order.
ITERATIONS = 4
SAME_KEYS = ("cells", "faces", "cl", "cd", "cm", "iterations", "residual_initial", "residual_final",
             "residual_drop_orders", "converged", "linear_iterations", "mach", "alpha_deg", "flux", "order")


@pytest.fixture(scope="module")
def ramp_solves(tmp_path_factory, source):
    root = tmp_path_factory.mktemp("solve")
    case = source / "cases/ramp30"
    # Exit 3: not converged in so few iterations, as asked.
    run_program("solve", case, "-o", root / "program", "--iterations", ITERATIONS, "--threads", 1,
                "--no-plots", "--quiet", ok=(0, 3))
    solution = hymesh.solve(case, root / "python", iterations=ITERATIONS, threads=1, plots=False)
    return root, case, solution


def test_solve_gives_the_programs_report(ramp_solves):
    root, _, s = ramp_solves
    program = read_json(root / "program/report.json")
    for key in SAME_KEYS:
        assert s.report[key] == program[key], key
    assert (s.cl, s.cd, s.cm) == (program["cl"], program["cd"], program["cm"])
    assert s.iterations == ITERATIONS and not s.converged and not s.diverged
    assert read_json(root / "python/report.json") == s.report


def test_solution_fields_are_the_programs(ramp_solves):
    root, _, s = ramp_solves
    program = hymesh.read_mesh(root / "program/solution.h5")
    assert np.array_equal(s.state, program.fields["conserved"])
    assert np.array_equal(s.fields["mach"], program.fields["mach"])
    assert sorted(s.fields) == sorted(program.fields)
    assert np.shares_memory(s.state, s.state) and s.state.base is s
    history = np.genfromtxt(root / "program/residual.csv", delimiter=",", names=True)
    for column in ("iteration", "residual", "cl", "cd"):
        # The CSV holds 10 significant digits.
        assert np.allclose(s.history[column], history[column], rtol=1e-9, atol=1e-15), column
    assert s.history["residual"][0] == s.report["residual_initial"]


def test_solve_on_a_mesh_from_python(ramp_solves, tmp_path):
    _, case, s = ramp_solves
    again = hymesh.solve(case, tmp_path, mesh=s.mesh, iterations=ITERATIONS, threads=1, plots=False)
    assert (again.cl, again.cd, again.cm) == (s.cl, s.cd, s.cm)
    assert again.report["mesh"] == "a hymesh.Mesh from Python"


def test_two_cycle_adaptation_gives_the_programs_cycles(tmp_path, source):
    case = source / "cases/ramp30"
    run_program("adapt", case, "-o", tmp_path / "program", "--cycles", 2, "--iterations", 10, "--threads", 1,
                "--no-pictures", "--quiet", ok=(0, 3))
    report = hymesh.adapt(case, tmp_path / "python", cycles=2, iterations=10, threads=1, pictures=False)
    program = read_json(tmp_path / "program/report.json")
    assert len(report["cycles"]) == len(program["cycles"]) == 2
    for mine, theirs in zip(report["cycles"], program["cycles"]):
        for key in ("cycle", "cells", "cl", "cd", "cm"):
            assert mine[key] == theirs[key], key
    for k in (0, 1):
        same = hymesh.read_mesh(tmp_path / f"python/cycle-{k}/mesh.h5")
        theirs = hymesh.read_mesh(tmp_path / f"program/cycle-{k}/mesh.h5")
        assert np.array_equal(same.points, theirs.points)
        assert np.array_equal(same.cell_nodes, theirs.cell_nodes)
