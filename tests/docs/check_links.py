#!/usr/bin/python3
"""Every link and every repository path the documents name must exist.

Usage: /usr/bin/python3 tests/docs/check_links.py [SOURCE_DIR]   (default: the checkout holding
this file). Registered in ctest as `docs_links` (label docs).

Documents: README.md, CHANGELOG.md, docs/**/*.md, cases/README.md, cases/*/README.md,
tests/data/README.md. In each it checks
  - Markdown links and images, [text](target) and ![alt](target): a relative target (the
    #fragment dropped) must exist relative to the document; http(s), mailto and pure #anchors are
    not checked;
  - repository paths in `backticks` and in indented code blocks: every word that starts with one
    of the project's top-level folders (adapt/ app/ cases/ cmake/ docs/ mesher/ python/ scripts/
    solver/ tests/) or with ./ or ../ (relative to the document) must exist. Words with a placeholder are
    skipped: <...>, {...}, *, $, "...", or a path part in capitals without a dot (NAME, DIR, CASE,
    K) or ending in -K or -N (cycle-K).
Prints each broken reference as FILE:LINE: what, and exits 1 if there is any.
"""
import glob
import os
import re
import sys

TOP = ("adapt/", "app/", "cases/", "cmake/", "docs/", "mesher/", "python/", "scripts/", "solver/", "tests/")
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
CODE = re.compile(r"`([^`]+)`")


def documents(root):
    names = ["README.md", "CHANGELOG.md", "cases/README.md", "tests/data/README.md"]
    names += glob.glob("docs/**/*.md", root_dir=root, recursive=True)
    names += glob.glob("cases/*/README.md", root_dir=root)
    return sorted({n for n in names if os.path.isfile(os.path.join(root, n))})


def placeholder(word):
    if any(c in word for c in "<>{}*$") or "..." in word:
        return True
    for part in word.strip("/").split("/"):
        if part in (".", ".."):
            continue
        if re.fullmatch(r"[A-Z][A-Z0-9_]*", part) or re.search(r"-[A-Z]$", part):
            return True
    return False


def path_words(text):
    """Words of a code span or code line that name a repository path."""
    for word in text.split():
        word = word.strip("\"'()[],;:")
        if "=" in word:  # KEY=path arguments
            word = word.split("=", 1)[1]
        if word.startswith(TOP) or word.startswith(("./", "../")):
            yield word.rstrip(".")


def check(root, name):
    errors = []
    here = os.path.dirname(os.path.join(root, name))
    in_fence = False
    for number, line in enumerate(open(os.path.join(root, name), encoding="utf-8"), 1):
        if line.lstrip().startswith("```"):
            in_fence = not in_fence
            continue
        where = f"{name}:{number}"
        for target in LINK.findall(line):
            if re.match(r"[a-z]+:", target) or target.startswith("#"):
                continue
            path = target.split("#", 1)[0]
            if not os.path.exists(os.path.join(here, path)):
                errors.append(f"{where}: link to {target}, which does not exist")
        spans = CODE.findall(line)
        if in_fence or line.startswith("    "):
            spans.append(line)
        for span in spans:
            for word in path_words(span):
                if placeholder(word):
                    continue
                base = here if word.startswith(("./", "../")) else root
                if not os.path.exists(os.path.join(base, word)):
                    errors.append(f"{where}: path {word}, which does not exist")
    return errors


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    docs = documents(root)
    errors = [e for name in docs for e in check(root, name)]
    for e in errors:
        print(e)
    print(f"check_links: {len(docs)} documents, {len(errors)} broken references")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
