// Test helpers: analytic meshes and analytic single-view clouds (oracles for tests/cloud).
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/cloud/mesh.hpp"
#include "basin/core/rng.hpp"

namespace basin::cloud::test {

constexpr double kPi = 3.14159265358979323846;

/// Axis-aligned box with half-extents h centred at c, outward CCW winding.
inline TriangleMesh box_mesh(const Eigen::Vector3d& h, const Eigen::Vector3d& c = Eigen::Vector3d::Zero()) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(c + Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

/// UV sphere of radius r centred at c: `rings` latitude bands, `segments` longitudes.
inline TriangleMesh sphere_mesh(double r, int rings = 64, int segments = 128,
                                const Eigen::Vector3d& c = Eigen::Vector3d::Zero()) {
  TriangleMesh m;
  m.vertices.push_back(c + Eigen::Vector3d(0, 0, r));
  for (int i = 1; i < rings; ++i) {
    const double theta = kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      m.vertices.push_back(c + r * Eigen::Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                                   std::cos(theta)));
    }
  }
  m.vertices.push_back(c + Eigen::Vector3d(0, 0, -r));
  const int south = static_cast<int>(m.vertices.size()) - 1;
  const auto at = [&](int ring, int j) { return 1 + (ring - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) m.triangles.emplace_back(0, at(1, j), at(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      m.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  for (int j = 0; j < segments; ++j) m.triangles.emplace_back(south, at(rings - 1, j + 1), at(rings - 1, j));
  return m;
}

/// A single-view cloud of the graph z = h(x, y) seen from straight above: a regular grid
/// of spacing `step` over the points where `inside(x, y)`, with N(0, noise²) added to z
/// (the depth direction), and the viewpoint at (0, 0, view_height).
inline PointCloud graph_cloud(const std::function<double(double, double)>& h,
                              const std::function<bool(double, double)>& inside, double extent, double step,
                              double noise, std::uint64_t seed, double view_height = 0.6) {
  Rng rng(seed);
  PointCloud cloud;
  cloud.viewpoint = Eigen::Vector3d(0, 0, view_height);
  const int n = static_cast<int>(std::floor(extent / step));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const double x = i * step, y = j * step;
      if (!inside(x, y)) continue;
      cloud.points.emplace_back(x, y, h(x, y) + noise * rng.normal());
    }
  return cloud;
}

/// A fresh scratch directory for one test.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("basin_test_cloud_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string write_text(const std::filesystem::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
  return path.string();
}

inline double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace basin::cloud::test
