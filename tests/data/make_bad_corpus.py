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

# --- glTF 2.0 ------------------------------------------------------------------------------------
import base64
import json


def gltf_doc(buffer, accessors, views, primitives, nodes=None, extra=None):
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
           "nodes": nodes or [{"mesh": 0}], "meshes": [{"primitives": primitives}],
           "accessors": accessors, "bufferViews": views,
           "buffers": [{"byteLength": len(buffer),
                        "uri": "data:application/octet-stream;base64," + base64.b64encode(buffer).decode()}]}
    doc.update(extra or {})
    return doc


def glb(doc, binary):
    # the buffer of a .glb is its BIN chunk: no uri
    doc = dict(doc)
    doc["buffers"] = [{"byteLength": len(binary)}]
    j = json.dumps(doc).encode()
    j += b" " * (-len(j) % 4)
    binary += b"\0" * (-len(binary) % 4)
    return (b"glTF" + struct.pack("<II", 2, 12 + 8 + len(j) + 8 + len(binary)) + struct.pack("<I", len(j)) + b"JSON" +
            j + struct.pack("<I", len(binary)) + b"BIN\0" + binary)


cube_pos = b"".join(struct.pack("<3f", *v) for v in cube_v)
cube_idx = b"".join(struct.pack("<3H", *f) for f in cube_f)
cube_buf = cube_pos + cube_idx
cube_views = [{"buffer": 0, "byteOffset": 0, "byteLength": len(cube_pos)},
              {"buffer": 0, "byteOffset": len(cube_pos), "byteLength": len(cube_idx)}]
cube_acc = [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 1]},
            {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"}]
cube_prim = [{"attributes": {"POSITION": 0}, "indices": 1}]
cube_gltf = gltf_doc(cube_buf, cube_acc, cube_views, cube_prim)
put("ok_gltf_cube.gltf", json.dumps(cube_gltf))
put("ok_gltf_cube.glb", glb(cube_gltf, cube_buf))
# KHR_mesh_quantization: positions as 16-bit integers, scaled back by the node
qpos = b"".join(struct.pack("<3h", *[c * 1000 for c in v]) + b"\0\0" for v in cube_v)
qbuf = qpos + cube_idx
put("ok_gltf_quantized.gltf", json.dumps(gltf_doc(
    qbuf, [{"bufferView": 0, "componentType": 5122, "count": 8, "type": "VEC3", "min": [0, 0, 0],
            "max": [1000, 1000, 1000]}, cube_acc[1]],
    [{"buffer": 0, "byteOffset": 0, "byteLength": len(qpos), "byteStride": 8},
     {"buffer": 0, "byteOffset": len(qpos), "byteLength": len(cube_idx)}],
    cube_prim, nodes=[{"mesh": 0, "scale": [0.001, 0.001, 0.001], "translation": [5, 0, 0]}],
    extra={"extensionsUsed": ["KHR_mesh_quantization"], "extensionsRequired": ["KHR_mesh_quantization"]})))
# a strip: a 2 x 3 grid as one TRIANGLE_STRIP (alternate triangles wound back)
grid = [(x, y, 0) for y in range(2) for x in range(4)]
strip = [4, 0, 5, 1, 6, 2, 7, 3]
gpos = b"".join(struct.pack("<3f", *v) for v in grid)
gidx = struct.pack("<8H", *strip)
put("ok_gltf_strip.gltf", json.dumps(gltf_doc(
    gpos + gidx, [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3", "min": [0, 0, 0],
                   "max": [3, 1, 0]}, {"bufferView": 1, "componentType": 5123, "count": 8, "type": "SCALAR"}],
    [{"buffer": 0, "byteOffset": 0, "byteLength": len(gpos)},
     {"buffer": 0, "byteOffset": len(gpos), "byteLength": len(gidx)}],
    [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 5}])))
# a sparse accessor lifting one corner of the cube, and a line primitive beside the triangles
sp_idx = struct.pack("<H", 6) + b"\0\0"
sp_val = struct.pack("<3f", 1, 1, 3)
sbuf = cube_buf + sp_idx + sp_val
sacc = [dict(cube_acc[0], max=[1, 1, 3], sparse={"count": 1, "indices": {"bufferView": 2, "componentType": 5123},
                                                "values": {"bufferView": 3}}), cube_acc[1],
        {"bufferView": 4, "componentType": 5123, "count": 2, "type": "SCALAR"}]
sviews = cube_views + [{"buffer": 0, "byteOffset": len(cube_buf), "byteLength": 2},
                       {"buffer": 0, "byteOffset": len(cube_buf) + 4, "byteLength": 12},
                       {"buffer": 0, "byteOffset": len(cube_buf), "byteLength": 4}]
put("ok_gltf_sparse_and_lines.gltf", json.dumps(gltf_doc(
    sbuf, sacc, sviews, cube_prim + [{"attributes": {"POSITION": 0}, "indices": 2, "mode": 1}])))

# refused
put("gltf_garbage.gltf", "{ this is not json")
put("gltf_truncated.glb", glb(cube_gltf, cube_buf)[:100])
bad_chunk = bytearray(glb(cube_gltf, cube_buf))
bad_chunk[12:16] = struct.pack("<I", 100000)  # the JSON chunk claims more than the file holds
put("gltf_bad_chunk_length.glb", bytes(bad_chunk))
put("gltf_accessor_past_buffer.gltf", json.dumps(gltf_doc(
    cube_buf, [dict(cube_acc[0], count=80), cube_acc[1]], cube_views, cube_prim)))
oor = cube_pos + struct.pack("<36H", *([0, 1, 99] * 12))
put("gltf_index_out_of_range.gltf", json.dumps(gltf_doc(oor, cube_acc, cube_views, cube_prim)))
missing = gltf_doc(cube_buf, cube_acc, cube_views, cube_prim)
missing["buffers"] = [{"byteLength": len(cube_buf), "uri": "gltf_missing.bin"}]
put("gltf_missing_bin.gltf", json.dumps(missing))
put("gltf_draco.gltf", json.dumps(gltf_doc(
    cube_buf, cube_acc, cube_views,
    [{"attributes": {"POSITION": 0}, "indices": 1,
      "extensions": {"KHR_draco_mesh_compression": {"bufferView": 1, "attributes": {"POSITION": 0}}}}],
    extra={"extensionsUsed": ["KHR_draco_mesh_compression"], "extensionsRequired": ["KHR_draco_mesh_compression"]})))
put("gltf_count_mismatch.gltf", json.dumps(gltf_doc(
    cube_buf + cube_pos[:48], cube_acc + [{"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC3"}],
    cube_views + [{"buffer": 0, "byteOffset": len(cube_buf), "byteLength": 48}],
    [{"attributes": {"POSITION": 0, "NORMAL": 2}, "indices": 1}])))
put("gltf_only_points.gltf", json.dumps(gltf_doc(cube_buf, cube_acc, cube_views,
                                                  [{"attributes": {"POSITION": 0}, "mode": 0}])))
nan_pos = struct.pack("<3f", float("nan"), 0, 0) + cube_pos[12:]
put("gltf_nan.glb", glb(gltf_doc(nan_pos + cube_idx, cube_acc, cube_views, cube_prim), nan_pos + cube_idx))
put("gltf_cycle.gltf", json.dumps(gltf_doc(cube_buf, cube_acc, cube_views, cube_prim,
                                            nodes=[{"mesh": 0, "children": [1]}, {"children": [0]}])))
# glTF 1.0: objects keyed by id, which lodlab names as such instead of a JSON complaint
put("gltf_version1.gltf", json.dumps({
    "asset": {"version": "1.0"},
    "accessors": {"pos": {"bufferView": "v", "byteOffset": 0, "componentType": 5126, "count": 3, "type": "VEC3"}},
    "meshes": {"m": {"primitives": [{"attributes": {"POSITION": "pos"}, "mode": 4}]}},
    "nodes": {"n": {"meshes": ["m"]}}}))
print("with glTF: %d files in %s" % (len(os.listdir(here)), here))
