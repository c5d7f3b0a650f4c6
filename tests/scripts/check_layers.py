#!/usr/bin/env python3
"""Checks the layer rule of README.md's Layout section: each folder of the library
(include/geograd/<layer>/, src/<layer>/) includes only its own headers and those of
the layers listed below it there. apps/, tests/, bench/ and examples/ sit above
every layer. CGAL's headers (<CGAL/...>, but for the macros of version.h) are included in src/recon/cgal/ alone, the
files compiled with CGAL's flags (see CMakeLists.txt). Reads `#include "geograd/..."` and relative includes ("../ops/x.h");
prints file:line and the offending arrow for each include pointing up the order.

  python3 tests/scripts/check_layers.py [ROOT]   (default: this checkout)

Run by ctest (scripts.layer_rule).
"""
import pathlib
import re
import sys

ABOVE_ALL = ("apps", "tests", "bench", "examples")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
CGAL_INCLUDE_RE = re.compile(r'^\s*#\s*include\s*<CGAL/(?!version\.h>)')  # version.h: macros only
CGAL_FOLDER = ("src", "recon", "cgal")
SOURCE_SUFFIXES = (".h", ".hpp", ".cpp", ".def")


def read_layers(readme):
    """The layer folders of the Layout block, top first: the entries indented under
    `include/geograd/`."""
    text = readme.read_text()
    section = text.split("## Layout", 1)
    if len(section) < 2 or "```" not in section[1]:
        sys.exit("check_layers.py: %s has no Layout section with a folder block" % readme)
    block = section[1].split("```")[1]
    layers = re.findall(r"^  ([a-z_]+)/\s", block, re.M)
    if not layers:
        sys.exit("check_layers.py: no layer folders found in the Layout block of %s" % readme)
    return layers


def layer_of(path, root):
    """The layer a file under ROOT belongs to (its folder below include/geograd/ or
    src/), one of ABOVE_ALL, or None for anything else."""
    parts = path.relative_to(root).parts
    if parts[:2] == ("include", "geograd") and len(parts) > 3:
        return parts[2]
    if parts[0] == "src" and len(parts) > 2:
        return parts[1]
    if parts[0] in ABOVE_ALL:
        return parts[0]
    return None


def target_of(include, source, root):
    """The file an include names, or None for one outside the checkout's own code."""
    if include.startswith("geograd/"):
        return root / "include" / include
    target = (source.parent / include).resolve()
    return target if target.is_relative_to(root) else None


def violations(root):
    root = root.resolve()
    layers = read_layers(root / "README.md")
    rank = {name: i for i, name in enumerate(layers)}
    rank.update({name: -1 for name in ABOVE_ALL})
    found = []
    for top in (root / "include", root / "src"):
        for source in sorted(p for p in top.rglob("*") if p.suffix in SOURCE_SUFFIXES):
            here = layer_of(source, root)
            rel = source.relative_to(root)
            if here not in rank:
                folder = here or rel.parent.as_posix()
                found.append("%s: folder '%s' is not a layer of README.md's Layout" % (rel, folder))
                continue
            for n, line in enumerate(source.read_text().splitlines(), 1):
                if CGAL_INCLUDE_RE.match(line) and rel.parts[:3] != CGAL_FOLDER:
                    found.append("%s:%d: includes CGAL outside %s/" % (rel, n, "/".join(CGAL_FOLDER)))
                m = INCLUDE_RE.match(line)
                target = m and target_of(m.group(1), source, root)
                if not target:
                    continue
                there = layer_of(target, root)
                if there is None or there == here:
                    continue
                if there not in rank or rank[there] < rank[here]:
                    found.append("%s:%d: %s -> %s (\"%s\" is above %s)" % (rel, n, here, there, m.group(1), here))
    return found


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2])
    found = violations(root)
    for v in found:
        print(v)
    if found:
        print("check_layers.py: %d include(s) break the layer rule of README.md (section Layout)"
              " or the CGAL rule" % len(found),
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
