// Mesh and image files (scene/mesh_io.h, scene/image_io.h): what the readers must read (PLY in
// its three encodings with lists of any types, polygons and degenerate faces; OBJ with relative
// indices; Mitsuba's serialized meshes written here by a helper, versions 3 and 4, several
// meshes per file, single and double precision), and what they must refuse with a located
// one-line error instead of crashing or allocating what the file cannot hold: the broken
// meshes that crashed Assimp, headers that lie about their counts, truncated and corrupt
// files, images that claim more pixels than their bytes, truncated JPEGs, non-finite texels.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfTiledOutputFile.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "scene/image_io.h"
#include "scene/mesh_io.h"
#include "scene/mitsuba_xml.h"

using namespace rf;

namespace {

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/rf_asset_" + name; }

std::string write_file(const std::string& name, const std::string& bytes) {
  std::string p = temp_path(name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

template <typename T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

// A binary little-endian PLY of `faces` polygons over `verts` (x, y, z), face lists of
// (uchar count, int indices).
std::string ply_binary(const std::vector<float3>& verts, const std::vector<std::vector<int>>& faces,
                       int declared_faces = -1) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(verts.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(declared_faces < 0 ? faces.size() : declared_faces) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const float3& v : verts) put(s, v.x), put(s, v.y), put(s, v.z);
  for (const auto& f : faces) {
    put(s, static_cast<uint8_t>(f.size()));
    for (int i : f) put(s, static_cast<int32_t>(i));
  }
  return s;
}

const std::vector<float3> kQuad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

// One mesh of Mitsuba's .serialized format (version 3 or 4): the uncompressed header, then a
// zlib stream of flags, the name (version 4), counts, positions [, normals] [, uv], indices.
std::string serialized_mesh(int version, const std::vector<float3>& P, const std::vector<uint32_t>& F,
                            const std::vector<float3>* N, bool dbl, const std::string& name) {
  std::string body;
  uint32_t flags = (N ? 0x0001u : 0u) | (dbl ? 0x2000u : 0x1000u);
  put(body, flags);
  if (version == 4) body += name + std::string(1, '\0');
  put(body, static_cast<uint64_t>(P.size()));
  put(body, static_cast<uint64_t>(F.size() / 3));
  auto floats = [&](const std::vector<float3>& v) {
    for (const float3& p : v)
      for (float c : {p.x, p.y, p.z}) dbl ? put(body, static_cast<double>(c)) : put(body, c);
  };
  floats(P);
  if (N) floats(*N);
  for (uint32_t i : F) put(body, i);
  uLongf n = compressBound(body.size());
  std::string z(n, '\0');
  compress(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(body.data()), body.size());
  z.resize(n);
  std::string head;
  put(head, static_cast<uint16_t>(0x041C));
  put(head, static_cast<uint16_t>(version));
  return head + z;
}

std::string serialized_file(int version, const std::vector<std::string>& meshes) {
  std::string s;
  std::vector<uint64_t> offsets;
  for (const std::string& m : meshes) {
    offsets.push_back(s.size());
    s += m;
  }
  for (uint64_t o : offsets) version == 4 ? put(s, o) : put(s, static_cast<uint32_t>(o));
  put(s, static_cast<uint32_t>(meshes.size()));
  return s;
}

// Expects a SceneError that is one line, starts with `where`, and contains `part`.
template <typename F>
void expect_error(const std::string& what, F f, const std::string& where, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << what << ": no error";
  } catch (const SceneError& e) {
    std::string m = e.what();
    EXPECT_EQ(m.rfind(where, 0), 0u) << what << ": " << m;
    EXPECT_NE(m.find(part), std::string::npos) << what << ": " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << what << ": one line";
  }
}

}  // namespace

TEST(Assets, PlyEncodingsPolygonsAndDegenerateFaces) {
  // ASCII with a quad and a degenerate triangle (as Mitsuba's LEGO meshes have, which stopped
  // Assimp 5.2 in its triangulation), extra properties and comments.
  std::string ascii =
      "ply\nformat ascii 1.0\ncomment hi\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\nproperty float s\nproperty float t\n"
      "property uchar red\nelement face 2\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
      "end_header\n0 0 0 0 0 1 0 0 9\n1 0 0 0 0 1 1 0 9\n1 1 0 0 0 1 1 1 9\n0 1 0 0 0 1 0 1 9\n4 0 1 2 3 7\n3 0 0 2 "
      "7\n";
  Mesh a = load_ply(write_file("a.ply", ascii), "here", {});
  EXPECT_EQ(a.positions.size(), 4u);
  EXPECT_EQ(a.indices.size(), 9u);  // the quad as a fan of two, and the degenerate triangle
  ASSERT_EQ(a.uvs.size(), 4u);
  EXPECT_FLOAT_EQ(a.uvs[2].x, 1.0f);
  ASSERT_EQ(a.normals.size(), 4u);
  EXPECT_FLOAT_EQ(a.normals[1].z, 1.0f);
  // Binary, both byte orders, lists with short counts and unsigned indices.
  for (const char* order : {"binary_little_endian", "binary_big_endian"}) {
    const bool big = std::string(order) == "binary_big_endian";
    std::string s = std::string("ply\nformat ") + order +
                    " 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                    "element face 1\nproperty list ushort uint vertex_index\nend_header\n";
    auto be = [&](auto v) {
      char b[sizeof(v)];
      std::memcpy(b, &v, sizeof(v));
      if (big) std::reverse(b, b + sizeof(v));
      s.append(b, sizeof(v));
    };
    for (const float3& v : kQuad)
      be(static_cast<double>(v.x)), be(static_cast<double>(v.y)), be(static_cast<double>(v.z));
    be(static_cast<uint16_t>(4));
    for (uint32_t i : {0u, 1u, 2u, 3u}) be(i);
    Mesh b = load_ply(write_file(std::string("b_") + order + ".ply", s), "here", {});
    EXPECT_EQ(b.indices.size(), 6u) << order;
    EXPECT_FLOAT_EQ(b.positions[2].y, 1.0f) << order;
  }
  // An element of no properties holds nothing, whatever its count: it is read past at once
  // (a count of 6e16 spun in the reader: fuzz_mesh's fifth finding; the test would time out).
  const std::string empty_element =
      "ply\nformat binary_little_endian 1.0\nelement junk 60000000000000000\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  std::string bytes = empty_element;
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) bytes.append(reinterpret_cast<const char*>(&v), 4);
  bytes += '\x03';
  for (int32_t i : {0, 1, 2}) bytes.append(reinterpret_cast<const char*>(&i), 4);
  Mesh c = load_ply(write_file("empty_element.ply", bytes), "here", {});
  EXPECT_EQ(c.indices.size(), 3u);
}

TEST(Assets, BrokenMeshesGiveLocatedErrors) {
  const std::vector<std::vector<int>> tri = {{0, 1, 2}};
  struct Case {
    const char* name;
    std::string bytes;
    const char* message;
  };
  std::string cut = ply_binary(kQuad, {{0, 1, 2}, {0, 2, 3}});
  std::vector<Case> cases = {
      {"index_out_of_range.ply", ply_binary(kQuad, {{0, 1, 7}}), "out of range for 4 vertices"},
      {"negative_index.ply", ply_binary(kQuad, {{0, -1, 2}}), "out of range"},
      {"cut_mid_faces.ply", cut.substr(0, cut.size() - 5), "truncated at face 1 of 2"},
      {"list_longer_than_indices.ply",
       ply_binary(kQuad, {{0, 1, 2}}).replace(ply_binary(kQuad, {{0, 1, 2}}).size() - 13, 1, std::string(1, '\x0a')),
       "truncated at face 0 of 1"},
      {"million_faces_one_face.ply", ply_binary(kQuad, tri, 1000000), "declares 1000000 face records"},
      {"no_header_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "no end_header"},
      {"not_ply.ply", "solid cube\n", "not a PLY file"},
      {"trailing.ply", ply_binary(kQuad, tri) + "garbage", "content after the last element"},
      {"nan_vertex.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n",
       "vertex 1 is not finite"},
      // fuzz_mesh's second finding: a count or an index beyond any integer was cast for the message
      {"nan_count.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\nnan 0 1 2\n",
       "face 0 has nan vertices"},
      {"huge_count.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3e46 0 1 2\n",
       "face 0 has 3e+46 vertices"},
      {"huge_index.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1e30\n",
       "face 0 has vertex index 1e+30, out of range for 3 vertices"},
  };
  {  // a polygon of 5000 vertices (more than any mesh means: kMaxPolygon is 4096)
    std::string s =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list ushort int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n5000";
    for (int i = 0; i < 5000; ++i) s += " 0";
    cases.push_back({"huge_polygon.ply", s + "\n", "face 0 has 5000 vertices"});
  }
  for (const Case& c : cases) {
    std::string path = write_file(c.name, c.bytes);
    expect_error(
        c.name, [&] { load_mesh_file(path, "scene.xml:12", {}); }, "scene.xml:12: mesh " + path, c.message);
  }
  // Empty files of each format (fuzz_mesh's first finding: the PLY reader searched an empty
  // buffer through a null pointer).
  for (const char* name : {"empty.ply", "empty.obj", "empty.serialized"}) {
    std::string path = write_file(name, "");
    expect_error(
        name, [&] { load_mesh_file(path, "scene.xml:2", {}); }, "scene.xml:2: mesh " + path, "the file is empty");
  }
  // OBJ: an index past the vertices, relative indices reaching before the first vertex.
  std::string obj_bad = write_file("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  expect_error(
      "obj index", [&] { load_mesh_file(obj_bad, "scene.xml:3", {}); }, "scene.xml:3: mesh", "vertex 9 of 3");
  std::string obj_rel = write_file("rel.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -7\n");
  expect_error(
      "obj relative", [&] { load_mesh_file(obj_rel, "scene.xml:3", {}); }, "scene.xml:3: mesh", "refers to vertex");
  // ... and relative indices that are right load.
  Mesh rel = load_mesh_file(write_file("rel_ok.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3 -2 -1\n"), "x", {});
  EXPECT_EQ(rel.indices.size(), 6u);
  // The same broken meshes through a scene file and through `render X.ply` name the
  // referencing element, or the file.
  std::string bad_ply = temp_path("index_out_of_range.ply");
  std::string scene =
      write_file("bad_mesh.xml", std::string("<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n") +
                                     "<shape type=\"ply\">\n<string name=\"filename\" value=\"" + bad_ply +
                                     "\"/>\n</shape>\n</scene>\n");
  expect_error(
      "in a scene", [&] { load_mitsuba_xml(scene); }, scene + ":3: mesh " + bad_ply, "out of range");
  expect_error(
      "as the scene", [&] { load_mesh_scene(bad_ply); }, bad_ply + ": mesh " + bad_ply, "out of range");
}

// rayfilm's OBJ reader (docs/assets.md): what Debian's tinyobjloader got wrong, and what an OBJ
// from elsewhere holds.
TEST(Assets, ObjFacesIndicesAndNumbersAreReadExactly) {
  // A face of 300 vertices is a fan of 298 triangles, and the face after it is read as written
  // (tinyobjloader kept the count in a byte: 300 mod 256 = 44 vertices, the next face from the
  // wrong corners).
  std::string big;
  for (int i = 0; i < 300; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / 300;
    big += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
  }
  big += "v 5 5 1\nv 6 5 1\nv 5 6 1\nf";
  for (int i = 1; i <= 300; ++i) big += " " + std::to_string(i);
  big += "\nf 301 302 303\n";
  Mesh m = load_obj(write_file("big_face.obj", big), "here", {});
  ASSERT_EQ(m.indices.size(), 3u * 299u);
  const float3 last[3] = {m.positions[m.indices[3 * 298]], m.positions[m.indices[3 * 298 + 1]],
                          m.positions[m.indices[3 * 298 + 2]]};
  EXPECT_EQ(last[0].x, 5.0f);
  EXPECT_EQ(last[1].x, 6.0f);
  EXPECT_EQ(last[2].y, 6.0f);
  EXPECT_EQ(last[2].z, 1.0f);
  // uv and normals by index (v/t/n, v//n), CRLF endings, comments, a line continued by '\\',
  // groups, materials and smoothing skipped, a leading '+'.
  Mesh q = load_obj(write_file("full.obj",
                               "# a quad\r\nmtllib x.mtl\r\no quad\r\nv 0 0 0\r\nv 1 0 0\r\nv 1 1 0 1\r\n"
                               "v 0 1 0 0.5 0.5 0.5\r\nvt 0 0\r\nvt 1 0\r\nvt 1 1 0\r\nvt +0 1\r\n"
                               "vn 0 0 1\r\ng side\r\nusemtl red\r\ns 1\r\nf 1/1/1 2/2/1 \\\r\n"
                               " 3/3/1 4/4/1 # done\r\nl 1 2\r\n"),
                    "here", {});
  ASSERT_EQ(q.indices.size(), 6u);
  ASSERT_EQ(q.uvs.size(), 4u);
  ASSERT_EQ(q.normals.size(), 4u);
  EXPECT_EQ(q.uvs[2].x, 1.0f);
  EXPECT_EQ(q.normals[3].z, 1.0f);
  Mesh vn = load_obj(write_file("vn.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n"), "here", {});
  EXPECT_EQ(vn.normals.size(), 3u);
  EXPECT_TRUE(vn.uvs.empty());
  // Numbers and indices that are not what they look like are refused, each with its line.
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  struct Case {
    const char* name;
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {"index_past_2_32.obj", tri + "f 1 2 4294967299\n", "vertex 4294967299 of 3"},
      {"index_past_2_64.obj", tri + "f 1 2 99999999999999999999\n", "line 4: '99999999999999999999'"},
      {"index_0.obj", tri + "f 0 1 2\n", "line 4: '0': '0' is not a vertex index"},
      {"index_real.obj", tri + "f 1 2 3.0\n", "line 4: '3.0': '3.0' is not a vertex index"},
      {"two_dots.obj", "v 0 0 0\nv 1.5.5 0 0\nv 0 1 0\nf 1 2 3\n", "line 2: '1.5.5' is not a finite number"},
      {"garbage.obj", "v 0 0 0\nv abc 0 0\nv 0 1 0\nf 1 2 3\n", "line 2: 'abc' is not a finite number"},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "line 2: 'nan' is not a finite number"},
      {"overflow.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n", "line 2: '1e39' is not a finite number"},
      {"two_numbers.obj", "v 0 0\n", "line 1: 'v' with 2 numbers"},
      {"five_numbers.obj", "v 0 0 0 1 1\n", "line 1: 'v' with 5 numbers"},
      {"vn_two.obj", tri + "vn 0 1\nf 1//1 2//1 3//1\n", "line 4: 'vn' with 2 numbers"},
      {"two_corners.obj", tri + "f 1 2\n", "line 4: a face of 2 vertices"},
      {"bad_corner.obj", tri + "f 1/1/1/1 2 3\n", "'1/1/1/1' is not a face vertex"},
      {"uv_past.obj", tri + "vt 0 0\nf 1/1 2/2 3/1\n", "texture coordinate 2 of 1"},
      {"normal_past.obj", tri + "vn 0 0 1\nf 1//1 2//3 3//1\n", "normal 3 of 1"},
      {"relative_before.obj", tri + "f -1 -2 -4\n", "refers to vertex -4, before the first"},
  };
  for (const Case& c : cases) {
    std::string path = write_file(c.name, c.text);
    expect_error(
        c.name, [&] { load_mesh_file(path, "scene.xml:7", {}); }, "scene.xml:7: mesh " + path, c.message);
  }
}

TEST(Assets, SerializedMeshesRoundTripAndBrokenOnesAreRefused) {
  const std::vector<float3> P = {{0, 0, 0}, {2, 0, 0}, {2, 3, 0}, {0, 3, 0}};
  const std::vector<float3> N = {{0, 0, 1}, {0, 0, 1}, {0, 0.6f, 0.8f}, {0, 0, 1}};
  const std::vector<uint32_t> F = {0, 1, 2, 0, 2, 3};
  for (int version : {3, 4}) {
    std::string file = serialized_file(version, {serialized_mesh(version, P, F, &N, false, "a"),
                                                 serialized_mesh(version, P, {0, 1, 2}, nullptr, true, "b")});
    std::string path = write_file("m" + std::to_string(version) + ".serialized", file);
    MeshOptions o;
    Mesh a = load_serialized(path, "x", o);
    ASSERT_EQ(a.positions.size(), 4u);
    EXPECT_EQ(a.indices, F);
    EXPECT_FLOAT_EQ(a.positions[2].y, 3.0f);
    ASSERT_EQ(a.normals.size(), 4u);
    EXPECT_FLOAT_EQ(a.normals[2].z, 0.8f);
    o.shape_index = 1;
    Mesh b = load_serialized(path, "x", o);
    EXPECT_EQ(b.indices.size(), 3u);
    EXPECT_TRUE(b.normals.empty());           // the file has none (the loader computes them later)
    EXPECT_FLOAT_EQ(b.positions[1].x, 2.0f);  // double precision read
    o.shape_index = 2;
    expect_error(
        "index", [&] { load_serialized(path, "s.xml:4", o); }, "s.xml:4: mesh", "out of range (the file has 2");
    // cut inside the first mesh's zlib stream
    std::string cut = write_file("cut.serialized", file.substr(0, 40));
    expect_error(
        "cut", [&] { load_serialized(cut, "s.xml:4", {}); }, "s.xml:4: mesh", "truncated or corrupt");
  }
  // indices past the vertices
  {
    std::string body = serialized_file(4, {serialized_mesh(4, P, {0, 1, 9}, nullptr, false, "a")});
    expect_error(
        "index", [&] { load_serialized(write_file("idx.serialized", body), "s.xml:1", {}); }, "s.xml:1: mesh",
        "out of range for 4 vertices");
  }
  {  // a header that declares a hundred million vertices in a file of a hundred bytes
    std::string body;
    put(body, 0x1000u);
    body += std::string("big") + std::string(1, '\0');
    put(body, uint64_t{100000000});
    put(body, uint64_t{1});
    uLongf n = compressBound(body.size());
    std::string zz(n, '\0');
    compress(reinterpret_cast<Bytef*>(zz.data()), &n, reinterpret_cast<const Bytef*>(body.data()), body.size());
    zz.resize(n);
    std::string head;
    put(head, static_cast<uint16_t>(0x041C));
    put(head, static_cast<uint16_t>(4));
    std::string path = write_file("lying.serialized", head + zz);
    expect_error(
        "lying counts", [&] { load_serialized(path, "s.xml:2", {}); }, "s.xml:2: mesh",
        "declares 100000000 vertices and 1 triangles, more than the file can hold");
  }
  expect_error(
      "magic", [&] { load_serialized(write_file("nope.serialized", "not a mesh"), "s.xml:1", {}); }, "s.xml:1: mesh",
      "not a Mitsuba .serialized file");
}

namespace {

std::string png_chunk(const std::string& type, const std::string& data) {
  std::string s;
  uint32_t n = static_cast<uint32_t>(data.size());
  for (int i = 3; i >= 0; --i) s += static_cast<char>((n >> (8 * i)) & 0xFF);
  std::string td = type + data;
  uint32_t crc = crc32(0, reinterpret_cast<const Bytef*>(td.data()), td.size());
  s += td;
  for (int i = 3; i >= 0; --i) s += static_cast<char>((crc >> (8 * i)) & 0xFF);
  return s;
}

void write_exr(const std::string& path, int w, int h, const std::vector<float>& rgb) {
  Imf::Header header(w, h);
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  Imf::OutputFile out(path.c_str(), header);
  Imf::FrameBuffer fb;
  for (int c = 0; c < 3; ++c)
    fb.insert(std::string(1, "RGB"[c]),
              Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(rgb.data() + c)), 3 * sizeof(float),
                         3 * sizeof(float) * w));
  out.setFrameBuffer(fb);
  out.writePixels(h);
}

// A tiled EXR of one level, mipmapped or ripmapped: the value v everywhere, at every level.
void write_tiled_exr(const std::string& path, int w, int h, Imf::LevelMode mode, float v) {
  Imf::Header header(w, h);
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  header.setTileDescription(Imf::TileDescription(16, 8, mode));
  Imf::TiledOutputFile out(path.c_str(), header);
  std::vector<float> rgb(3 * static_cast<size_t>(w) * h, v);
  for (int ly = 0; ly < out.numYLevels(); ++ly)
    for (int lx = 0; lx < out.numXLevels(); ++lx) {
      if (mode != Imf::RIPMAP_LEVELS && lx != ly) continue;
      Imf::FrameBuffer fb;
      const int lw = out.levelWidth(lx);
      for (int c = 0; c < 3; ++c)
        fb.insert(std::string(1, "RGB"[c]), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgb.data() + c),
                                                       3 * sizeof(float), 3 * sizeof(float) * lw));
      out.setFrameBuffer(fb);
      out.writeTiles(0, out.numXTiles(lx) - 1, 0, out.numYTiles(ly) - 1, lx, ly);
    }
}

}  // namespace

TEST(Assets, TiledAndTruncatedExrs) {
  // Every chunk of an EXR is checked against its offset table before OpenEXR's C++ library
  // reads it (scene/exr_header.cpp): tiled files of every level mode pass, ...
  for (Imf::LevelMode mode : {Imf::ONE_LEVEL, Imf::MIPMAP_LEVELS, Imf::RIPMAP_LEVELS}) {
    const std::string p = temp_path("tiled" + std::to_string(mode) + ".exr");
    write_tiled_exr(p, 37, 21, mode, 0.25f);
    const Image img = read_image(p, "t.xml:3", false);
    EXPECT_EQ(img.width, 37);
    EXPECT_EQ(img.height, 21);
    EXPECT_FLOAT_EQ(img.rgb[3 * (10 * 37 + 36) + 1], 0.25f) << "level mode " << mode;
  }
  // ... and a two-part file (headers, an empty one, two offset tables)
  {
    const std::string p = temp_path("twoparts.exr");
    std::vector<Imf::Header> headers(2, Imf::Header(19, 11));
    for (int k = 0; k < 2; ++k) {
      for (const char* c : {"R", "G", "B"}) headers[k].channels().insert(c, Imf::Channel(Imf::FLOAT));
      headers[k].setName(k == 0 ? "beauty" : "other");
      headers[k].setType(Imf::SCANLINEIMAGE);
    }
    std::vector<float> rgb(3 * 19 * 11, 0.75f);
    {
      Imf::MultiPartOutputFile out(p.c_str(), headers.data(), 2);
      for (int k = 0; k < 2; ++k) {
        Imf::OutputPart part(out, k);
        Imf::FrameBuffer fb;
        for (int c = 0; c < 3; ++c)
          fb.insert(std::string(1, "RGB"[c]), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgb.data() + c),
                                                         3 * sizeof(float), 3 * sizeof(float) * 19));
        part.setFrameBuffer(fb);
        part.writePixels(11);
      }
    }
    const Image img = read_image(p, "t.xml:5", false);
    EXPECT_EQ(img.width, 19);
    EXPECT_FLOAT_EQ(img.rgb[5], 0.75f);
  }
  // ... a file cut short (its last chunks beyond the end) is a located error, not a rebuilt table
  std::vector<float> px(3 * 64 * 64, 0.5f);
  const std::string whole = temp_path("whole.exr"), cut = temp_path("cut.exr");
  write_exr(whole, 64, 64, px);
  std::ifstream in(whole, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 40);
  expect_error(
      "cut exr", [&] { read_image(cut, "t.xml:4", false); }, "t.xml:4: image " + cut,
      "damaged chunk table");
}

TEST(Assets, ImagesAreReadByTheReaderTheirSignatureNames) {
  // 2x1 pixels, left (255, 0, 0), right (0, 0, 255), as BMP (24-bit, rows padded to 4 bytes,
  // bottom-up, BGR) and TGA (type 2, 24-bit, BGR, bottom-up): decoded sRGB to linear.
  auto le = [](uint32_t v, int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFF);
    return s;
  };
  const std::string pixels = std::string("\x00\x00\xff\xff\x00\x00", 6);
  const std::string bmp = "BM" + le(54 + 8, 4) + le(0, 4) + le(54, 4) + le(40, 4) + le(2, 4) + le(1, 4) + le(1, 2) +
                          le(24, 2) + le(0, 4) + le(8, 4) + le(2835, 4) + le(2835, 4) + le(0, 4) + le(0, 4) + pixels +
                          std::string(2, '\0');
  const std::string tga = std::string("\x00\x00\x02", 3) + std::string(9, '\0') + le(2, 2) + le(1, 2) +
                          std::string("\x18\x00", 2) + pixels;
  struct File {
    const char* name;
    std::string bytes;
  };
  for (const File& f : {File{"two.bmp", bmp}, File{"two.tga", tga}, File{"bmp_named.jpg", bmp}}) {
    const std::string p = temp_path(f.name);
    std::ofstream(p, std::ios::binary) << f.bytes;
    const Image img = read_image(p, "t.xml:6", false);
    ASSERT_EQ(img.width, 2) << f.name;
    ASSERT_EQ(img.height, 1) << f.name;
    EXPECT_NEAR(img.rgb[0], 1.0f, 1e-3f) << f.name;
    EXPECT_NEAR(img.rgb[2], 0.0f, 1e-3f) << f.name;
    EXPECT_NEAR(img.rgb[5], 1.0f, 1e-3f) << f.name;
  }
  // a file of no signature rayfilm reads never reaches OpenImageIO's other readers
  const std::string odd = temp_path("odd.bmp");
  std::ofstream(odd, std::ios::binary) << std::string("\x02\xff\xd8\x12\xff\xff\xcf\x00", 8) << std::string(300, '\0');
  expect_error(
      "no signature", [&] { read_image(odd, "t.xml:7", false); }, "t.xml:7: image " + odd,
      "not an image rayfilm reads");
}

TEST(Assets, HostileImagesGiveLocatedErrors) {
  // PNGs of some 70 bytes that declare 20000 x 20000 and 12000 x 12000 pixels: refused from
  // their headers, before any of their gigabytes could be allocated.
  for (uint32_t side : {20000u, 12000u}) {
    std::string ihdr;
    for (uint32_t v : {side, side})
      for (int i = 3; i >= 0; --i) ihdr += static_cast<char>((v >> (8 * i)) & 0xFF);
    ihdr += std::string("\x08\x02\x00\x00\x00", 5);
    std::string idat(11, '\0');
    uLongf zn = 64;
    std::string z(64, '\0');
    compress(reinterpret_cast<Bytef*>(z.data()), &zn, reinterpret_cast<const Bytef*>(idat.data()), idat.size());
    z.resize(zn);
    std::string png =
        std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + png_chunk("IDAT", z) + png_chunk("IEND", "");
    EXPECT_LT(png.size(), 80u);
    std::string big = write_file("big" + std::to_string(side) + ".png", png);
    expect_error(
        "huge png", [&] { read_image(big, "t.xml:5", false); }, "t.xml:5: image " + big,
        side == 20000u ? "20000x20000 is too large" : "more than its 68 bytes can hold");
  }
  // A JPEG cut in its scan data (libjpeg fills the rest with grey and only warns).
  std::string jpeg;
  {
    std::ifstream in(std::string(RF_SOURCE_DIR) + "/tests/scenes/checker.jpg", std::ios::binary);
    jpeg.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(jpeg.size(), 400u);
  std::string cut = write_file("cut.jpg", jpeg.substr(0, jpeg.size() * 2 / 3));
  expect_error(
      "cut jpeg", [&] { read_image(cut, "t.xml:6", false); }, "t.xml:6: image " + cut, "");
  // Non-finite texels are refused; negative ones are read as zero and counted.
  std::vector<float> px(4 * 3 * 3, 0.5f);
  px[5] = std::nanf("");
  std::string nan_exr = temp_path("nan.exr");
  write_exr(nan_exr, 4, 3, px);
  expect_error(
      "nan exr", [&] { read_image(nan_exr, "t.xml:7", false); }, "t.xml:7: image " + nan_exr,
      "texel (1, 0) is not finite");
  px[5] = -2.0f;
  px[9] = -0.5f;
  std::string neg_exr = temp_path("neg.exr");
  write_exr(neg_exr, 4, 3, px);
  Image neg = read_image(neg_exr, "t.xml:8", false);
  EXPECT_EQ(neg.clamped_texels, 2u);
  EXPECT_EQ(neg.rgb[5], 0.0f);
  EXPECT_EQ(neg.rgb[9], 0.0f);
  EXPECT_EQ(neg.rgb[6], 0.5f);
  // ... and a scene that uses such a map as its environment says so once, as a warning.
  std::string scene = write_file("negenv.xml",
                                 "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n<shape type=\"cube\"/>\n"
                                 "<emitter type=\"envmap\">\n<string name=\"filename\" value=\"" +
                                     neg_exr + "\"/>\n</emitter>\n</scene>\n");
  Scene s = load_mitsuba_xml(scene);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find(scene + ":4: <emitter type=\"envmap\">: 2 negative texel values"), std::string::npos)
      << s.warnings[0];
  // An EXR that holds no colour (an alpha mask, a depth pass) is refused, not read as grey;
  // one named Y is grey.
  for (const char* channel : {"A", "Z", "Y"}) {
    std::string path = temp_path(std::string("only_") + channel + ".exr");
    {
      Imf::Header header(4, 3);
      header.channels().insert(channel, Imf::Channel(Imf::FLOAT));
      Imf::OutputFile out(path.c_str(), header);
      std::vector<float> v(12, 0.25f);
      Imf::FrameBuffer fb;
      fb.insert(channel, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data()), sizeof(float), 4 * sizeof(float)));
      out.setFrameBuffer(fb);
      out.writePixels(3);
    }
    if (std::string(channel) == "Y") {
      Image grey = read_image(path, "t.xml:9", false);
      EXPECT_EQ(grey.rgb[4], 0.25f);
      continue;
    }
    expect_error(
        channel, [&] { read_image(path, "t.xml:9", false); }, "t.xml:9: image " + path,
        std::string("has no colour channels (R, G, B or Y) to read: its channels are ") + channel);
  }
  // Radiance HDR (RGBE) is read, linear.
  Image hdr = read_image(std::string(RF_SOURCE_DIR) + "/tests/scenes/real/common/textures/sky.hdr", "x", false);
  EXPECT_EQ(hdr.width, 32);
  EXPECT_EQ(hdr.height, 16);
  EXPECT_NEAR(hdr.rgb[3 * (3 * 32 + 9)], 30.0f, 0.5f);  // the sun texel written by make_real_corpus.py
}
