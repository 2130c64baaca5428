// Kernel-density evaluation cost: log Q(s) of a PoseDensity (Eq. 18) per query.
//
// Setup: N kernels on a sphere of radius 0.1 m (a 20 cm object's surface, ~0.126 m²),
// orientations the surface frame (z along the outward normal, x from a fixed world axis,
// so neighbouring kernels have similar orientations — the costly case, where every
// kernel in range contributes), σ_p = 5 mm, κ = 200. Queries: a random kernel's pose
// perturbed by its own kernel (position + N(0, σ_p²), orientation ~ Θ(·|q_j, κ)), 4096 of
// them, cycled. Truncation at 3 σ_p and 5 σ_p, and exact (every kernel).
//
// Counters: kernels_in_range = mean number of kernels within the cut-off per query.
// Peer numbers (Nuklei, kd-tree, 10 mm triangular support, same machine kind): N = 10 000
// about 2.4 µs/query, N = 100 000 about 25 µs.
//
// Run:  build/bin/bench_density --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "basin/density/kde.hpp"
#include "basin/density/kernels.hpp"

namespace {

using basin::Pose;
using basin::Rng;
using basin::density::PoseDensity;
using basin::density::Truncation;

constexpr double kSigma = 0.005;
constexpr double kKappa = 200.0;

Eigen::Quaterniond surface_frame(const Eigen::Vector3d& normal) {
  const Eigen::Vector3d z = normal.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - z.y() * z;
  x.normalize();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return Eigen::Quaterniond(r).normalized();
}

std::vector<Pose> surface_kernels(int n, Rng& rng) {
  std::vector<Pose> out(n);
  for (auto& s : out) {
    const Eigen::Vector3d normal = rng.normal_vector<3>().normalized();
    s = Pose(0.1 * normal, surface_frame(normal));
  }
  return out;
}

std::vector<Pose> queries_near(const std::vector<Pose>& kernels, int n, Rng& rng) {
  std::vector<Pose> out(n);
  for (auto& s : out) {
    const Pose& c = kernels[rng.index(kernels.size())];
    s = Pose(c.position + kSigma * rng.normal_vector<3>(), basin::density::sample_theta(c.rotation, kKappa, rng));
  }
  return out;
}

/// Args: N, cut-off in tenths of σ_p (0 = exact).
void BM_PoseDensityLogPdf(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double cutoff = state.range(1) / 10.0;
  Rng rng(1234);
  const std::vector<Pose> kernels = surface_kernels(n, rng);
  const std::vector<double> weights(n, 1.0);
  const PoseDensity density(kernels, weights, kSigma, kKappa, Truncation{cutoff});
  const std::vector<Pose> queries = queries_near(kernels, 4096, rng);
  std::size_t i = 0;
  double sink = 0.0;
  for (auto _ : state) {
    sink += density.log_pdf(queries[i]);
    i = (i + 1) & 4095;
  }
  benchmark::DoNotOptimize(sink);
  // Mean number of kernels within the cut-off (outside the timed loop).
  if (cutoff > 0) {
    double in_range = 0;
    for (int q = 0; q < 256; ++q)
      for (const Pose& k : kernels) in_range += (k.position - queries[q].position).norm() <= cutoff * kSigma;
    state.counters["kernels_in_range"] = in_range / 256;
  } else {
    state.counters["kernels_in_range"] = n;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PoseDensityLogPdf)
    ->ArgNames({"N", "cutoff_x10"})
    ->ArgsProduct({{1000, 10000, 100000}, {30, 50, 0}})
    ->Unit(benchmark::kMicrosecond);

void BM_SampleTheta(benchmark::State& state) {
  Rng rng(5);
  const Eigen::Quaterniond mu = Eigen::Quaterniond(0.3, 0.1, -0.5, 0.8).normalized();
  const double kappa = static_cast<double>(state.range(0));
  double sink = 0;
  for (auto _ : state) sink += basin::density::sample_theta(mu, kappa, rng).w();
  benchmark::DoNotOptimize(sink);
}
BENCHMARK(BM_SampleTheta)->Arg(1)->Arg(200)->Arg(100000);

void BM_LogC4(benchmark::State& state) {
  const double kappa = static_cast<double>(state.range(0));
  double sink = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kappa);
    sink += basin::density::log_c4(kappa);
  }
  benchmark::DoNotOptimize(sink);
}
BENCHMARK(BM_LogC4)->Arg(5)->Arg(200);

}  // namespace
