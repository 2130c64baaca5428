// Micro-benchmarks of the object catalogue: building objects, mass properties, point to
// simulator-shape distances, and one default single view (the cost of `basin sense`).
//   build/bin/bench_objects --benchmark_format=json --benchmark_out=bench_objects.json
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "basin/cloud/sensor.hpp"
#include "basin/core/rng.hpp"
#include "basin/objects/mass_properties.hpp"
#include "basin/objects/object.hpp"

namespace {

using namespace basin;

const std::vector<std::string> kNames = {"colander", "mug_round", "kettle", "bucket"};

void BM_MakeObject(benchmark::State& state) {
  const std::string& name = kNames[state.range(0)];
  for (auto _ : state) benchmark::DoNotOptimize(objects::make_object(name));
  state.SetLabel(name);
}
BENCHMARK(BM_MakeObject)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

void BM_SolidMassProperties(benchmark::State& state) {
  const objects::Object o = objects::make_object(kNames[state.range(0)]);
  for (auto _ : state) benchmark::DoNotOptimize(objects::solid_mass_properties(o.mesh, 1000.0));
  state.SetLabel(kNames[state.range(0)] + " " + std::to_string(o.mesh.triangles.size()) + " triangles");
}
BENCHMARK(BM_SolidMassProperties)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

// Distance from one point to the nearest of an object's shapes (brute force over shapes).
void BM_DistanceToShapes(benchmark::State& state) {
  const objects::Object o = objects::make_object(kNames[state.range(0)]);
  Rng rng(1);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 1024; ++i)
    points.emplace_back(rng.uniform(o.bounds_min.x(), o.bounds_max.x()), rng.uniform(o.bounds_min.y(), o.bounds_max.y()),
                        rng.uniform(o.bounds_min.z(), o.bounds_max.z()));
  std::size_t i = 0;
  for (auto _ : state) {
    double best = 1e9;
    for (const auto& s : o.shapes) best = std::min(best, objects::signed_distance(s, points[i++ & 1023]));
    benchmark::DoNotOptimize(best);
  }
  state.SetLabel(kNames[state.range(0)] + " " + std::to_string(o.shapes.size()) + " shapes");
}
BENCHMARK(BM_DistanceToShapes)->DenseRange(0, 3);

void BM_SenseDefaultView(benchmark::State& state) {
  const objects::Object o = objects::make_object(kNames[state.range(0)]);
  const cloud::TriangleMesh world = objects::world_mesh(o);
  const cloud::CameraParams camera = objects::camera_looking_at(o);
  for (auto _ : state) {
    Rng rng(7);
    benchmark::DoNotOptimize(cloud::sense(world, camera, rng));
  }
  state.SetLabel(kNames[state.range(0)]);
}
BENCHMARK(BM_SenseDefaultView)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace
