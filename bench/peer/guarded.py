"""Runs one benchmark process, noise-guarded, and appends its result to a JSON-lines record.

usage: python3 guarded.py --record OUT.jsonl [--tag KEY=VALUE ...] [--gbench-out FILE]
                          [--tries 4] [--max-noise 0.25] [--no-wait] -- CMD [ARGS...]

The result is the last JSON line CMD prints (the peer scripts), or, with --gbench-out, the
Google Benchmark JSON file CMD writes there (geograd; stdout then goes to stderr). Its noise
is the largest "other_cores" in it (cores busy with other processes while it timed). Before
each attempt the machine must be quiet (shared run_all.wait_quiet, at most 180 s; --no-wait
skips it); an attempt noisier than --max-noise is repeated, at most --tries times, and the
quietest is kept. The peak RSS of CMD's process (wait4's ru_maxrss, the same for both sides)
is recorded with it, as are the tags, the command and the attempts.
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import point_refs  # noqa: E402,F401  (puts the shared peers on sys.path)
from run_all import wait_quiet  # noqa: E402


def noise_of(result):
    entries = result.get("benchmarks", [result])
    # a benchmark's stddev / cv aggregates are spreads, not noise levels
    entries = [e for e in entries if e.get("aggregate_name") not in ("stddev", "cv")]
    return max([float(e.get("other_cores", 0.0)) for e in entries] + [0.0])


def attempt(cmd, gbench_out):
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE if not gbench_out else sys.stderr, text=True)
    out = p.stdout.read() if p.stdout else ""
    _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        raise SystemExit("guarded: %s exited with %d" % (" ".join(cmd), p.returncode))
    if gbench_out:
        with open(gbench_out) as f:
            result = json.load(f)
    else:
        lines = [ln for ln in out.splitlines() if ln.startswith("{")]
        if not lines:
            raise SystemExit("guarded: %s printed no JSON line" % " ".join(cmd))
        result = json.loads(lines[-1])
    return result, usage.ru_maxrss / 1024.0  # KiB on Linux


def main():
    ap = argparse.ArgumentParser(usage=__doc__.split("\n")[2].strip())
    ap.add_argument("--record", required=True)
    ap.add_argument("--tag", action="append", default=[])
    ap.add_argument("--gbench-out")
    ap.add_argument("--tries", type=int, default=4)
    ap.add_argument("--max-noise", type=float, default=0.25)
    ap.add_argument("--no-wait", action="store_true")
    ap.add_argument("cmd", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.cmd[1:] if a.cmd[:1] == ["--"] else a.cmd
    if not cmd:
        ap.error("no command after --")
    tags = dict(t.split("=", 1) for t in a.tag)
    best = None
    for n in range(1, a.tries + 1):
        waited = -2 if a.no_wait else wait_quiet()
        result, rss = attempt(cmd, a.gbench_out)
        noise = noise_of(result)
        if best is None or noise < best["noise"]:
            best = dict(tags, cmd=" ".join(cmd), noise=round(noise, 3), peak_rss_mb=round(rss, 1),
                        waited_quiet_s=round(waited, 1), result=result)
        if noise <= a.max_noise:
            break
        sys.stderr.write("guarded: %s: %.2f cores busy elsewhere, attempt %d of %d\n"
                         % (tags or cmd[-1], noise, n, a.tries))
    best["attempts"] = n
    with open(a.record, "a") as f:
        f.write(json.dumps(best) + "\n")


if __name__ == "__main__":
    main()
