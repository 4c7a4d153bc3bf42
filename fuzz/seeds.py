#!/usr/bin/env python3
"""Writes the committed seed corpus fuzz/corpus/<target>/: a few tiny valid files per format
(several from the readers' unit tests). Run from anywhere: python3 fuzz/seeds.py"""
import os, struct, zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")
SEEDS = {}

def add(target, name, data):
    if isinstance(data, str):
        data = data.encode()
    SEEDS.setdefault(target, []).append((name, data))

# --- OBJ
add("obj", "triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
add("obj", "colours.obj", "# MeshLab colours\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 1 1 0 0.5 0.5 0.5\nf 1 2 3\nf 2 4 3\n")
add("obj", "quad-mixed.obj", "o part\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1e-3\nvt 0 0\nvn 0 0 1\ng g1\nusemtl m\ns 1\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf -1 -4 -5\nf 5//1 3//1 \\\n 4//1\n")
add("obj", "tetra.obj", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nv 0 0 1\r\nf 1 3 2\r\nf 1 2 4\r\nf 2 3 4\r\nf 1 4 3\r\n")
# --- OFF
add("off", "triangle.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
add("off", "coff.off", "COFF\n# colours\n4 2 5\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n1 1 0 9 9 9 255\n3 0 1 2 10 20 30\n3 1 3 2 0.1 0.2 0.3\n")
add("off", "noff-glued.off", "NOFF3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n")
add("off", "cube.off", "OFF\n8 6 12\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n")
# --- PLY ascii
tri_hdr = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
add("ply_ascii", "triangle.ply", "ply\nformat ascii 1.0\ncomment tiny\n" + tri_hdr + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
add("ply_ascii", "colours-attrs.ply",
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float quality\n"
    "element face 2\nproperty list uchar uint vertex_index\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty int label\n"
    "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
    "0 0 0 255 0 0 1.5\n1 0 0 0 255 0 -1\n0 1 0 0 0 255 0\n1 1 0 10 20 30 2e10\n3 0 1 2 9 8 7 -7\n4 1 3 2 0 1 2 3 12\n0 1\n")
add("ply_ascii", "int16.ply", "ply\r\nformat ascii 1.0\r\nobj_info x\r\nelement vertex 3\r\nproperty int16 x\r\nproperty int16 y\r\nproperty int16 z\r\nproperty float nx\r\nelement face 1\r\nproperty list uint8 int32 vertex_indices\r\nend_header\r\n-3 0 -1 0.5\r\n7 1 0 0\r\n0 -2 127 1\r\n3 0 1 2\r\n")
# --- PLY binary
def ply_bin(big, verts, faces, vtype="float", fmt="f"):
    e = ">" if big else "<"
    h = ("ply\nformat binary_%s_endian 1.0\nelement vertex %d\nproperty %s x\nproperty %s y\nproperty %s z\n"
         "element face %d\nproperty list uchar int vertex_indices\nend_header\n") % (
        "big" if big else "little", len(verts), vtype, vtype, vtype, len(faces))
    b = h.encode()
    for v in verts:
        b += struct.pack(e + fmt * 3, *v)
    for f in faces:
        b += struct.pack(e + "B", len(f)) + struct.pack(e + "i" * len(f), *f)
    return b
square = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
add("ply_binary", "le-float.ply", ply_bin(False, square[:3], [(0, 1, 2)]))
add("ply_binary", "be-double.ply", ply_bin(True, square, [(0, 1, 2), (0, 2, 3)], "double", "d"))
add("ply_binary", "le-quad.ply", ply_bin(False, square, [(0, 1, 2, 3)], "double", "d"))
h = ("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
     "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float confidence\n"
     "element face 1\nproperty list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n").encode()
for i, v in enumerate([(-3, 0.25, -1), (7, 1.5, 0), (0, -2, 127)]):
    h += struct.pack("<fff", *v) + bytes([255, 128, 0]) + struct.pack("<f", 1000.0 * i)
h += bytes([3]) + struct.pack("<iii", 0, 1, 2) + bytes([9, 8, 7])
add("ply_binary", "le-colours.ply", h)
# --- MEDIT
add("medit", "gmsh.mesh", " MeshVersionFormatted 2\n Dimension\n 3\n Vertices\n 4\n"
    "0 0 0 1\n 1 0 0 1\n 0 1 0 2\n 0 0 1 2\n Edges\n 2\n 1 2 0\n 2 3 0\n"
    "Triangles\n 2\n 1 3 2 5\n 1 2 4 5\n Tetrahedra\n 1\n 1 2 3 4 7\n End\n")
add("medit", "tetgen.mesh", "MeshVersionFormatted 1\r\n\r\nDimension\r\n3\r\n\r\n"
    "# Set of mesh vertices\r\nVertices\r\n4\r\n0  0  0  0\r\n1  0  0  0\r\n0  1  0  0\r\n"
    "0  0  1  0\r\n\r\n# Set of Triangles\r\nTriangles\r\n1\r\n1  3  2  1\r\n\r\n"
    "# Set of Tetrahedra\r\nTetrahedra\r\n1\r\n1  2  3  4  3\r\n\r\nEnd\r\n")
add("medit", "cgal.mesh", "MeshVersionFormatted 1\nDimension 3\nIdentifier \"a mesh name\"\n"
    "vertices\n5\n0 0 0 0\n1 0 0 0\n0 1 0 0\n1 1 0 0\n7 7 7 0\n"
    "RequiredVertices\n2\n1\n2\nCorners\n1\n3\nRidges\n1\n1\n"
    "Normals\n1\n0 0 1\nNormalAtVertices\n1\n1 1\n"
    "QUADRILATERALS\n1\n1 2 4 3 9\nTriangles\n1\n1 2 3 8\nHexahedra\n0\nEND")
add("medit", "planar.mesh", "MeshVersionFormatted 2 Dimension 2 Vertices 3 0 0 1 1 0 1 0 1 1 Triangles 1 1 2 3 0 End")
# --- Matrix Market
add("mtx", "general-real.mtx", "%%MatrixMarket matrix coordinate real general\n% a comment\n3 4 4\n1 1 2.5\n2 3 -0.1\n3 4 1e-300\n3 1 -0.0\n")
add("mtx", "symmetric-integer.mtx", "%%MatrixMarket matrix coordinate integer symmetric\n3 3 3\n1 1 2\n2 1 -1\n3 2 9223372036854775807\n")
add("mtx", "skew-pattern.mtx", "%%MatrixMarket matrix coordinate pattern skew-symmetric\n2 2 1\n2 1\n")
add("mtx", "empty.mtx", "%%MatrixMarket matrix coordinate real general\n0 5 0\n")
# --- DGtal vol
def vol(x, y, z, data, extra=""):
    return ("Center-X: %d\nCenter-Y: %d\nCenter-Z: %d\nX: %d\nY: %d\nZ: %d\nVoxel-Size: 1\n%sAlpha-Color: 0\n"
            "Voxel-Endian: 0\nInt-Endian: 0123\nVersion: 2\n.\n" % (x // 2, y // 2, z // 2, x, y, z, extra)).encode() + bytes(data)
add("vol", "cube2.vol", vol(2, 2, 2, [0, 255, 255, 0, 0, 0, 255, 1]))
add("vol", "line.vol", vol(3, 1, 1, [0, 10, 200]))
add("vol", "ball.vol", vol(3, 3, 3, [255 if (i % 3 - 1) ** 2 + (i // 3 % 3 - 1) ** 2 + (i // 9 - 1) ** 2 <= 1 else 0 for i in range(27)], "Voxel-Size: 0.5 0.5 0.5\n"))
add("vol", "crlf.vol", b"x: 1\r\ny: 1\r\nz: 2\r\nversion: 1\r\n.\r\n\x07\x08")
# --- PNG
def png(w, h, color_type, depth, rows):
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    raw = b"".join(b"\x00" + r for r in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, color_type, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
add("png", "gray8.png", png(3, 2, 0, 8, [bytes([0, 128, 255]), bytes([1, 2, 3])]))
add("png", "rgb8.png", png(2, 2, 2, 8, [bytes([255, 0, 0, 0, 255, 0]), bytes([0, 0, 255, 9, 9, 9])]))
add("png", "gray16.png", png(2, 1, 0, 16, [struct.pack(">HH", 0, 65535)]))
add("png", "graya8.png", png(1, 2, 4, 8, [bytes([7, 255]), bytes([200, 0])]))
add("png", "rgba16.png", png(1, 1, 6, 16, [struct.pack(">HHHH", 1, 2, 3, 4)]))
add("png", "gray1.png", png(9, 1, 0, 1, [bytes([0b10110011, 0b10000000])]))
# --- PNM
add("pnm", "p5.pgm", b"P5\n3 2\n255\n" + bytes([0, 128, 255, 1, 2, 3]))
add("pnm", "p2.pgm", "P2\n# ascii gray\n3 2\n15\n0 7 15\n1 2 3\n")
add("pnm", "p6.ppm", b"P6 2 1 255\n" + bytes([255, 0, 0, 0, 255, 0]))
add("pnm", "p3.ppm", "P3\n2 1\n65535\n0 0 0 65535 1 2\n")
add("pnm", "p5-16.pgm", b"P5 2 1 65535\n" + struct.pack(">HH", 0, 40000))
add("pnm", "p4.pbm", b"P4\n9 2\n" + bytes([0b10110011, 0b10000000, 0xff, 0x00]))
add("pnm", "p1.pbm", "P1\n3 2\n0 1 0\n1 1 1\n")
add("pnm", "p7.pam", b"P7\nWIDTH 2\nHEIGHT 1\nDEPTH 1\nMAXVAL 255\nTUPLTYPE GRAYSCALE\nENDHDR\n" + bytes([3, 250]))
# --- value files (--form, --weights, --hodge)
add("values", "form.txt", "# one value per edge\n0.5 -1 2e-3\n\n1e300 -0.0\t7\r\n")
add("values", "weights.txt", "1\n2\n3\n0.1\n")
add("values", "column.txt", "".join("%r\n" % (i / 7) for i in range(12)))
# --- face masks: 2 bytes face count (little-endian), then the file
add("mask", "mask.txt", struct.pack("<H", 10) + b"3\n\n# hole\n 1 \r\n3\n0\n")
add("mask", "one.txt", struct.pack("<H", 1) + b"0\n")
add("mask", "range.txt", struct.pack("<H", 300) + "".join("%d\n" % i for i in range(0, 300, 7)).encode())
# --- option values; first byte picks the option where a target has two
add("cones", "cones.txt", b"\x00" + b"0:1,17:1,230:2,400:2,999:2")
add("cones", "angles.txt", b"\x01" + b"12:1.5708, 3:-0.5e-1")
add("cones", "spaces.txt", b"\x00" + b" 5 : -1 ,, 99:1 ,")
add("singularities", "sphere.txt", b"0:2,17:2,230:2,400:2")
add("singularities", "torus.txt", b"5:1, 99:-1")
add("eps_lambda", "eps.txt", b"\x00" + b"4,2,1,0.5,0.25")
add("eps_lambda", "lambda.txt", b"\x01" + b"0.08,0.04,0.02,0.01")
add("eps_lambda", "one.txt", b"\x01" + b" 1e-2 ")

total = 0
for target, files in SEEDS.items():
    d = os.path.join(ROOT, target)
    os.makedirs(d, exist_ok=True)
    for name, data in files:
        with open(os.path.join(d, name), "wb") as f:
            f.write(data)
        total += len(data)
print("%d targets, %d files, %d bytes" % (len(SEEDS), sum(len(f) for f in SEEDS.values()), total))
