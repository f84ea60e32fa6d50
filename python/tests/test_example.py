"""The example of docs/python.md runs, from a folder that sees the project's cases and data."""
import os
import re
import subprocess
import sys

import hymesh


def test_the_documents_example_runs(tmp_path, source):
    text = (source / "docs/python.md").read_text()
    example = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    (tmp_path / "cases").symlink_to(source / "cases")
    (tmp_path / "tests").symlink_to(source / "tests")
    (tmp_path / "example.py").write_text(example)
    # One OpenMP thread: on a busy machine a second one mostly waits at the solver's barriers.
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.abspath(hymesh.__file__)), OMP_NUM_THREADS="1")
    p = subprocess.run([sys.executable, "example.py"], cwd=tmp_path, capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    printed = re.search(r"It prints[^\n]*\n\n((?:    .*\n)+)", text).group(1)
    # The forces and cell counts the document shows are what it prints.
    assert p.stdout.split("\n")[:4] == [line[4:] for line in printed.rstrip("\n").split("\n")]
