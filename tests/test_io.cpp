// Mesh input, the noise filter (paper §3 step 1; docs/formats.md) and output.
#include "lodlab/io.h"
#include "lodlab/mesh.h"
#include "lodlab/simplify.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sys/stat.h>

using namespace lod;
using lodtest::asset;

namespace {

std::string binary_ply(bool big_endian) {
    // 4 vertices with an extra float property, 2 triangles as one quad + a uchar "flags".
    std::string s = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                    "property float confidence\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "property uchar flags\nend_header\n";
    auto put = [&](const void* p, size_t n) {
        std::string b(static_cast<const char*>(p), n);
        if (big_endian) std::reverse(b.begin(), b.end());
        s += b;
    };
    float v[4][4] = {{0, 0, 0, 1}, {1, 0, 0, 1}, {1, 1, 0, 1}, {0, 1, 0, 1}};
    for (auto& row : v)
        for (float x : row)
            put(&x, 4);
    uint8_t n = 4;
    put(&n, 1);
    for (int32_t i : {0, 1, 2, 3})
        put(&i, 4);
    uint8_t flags = 7;
    put(&flags, 1);
    return s;
}

} // namespace

TEST(Io, CowReferenceCounts) {
    // The paper's program (Fig. 17) reports 2903 vertices and 5804 faces for cow.off.
    FilterReport r;
    Mesh m = read_mesh(asset("cow.off"), &r);
    EXPECT_EQ(r.input_vertex_count, 2904u);
    EXPECT_EQ(m.vertex_count(), 2903u);
    EXPECT_EQ(m.triangle_count(), 5804u);
    EXPECT_EQ(r.welded_vertex_count, 1u);
    EXPECT_EQ(r.standalone_vertex_count, 0u);
}

TEST(Io, StanfordBunnyWithItsHoles) {
    // The paper's bunny, through tinyobjloader: 35,947 vertices of which 1,113 are
    // referenced by no triangle, 69,451 triangles, 223 boundary edges around its holes.
    FilterReport r;
    Mesh m = read_mesh(asset("stanford_bunny.obj"), &r);
    EXPECT_EQ(r.input_vertex_count, 35947u);
    EXPECT_EQ(r.standalone_vertex_count, 1113u);
    EXPECT_EQ(m.vertex_count(), 34834u);
    EXPECT_EQ(m.triangle_count(), 69451u);
    Classification c = classify_vertices(m);
    EXPECT_EQ(c.boundary_edge_count, 223u);
    EXPECT_EQ(c.boundary_count, 223u);
    EXPECT_EQ(c.locked_count, 0u);
}

TEST(Io, AssetsLoad) {
    for (const char* name : {"cow.off", "bunny_holes.ply", "spider.obj"}) {
        Mesh m = read_mesh(asset(name));
        EXPECT_GT(m.triangle_count(), 1000u) << name;
        for (uint32_t i : m.indices)
            ASSERT_LT(i, m.vertex_count());
    }
    FilterReport r;
    read_mesh(asset("bunny_holes.ply"), &r); // extra PLY properties skipped, duplicates dropped
    EXPECT_EQ(r.input_vertex_count, 1889u);
    EXPECT_GT(r.duplicate_count, 0u);
}

TEST(Io, OffVariantsAndComments) {
    Mesh m = filter_mesh(
        parse_raw_mesh("OFF 4 1 0\n# comment\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", "off", "q.off"), "q.off");
    EXPECT_EQ(m.triangle_count(), 2u);
    // CR-only line endings and counts on their own line
    Mesh cr = filter_mesh(parse_raw_mesh("OFF\r3 1 0\r0 0 0\r1 0 0\r0 1 0\r3 0 1 2\r", "off", "cr.off"), "cr.off");
    EXPECT_EQ(cr.triangle_count(), 1u);
    // COFF with colours after the coordinates
    Mesh c =
        filter_mesh(parse_raw_mesh("COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n",
                                   "off", "c.off"),
                    "c.off");
    EXPECT_EQ(c.vertex_count(), 3u);
}

TEST(Io, PlyAsciiAndBinaryBothEndians) {
    Mesh a = filter_mesh(parse_raw_mesh("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                        "property float z\nproperty uchar red\nelement face 1\n"
                                        "property list uchar int vertex_indices\nend_header\n"
                                        "0 0 0 9\n1 0 0 9\n0 1 0 9\n3 0 1 2\n",
                                        "ply", "a.ply"),
                         "a.ply");
    EXPECT_EQ(a.triangle_count(), 1u);
    for (bool big : {false, true}) {
        Mesh b = filter_mesh(parse_raw_mesh(binary_ply(big), "ply", "b.ply"), "b.ply");
        EXPECT_EQ(b.vertex_count(), 4u);
        EXPECT_EQ(b.triangle_count(), 2u);
        EXPECT_FLOAT_EQ(b.positions[3 * 2 + 1], 1.0f);
    }
}

TEST(Io, NoiseFilterCountsEverything) {
    // v5 is standalone, v4 repeats v0's position (welded), a line, a 2-vertex face, a
    // degenerate (repeated index), a zero-area (collinear) triangle, a duplicate (2 3 1: the
    // first triangle turned, wound the same way) and a back face (3 2 1: wound the other way).
    std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 0\nv 5 5 5\nv 2 0 0\n"
                      "f 1 2 3\nf 2 4 3\nl 1 2\nf 1 2\nf 1 1 2\nf 1 2 7\nf 2 3 1\nf 3 2 1\nf 5 2 4\n";
    FilterReport r;
    Mesh m = filter_mesh(parse_raw_mesh(obj, "obj", "n.obj"), "n.obj", &r);
    // (1,2,3), (2,4,3), (5->1,2,4), then the back face on copies of 3, 2, 1
    EXPECT_EQ(m.triangle_count(), 4u);
    EXPECT_EQ(r.line_count, 2u);
    EXPECT_EQ(r.degenerate_count, 2u);
    EXPECT_EQ(r.duplicate_count, 1u);
    EXPECT_EQ(r.double_sided_count, 1u);
    EXPECT_EQ(r.welded_vertex_count, 1u);
    EXPECT_EQ(r.standalone_vertex_count, 2u); // v6 (5,5,5) and v7 (only in the collinear triangle)
    EXPECT_EQ(m.vertex_count(), 7u);          // 4 and the back face's own 3
    // the back face is the last triangle, on vertices no other triangle uses, at the same places
    const uint32_t* back = &m.indices[9];
    for (int k = 0; k < 3; ++k)
        EXPECT_GE(back[k], 4u);
    EXPECT_EQ(m.positions[3 * back[0] + 1], 1.0f); // v3 = (0, 1, 0) first: its winding kept
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("double-sided"), std::string::npos);
    // dropped instead, as the paper's filter reads it: a duplicate like any other
    FilterOptions drop;
    drop.keep_double_sided = false;
    Mesh d = filter_mesh(parse_raw_mesh(obj, "obj", "n.obj"), "n.obj", &r, drop);
    EXPECT_EQ(d.triangle_count(), 3u);
    EXPECT_EQ(d.vertex_count(), 4u);
    EXPECT_EQ(r.duplicate_count, 2u);
    EXPECT_EQ(r.double_sided_count, 0u);
    EXPECT_TRUE(r.warnings.empty());
}

// A double-sided sheet (each triangle twice, wound both ways) keeps both sides as two shells;
// each simplifies as the surface it is.
TEST(Io, DoubleSidedSheetKeepsBothSides) {
    Mesh front = lodtest::grid(8, 0.1f);
    RawMesh raw;
    raw.positions = front.positions;
    raw.face_offsets.push_back(0);
    for (int side = 0; side < 2; ++side)
        for (size_t t = 0; t < front.triangle_count(); ++t) {
            const uint32_t* c = &front.indices[3 * t];
            if (side == 0)
                raw.face_indices.insert(raw.face_indices.end(), {c[0], c[1], c[2]});
            else
                raw.face_indices.insert(raw.face_indices.end(), {c[0], c[2], c[1]});
            raw.face_offsets.push_back(uint32_t(raw.face_indices.size()));
        }
    FilterReport r;
    Mesh m = filter_mesh(raw, "sheet", &r);
    EXPECT_EQ(m.triangle_count(), 2 * front.triangle_count());
    EXPECT_EQ(m.vertex_count(), 2 * front.vertex_count());
    EXPECT_EQ(r.double_sided_count, front.triangle_count());
    EXPECT_EQ(r.duplicate_count, 0u);
}

TEST(Io, BadInputIsOneLineNamingTheFile) {
    struct Case {
        const char* format;
        std::string bytes;
        const char* expect;
    };
    std::vector<Case> cases = {
        {"off", "", "empty"},
        {"off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "truncated"},
        {"off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "outside"},
        {"off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "non-finite"},
        {"off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "non-finite"},
        {"off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "outside"},
        {"off", "OFF\n999999999 999999999 0\n0 0 0\n", "more than the file can hold"},
        {"off", "NOPE\n", "not an OFF"},
        {"off", std::string("O\0F\0F\0", 6), "binary"},
        {"ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n", "end_header"},
        {"ply",
         "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float "
         "z\nend_header\n0 0 0\n",
         "more than the file can hold"},
        {"ply", "garbage", "not a PLY"},
        {"obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n", "outside"},
        {"obj", "v 0 0 0\nv 1 0 0\nv 1 1 1\nl 1 2\n", "no valid triangles"},
        {"obj", std::string("\xff\xfev\0 \0", 6), "binary"},
        // glTF 1.0, as a file and as a container of version 1
        {"gltf", R"({"asset":{"version":"1.0"},"meshes":{"m":{"primitives":[]}}})", "glTF 1.0"},
        {"gltf", R"({"accessors":{"a":{}},"meshes":{"m":{}}})", "glTF 1.0"},
        {"glb", std::string("glTF\x01\0\0\0\x14\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0", 20), "glTF 1.0"},
    };
    for (const Case& c : cases) {
        try {
            filter_mesh(parse_raw_mesh(c.bytes, c.format, "bad.x"), "bad.x");
            ADD_FAILURE() << "accepted: " << c.bytes.substr(0, 40);
        } catch (const InputError& e) {
            std::string what = e.what();
            EXPECT_EQ(what.rfind("bad.x: ", 0), 0u) << what;
            EXPECT_NE(what.find(c.expect), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    }
    EXPECT_THROW(read_mesh("/nonexistent/file.obj"), InputError);
    EXPECT_THROW(read_mesh("/tmp/file.stl"), InputError);
}

TEST(Io, WritersRoundTrip) {
    Mesh cow = read_mesh(asset("cow.off"));
    std::string dir = lodtest::temp_dir();
    for (const char* ext : {"obj", "off", "ply"}) {
        std::string path = dir + "/cow." + ext;
        write_mesh(path, cow);
        Mesh back = read_mesh(path);
        ASSERT_EQ(back.vertex_count(), cow.vertex_count()) << ext;
        ASSERT_EQ(back.indices, cow.indices) << ext;
        for (size_t i = 0; i < cow.positions.size(); ++i)
            ASSERT_FLOAT_EQ(back.positions[i], cow.positions[i]) << ext;
        std::remove(path.c_str());
    }
    EXPECT_THROW(write_mesh(dir + "/no/such/dir/x.obj", cow), InputError);
    EXPECT_FALSE(lodtest::file_exists(dir + "/no/such/dir/x.obj"));
}

// OBJ goes through tinyobjloader; these pin down what lodlab's wrapper adds to it.

TEST(Io, ObjPolygonOfAnyCornerCountReadsAsWritten) {
    // tinyobjloader's LoadObj keeps corner counts in an unsigned char (a 300-gon would come back
    // as a 44-gon followed by garbage); the callback interface lodlab reads through passes each
    // face whole, so a 300-gon is 300 corners in order, fan-triangulated into 298 triangles.
    std::string obj;
    const int n = 300;
    for (int k = 0; k < n; ++k)
        obj += "v " + std::to_string(std::cos(2 * M_PI * k / n)) + " " + std::to_string(std::sin(2 * M_PI * k / n)) +
               " 0\n";
    obj += "f";
    for (int k = 1; k <= n; ++k)
        obj += " " + std::to_string(k);
    obj += "\nf 1 2 3\n";
    RawMesh raw = parse_raw_mesh(obj, "obj", "p.obj");
    ASSERT_EQ(raw.face_count(), 2u);
    EXPECT_EQ(raw.face_offsets, (std::vector<uint32_t>{0, uint32_t(n), uint32_t(n + 3)}));
    for (int k = 0; k < n; ++k)
        ASSERT_EQ(raw.face_indices[size_t(k)], uint32_t(k));
    FilterReport r;
    Mesh m = filter_mesh(std::move(raw), "p.obj", &r);
    EXPECT_EQ(r.polygon_count, 1u);
    // the 298 triangles of the fan and the separate triangle (a duplicate of the fan's first)
    EXPECT_EQ(m.triangle_count() + r.duplicate_count, size_t(n - 2 + 1));
}

TEST(Io, ObjWrapperCatchesWhatTinyobjloaderLetsThrough) {
    struct Case {
        std::string bytes;
        const char* expect;
    };
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    std::vector<Case> cases = {
        {tri + "f 1 2 4\n", "line 4: face 1 refers to vertex 4, outside 1..3"}, // it never range-checks
        {tri + "f 1 2 3\nf -1 -2 -9\n", "line 5: face 2 has a relative index that reaches before the first vertex"},
        {tri + "v 1e999 0 0\nf 1 2 4\n", "vertex 3 has a non-finite coordinate"}, // its parser gives inf
        {tri + "f 1 2 3\nf 0 1 2\n", "line 5: face 2 has vertex index 0"},
        // a face of 2 corners is noise, but it keeps its number and its line
        {tri + "f 1 2\n\n# c\nf 1 2 3\nf 1 2 9\n", "line 8: face 3 refers to vertex 9, outside 1..3"},
        {tri + "vn 0 0 1\nf 1//2 2//1 3//1\n", "line 5: face 1 refers to normal 2, outside 1..1"},
        {tri + "vt 0 0\nf 1/-2 2/1 3/1\n", "face 1 has a relative texture coordinate index that reaches before"},
        {tri + "f 1 2 3\nf 1//1 2//1 3//1\n", "line 5: face 2 refers to normal 1, but the file has none"},
        {tri + "f 1/4 2/4 3/4\n", "line 4: face 1 refers to texture coordinate 4, but the file has none"},
    };
    for (const Case& c : cases) {
        try {
            parse_raw_mesh(c.bytes, "obj", "w.obj");
            ADD_FAILURE() << "accepted: " << c.bytes;
        } catch (const InputError& e) {
            std::string what = e.what();
            EXPECT_EQ(what.rfind("w.obj: ", 0), 0u) << what;
            EXPECT_NE(what.find(c.expect), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    }
}

TEST(Io, ObjCornersNoiseAndRelativeIndicesAsWritten) {
    // quads and a pentagon keep their corner order; v//vn and v/vt/vn corners; a relative face;
    // `l`, `p` and a 2-corner `f` are noise (tinyobjloader drops the last with a warning).
    std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nvn 0 0 1\nvt 0 0\n"
                      "f 1//1 2//1 3//1 4//1\nf 4/1/1 3/1/1 5/1/1\nf -5 -4 -1\nl 1 2 3\np 4\nf 1 3\n";
    RawMesh raw = parse_raw_mesh(obj, "obj", "c.obj");
    ASSERT_EQ(raw.face_count(), 3u);
    EXPECT_EQ(raw.face_offsets, (std::vector<uint32_t>{0, 4, 7, 10}));
    EXPECT_EQ(raw.face_indices, (std::vector<uint32_t>{0, 1, 2, 3, 3, 2, 4, 0, 1, 4}));
    EXPECT_EQ(raw.line_count, 2u); // the `l` element and the 2-corner face
    EXPECT_EQ(raw.point_count, 1u);
    EXPECT_FLOAT_EQ(raw.positions[3 * 4 + 1], 1.5f);
}

TEST(Io, ObjWhatTinyobjloaderHidesIsDocumented) {
    // README "What lodlab accepts and refuses": tinyobjloader turns a coordinate it cannot parse
    // or that is missing into 0 and wraps an index beyond int in atoi(); nothing after parsing
    // can tell. This test pins the documented behaviour, so a library change that starts to
    // report them is noticed.
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    RawMesh nan = parse_raw_mesh(tri + "v nan 1 1\nv 2 2\nf 1 2 3\n", "obj", "h.obj");
    ASSERT_EQ(nan.vertex_count(), 5u);
    EXPECT_EQ(nan.positions[9], 0.0f);
    EXPECT_EQ(nan.positions[14], 0.0f);
    RawMesh wrap = parse_raw_mesh(tri + "f 1 2 99999999999999999999\n", "obj", "h.obj");
    ASSERT_EQ(wrap.face_indices.size(), 3u);
    EXPECT_EQ(wrap.face_indices[2], 2u); // LONG_MAX -> (int)-1 -> the last vertex
}

TEST(Io, PlyTriangleStripsAsTheStanfordRepositoryWritesThem) {
    // A 3×3 grid of vertices as strips: rows joined once by a -1 restart, once by the repeated
    // indices that stitch strips together (those make degenerate triangles, dropped as noise).
    std::string head = "ply\nformat ascii 1.0\nelement vertex 9\nproperty float x\nproperty float y\n"
                       "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n";
    std::string verts;
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x)
            verts += std::to_string(x) + " " + std::to_string(y) + " 0\n";
    for (const char* strip : {"13 0 3 1 4 2 5 -1 3 6 4 7 5 8\n", "16 0 3 1 4 2 5 5 3 3 6 4 7 5 8 8 8\n"}) {
        SCOPED_TRACE(strip);
        FilterReport r;
        Mesh m = filter_mesh(parse_raw_mesh(head + verts + strip, "ply", "s.ply"), "s.ply", &r);
        ASSERT_EQ(m.triangle_count(), 8u);
        // every other triangle of a strip is reversed, so all 8 face the same way (here -z)
        for (size_t t = 0; t < 8; ++t) {
            const float* a = &m.positions[3 * m.indices[3 * t]];
            const float* b = &m.positions[3 * m.indices[3 * t + 1]];
            const float* c = &m.positions[3 * m.indices[3 * t + 2]];
            float nz = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            EXPECT_LT(nz, 0.0f) << "triangle " << t;
        }
        EXPECT_EQ(r.degenerate_count, std::string(strip).find("-1") == std::string::npos ? 6u : 0u);
    }
    // a strip index outside the vertices is refused like a face index
    EXPECT_THROW(parse_raw_mesh(head + verts + "4 0 1 2 9\n", "ply", "s.ply"), InputError);
    // a strip longer than the data left is refused before anything is allocated
    EXPECT_THROW(parse_raw_mesh(head + verts + "2000000000 0 1 2\n", "ply", "s.ply"), InputError);
}

// A header line PLY does not define ("Created by ..." from some exporters) is skipped with a
// warning, as assimp and MeshLab read such files; the data are read as the header says.
TEST(Io, PlyStrayHeaderLineIsSkippedWithAWarning) {
    std::string ply = "ply\nformat ascii 1.0\nCreated by SomeExporter 2.1\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    RawMesh raw = parse_raw_mesh(ply, "ply", "stray.ply");
    EXPECT_EQ(raw.vertex_count(), 3u);
    EXPECT_EQ(raw.face_count(), 1u);
    ASSERT_EQ(raw.warnings.size(), 1u);
    EXPECT_NE(raw.warnings[0].find("line 3"), std::string::npos) << raw.warnings[0];
    FilterReport r;
    filter_mesh(raw, "stray.ply", &r);
    EXPECT_EQ(r.warnings, raw.warnings); // passed on to what the commands print
    // what says how to read the data stays strict
    std::string bad = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x y\nend_header\n";
    EXPECT_THROW(parse_raw_mesh(bad, "ply", "bad.ply"), InputError);
}

// Numbers the fast path (std::from_chars) does not take are still read as strtod reads them, and
// a directory is refused in one line.
// A file of 4 MB or more is read into a buffer of its own pages rather than a string: every
// format reads the same from it as from the string of its bytes, up to its last byte.
TEST(Io, ALargeFileReadsAsItsBytesDo) {
    std::string dir = lodtest::temp_dir();
    const int n = 360; // a (n+1)^2 grid: 2 n^2 triangles, over 4 MB in every format
    Mesh grid;
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x)
            for (float c : {float(x) / n, float(y) / n, 0.25f * float((x * 7 + y * 3) % 5) / n})
                grid.positions.push_back(c);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            uint32_t a = uint32_t(y * (n + 1) + x), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
            for (uint32_t i : {a, b, d, a, d, c})
                grid.indices.push_back(i);
        }
    for (const char* format : {"off", "obj", "ply"}) {
        SCOPED_TRACE(format);
        std::string path = dir + "/grid." + format;
        write_mesh(path, grid);
        std::string bytes = read_file(path);
        ASSERT_GE(bytes.size(), size_t(4) << 20);
        RawMesh from_file = read_raw_mesh(path), from_bytes = parse_raw_mesh(bytes, format, path);
        EXPECT_EQ(from_file.positions, from_bytes.positions);
        EXPECT_EQ(from_file.face_indices, from_bytes.face_indices);
        EXPECT_EQ(from_file.face_count(), size_t(2 * n * n));
    }
    // a large file cut short still fails as a cut file, with its own message
    std::string bytes = read_file(dir + "/grid.off");
    std::ofstream(dir + "/cut.off", std::ios::binary) << bytes.substr(0, bytes.size() - 100);
    try {
        read_raw_mesh(dir + "/cut.off");
        FAIL() << "a truncated OFF was read";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("cut.off"), std::string::npos) << e.what();
    }
}

TEST(Io, NumbersBeyondTheFastPathAndADirectory) {
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/plus.off") << "OFF\n+3 1 0\n+0 0 0\n0x1p0 0 0\n0 1.0e+0 0\n3 0 1 +2\n";
    Mesh m = read_mesh(dir + "/plus.off");
    ASSERT_EQ(m.vertex_count(), 3u);
    EXPECT_EQ(m.positions[3], 1.0f); // hexadecimal 0x1p0
    EXPECT_EQ(m.positions[7], 1.0f);
    ASSERT_EQ(::mkdir((dir + "/folder.obj").c_str(), 0755), 0);
    try {
        read_mesh(dir + "/folder.obj");
        FAIL() << "a directory was read";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("it is a directory"), std::string::npos) << e.what();
    }
}
