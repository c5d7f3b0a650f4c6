"""Writes the mesh of the DiffusionNet peer driver (../shared/bench/peers/bench_diffusionnet.py:
meshgen.make_mesh(V, seed=7), normalised by diffusion_net.geometry.normalize_positions in
float32 as that driver does) to an OBJ, so that geograd's spectral_bench times the same mesh.

usage: python export_diffusionnet_mesh.py PEERS_DIR OUT.obj [--verts 5000]
"""
import argparse
import sys

import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("peers")
    ap.add_argument("out")
    ap.add_argument("--verts", type=int, default=5000)
    a = ap.parse_args()
    sys.path.insert(0, a.peers)
    import meshgen
    v, f = meshgen.make_mesh(a.verts, seed=7)
    v = v.astype(np.float32)
    v = v - v.mean(axis=0, keepdims=True)  # normalize_positions: mean centre, max radius 1
    v = v / np.linalg.norm(v, axis=1).max()
    with open(a.out, "w") as out:
        out.writelines("v %.9g %.9g %.9g\n" % tuple(p) for p in v.astype(np.float64))
        out.writelines("f %d %d %d\n" % tuple(t + 1) for t in f)
    print("%s: %d vertices, %d faces" % (a.out, len(v), len(f)), file=sys.stderr)


if __name__ == "__main__":
    main()
