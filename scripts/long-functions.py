#!/usr/bin/env python3
"""Lists the functions longer than a limit (default 100 lines) in the given
folders (default: src, input, kiosk and bench, whose mains are read as often
as the product's; shaders/ is GLSL). A function is a definition starting in
column 0 whose body opens with '{' at a line end and ends with '}' alone in
column 0, the project's style; one-line definitions are skipped.

    scripts/long-functions.py [--limit N] [FOLDER...]
"""
import argparse
import pathlib
import re
import sys

SIGNATURE = re.compile(r"^[A-Za-z_].*\(")
NOT_FUNCTIONS = ("namespace", "struct", "class", "enum", "#", "using", "template", "static_assert", "typedef")


def long_functions(path, limit):
    lines = path.read_text(errors="replace").split("\n")
    start, name = None, ""
    for i, line in enumerate(lines):
        if start is None:
            if not SIGNATURE.match(line) or line.startswith(NOT_FUNCTIONS):
                continue
            # The signature may run over a few lines, up to the '{' of the body.
            for j in range(i, min(i + 6, len(lines))):
                end = lines[j].rstrip()
                if end.endswith(";") or end.endswith("}") or end.endswith("= {"):
                    break
                if end.endswith("{"):
                    start, name = i, line.strip()
                    break
        elif line.rstrip() == "}":
            if i - start + 1 > limit:
                yield i - start + 1, start + 1, name
            start = None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--limit", type=int, default=100)
    parser.add_argument("folders", nargs="*", default=["src", "input", "kiosk", "bench"])
    args = parser.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    found = []
    for folder in args.folders:
        for path in sorted((root / folder).rglob("*")):
            if path.suffix in (".cpp", ".h"):
                for n, line, name in long_functions(path, args.limit):
                    found.append((n, f"{path.relative_to(root)}:{line}", name[:100]))
    for n, where, name in sorted(found, reverse=True):
        print(f"{n:5d} {where} {name}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
