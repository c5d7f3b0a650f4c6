"""Open3D's surface reconstructions, the peers of `geograd reconstruct CLOUD` in the
point-cloud table (scripts/cloud_table.py), run as their documentation shows:

  poisson  normals estimated (PCA over 30 neighbours) and oriented by a tangent-plane
           spanning tree (orient_normals_consistent_tangent_plane, 30), Screened
           Poisson at octree depth 8 (Open3D's default), cropped to the cloud's
           bounding box, as Open3D's tutorial does;
  bpa      the same normals, ball pivoting with radii 1, 2 and 4 times the mean
           nearest-neighbour distance.

    python bench/peer/open3d_surface.py CLOUD --out MESH --method poisson|bpa

Prints one JSON line: method, vertices, faces and the seconds from the cloud read to
the mesh written (normals included), the same span `geograd reconstruct` times."""
import argparse
import json
import time

import numpy as np
import open3d as o3d


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("cloud")
    p.add_argument("--out", required=True)
    p.add_argument("--method", choices=("poisson", "bpa"), required=True)
    a = p.parse_args()
    cloud = o3d.io.read_point_cloud(a.cloud)
    start = time.perf_counter()
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(30))
    cloud.orient_normals_consistent_tangent_plane(30)
    if a.method == "poisson":
        mesh, _ = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(cloud, depth=8)
        mesh = mesh.crop(cloud.get_axis_aligned_bounding_box())
    else:
        spacing = float(np.mean(cloud.compute_nearest_neighbor_distance()))
        radii = o3d.utility.DoubleVector([spacing, 2 * spacing, 4 * spacing])
        mesh = o3d.geometry.TriangleMesh.create_from_point_cloud_ball_pivoting(cloud, radii)
    o3d.io.write_triangle_mesh(a.out, mesh)
    seconds = time.perf_counter() - start
    print(json.dumps({"method": a.method, "vertices": len(mesh.vertices), "faces": len(mesh.triangles),
                      "seconds": seconds}))


if __name__ == "__main__":
    main()
