// Point-cloud files: exact round trips through PCD and PLY, files written by PCL itself,
// and hostile files.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "basin/cloud/features.hpp"
#include "basin/cloud/mesh.hpp"
#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/core/rng.hpp"
#include "shapes.hpp"

namespace basin::cloud {
namespace {

namespace fs = std::filesystem;
using test::scratch_dir;
using test::write_text;

PointCloud random_cloud(std::size_t n, bool normals, std::uint64_t seed) {
  Rng rng(seed);
  PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points.emplace_back(rng.normal(0, 0.1), rng.normal(0, 0.1), rng.uniform(-1, 1) / 3.0);
    if (normals) cloud.normals.push_back(Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized());
  }
  cloud.viewpoint = Eigen::Vector3d(0.1 / 3.0, -0.7, std::sqrt(0.2));
  return cloud;
}

void expect_same(const PointCloud& a, const PointCloud& b, const std::string& what) {
  ASSERT_EQ(a.points.size(), b.points.size()) << what;
  ASSERT_EQ(a.normals.size(), b.normals.size()) << what;
  for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]) << what << " point " << i;
  for (std::size_t i = 0; i < a.normals.size(); ++i) ASSERT_EQ(a.normals[i], b.normals[i]) << what << " normal " << i;
  EXPECT_EQ(a.viewpoint, b.viewpoint) << what;
}

void expect_bad_cloud(const std::string& path, const std::string& needle, std::size_t min_points = kMinCloudPoints) {
  try {
    load_cloud(path, min_points);
    ADD_FAILURE() << "no FileError for " << path;
  } catch (const FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << "'" << needle << "' not in: " << what;
  }
}

TEST(CloudIo, RoundTripsExactlyThroughPcdAndPly) {
  const fs::path dir = scratch_dir("cloud_round_trip");
  for (const bool normals : {true, false}) {
    const PointCloud cloud = random_cloud(257, normals, normals ? 1 : 2);
    const std::string suffix = normals ? "_n" : "";
    const std::string pcd = (dir / ("c" + suffix + ".pcd")).string();
    const std::string ply = (dir / ("c" + suffix + ".ply")).string();
    const std::string ascii = (dir / ("a" + suffix + ".ply")).string();
    save_cloud(pcd, cloud);
    save_cloud(ply, cloud);
    save_cloud(ascii, cloud, /*binary=*/false);
    expect_same(cloud, load_cloud(pcd), pcd);
    expect_same(cloud, load_cloud(ply), ply);
    expect_same(cloud, load_cloud(ascii), ascii);
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 6);
}

TEST(CloudIo, ReadsPcdFilesWrittenByPcl) {
  const fs::path dir = scratch_dir("cloud_pcl");
  pcl::PointCloud<pcl::PointNormal> source;
  Rng rng(7);
  for (int i = 0; i < 100; ++i) {
    pcl::PointNormal p;
    p.x = static_cast<float>(rng.normal(0, 0.1));
    p.y = static_cast<float>(rng.normal(0, 0.1));
    p.z = static_cast<float>(rng.normal(0.5, 0.1));
    p.normal_x = 0.0f;
    p.normal_y = 0.6f;
    p.normal_z = 0.8f;
    source.push_back(p);
  }
  source.sensor_origin_ = Eigen::Vector4f(0.25f, -0.5f, 0.75f, 0.0f);
  const std::string ascii = (dir / "ascii.pcd").string(), binary = (dir / "binary.pcd").string(),
                    compressed = (dir / "compressed.pcd").string();
  ASSERT_EQ(pcl::io::savePCDFileASCII(ascii, source), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary(binary, source), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(compressed, source), 0);
  for (const std::string& path : {binary, compressed, ascii}) {
    const PointCloud cloud = load_cloud(path);
    ASSERT_EQ(cloud.points.size(), 100u) << path;
    ASSERT_EQ(cloud.normals.size(), 100u) << path;
    EXPECT_EQ(cloud.viewpoint, Eigen::Vector3d(0.25, -0.5, 0.75)) << path;
    const double tolerance = path == ascii ? 1e-6 : 0.0;  // PCL's ascii prints ~8 digits
    for (int i = 0; i < 100; ++i) {
      EXPECT_LE((cloud.points[i] - source[i].getVector3fMap().cast<double>()).norm(), tolerance) << path;
      EXPECT_LE((cloud.normals[i] - Eigen::Vector3d(0.0, 0.6f, 0.8f)).norm(), tolerance) << path;
    }
  }
}

TEST(CloudIo, OrganisedPcdDropsNanPixelsButUnorganisedNanIsAnError) {
  const fs::path dir = scratch_dir("cloud_nan");
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 6\nHEIGHT 2\n"
      "VIEWPOINT 0 0 1 1 0 0 0\nPOINTS 12\nDATA ascii\n";
  std::string body;
  for (int i = 0; i < 12; ++i) body += (i % 5 == 2) ? "nan nan nan\n" : std::to_string(i) + " 0 0\n";
  const std::string organised = write_text(dir / "organised.pcd", header + body);
  const PointCloud cloud = load_cloud(organised, 0);
  EXPECT_EQ(cloud.points.size(), 10u);  // pixels 2 and 7 had no return
  EXPECT_EQ(cloud.points[2], Eigen::Vector3d(3, 0, 0));
  EXPECT_EQ(cloud.viewpoint, Eigen::Vector3d(0, 0, 1));
  std::string flat = header;
  flat.replace(flat.find("WIDTH 6\nHEIGHT 2"), 16, "WIDTH 12\nHEIGHT 1");
  expect_bad_cloud(write_text(dir / "flat.pcd", flat + body), "point 2 (nan, nan, nan) is not finite", 0);
}

TEST(CloudIo, BadFilesThrowFileErrorNamingTheFile) {
  const fs::path dir = scratch_dir("cloud_bad");
  const PointCloud cloud = random_cloud(50, false, 3);
  const std::string good = (dir / "good.pcd").string();
  save_cloud(good, cloud);
  const std::string bytes = read_file(good);
  expect_bad_cloud((dir / "missing.pcd").string(), "no such file");
  expect_bad_cloud(write_text(dir / "empty.pcd", ""), "empty file");
  expect_bad_cloud(write_text(dir / "empty.ply", ""), "empty file");
  expect_bad_cloud(write_text(dir / "cut.pcd", bytes.substr(0, bytes.size() - 100)), "truncated PCD");
  expect_bad_cloud(write_text(dir / "header_only.pcd", bytes.substr(0, 60)), "no DATA line");
  std::string huge = bytes.substr(0, bytes.find("DATA"));
  huge.replace(huge.find("POINTS 50"), 9, "POINTS 900000000000");
  huge.replace(huge.find("WIDTH 50"), 8, "WIDTH 900000000000");
  expect_bad_cloud(write_text(dir / "huge.pcd", huge + "DATA binary\n0123"), "truncated PCD");
  expect_bad_cloud(write_text(dir / "mismatch.pcd",
                              "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 5\nHEIGHT 1\nPOINTS 4\nDATA ascii\n"),
                   "differs from POINTS 4");
  expect_bad_cloud(write_text(dir / "nox.pcd",
                              "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n"
                              "1 2 3\n"),
                   "no x, y, z fields", 0);
  expect_bad_cloud(write_text(dir / "badvp.pcd",
                              "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
                              "VIEWPOINT 0 zero 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n"),
                   "bad VIEWPOINT value 'zero'", 0);
  expect_bad_cloud(write_text(dir / "c.xyz", "1 2 3\n"), "unsupported cloud format '.xyz'");
  expect_bad_cloud(write_text(dir / "noxyz.ply",
                              "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n"),
                   "lacks one of the properties x, y, z", 0);
  // Too few points for features: named with the count.
  PointCloud three;
  three.points = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)};
  for (const char* name : {"three.pcd", "three.ply"}) {
    const std::string path = (dir / name).string();
    save_cloud(path, three);
    expect_bad_cloud(path, "3 points, fewer than the minimum 10");
    EXPECT_EQ(load_cloud(path, 3).points.size(), 3u);
  }
  try {
    compute_features(three);
    ADD_FAILURE() << "no exception for a 3-point cloud";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 points"), std::string::npos) << e.what();
  }
  // An empty cloud is a valid file when the caller accepts it.
  const std::string none = (dir / "none.pcd").string();
  save_cloud(none, PointCloud{});
  EXPECT_TRUE(load_cloud(none, 0).points.empty());
  expect_bad_cloud(none, "0 points, fewer than the minimum 10");
}

TEST(CloudIo, SaveRejectsMismatchedNormals) {
  const fs::path dir = scratch_dir("cloud_bad_save");
  PointCloud cloud = random_cloud(20, true, 4);
  cloud.normals.pop_back();
  EXPECT_THROW(save_cloud((dir / "x.pcd").string(), cloud), std::invalid_argument);
  EXPECT_THROW(save_cloud((dir / "x.txt").string(), random_cloud(20, false, 4)), FileError);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
}

/// Fixed-seed mutations (truncation, random bytes, number-like characters) of valid files
/// of every format: loading either succeeds or throws FileError — never anything else.
TEST(CloudIo, MutatedFilesEitherLoadOrThrowFileError) {
  const fs::path dir = scratch_dir("cloud_mutations");
  PointCloud cloud = random_cloud(40, true, 5);
  save_cloud((dir / "a.pcd").string(), cloud);
  save_cloud((dir / "a.ply").string(), cloud);
  save_cloud((dir / "b.ply").string(), cloud, /*binary=*/false);
  pcl::PointCloud<pcl::PointXYZ> source;
  for (const Eigen::Vector3d& p : cloud.points) source.push_back(pcl::PointXYZ(p.cast<float>().x(), p.cast<float>().y(), p.cast<float>().z()));
  ASSERT_EQ(pcl::io::savePCDFileASCII((dir / "c.pcd").string(), source), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed((dir / "d.pcd").string(), source), 0);
  const TriangleMesh mesh = test::sphere_mesh(0.1, 4, 6);
  for (const char* name : {"m.obj", "m.stl", "m.ply"}) save_mesh((dir / name).string(), mesh);
  Rng rng(99);
  int loaded = 0, refused = 0;
  for (const char* name : {"a.pcd", "a.ply", "b.ply", "c.pcd", "d.pcd", "m.obj", "m.stl", "m.ply"}) {
    const std::string original = read_file((dir / name).string());
    const std::string path = (dir / (std::string("mutant") + fs::path(name).extension().string())).string();
    for (int round = 0; round < 150; ++round) {
      std::string bytes = original;
      const std::uint64_t kind = rng.index(3);
      if (kind == 0) {
        bytes.resize(rng.index(bytes.size()));
      } else {
        for (std::uint64_t k = 0, n = 1 + rng.index(6); k < n; ++k)
          bytes[rng.index(bytes.size())] = kind == 1 ? static_cast<char>(rng.index(256)) : "0123456789-. \nenaifx"[rng.index(20)];
      }
      write_text(path, bytes);
      try {
        if (name[0] == 'm')
          load_mesh(path);
        else
          load_cloud(path, 0);
        ++loaded;
      } catch (const FileError& e) {
        ++refused;
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << " round " << round << ": not a FileError: " << e.what();
      }
    }
  }
  EXPECT_GT(refused, 300);
  EXPECT_GT(loaded, 100);
}

}  // namespace
}  // namespace basin::cloud
