"""Writes the point-cloud reader fixtures (tests/io/point_io_test.cpp).
Run from this directory: python3 make_fixtures.py. Plain Python, no packages."""
import struct

PTS = [(0.0, 0.0, 0.0, 0.0, 0.0, 1.0), (1.0, 0.0, 0.0, 1.0, 0.0, 0.0),
       (0.0, 2.0, 0.0, 0.0, 1.0, 0.0), (0.0, 0.0, 3.0, -1.0, 0.0, 0.0), (0.5, 0.25, -1.5, 0.0, 0.0, -1.0)]

def header(fmt, normals=True, count=len(PTS)):
    h = ["ply", f"format {fmt} 1.0", "comment geograd point fixture", f"element vertex {count}",
         "property float x", "property float y", "property float z"]
    if normals:
        h += ["property float nx", "property float ny", "property float nz"]
    h += ["property uchar red", "element face 0", "property list uchar int vertex_indices", "end_header"]
    return ("\n".join(h) + "\n").encode()

def binary_rows(rows):
    return b"".join(struct.pack("<6fB", *r, 200) for r in rows)

with open("cloud_ascii.ply", "wb") as f:
    f.write(header("ascii") + "".join(" ".join(f"{v:g}" for v in r) + " 200\n" for r in PTS).encode())
with open("cloud_binary.ply", "wb") as f:
    f.write(header("binary_little_endian") + binary_rows(PTS))
with open("cloud_binary_truncated.ply", "wb") as f:
    f.write(header("binary_little_endian") + binary_rows(PTS)[:-10])
with open("cloud_no_normals.ply", "wb") as f:
    f.write(header("ascii", normals=False) + "".join(" ".join(f"{v:g}" for v in r[:3]) + " 7\n" for r in PTS).encode())
with open("cloud_nan.ply", "wb") as f:
    bad = list(PTS)
    bad[2] = (0.0, float("nan"), 0.0, 0.0, 1.0, 0.0)
    f.write(header("binary_little_endian") + binary_rows(bad))

def text(name, s):
    with open(name, "w") as f:
        f.write(s)

text("modelnet_rows.txt", "".join(",".join(f"{v:.6f}" for v in r) + "\n" for r in PTS))
text("cloud.xyz", "# x y z\n\n" + "".join(f"{r[0]:g} {r[1]:g}\t{r[2]:g}\n" for r in PTS) + "\n")
text("empty.xyz", "")
text("comments_only.xyz", "# nothing here\n\n")
text("nan.xyz", "0 0 0\n1 nan 0\n")
text("inf.txt", "0,0,0,0,0,1\n1,0,0,inf,0,0\n")
text("four_columns.txt", "0 0 0 1\n1 0 0 1\n")
text("ragged.txt", "0,0,0,0,0,1\n1,0,0\n")
text("not_a_number.xyz", "0 0 0\n1 x 0\n")
text("truncated.txt", "0,0,0,0,0,1\n1,0,0,0")
text("coincide.xyz", "".join("0.5 0.5 0.5\n" for _ in range(8)))
text("three_points.xyz", "0 0 0\n1 0 0\n0 1 0\n")
