#!/usr/bin/env python3
"""The remeshing tables of docs/results.md: remeshes each model with `geograd
reconstruct --method M --vertices N` for each method and budget and measures the
result against its input with `geograd compare`.

    python3 scripts/remesh_table.py [--geograd build/apps/geograd] [--budgets 2000 10000]
                                    [--methods isotropic] [--samples 100000]
                                    [--out-dir build/remesh] MODEL...

Prints one markdown row per model, budget and method (the methods of one model and
budget side by side): Chamfer L1 and Hausdorff as fractions of the input's
bounding-box diagonal, the input's and the result's minimum angle and share of
angles in [30, 90] degrees, vertices, and the reconstruct time (all stages, the
write included)."""
import argparse
import json
import os
import subprocess


def run_json(args):
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("models", nargs="+")
    p.add_argument("--geograd", default="build/apps/geograd")
    p.add_argument("--budgets", type=int, nargs="+", default=[2000, 10000])
    p.add_argument("--methods", nargs="+", default=["isotropic"])
    p.add_argument("--samples", type=int, default=100000)
    p.add_argument("--out-dir", default="build/remesh")
    a = p.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    print("| model | input V | budget | method | V | Chamfer L1 / diag | Hausdorff / diag | min angle in -> out | "
          "angles in [30, 90] in -> out | time (s) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for model in a.models:
        name = os.path.splitext(os.path.basename(model))[0]
        for budget in a.budgets:
            for method in a.methods:
                out = os.path.join(a.out_dir, "%s_%d_%s.ply" % (name, budget, method))
                r = run_json([a.geograd, "--quiet", "reconstruct", model, "--out", out, "--vertices", str(budget),
                              "--method", method, "--json"])
                c = run_json([a.geograd, "--quiet", "compare", model, out, "--samples", str(a.samples), "--json"])
                diag = c["threshold"] / 0.01  # the default threshold is 1% of A's diagonal
                print("| %s | %d | %d | %s | %d | %.2e | %.2e | %.1f -> %.1f | %.4f -> %.4f | %.2f |" % (
                    name, c["vertices"]["a"], budget, method, r["vertices"], c["chamfer_l1"] / diag,
                    c["hausdorff"] / diag, c["min_angle_deg"]["a"], c["min_angle_deg"]["b"], c["angles_30_90"]["a"],
                    c["angles_30_90"]["b"], r["seconds"]["total"]), flush=True)


if __name__ == "__main__":
    main()
