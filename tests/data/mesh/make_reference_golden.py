#!/usr/bin/env python3
"""Writes reference_T133.txt: MeshCNN's own preparation of one SHREC mesh, the
golden that tests/mesh/reference_golden_test.cpp compares our edge table and
features with; and reference_T133_flip.txt: the faces after the reference's
flip_edges(0.2) with a fixed visiting order (numpy RandomState(0)), given to
the reference by replacing np.random.permutation.

It runs the reference implementation itself (not a copy of it): pass a checkout
of https://github.com/ranahanocka/MeshCNN (we used 5bf0b89). Only numpy is needed.

  python3 make_reference_golden.py /path/to/MeshCNN /path/to/shared/data/shrec_16/alien/train/T133.obj
"""
import os
import sys

import numpy as np


def main():
    checkout, mesh_path = sys.argv[1], sys.argv[2]
    sys.path.insert(0, os.path.join(checkout, "models", "layers"))
    import mesh_prepare  # the reference's models/layers/mesh_prepare.py

    class Options:
        num_aug = 1  # no augmentation, as for the test split and the mean/std pass

    m = mesh_prepare.from_scratch(mesh_path, Options())
    points = mesh_prepare.get_edge_points(m)
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference_T133.txt")
    with open(out, "w") as f:
        f.write("# MeshCNN reference (ranahanocka/MeshCNN, mesh_prepare.from_scratch, num_aug=1) on\n")
        f.write("# shrec_16/alien/train/T133.obj; one line per edge:\n")
        f.write("# v0 v1 | gemm a b c d | sides a b c d | edge points 0..3 | features 0..4 | edge area\n")
        f.write("edges %d\n" % m.edges_count)
        for e in range(m.edges_count):
            ints = list(m.edges[e]) + list(m.gemm_edges[e]) + list(m.sides[e]) + list(points[e])
            floats = ["%.12g" % x for x in m.features[:, e]] + ["%.9g" % m.edge_areas[e]]
            f.write(" ".join(str(int(i)) for i in ints) + " " + " ".join(floats) + "\n")
    print("wrote", out)

    class Holder:
        pass

    h = Holder()
    h.vs, faces = mesh_prepare.fill_from_file(h, mesh_path)
    faces, _ = mesh_prepare.remove_non_manifolds(h, faces)
    edge_count = mesh_prepare.get_edge_faces(faces)[0]
    order = np.random.RandomState(0).permutation(edge_count)
    np.random.permutation = lambda n: order.copy()
    flipped = mesh_prepare.flip_edges(h, 0.2, faces.copy())
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference_T133_flip.txt")
    with open(out, "w") as f:
        f.write("# MeshCNN reference flip_edges(p = 0.2) on shrec_16/alien/train/T133.obj with the edge\n")
        f.write("# visiting order below; then the faces after flipping, one per line\n")
        f.write("order %d\n%s\n" % (edge_count, " ".join(str(int(k)) for k in order)))
        f.write("faces %d\n" % len(flipped))
        for face in flipped:
            f.write("%d %d %d\n" % tuple(int(v) for v in face))
    print("wrote", out)


if __name__ == "__main__":
    main()
