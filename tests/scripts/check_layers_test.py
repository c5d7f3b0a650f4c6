"""tests/scripts/check_layers.py on made-up trees: a clean one passes; one with an
include up the order (by name and by relative path), one into apps/ and one from a
folder the README does not list fails, naming each. Run by ctest
(scripts.check_layers)."""
import pathlib
import subprocess
import sys
import tempfile

SCRIPT = pathlib.Path(__file__).resolve().parent / "check_layers.py"

README = """# x

## Layout

Each folder uses only the ones listed below it.

```
include/geograd/ public headers
  top/           the upper layer
  low/           the lower layer, with a note that
                 wraps/: onto a second line
src/             compiled code
```

## Next
"""

CLEAN = {
    "include/geograd/top/a.h": '#include "geograd/low/b.h"\n#include "geograd/top/c.h"\n#include <vector>\n',
    "include/geograd/top/c.h": "",
    "include/geograd/low/b.h": '#include "geograd/low/d.h"\n',
    "include/geograd/low/d.h": "",
    "src/top/a.cpp": '#include "geograd/top/a.h"\n#include "../low/private.h"\n#include "local.h"\n',
    "src/top/local.h": "",
    "src/top/sub/e.cpp": '#include "../local.h"\n',
    "src/low/private.h": "",
    "apps/main.cpp": '#include "geograd/top/a.h"\n',
}

BROKEN = {
    "include/geograd/low/b.h": '#include "geograd/low/d.h"\n#include "geograd/top/c.h"\n',
    "src/low/f.cpp": '// first\n#include "../top/local.h"\n',
    "src/low/g.cpp": '#include "../../apps/main.cpp"\n',
    "src/extra/h.cpp": '#include "geograd/low/d.h"\n',
}


def run(files):
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        (root / "README.md").write_text(README)
        for name, text in files.items():
            path = root / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        r = subprocess.run([sys.executable, str(SCRIPT), d], capture_output=True, text=True)
    return r.returncode, r.stdout.splitlines()


def main():
    code, out = run(CLEAN)
    if code != 0 or out:
        sys.exit("a clean tree failed (exit %d):\n%s" % (code, "\n".join(out)))
    code, out = run({**CLEAN, **BROKEN})
    want = ['include/geograd/low/b.h:2: low -> top ("geograd/top/c.h" is above low)',
            'src/extra/h.cpp: folder \'extra\' is not a layer of README.md\'s Layout',
            'src/low/f.cpp:2: low -> top ("../top/local.h" is above low)',
            'src/low/g.cpp:1: low -> apps ("../../apps/main.cpp" is above low)']
    if code != 1 or out != want:
        sys.exit("a broken tree gave exit %d and\n%s\nexpected exit 1 and\n%s" % (code, "\n".join(out), "\n".join(want)))
    print("ok")


if __name__ == "__main__":
    main()
