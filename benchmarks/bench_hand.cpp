// Micro-benchmarks of basin::hand: forward kinematics (fast path, templated double, Jet),
// posing the collision shapes, and the penetration of a 5 000-point cloud into the hand.
// Targets on one core: FK ≤ 2 µs, penetration ≤ 100 µs. Run e.g.
//   build/bin/bench_hand --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <ceres/jet.h>  // header-only Jet, for the cost of autodiff through the kinematics

#include "basin/core/rng.hpp"
#include "basin/hand/geometry.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"

namespace {

using namespace basin;
using namespace basin::hand;

const HandModel& model() {
  static const HandModel m = HandModel::softhand();
  return m;
}

Pose wrist_pose() {
  return Pose(Eigen::Vector3d(0.1, -0.2, 0.3),
              Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2).normalized());
}

/// 5 000 points on a sphere of radius 4 cm held in the half-closed hand (an object being
/// grasped): many points lie near the fingers and palm, some inside them.
std::vector<Eigen::Vector3d> object_cloud(HandData& data) {
  const HandModel& m = model();
  forward_kinematics(m, data, wrist_pose(), free_space_closing(m, 0.5));
  const Pose& world_T_palm = data.world_T_link[static_cast<std::size_t>(m.palm_link())];
  const Eigen::Vector3d centre = world_T_palm * Eigen::Vector3d(0.05, 0.0, 0.12);
  Rng rng(7);
  std::vector<Eigen::Vector3d> cloud;
  while (cloud.size() < 5000) {
    const Eigen::Vector3d n(rng.normal(), rng.normal(), rng.normal());
    cloud.push_back(centre + 0.04 * n.normalized());
  }
  return cloud;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const HandModel& m = model();
  HandData data(m);
  const Eigen::VectorXd q = free_space_closing(m, 0.5);
  const Pose wrist = wrist_pose();
  for (auto _ : state) {
    forward_kinematics(m, data, wrist, q);
    benchmark::DoNotOptimize(data.world_T_link.back().position.data());
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_ForwardKinematicsTemplatedDouble(benchmark::State& state) {
  const HandModel& m = model();
  const Eigen::VectorXd q = free_space_closing(m, 0.5);
  const Pose wrist = wrist_pose();
  std::vector<Pose> poses;
  for (auto _ : state) {
    forward_kinematics_t<double>(m, wrist, q.data(), poses);
    benchmark::DoNotOptimize(poses.back().position.data());
  }
}
BENCHMARK(BM_ForwardKinematicsTemplatedDouble);

void BM_ForwardKinematicsJet25(benchmark::State& state) {  // 6 wrist + 19 joint derivatives
  using Jet = ceres::Jet<double, 25>;
  const HandModel& m = model();
  const Eigen::VectorXd q0 = free_space_closing(m, 0.5);
  std::vector<Jet> q(19);
  for (int k = 0; k < 19; ++k) q[static_cast<std::size_t>(k)] = Jet(q0[k], 6 + k);
  Eigen::Matrix<Jet, 6, 1> xi;
  for (int i = 0; i < 6; ++i) xi[i] = Jet(0.0, i);
  const PoseT<Jet> reference = wrist_pose().cast<Jet>();
  std::vector<PoseT<Jet>> poses;
  for (auto _ : state) {
    const PoseT<Jet> wrist = pose_exp_about<Jet>(reference, xi);
    forward_kinematics_t<Jet>(m, wrist, q.data(), poses);
    benchmark::DoNotOptimize(poses.back().position.data());
  }
}
BENCHMARK(BM_ForwardKinematicsJet25);

void BM_UpdateGeometry(benchmark::State& state) {
  const HandModel& m = model();
  HandData data(m);
  forward_kinematics(m, data, wrist_pose(), free_space_closing(m, 0.5));
  for (auto _ : state) {
    update_geometry(m, data);
    benchmark::DoNotOptimize(data.aabb_max.data());
  }
}
BENCHMARK(BM_UpdateGeometry);

// FK + posing the shapes + penetration: what one collision check of a candidate costs.
void BM_PenetrationLinear5000(benchmark::State& state) {
  const HandModel& m = model();
  HandData data(m);
  const std::vector<Eigen::Vector3d> cloud = object_cloud(data);
  const Eigen::VectorXd q = free_space_closing(m, 0.5);
  Penetration p;
  for (auto _ : state) {
    forward_kinematics(m, data, wrist_pose(), q);
    p = max_penetration(m, data, cloud);
    benchmark::DoNotOptimize(p.depth);
  }
  state.counters["depth_mm"] = 1e3 * p.depth;
}
BENCHMARK(BM_PenetrationLinear5000);

void BM_PenetrationGrid5000(benchmark::State& state) {
  const HandModel& m = model();
  HandData data(m);
  const std::vector<Eigen::Vector3d> cloud = object_cloud(data);
  const PointGrid grid(cloud, 0.01);  // built once per object, reused for every candidate
  const Eigen::VectorXd q = free_space_closing(m, 0.5);
  Penetration p;
  for (auto _ : state) {
    forward_kinematics(m, data, wrist_pose(), q);
    p = max_penetration(m, data, grid);
    benchmark::DoNotOptimize(p.depth);
  }
  state.counters["depth_mm"] = 1e3 * p.depth;
}
BENCHMARK(BM_PenetrationGrid5000);

void BM_PointGridBuild5000(benchmark::State& state) {
  HandData data(model());
  const std::vector<Eigen::Vector3d> cloud = object_cloud(data);
  for (auto _ : state) {
    PointGrid grid(cloud, 0.01);
    benchmark::DoNotOptimize(grid.size());
  }
}
BENCHMARK(BM_PointGridBuild5000);

void BM_ClosestPointsOnLink5000(benchmark::State& state) {
  const HandModel& m = model();
  HandData data(m);
  const std::vector<Eigen::Vector3d> cloud = object_cloud(data);
  const int link = m.link_index("index_distal");
  std::vector<SurfacePoint> out;
  for (auto _ : state) {
    closest_points_on_link(m, data, link, cloud, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ClosestPointsOnLink5000);

}  // namespace
