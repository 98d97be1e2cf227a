#!/usr/bin/env python3
"""Lists the C++ functions whose body is longer than a limit (default 60 lines).

  tools/long_functions.py [--limit N] DIR_OR_FILE...

Functions and their end lines come from universal-ctags (Debian: universal-ctags); a body's lines
are those strictly between the line with its opening brace and the line with its closing one
(blank and comment lines included). Prints `lines path:first-last name`, longest first; a line
`// long: ...` starting the comment just above a function (above its template line, if any)
marks it as long on purpose and is printed after it.
"""
import argparse
import json
import subprocess
import sys


def functions(paths):
    out = subprocess.run(
        ["ctags", "--languages=C++", "--kinds-C++=f", "--fields=+ne", "--output-format=json",
         "--extras=-F", "-R", "-o", "-", *paths],
        check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        tag = json.loads(line)
        if tag.get("_type") == "tag" and "end" in tag:
            yield tag


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--limit", type=int, default=60)
    parser.add_argument("paths", nargs="+")
    args = parser.parse_args()
    rows = []
    cache = {}
    for tag in functions(args.paths):
        path, first, last = tag["path"], tag["line"], tag["end"]
        lines = cache.setdefault(path, open(path, encoding="utf-8").read().splitlines())
        brace = first
        while brace <= last and "{" not in lines[brace - 1]:
            brace += 1
        body = last - brace - 1
        if body <= args.limit:
            continue
        above = first - 2
        while above >= 0 and lines[above].lstrip().startswith("template"):
            above -= 1
        note = ""
        while above >= 0 and lines[above].lstrip().startswith("//"):  # the comment block above
            if lines[above].lstrip().startswith("// long:"):
                note = lines[above].strip()
            above -= 1
        name = tag.get("scope", "") + ("::" if "scope" in tag else "") + tag["name"]
        rows.append((body, f"{path}:{first}-{last}", name, note))
    for body, where, name, note in sorted(rows, reverse=True):
        print(f"{body:4d} {where} {name}" + (f"  [{note}]" if note else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
