"""Bad input from Python raises hymesh.InputError (a ValueError) with the library's message."""
import numpy as np
import pytest

import hymesh


def test_bad_mesh_file_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.su2"
    bad.write_text("NDIME= 2\nNPOIN= 3\n0 0\n1 0\n")
    with pytest.raises(hymesh.InputError, match=rf"{bad}:\d+: "):
        hymesh.read_mesh(bad)


def test_unknown_format_and_missing_file(tmp_path):
    with pytest.raises(hymesh.InputError, match="nope.xyz"):
        hymesh.read_mesh(tmp_path / "nope.xyz")
    with pytest.raises(hymesh.InputError, match="missing.h5"):
        hymesh.read_mesh(tmp_path / "missing.h5")


def test_bad_case_key_names_file_and_line(tmp_path):
    (tmp_path / "case.toml").write_text('name = "x"\nnot_a_key = 3\n')
    with pytest.raises(hymesh.InputError, match=r"case.toml:2"):
        hymesh.read_case(tmp_path)
    with pytest.raises(hymesh.InputError, match=r"case.toml:1"):
        hymesh.Case.from_toml("bogus = 1\n", tmp_path)


def test_bad_arrays():
    case = hymesh.Case.from_toml('name = "x"\n')
    with pytest.raises(hymesh.InputError, match="row 1: the point is not finite"):
        case.add_body(np.array([[0, 0], [np.nan, 0], [1, 1]]), name="b")
    with pytest.raises(hymesh.InputError, match=r"shape \(N, 2\)"):
        case.add_body(np.zeros((4, 3)), name="b")
    with pytest.raises(hymesh.InputError, match="node 9 is not a point"):
        hymesh.Mesh(np.zeros((3, 2)), [0, 3], [0, 1, 9])
    with pytest.raises(ValueError, match="area_tolerance"):
        hymesh.Mesh(np.array([[0, 0], [1, 0], [0, 1]], float), [0, 3], [0, 1, 2]).quality(area_tolerance=-1)


def test_self_intersecting_body_is_refused(tmp_path):
    case = hymesh.Case.from_toml('name = "x"\nchord = 1.0\n')
    bowtie = np.array([[0, 0], [1, 1], [1, 0], [0, 1]], float)
    case.add_body(bowtie, name="bowtie")
    with pytest.raises(hymesh.InputError, match="bowtie"):
        hymesh.mesh_case(case, tmp_path / "out", pictures=False)


def test_bad_solve_and_adapt_input(tmp_path, source):
    with pytest.raises(hymesh.InputError, match="--preconditioner|preconditioner"):
        hymesh.solve(source / "cases/ramp30", tmp_path / "s", preconditioner="nonsense", iterations=1)
    with pytest.raises(hymesh.InputError, match="TABLE.KEY"):
        hymesh.adapt(source / "cases/ramp30", tmp_path / "a", overrides={"cycles": 2})
    with pytest.raises(hymesh.InputError, match=r"overrides\['adapt.cycles'\]"):
        hymesh.adapt(source / "cases/ramp30", tmp_path / "a", overrides={"adapt.cycles": -1})


def test_output_folder_checked_before_any_work(tmp_path, source):
    taken = tmp_path / "a_file"
    taken.write_text("")
    for call in (lambda: hymesh.mesh_case(source / "cases/ramp30", taken),
                 lambda: hymesh.solve(source / "cases/ramp30", taken, iterations=1),
                 lambda: hymesh.adapt(source / "cases/ramp30", taken / "sub", cycles=1)):
        with pytest.raises(hymesh.InputError, match=f"output folder '{taken}.*': (it exists and is not a folder|"
                                                    "it cannot be made)"):
            call()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]
