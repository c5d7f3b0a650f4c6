#!/usr/bin/env python3
"""Prints the op tables of README.md from the sources, so the README stays accurate.

  python3 scripts/list_ops.py                    print the markdown
  python3 scripts/list_ops.py --update README.md replace the text between
                                                 <!-- ops:begin --> and <!-- ops:end -->
  python3 scripts/list_ops.py --check README.md  exit 1 if that text is stale

Registered ops come from each layer's ops.def (include/geograd/ops/ops.def first,
then include/geograd/*/ops.def; their "// header.h" comment lines name the header
of the ops below them), each of which tests/ops/gradcheck_test.cpp must gather.
For each op struct the script reads,
from the header that defines it, the registry name, the shape comment above the
struct and the public functions whose inline body uses it. Every other public
function returning a Tensor in those headers (declared outside namespace ops) is
listed as a composite, with the comment above it.
"""
import argparse
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
INCLUDE = ROOT / "include" / "geograd"
# ops/ first, then the upper layers' lists by folder name
OPS_DEFS = sorted(INCLUDE.glob("*/ops.def"), key=lambda p: (p.parent.name != "ops", p.parent.name))
GRADCHECK_TEST = ROOT / "tests" / "ops" / "gradcheck_test.cpp"
BEGIN, END = "<!-- ops:begin -->", "<!-- ops:end -->"

FUNC_RE = re.compile(r"^\s*(?:inline\s+)?(?:geograd::)?Tensor\s+(\w+)\s*\(")


def def_names():
    return [p.relative_to(ROOT / "include").as_posix() for p in OPS_DEFS]


def read_registry():
    """[(header section, struct name)] in the order of OPS_DEFS and their lines."""
    gathered = GRADCHECK_TEST.read_text()
    entries = []
    for path, name in zip(OPS_DEFS, def_names()):
        if '#include "%s"' % name not in gathered:
            sys.exit("list_ops.py: %s is not gathered by %s" % (name, GRADCHECK_TEST.relative_to(ROOT)))
        section = "?"
        for line in path.read_text().splitlines():
            line = line.strip()
            m = re.fullmatch(r"GEOGRAD_OP\((\w+)\)", line)
            if m:
                entries.append((section, m.group(1)))
            elif re.fullmatch(r"//\s*[\w/.]+", line):
                section = line[2:].strip()
    return entries


def strip_code(line):
    """The line without // comments and string literals (for brace counting)."""
    line = re.sub(r'"(?:\\.|[^"\\])*"', '""', line)
    return line.split("//", 1)[0]


def comment_above(lines, i):
    """The // comment block directly above line i, joined into one line."""
    out = []
    j = i - 1
    while j >= 0 and lines[j].strip().startswith("//"):
        text = lines[j].strip()[2:].strip()
        if not text.startswith("---"):  # section dividers are not about this line
            out.insert(0, text)
        j -= 1
    return re.sub(r"\s+", " ", " ".join(out))


def without_empty_braces(code):
    """`{}` (a default argument such as `then = {}`) neither opens nor closes a body."""
    return re.sub(r"\{\s*\}", "", code)


def block_end(lines, i):
    """Index of the line closing the brace block that opens on or after line i;
    i itself for a declaration ending in ';' before any brace."""
    depth, opened = 0, False
    for j in range(i, len(lines)):
        code = without_empty_braces(strip_code(lines[j]))
        for ch in code:
            if ch == "{":
                depth, opened = depth + 1, True
            elif ch == "}":
                depth -= 1
        if opened and depth <= 0:
            return j
        if not opened and ";" in code:
            return j
    return len(lines) - 1


def parse_header(path, registry_structs):
    """(structs: {struct: (op name, comment)}, functions: [(fn, comment, structs used)]).
    A function only declared here has no body to look into: its `used` is None."""
    lines = path.read_text().splitlines()
    structs, functions = {}, []
    depth, ops_depth = 0, None  # brace depth, and the depth inside `namespace ops`
    i = 0
    while i < len(lines):
        line = lines[i]
        code = strip_code(line)
        if re.match(r"\s*namespace\s+ops\s*\{", code):
            ops_depth = depth + 1
        m = re.match(r"\s*struct\s+(\w+)\b", code)
        if m and m.group(1) in registry_structs and not code.rstrip().endswith(";"):
            end = block_end(lines, i)
            body = "\n".join(lines[i:end + 1])
            name = re.search(r'name\s*=\s*"([^"]+)"', body)
            structs[m.group(1)] = (name.group(1) if name else "?", comment_above(lines, i))
        f = FUNC_RE.match(code)
        if f and (ops_depth is None or depth < ops_depth):
            end = block_end(lines, i)
            body = "\n".join(lines[i:end + 1])
            declared_only = "{" not in without_empty_braces(strip_code(body))
            used = None if declared_only else uses(body, registry_structs)
            functions.append((f.group(1), comment_above(lines, i), used))
            for ln in lines[i:end + 1]:
                for ch in strip_code(ln):
                    depth += (ch == "{") - (ch == "}")
            i = end + 1
            continue
        for ch in code:
            depth += (ch == "{") - (ch == "}")
        if ops_depth is not None and depth < ops_depth:
            ops_depth = None
        i += 1
    return structs, functions


def uses(body, registry_structs):
    """The registered op structs a function body constructs (`ops::T{}`, `T op;`)."""
    return [s for s in registry_structs if re.search(r"\b(?:ops::)?%s\s*(?:\{|\b\s+\w+\s*;)" % s, body)]


def source_definitions(registry_structs):
    """{function name: structs used} over the out-of-line definitions in src/."""
    defs = {}
    for path in sorted((ROOT / "src").rglob("*.cpp")):
        lines = path.read_text().splitlines()
        for i, line in enumerate(lines):
            f = FUNC_RE.match(strip_code(line))
            if f:
                body = "\n".join(lines[i:block_end(lines, i) + 1])
                defs.setdefault(f.group(1), set()).update(uses(body, registry_structs))
    return defs


def headers():
    return sorted(p for p in INCLUDE.rglob("*.h"))


def md_escape(text):
    return text.replace("|", "\\|")


def render():
    registry = read_registry()
    wanted = {s for _, s in registry}
    found, funcs_by_header = {}, {}
    for h in headers():
        structs, functions = parse_header(h, wanted)
        rel = h.relative_to(ROOT / "include").as_posix()
        for s, info in structs.items():
            found.setdefault(s, (rel, *info))
        funcs_by_header[rel] = functions
    defined_in_src = source_definitions(wanted)
    for header, functions in funcs_by_header.items():
        funcs_by_header[header] = [(fn, comment, sorted(defined_in_src.get(fn, ())) if used is None else used)
                                   for fn, comment, used in functions]
    missing = sorted(wanted - set(found))
    if missing:
        sys.exit("list_ops.py: ops.def lists structs with no definition under include/: " + ", ".join(missing))

    out = ["Registered differentiable ops (%d, from each layer's ops.def: %s; each has a"
           " forward, a backward and a gradcheck case):" % (len(registry), ", ".join("`include/%s`" % n for n in def_names())),
           "",
           "| header | op | functions | shapes / notes |", "| --- | --- | --- | --- |"]
    for _, s in registry:
        header, name, comment = found[s]
        fns = sorted({fn for fn, _, used in funcs_by_header.get(header, []) if s in used})
        out.append("| `%s` | `%s` | %s | %s |" % (header.split("/", 1)[1], name,
                                                  ", ".join("`%s`" % f for f in fns) or "-", md_escape(comment)))
    # every header of the ops folder, and any other header defining a registered op
    op_headers = sorted({found[s][0] for _, s in registry} |
                        {h for h in funcs_by_header if h.startswith("geograd/ops/")})
    rows = []
    for header in op_headers:
        for fn, comment, used in funcs_by_header[header]:
            if not used:
                rows.append("| `%s` | `%s` | %s |" % (header.split("/", 1)[1], fn, md_escape(comment) or "-"))
    if rows:
        out += ["", "Composites and helpers in the same headers (no backward of their own; differentiable"
                " through the ops they call unless the note says otherwise):", "",
                "| header | function | notes |", "| --- | --- | --- |"] + rows
    return "\n".join(out) + "\n"


def replace_block(text, table):
    if BEGIN not in text or END not in text:
        sys.exit("list_ops.py: markers %s ... %s not found" % (BEGIN, END))
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return head + BEGIN + "\n" + table + END + tail


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--update", metavar="README")
    g.add_argument("--check", metavar="README")
    a = ap.parse_args()
    table = render()
    if not (a.update or a.check):
        sys.stdout.write(table)
        return 0
    path = pathlib.Path(a.update or a.check)
    text = path.read_text()
    new = replace_block(text, table)
    if a.update:
        path.write_text(new)
        return 0
    if new != text:
        print("%s: op table is stale; run python3 scripts/list_ops.py --update %s" % (path, path), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
