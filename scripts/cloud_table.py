#!/usr/bin/env python3
"""The point-cloud reconstruction table of docs/results.md: for each cloud made by
bench/peer/make_scan_clouds.py (<mesh>_<variant>.ply), reconstructs it with each
geograd method (`geograd reconstruct CLOUD --method M --json`, normals estimated)
and each Open3D method (bench/peer/open3d_surface.py, run by --python), in one run,
and measures every result against the true mesh with `geograd compare` (the true
mesh as A: F-score at 1% of its diagonal, Chamfer L1 as a fraction of it, normal
consistency).

    python3 scripts/cloud_table.py --clouds DIR --python VENV/bin/python MESH...
        [--geograd build/apps/geograd] [--methods poisson afront] [--peers poisson bpa]
        [--samples 100000] [--out-dir build/clouds]

Prints one markdown row per cloud and method; a method that fails gets a row saying
so (its error's last line)."""
import argparse
import json
import os
import subprocess

VARIANTS = ("noise0", "noise0.5", "noise1", "partial")


def run_json(args):
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines()
        raise RuntimeError(lines[-1] if lines else "exit %d" % done.returncode)
    return json.loads(done.stdout)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("meshes", nargs="+")
    p.add_argument("--clouds", required=True)
    p.add_argument("--python", required=True, help="a Python with open3d")
    p.add_argument("--geograd", default="build/apps/geograd")
    p.add_argument("--methods", nargs="+", default=["poisson", "afront"])
    p.add_argument("--peers", nargs="+", default=["poisson", "bpa"])
    p.add_argument("--samples", type=int, default=100000)
    p.add_argument("--out-dir", default="build/clouds")
    a = p.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    peer = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench", "peer", "open3d_surface.py")
    print("| mesh | cloud | method | V | F | F-score | Chamfer L1 / diag | normal consistency | closed | time (s) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for mesh in a.meshes:
        name = os.path.splitext(os.path.basename(mesh))[0]
        for variant in VARIANTS:
            cloud = os.path.join(a.clouds, "%s_%s.ply" % (name, variant))
            runs = [("geograd " + m, [a.geograd, "--quiet", "reconstruct", cloud, "--method", m, "--normals",
                                      "estimate", "--json", "--out"]) for m in a.methods]
            runs += [("Open3D " + m, [a.python, peer, cloud, "--method", m, "--out"]) for m in a.peers]
            for label, args in runs:
                out = os.path.join(a.out_dir, "%s_%s_%s.ply" % (name, variant, label.replace(" ", "_")))
                try:
                    r = run_json(args + [out])
                    c = run_json([a.geograd, "--quiet", "compare", mesh, out, "--samples", str(a.samples), "--json"])
                except (RuntimeError, json.JSONDecodeError) as e:
                    print("| %s | %s | %s | failed: %s |  |  |  |  |  |  |" % (name, variant, label, e), flush=True)
                    continue
                diag = c["threshold"] / 0.01  # the default threshold is 1% of A's diagonal
                seconds = r["seconds"]["total"] if isinstance(r["seconds"], dict) else r["seconds"]
                closed = "yes" if c["boundary_loops"]["b"] == 0 else "%d holes" % c["boundary_loops"]["b"]
                print("| %s | %s | %s | %d | %d | %.4f | %.2e | %.4f | %s | %.2f |" % (
                    name, variant, label, c["vertices"]["b"], c["faces"]["b"], c["fscore"], c["chamfer_l1"] / diag,
                    c["normal_consistency"], closed, seconds), flush=True)


if __name__ == "__main__":
    main()
