#!/usr/bin/env python3
"""Writes the bad-input corpus of tests/data/bad/ (docs/formats.md, bad input).

Every file is small and deterministic; the corpus test runs every lodlab command on each of
them. Files named ok_* are odd but valid: the commands must succeed on them. The others must
be refused with one line naming the file, or (noted per file) may succeed with a valid result.
Run from anywhere: python3 tests/data/make_bad_corpus.py
"""
import os
import random
import struct

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bad")
os.makedirs(here, exist_ok=True)


def put(name, data):
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(here, name), "wb") as f:
        f.write(data)


cube_v = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
cube_f = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
          (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]


def off(vs, fs, head="OFF"):
    s = "%s\n%d %d 0\n" % (head, len(vs), len(fs))
    s += "".join("%s %s %s\n" % v for v in vs)
    s += "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in fs)
    return s


def obj(vs, fs):
    return "".join("v %s %s %s\n" % v for v in vs) + "".join(
        "f %s\n" % " ".join(str(i + 1) for i in f) for f in fs)


def ply_binary(vs, fs, endian="<", fmt="binary_little_endian", vcount=None, fcount=None):
    head = "ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n" \
           "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % (
               fmt, len(vs) if vcount is None else vcount, len(fs) if fcount is None else fcount)
    b = head.encode()
    for v in vs:
        b += struct.pack(endian + "3f", *v)
    for f in fs:
        b += struct.pack(endian + "B", len(f)) + struct.pack(endian + "%di" % len(f), *f)
    return b


cube_off = off(cube_v, cube_f)
cube_obj = obj(cube_v, cube_f)

# --- empty, truncated, garbage, wrong magic -----------------------------------------------
put("empty.obj", "")
put("empty.off", "")
put("empty.ply", "")
put("empty.lodseq", "")
put("off_truncated_header.off", "OFF\n")
put("off_truncated_counts.off", "OFF\n8 12")
put("off_truncated_vertices.off", cube_off[:cube_off.index("1 1 1")])
put("off_truncated_faces.off", cube_off[:-12])
put("ply_truncated_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n")
put("ply_truncated_vertices.ply", ply_binary(cube_v, cube_f)[:200])
put("ply_truncated_faces.ply", ply_binary(cube_v, cube_f)[:-7])
put("obj_truncated_vertex.obj", "v 0 0 0\nv 1 0 0\nv 1 1\nf 1 2 3\n")
rng = random.Random(5)
put("garbage.obj", bytes(rng.randrange(256) for _ in range(4096)))
put("garbage.off", b"OFF\n" + bytes(rng.randrange(256) for _ in range(4096)))
put("garbage.ply", b"ply\n" + bytes(rng.randrange(256) for _ in range(4096)))
put("garbage.lodseq", b"LODSEQ\r\n" + bytes(rng.randrange(256) for _ in range(4096)))
put("wrong_magic.off", off(cube_v, cube_f, head="OFX"))
put("wrong_magic.ply", b"plx" + ply_binary(cube_v, cube_f)[3:])
put("wrong_format.ply", ply_binary(cube_v, cube_f, fmt="binary_middle_endian"))

# --- bad numbers and indices ----------------------------------------------------------------
put("nan.obj", cube_obj.replace("v 1 1 1", "v nan 1 1"))
put("inf.off", cube_off.replace("1 1 1\n", "inf 1 1\n", 1))
put("nan_binary.ply", ply_binary([(float("nan"), 0, 0)] + cube_v[1:], cube_f))
put("negative_index.off", cube_off.replace("3 0 2 1", "3 0 -2 1"))
put("negative_out_of_range.obj", cube_obj + "f -1 -2 -30\n")
put("out_of_range.off", cube_off.replace("3 0 2 1", "3 0 2 8"))
put("out_of_range.obj", cube_obj + "f 1 2 9\n")
put("out_of_range_binary.ply", ply_binary(cube_v, cube_f[:-1] + [(3, 4, 99)]))
put("index_overflow.obj", cube_obj + "f 1 2 99999999999999999999\n")

# --- faces with 0-2 vertices, absurd counts ---------------------------------------------------
put("face_zero_corners.off", off(cube_v, cube_f + [()]))
put("face_two_corners.off", off(cube_v, cube_f + [(0, 1)]))
put("face_two_corners.obj", cube_obj + "f 1 2\n")
put("only_lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\np 1\n")
put("huge_counts.off", "OFF\n2000000000 2000000000 0\n0 0 0\n")
put("huge_counts.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
    "property float y\nproperty float z\nelement face 4000000000\nproperty list uchar int vertex_indices\n"
    "end_header\n")
put("huge_face_corners.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n")
put("huge_list.ply", ply_binary(cube_v, [], fcount=1) + b"\xff\x00\x00\x00\x00")

# --- odd but valid ---------------------------------------------------------------------------
put("ok_single_triangle.off", off([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2)]))
put("ok_nonmanifold_fin.off", off(cube_v + [(0.5, -1, 0.5)], cube_f + [(0, 1, 8)]))
put("ok_bowtie.off", off([(0, 0, 0), (1, 0, 0), (0, 1, 0), (-1, 0, 0), (0, -1, 0)], [(0, 1, 2), (0, 3, 4)]))
pieces_v, pieces_f = [], []
for k in range(4):
    base = len(pieces_v)
    pieces_v += [(x + 3 * k, y, z) for (x, y, z) in cube_v]
    pieces_f += [tuple(base + i for i in f) for f in cube_f]
put("ok_disconnected_pieces.obj", obj(pieces_v, pieces_f))
put("ok_cr_only.obj", cube_obj.replace("\n", "\r"))
put("ok_cr_only.off", cube_off.replace("\n", "\r"))
put("ok_crlf.off", cube_off.replace("\n", "\r\n"))
put("ok_long_line.obj", "# " + "x" * 1000000 + "\n" + cube_obj)
put("ok_relative_indices.obj", "".join("v %s %s %s\n" % v for v in cube_v[:3]) + "f -3 -2 -1\n")
put("ok_big_endian.ply", ply_binary(cube_v, cube_f, endian=">", fmt="binary_big_endian"))
put("ok_polygons.off", off(cube_v, [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]))

# Stanford-style triangle strips (igea.ply, ...): one `tristrips` element, int counts and
# indices, -1 restarts; the last three quads are stitched into one strip by repeating an index,
# which gives the 4 degenerate triangles per stitch that the noise filter drops and counts.
def quad_strip(q):
    a, b, c, d = q
    return [b, c, a, d]  # (b,c,a) then (c,a,d) reversed = the quad's two triangles, same winding


cube_quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
strips = quad_strip(cube_quads[0]) + [-1] + quad_strip(cube_quads[1]) + [-1] + quad_strip(cube_quads[2]) + [-1]
tail = [quad_strip(q) for q in cube_quads[3:]]
strips += tail[0] + [tail[0][-1], tail[1][0]] + tail[1] + [tail[1][-1], tail[2][0]] + tail[2]
strip_head = ("ply\nformat binary_little_endian 1.0\ncomment triangle strips as the Stanford repository writes them\n"
              "element vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
              "element tristrips 1\nproperty list int int vertex_indices\nend_header\n" % len(cube_v))
put("ok_tristrips.ply", strip_head.encode() + b"".join(struct.pack("<3f", *v) for v in cube_v) +
    struct.pack("<i", len(strips)) + struct.pack("<%di" % len(strips), *strips))

# --- all degenerate, UTF-16 ----------------------------------------------------------------------
put("all_degenerate.off", off([(0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0)], [(0, 1, 2), (1, 2, 3), (0, 0, 1)]))
put("utf16.obj", b"\xff\xfe" + cube_obj.encode("utf-16-le"))
put("utf16.off", b"\xff\xfe" + cube_off.encode("utf-16-le"))
print("wrote %d files to %s" % (len(os.listdir(here)), here))
