"""Scan-like point clouds of meshes, the inputs of the point-cloud reconstruction
table (scripts/cloud_table.py): per mesh, N points drawn uniformly by area (Open3D's
sample_points_uniformly, seeded), written without normals (as a scanner's raw
output: every method estimates its own), at Gaussian noise of 0, 0.5% and 1% of the
bounding-box diagonal (standard deviation per coordinate), and one noise-free cloud
with the third of its points farthest along a fixed direction removed (a side the
scanner never saw).

    python bench/peer/make_scan_clouds.py OUT_DIR MESH... [--points 20000] [--seed 0]

Writes OUT_DIR/<mesh>_<variant>.ply (binary, x y z float) for the variants noise0,
noise0.5, noise1, partial, and prints one line per file."""
import argparse
import os

import numpy as np
import open3d as o3d

VARIANTS = (("noise0", 0.0), ("noise0.5", 0.005), ("noise1", 0.01), ("partial", 0.0))
# Seen from one side: the points whose projection on this direction is in the top
# third are dropped (not an axis, so no mesh loses exactly a flat face).
HIDDEN_SIDE = np.array([0.48, 0.64, 0.6]) / np.linalg.norm([0.48, 0.64, 0.6])


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("out_dir")
    p.add_argument("meshes", nargs="+")
    p.add_argument("--points", type=int, default=20000)
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    o3d.utility.random.seed(a.seed)
    rng = np.random.default_rng(a.seed)
    for mesh_path in a.meshes:
        name = os.path.splitext(os.path.basename(mesh_path))[0]
        mesh = o3d.io.read_triangle_mesh(mesh_path)
        xyz = np.asarray(mesh.sample_points_uniformly(number_of_points=a.points).points)
        diag = np.linalg.norm(xyz.max(0) - xyz.min(0))
        for variant, noise in VARIANTS:
            pts = xyz + rng.normal(scale=noise * diag, size=xyz.shape) if noise > 0 else xyz
            if variant == "partial":
                depth = pts @ HIDDEN_SIDE
                pts = pts[depth < np.quantile(depth, 2 / 3)]
            cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))
            out = os.path.join(a.out_dir, "%s_%s.ply" % (name, variant))
            o3d.io.write_point_cloud(out, cloud, write_ascii=False)
            print("%s: %d points" % (out, len(pts)), flush=True)


if __name__ == "__main__":
    main()
