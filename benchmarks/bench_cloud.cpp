// Cost of the cloud module's two hot paths: surface features and the depth camera.
//
// Features: a single view of a sphere of radius 6 cm (a 16 k-triangle UV mesh) sensed by
// the default camera (320 × 240, 45°, 0.65 m, 0.5 mm noise): about 2 000 points, ~2.2 mm
// apart. Timed: PCA normals only (with_normals) and the full features (normals +
// quadric curvature + frame, compute_surface_points) at radius 10, 15, 20 mm.
// Counter time_per_1k_points = CPU seconds per 1 000 points.
// Peers at 15 mm on the same machine kind (FACTS): CGAL jet fitting ~94 ms, PCL normals +
// PrincipalCurvaturesEstimation ~37 ms per 1 000 points.
//
// Render: sense() of a sphere of radius 0.25 m (16 128 triangles) that fills most of the
// 320 × 240 image from 0.65 m: one ray per pixel plus ~20 000 coverage rays, each call
// building its own ray-casting hierarchy. BM_Coverage times the coverage alone
// (visible_area_fraction, hierarchy included); the image costs the difference.
// Counter rays_per_s = (pixels + coverage samples) per second.
// Reference: ODE ray geoms (closest hit) against the same mesh measured ~1.6 µs per ray
// here (the first sensor implementation): ~125 ms for the image alone.
//
// Run:  build/bin/bench_cloud --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "basin/cloud/features.hpp"
#include "basin/cloud/sensor.hpp"
#include "../tests/cloud/shapes.hpp"  // the same analytic meshes the tests use

namespace {

using namespace basin::cloud;


const PointCloud& sensed_sphere() {
  static const PointCloud cloud = [] {
    basin::Rng rng(1);
    return sense(test::sphere_mesh(0.06, 64, 128), CameraParams{}, rng).cloud;
  }();
  return cloud;
}

void per_1k_points(benchmark::State& state, std::size_t points) {
  state.counters["points"] = static_cast<double>(points);
  state.counters["time_per_1k_points"] =  // seconds (printed with an SI prefix: 9.9m = 9.9 ms)
      benchmark::Counter(static_cast<double>(points) / 1000.0,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Normals(benchmark::State& state) {
  const PointCloud& cloud = sensed_sphere();
  FeatureOptions options;
  options.radius = state.range(0) / 1000.0;
  for (auto _ : state) benchmark::DoNotOptimize(with_normals(cloud, options));
  per_1k_points(state, cloud.points.size());
}
BENCHMARK(BM_Normals)->Arg(15)->Unit(benchmark::kMillisecond);

void BM_Features(benchmark::State& state) {
  const PointCloud& cloud = sensed_sphere();
  FeatureOptions options;
  options.radius = state.range(0) / 1000.0;
  std::size_t features = 0;
  for (auto _ : state) {
    const std::vector<SurfacePoint> points = compute_surface_points(cloud, options);
    features = points.size();
    benchmark::DoNotOptimize(points.data());
  }
  per_1k_points(state, cloud.points.size());
  state.counters["features"] = static_cast<double>(features);
}
BENCHMARK(BM_Features)->Arg(10)->Arg(15)->Arg(20)->Unit(benchmark::kMillisecond);

const TriangleMesh& big_sphere() {
  static const TriangleMesh mesh = test::sphere_mesh(0.25, 64, 128);
  return mesh;
}

void BM_Render(benchmark::State& state) {
  const TriangleMesh& mesh = big_sphere();
  CameraParams camera;
  std::size_t points = 0;
  for (auto _ : state) {
    basin::Rng rng(2);
    const SensedCloud sensed = sense(mesh, camera, rng);
    points = sensed.cloud.points.size();
    benchmark::DoNotOptimize(sensed.coverage);
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["points"] = static_cast<double>(points);
  state.counters["rays_per_s"] = benchmark::Counter(camera.width * camera.height + kCoverageSamples,
                                                    benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Render)->Unit(benchmark::kMillisecond);

void BM_Coverage(benchmark::State& state) {
  const TriangleMesh& mesh = big_sphere();
  const CameraParams camera;
  for (auto _ : state) benchmark::DoNotOptimize(visible_area_fraction(mesh, camera));
  state.counters["samples"] = kCoverageSamples;
}
BENCHMARK(BM_Coverage)->Unit(benchmark::kMillisecond);

}  // namespace
