"""Writing a study's tables into its document, between <!-- PREFIX NAME begin/end --> marks."""
import pathlib
import sys


def write_between_marks(doc: pathlib.Path, prefix: str, tables: dict):
    """Replaces the text between each table's marks; a table whose marks are missing is reported
    on stderr and not written."""
    s = doc.read_text()
    for name, text in tables.items():
        a, b = f"<!-- {prefix} {name} begin -->", f"<!-- {prefix} {name} end -->"
        if a not in s or b not in s:
            print(f"{doc}: no {a} ... {b} marks; table not written there", file=sys.stderr)
            continue
        s = s[: s.index(a) + len(a)] + "\n" + text + "\n" + s[s.index(b):]
    doc.write_text(s)
