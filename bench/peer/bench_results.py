"""Helpers the side-by-side tables share (meshcnn_table.py, points_table.py): reading
Google Benchmark JSON and writing markdown cells."""


def gbench_ms(b):
    """A Google Benchmark entry's real time in milliseconds."""
    return b["real_time"] * {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]


def gbench_entries(data):
    """{benchmark name without its /min_time:..., /real_time, /process_time parts: entry}; the median
    aggregate stands for a benchmark run with repetitions."""
    out = {}
    for b in data.get("benchmarks", []):
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        parts = b.get("run_name", b["name"]).split("/")
        name = "/".join(p for p in parts if ":" not in p and p not in ("real_time", "process_time"))
        if b.get("run_type") == "aggregate" or name not in out:
            out[name] = b
    return out


def fmt(x, digits=3):
    if x is None:
        return "-"
    return ("%%.%dg" % digits) % x if abs(x) < 1000 else "%.0f" % x


def row(cells):
    return "| " + " | ".join(cells) + " |"
