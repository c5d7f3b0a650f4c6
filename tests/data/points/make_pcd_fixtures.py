"""Writes the PCD reader fixtures (tests/io/point_io_pcd_test.cpp). The clouds are
written by Open3D (another tool's writer, in its three encodings); the organized
cloud and the broken files are made here by hand from those.
Run from this directory with the peer venv (bench/peer/setup_venv.sh, then
pip install open3d-cpu; Open3D also needs Debian's libusb-1.0-0):
../../../.venv-bench/bin/python make_pcd_fixtures.py"""
import numpy as np
import open3d as o3d
import struct

XYZ = np.array([[0, 0, 0], [1, 0, 0], [0, 2, 0], [0, 0, 3], [0.5, 0.25, -1.5]], dtype=np.float64)
NORMALS = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, 0, -1]], dtype=np.float64)
COLORS = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [0.2, 0.4, 0.6]], dtype=np.float64)


def cloud(xyz, normals=None, colors=None):
    c = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(xyz))
    if normals is not None:
        c.normals = o3d.utility.Vector3dVector(normals)
    if colors is not None:
        c.colors = o3d.utility.Vector3dVector(colors)
    return c


def write(name, c, ascii=False, compressed=False):
    assert o3d.io.write_point_cloud(name, c, write_ascii=ascii, compressed=compressed)


five = cloud(XYZ, NORMALS, COLORS)
write("cloud_ascii.pcd", five, ascii=True)
write("cloud_binary.pcd", five)
write("cloud_compressed.pcd", five, compressed=True)
write("cloud_xyz_only.pcd", cloud(XYZ), compressed=True)

# A larger cloud (1,000 Gaussian points, normals radial), in PCD and, by the same writer, in PLY.
rng = np.random.default_rng(0)
real = rng.normal(size=(1000, 3)) * [0.3, 0.5, 0.2]
real_normals = real / np.linalg.norm(real, axis=1, keepdims=True)
write("real_compressed.pcd", cloud(real, real_normals), compressed=True)
write("real_binary.ply", cloud(real, real_normals))

# Missing returns: two points of seven NaN (Open3D writes them as they are).
with_nan = np.vstack([XYZ[:2], [[np.nan, np.nan, np.nan]], XYZ[2:], [[0, np.nan, 0]]])
write("cloud_nan_binary.pcd", cloud(with_nan))

# An organized 4 x 3 cloud (HEIGHT > 1, as a depth camera writes), 5 returns missing.
grid = np.full((12, 3), np.nan, dtype=np.float32)
for i, p in enumerate(XYZ):
    grid[[0, 2, 5, 7, 11][i]] = p
for i in (1, 4, 8):
    grid[i] = (9, 9, 9)
head = ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
        "COUNT 1 1 1\nWIDTH 4\nHEIGHT 3\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 12\nDATA binary\n").encode()
with open("organized.pcd", "wb") as f:
    f.write(head + grid.tobytes())

# Broken files, from the valid ones.
binary = open("cloud_binary.pcd", "rb").read()
compressed = open("cloud_compressed.pcd", "rb").read()
open("truncated_binary.pcd", "wb").write(binary[:-7])
open("truncated_compressed.pcd", "wb").write(compressed[:-5])
body = compressed.index(b"DATA binary_compressed\n") + len(b"DATA binary_compressed\n")
size_c, size_u = struct.unpack("<II", compressed[body:body + 8])
corrupt = bytearray(compressed)
corrupt[body + 8] = 0xFF  # an LZF control byte asking for a back-reference before the start
open("corrupt_lzf.pcd", "wb").write(bytes(corrupt))
huge = bytearray(compressed)
huge[body + 4:body + 8] = struct.pack("<I", 4_000_000_000)
open("absurd_size.pcd", "wb").write(bytes(huge))
open("points_mismatch.pcd", "wb").write(binary.replace(b"POINTS 5", b"POINTS 6"))
open("no_z.pcd", "wb").write(b"VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\n"
                             b"POINTS 1\nDATA ascii\n1 2\n")
open("no_data_line.pcd", "wb").write(b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n")
open("all_nan.pcd", "wb").write(b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\n"
                                b"HEIGHT 1\nPOINTS 2\nDATA ascii\nnan nan nan\nnan 1 2\n")
open("bad_type.pcd", "wb").write(b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F Q F\nCOUNT 1 1 1\nWIDTH 1\n"
                                 b"HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n")
open("rgb_out_of_range.pcd", "wb").write(b"VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
                                        b"WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n0 0 0 255\n1 0 0 65280\n"
                                        b"0 1 0 1671168088888888888888888888888888888888888888\n")  # found by fuzz_pcd
open("negative_unsigned.pcd", "wb").write(b"VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 1\nTYPE F F F U\n"
                                         b"COUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 0 3\n1 0 0 -1\n")
