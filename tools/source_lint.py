#!/usr/bin/env python3
"""The lint that neither clang-format nor the clang-tidy set catches, over the C++ sources of
host/, engine/, tests/ and bench/ (the ctest test `source_lint` runs it):

- a line over 100 columns (clang-format leaves some: long string literals, URLs in comments);
- an empty namespace (`namespace {}`), which says nothing;
- a named namespace closed and opened again at file level (one block per file says where the
  file's code lives; anonymous namespaces may come and go beside the code that uses them);
- a GCC vector extension (`__attribute__((vector_size(...)))`): not ISO C++ and not portable to
  every compiler; engine/cpu/sequence_search.cpp shows the portable form (SSE2/NEON intrinsics
  with a plain fallback).

Usage: source_lint.py SOURCE_DIR. Prints one line per finding (file:line: what) and exits 1 if
there is any."""
import pathlib
import re
import sys

ROOTS = ("host", "engine", "tests", "bench")
EMPTY_NAMESPACE = re.compile(r"^\s*namespace(\s+[\w:]+)?\s*\{\s*\}")
OPEN = re.compile(r"^namespace(\s+[\w:]+)?\s*\{\s*(//.*)?$")
CLOSE = re.compile(r"^\}\s*//\s*namespace(\s+[\w:]+)?\s*$")
VECTOR_EXTENSION = re.compile(r"__attribute__\s*\(\(\s*vector_size")


def lint(path, rel):
    findings = []
    closed = set()  # file-level namespaces closed so far
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        where = f"{rel}:{number}"
        if len(line) > 100:
            findings.append(f"{where}: {len(line)} columns (at most 100)")
        if EMPTY_NAMESPACE.match(line):
            findings.append(f"{where}: empty namespace")
        if VECTOR_EXTENSION.search(line):
            findings.append(f"{where}: GCC vector extension (vector_size): not portable")
        opened = OPEN.match(line)
        if opened and opened.group(1):
            name = opened.group(1).strip()
            if name in closed:
                findings.append(f"{where}: namespace {name} reopened (one block per file)")
        ended = CLOSE.match(line)
        if ended and ended.group(1):
            closed.add(ended.group(1).strip())
    return findings


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = pathlib.Path(sys.argv[1])
    findings = []
    for top in ROOTS:
        for path in sorted((root / top).rglob("*")):
            if path.suffix in (".cpp", ".hpp") and path.is_file():
                findings += lint(path, path.relative_to(root))
    for f in findings:
        print(f)
    if findings:
        print(f"source_lint: {len(findings)} finding(s)")
        return 1
    print("source_lint: clean")
    return 0


if __name__ == "__main__":
    sys.exit(main())
