// Trials on user meshes (ODE trimeshes) in several threads at once: every run must equal the
// same run made alone, bit for bit, and nothing may crash. Debian's ODE is built without its
// OU extension, so its trimesh collider keeps shared state; the simulator serialises trimesh
// collision (sim/world.cpp), which this test stresses.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "basin/objects/mesh_builder.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/world.hpp"

namespace basin::sim {
namespace {

const hand::HandModel& softhand() {
  static const hand::HandModel model = hand::HandModel::softhand();
  return model;
}

/// The hand lowered beside a mesh box and closed: 400 steps with hand–trimesh and
/// trimesh–table contacts (the fingers push the box along the table). The object's final pose.
Pose squeeze_mesh(const hand::HandModel& hand, const objects::Object& object, double offset) {
  // Fingers down (the palm frame's +z), the palm's inner side towards −x: the fingers come
  // down along the box's +x side and close over it.
  const Pose start(Eigen::Vector3d(0.05 + offset, 0.0, 0.36), Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY())));
  Simulation sim(hand, &object, WorldOptions{}, start, 0.0);
  for (int k = 0; k < 400; ++k) {
    Pose target = start;
    target.position.z() -= 0.10 * std::min(1.0, k / 200.0);
    sim.set_wrist_target(target);
    sim.set_motor(std::min(1.0, k / 300.0));
    if (!sim.step()) break;
  }
  return sim.object_pose();
}

TEST(ParallelMeshes, TrimeshTrialsInThreadsEqualTheSameTrialsAlone) {
  const hand::HandModel& hand = softhand();
  std::vector<objects::Object> objects;
  objects.push_back(objects::object_from_mesh(objects::box_mesh(Eigen::Vector3d(0.06, 0.06, 0.10)), "box_mesh"));
  objects.push_back(objects::object_from_mesh(objects::box_mesh(Eigen::Vector3d(0.05, 0.08, 0.07)), "flat_box_mesh"));
  ASSERT_TRUE(objects[0].shapes.empty());
  constexpr int kRuns = 8;
  std::vector<Pose> alone(kRuns);
  for (int r = 0; r < kRuns; ++r) alone[static_cast<std::size_t>(r)] = squeeze_mesh(hand, objects[r % 2], 0.002 * r);
  for (int round = 0; round < 2; ++round) {
    std::vector<Pose> together(kRuns);
    std::vector<std::thread> threads;
    for (int r = 0; r < kRuns; ++r)
      threads.emplace_back([&, r] { together[static_cast<std::size_t>(r)] = squeeze_mesh(hand, objects[r % 2], 0.002 * r); });
    for (std::thread& t : threads) t.join();
    for (int r = 0; r < kRuns; ++r) {
      EXPECT_EQ(together[static_cast<std::size_t>(r)].position, alone[static_cast<std::size_t>(r)].position) << "run " << r;
      EXPECT_EQ(together[static_cast<std::size_t>(r)].rotation.coeffs(), alone[static_cast<std::size_t>(r)].rotation.coeffs()) << "run " << r;
    }
  }
  // The squeeze moved the boxes (the hand touched them): the test exercises contacts.
  int moved = 0;
  for (int r = 0; r < kRuns; ++r)
    moved += (alone[static_cast<std::size_t>(r)].position - objects[r % 2].table_T_object.position).norm() > 1e-4;
  EXPECT_GT(moved, 0);
}

}  // namespace
}  // namespace basin::sim
