// Mesh geometry and OBJ / STL / PLY reading and writing, including hostile files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "basin/cloud/mesh.hpp"
#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "shapes.hpp"

namespace basin::cloud {
namespace {

namespace fs = std::filesystem;
using test::box_mesh;
using test::scratch_dir;
using test::write_text;

/// Expects load_mesh(path) to throw FileError whose message names the file and holds `needle`.
void expect_bad_mesh(const std::string& path, const std::string& needle) {
  try {
    load_mesh(path);
    ADD_FAILURE() << "no FileError for " << path;
  } catch (const FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << "'" << needle << "' not in: " << what;
    EXPECT_EQ(e.path(), path);
  }
}

TEST(MeshGeometry, BoxAreaBoundsAndAppend) {
  const TriangleMesh box = box_mesh(Eigen::Vector3d(0.5, 1.0, 1.5));
  EXPECT_NEAR(box.surface_area(), 2 * (1 * 2 + 1 * 3 + 2 * 3), 1e-12);  // 2(ab + ac + bc)
  EXPECT_TRUE(box.min_corner().isApprox(Eigen::Vector3d(-0.5, -1.0, -1.5)));
  EXPECT_TRUE(box.max_corner().isApprox(Eigen::Vector3d(0.5, 1.0, 1.5)));
  TriangleMesh two = box;
  two.append(box_mesh(Eigen::Vector3d::Constant(0.1), Eigen::Vector3d(3, 0, 0)));
  EXPECT_EQ(two.vertices.size(), 16u);
  EXPECT_EQ(two.triangles.size(), 24u);
  EXPECT_EQ(two.triangles[12].minCoeff(), 8);
  EXPECT_NEAR(two.surface_area(), 22.0 + 6 * 0.04, 1e-12);
  EXPECT_NEAR(two.max_corner().x(), 3.1, 1e-12);
  const TriangleMesh empty;
  EXPECT_EQ(empty.min_corner(), Eigen::Vector3d::Zero());
  EXPECT_EQ(empty.max_corner(), Eigen::Vector3d::Zero());
  EXPECT_EQ(empty.surface_area(), 0.0);
}

TEST(MeshGeometry, SphereAreaConvergesToAnalytic) {
  const double r = 0.05;
  const double area = test::sphere_mesh(r, 64, 128).surface_area();
  EXPECT_NEAR(area / (4 * test::kPi * r * r), 1.0, 2e-3);
}

TEST(MeshIo, ObjPolygonsNegativeIndicesAndIgnoredStatements) {
  const fs::path dir = scratch_dir("obj_parse");
  const std::string path = write_text(dir / "quad.obj",
                                      "# a quad and a triangle\r\n"
                                      "mtllib x.mtl\n"
                                      "o thing\n"
                                      "v 0 0 0\n"
                                      "v 1 0 0 1.0\n"
                                      "v 1 1 0\n"
                                      "v 0 1 0\n"
                                      "vt 0 0\nvn 0 0 1\nusemtl red\ns off\ng group\n"
                                      "f 1/1/1 2/1/1 3/1/1 4/1/1\n"
                                      "v 0 0 1  # a comment after a vertex\n"
                                      "f -1 -4 -3\n"
                                      "l 1 2\n");
  const TriangleMesh mesh = load_mesh(path, 2.0);
  ASSERT_EQ(mesh.vertices.size(), 5u);
  ASSERT_EQ(mesh.triangles.size(), 3u);
  EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(mesh.triangles[2], Eigen::Vector3i(4, 1, 2));
  EXPECT_EQ(mesh.vertices[4], Eigen::Vector3d(0, 0, 2));  // scaled by 2
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(2, 2, 0));
}

TEST(MeshIo, RoundTripsObjAndPlyExactlyAndStlToFloat) {
  const fs::path dir = scratch_dir("round_trip");
  TriangleMesh mesh = test::sphere_mesh(0.0371, 8, 16, Eigen::Vector3d(0.1, -0.2, 1.0 / 3.0));
  for (const char* name : {"m.obj", "m.ply"}) {
    const std::string path = (dir / name).string();
    save_mesh(path, mesh);
    const TriangleMesh back = load_mesh(path);
    ASSERT_EQ(back.vertices.size(), mesh.vertices.size()) << name;
    ASSERT_EQ(back.triangles.size(), mesh.triangles.size()) << name;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) EXPECT_EQ(back.vertices[i], mesh.vertices[i]) << name;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) EXPECT_EQ(back.triangles[t], mesh.triangles[t]) << name;
  }
  // STL keeps no indices: corners are welded back into the same 8 box vertices.
  const TriangleMesh box = box_mesh(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.01, 0.02, 0.03));
  const std::string stl = (dir / "box.stl").string();
  save_mesh(stl, box);
  EXPECT_EQ(fs::file_size(stl), 84u + 50u * 12u);
  const TriangleMesh back = load_mesh(stl);
  EXPECT_EQ(back.vertices.size(), 8u);
  ASSERT_EQ(back.triangles.size(), 12u);
  EXPECT_NEAR(back.surface_area(), box.surface_area(), 1e-6);
  for (std::size_t t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k)
      EXPECT_LT((back.vertices[back.triangles[t][k]] - box.vertices[box.triangles[t][k]]).norm(), 1e-7);
  // Nothing but the three outputs is left in the folder (atomic writes).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);
}

TEST(MeshIo, AsciiStlAndAsciiPlyWithExtraProperties) {
  const fs::path dir = scratch_dir("ascii_formats");
  const std::string stl = write_text(dir / "t.stl",
                                     "solid t\n"
                                     " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                                     "   vertex 0 1 0\n  endloop\n endfacet\n"
                                     " facet normal 0 0 1\n  outer loop\n   vertex 1 0 0\n   vertex 1 1 0\n"
                                     "   vertex 0 1 0\n  endloop\n endfacet\n"
                                     "endsolid t\n");
  const TriangleMesh a = load_mesh(stl);
  EXPECT_EQ(a.vertices.size(), 4u);
  EXPECT_EQ(a.triangles.size(), 2u);
  EXPECT_NEAR(a.surface_area(), 1.0, 1e-12);

  const std::string ply = write_text(dir / "q.ply",
                                     "ply\nformat ascii 1.0\ncomment colours and a quad\n"
                                     "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                     "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                                     "element face 1\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
                                     "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
                                     "end_header\n"
                                     "0 0 0 255 0 0\n2 0 0 0 255 0\n2 2 0 0 0 255\n0 2 0 9 9 9\n"
                                     "4 0 1 2 3 7\n"
                                     "0 1\n");
  const TriangleMesh b = load_mesh(ply);
  EXPECT_EQ(b.vertices.size(), 4u);
  ASSERT_EQ(b.triangles.size(), 2u);
  EXPECT_EQ(b.triangles[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_NEAR(b.surface_area(), 4.0, 1e-12);
}

/// A binary big-endian PLY written byte by byte.
TEST(MeshIo, BinaryBigEndianPly) {
  const fs::path dir = scratch_dir("ply_be");
  std::string content =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  const auto put_be = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) content.push_back(static_cast<char>(b[n - 1 - i]));  // host is little-endian
  };
  const double xyz[9] = {0, 0, 0, 0.5, 0, 0, 0, 0.25, 0};
  for (double v : xyz) put_be(&v, 8);
  content.push_back(3);
  for (std::uint32_t i : {0u, 1u, 2u}) put_be(&i, 4);
  const std::string path = write_text(dir / "be.ply", content);
  const TriangleMesh mesh = load_mesh(path);
  ASSERT_EQ(mesh.triangles.size(), 1u);
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(0, 0.25, 0));
  EXPECT_NEAR(mesh.surface_area(), 0.0625, 1e-15);
}

TEST(MeshIo, BadFilesThrowFileErrorNamingFileAndValue) {
  const fs::path dir = scratch_dir("bad_meshes");
  const std::string cube_v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";
  expect_bad_mesh((dir / "missing.obj").string(), "no such file");
  expect_bad_mesh(write_text(dir / "empty.obj", ""), "empty");
  expect_bad_mesh(write_text(dir / "blank.obj", "  \n\n"), "empty");
  expect_bad_mesh(write_text(dir / "empty.stl", ""), "empty");
  expect_bad_mesh(write_text(dir / "noface.obj", cube_v), "no triangles");
  expect_bad_mesh(write_text(dir / "range.obj", cube_v + "f 1 2 3\nf 1 2 9\n"), "line 10: vertex index 9 out of range (8 vertices)");
  expect_bad_mesh(write_text(dir / "neg.obj", cube_v + "f -1 -2 -9\n"), "vertex index -9 out of range (8 vertices)");
  expect_bad_mesh(write_text(dir / "zero.obj", cube_v + "f 0 1 2\n"), "vertex index 0");
  expect_bad_mesh(write_text(dir / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), "line 2: vertex coordinate 'nan' is not finite");
  expect_bad_mesh(write_text(dir / "inf.obj", "v 0 0 0\nv 1 -inf 0\nv 0 1 0\nf 1 2 3\n"), "'-inf' is not finite");
  expect_bad_mesh(write_text(dir / "word.obj", "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n"), "line 2: bad vertex coordinate 'zero'");
  expect_bad_mesh(write_text(dir / "short.obj", "v 0 0\n"), "line 1: a vertex needs 3 coordinates, found 2");
  expect_bad_mesh(write_text(dir / "twoface.obj", cube_v + "f 1 2\n"), "line 9: a face needs at least 3 vertices");
  expect_bad_mesh(write_text(dir / "badidx.obj", cube_v + "f 1 2 x\n"), "bad vertex index 'x'");
  expect_bad_mesh(write_text(dir / "bin.obj", std::string("v 0 0 0\n\0\1\2", 11)), "NUL byte");
  expect_bad_mesh(write_text(dir / "mesh.xyz", "1 2 3\n"), "unsupported mesh format '.xyz'");

  // Binary STL cut short: the header declares 12 triangles.
  const std::string good_stl = (dir / "good.stl").string();
  save_mesh(good_stl, box_mesh(Eigen::Vector3d::Constant(0.1)));
  std::string bytes = read_file(good_stl);
  expect_bad_mesh(write_text(dir / "truncated.stl", bytes.substr(0, 84 + 50 * 7 + 20)), "truncated binary STL");
  expect_bad_mesh(write_text(dir / "tiny.stl", bytes.substr(0, 40)), "truncated binary STL");
  std::string nan_stl = bytes;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan_stl[84 + 50 * 3 + 12 + 4], &nan, 4);  // triangle 3, first corner, y
  expect_bad_mesh(write_text(dir / "nan.stl", nan_stl), "triangle 3: vertex coordinate nan is not finite");
  expect_bad_mesh(write_text(dir / "open.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"),
                  "facet not closed");
  expect_bad_mesh(write_text(dir / "garbage.stl", "solid x\nfacet normal 0 0 1\nouter loop\nwhat 0 0 0\n"),
                  "unexpected 'what'");

  // PLY: truncated binary data, out-of-range index, missing header end, bad type.
  const std::string good_ply = (dir / "good.ply").string();
  save_mesh(good_ply, box_mesh(Eigen::Vector3d::Constant(0.1)));
  const std::string ply = read_file(good_ply);
  expect_bad_mesh(write_text(dir / "truncated.ply", ply.substr(0, ply.size() - 30)), "truncated data");
  expect_bad_mesh(write_text(dir / "header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"), "no 'end_header'");
  expect_bad_mesh(write_text(dir / "range.ply",
                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
                  "face 0: vertex index 3 out of range (3 vertices)");
  expect_bad_mesh(write_text(dir / "type.ply",
                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty quad x\nend_header\n"),
                  "line 4: unknown type 'quad'");
  expect_bad_mesh(write_text(dir / "nan.ply",
                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"),
                  "element 'vertex' 1: vertex coordinate");
  expect_bad_mesh(write_text(dir / "huge.ply",
                             "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\nabc"),
                  "truncated data");
  expect_bad_mesh(write_text(dir / "notply.ply", "solid\n"), "not a PLY file");
}

TEST(MeshIo, BadArguments) {
  const fs::path dir = scratch_dir("bad_args");
  EXPECT_THROW(load_mesh((dir / "x.obj").string(), 0.0), std::invalid_argument);
  EXPECT_THROW(load_mesh((dir / "x.obj").string(), std::nan("")), std::invalid_argument);
  TriangleMesh broken = box_mesh(Eigen::Vector3d::Constant(1));
  broken.triangles[3][1] = 8;
  EXPECT_THROW(save_mesh((dir / "b.obj").string(), broken), std::invalid_argument);
  EXPECT_THROW(save_mesh((dir / "b.txt").string(), box_mesh(Eigen::Vector3d::Constant(1))), FileError);
  EXPECT_THROW(save_mesh((dir / "no_such_dir" / "b.obj").string(), box_mesh(Eigen::Vector3d::Constant(1))), FileError);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
}

}  // namespace
}  // namespace basin::cloud
