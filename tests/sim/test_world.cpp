// The ODE world and the adaptive synergy: free-space closing against forward kinematics,
// the merged rolling-joint model against the two-hinge model, adaptivity when a phalanx is
// blocked, instability detection.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "basin/core/rng.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"
#include "basin/objects/mesh_builder.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/hand_layout.hpp"
#include "basin/sim/world.hpp"

namespace basin::sim {
namespace {

const hand::HandModel& softhand() {
  static const hand::HandModel model = hand::HandModel::softhand();
  return model;
}

Pose some_wrist_pose() {
  return Pose(Eigen::Vector3d(0.1, -0.2, 0.5), Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())));
}

// The SoftHand as simulated: body 0 = wrist + palm; 19 dynamic bodies, one per coordinate;
// rolling joints merged (gain 2), abductions plain (gain 1).
TEST(HandLayout, SoftHandHasOneHingePerCoordinate) {
  const hand::HandModel& hand = softhand();
  const HandLayout layout = HandLayout::build(hand);
  ASSERT_EQ(static_cast<int>(layout.bodies.size()), hand.num_dofs() + 1);
  int merged = 0;
  for (std::size_t b = 1; b < layout.bodies.size(); ++b) {
    const BodySpec& s = layout.bodies[b];
    EXPECT_GT(s.mass, 0.0) << s.name;
    EXPECT_EQ(layout.dof_body[static_cast<std::size_t>(s.dof)], static_cast<int>(b));
    if (s.gain == 2.0) ++merged;
  }
  EXPECT_EQ(merged, 14);  // 2 thumb + 4 × 3 finger flexion joints
  EXPECT_EQ(layout.roll_links.size(), 14u);
  EXPECT_EQ(layout.link_body[static_cast<std::size_t>(hand.link_index("palm"))], 0);
  // Total mass of the dynamic bodies = the URDF's mass of every link but the wrist and palm.
  double urdf = 0.0, sim = 0.0;
  for (int l = 0; l < hand.num_links(); ++l)
    if (hand.link(l).has_inertial && layout.link_body[static_cast<std::size_t>(l)] != 0) urdf += hand.link(l).inertial.mass;
  for (std::size_t b = 1; b < layout.bodies.size(); ++b) sim += layout.bodies[b].mass;
  EXPECT_NEAR(sim, urdf, 1e-12);
}

// The merged hinge reproduces the two-hinge rolling joint exactly at q = 0 and at full
// flexion, and within a few mm in between (analytic bound: 0.082·13 mm per rolling joint).
TEST(HandLayout, MergedRollingJointsMatchForwardKinematics) {
  const hand::HandModel& hand = softhand();
  hand::HandData data(hand);
  const Pose wrist = some_wrist_pose();
  double worst_mid = 0.0;
  for (double sigma : {0.0, 0.1, 0.25, 0.4, 0.5, 0.6, 0.75, 0.9, 1.0}) {
    const Eigen::VectorXd q = hand::free_space_closing(hand, sigma);
    hand::forward_kinematics(hand, data, wrist, q);
    const std::vector<Pose> sim = simulated_link_poses(hand, wrist, q);
    for (int l = 0; l < hand.num_links(); ++l) {
      const double dp = (sim[static_cast<std::size_t>(l)].position - data.world_T_link[static_cast<std::size_t>(l)].position).norm();
      const double dr = rotation_angle(sim[static_cast<std::size_t>(l)].rotation, data.world_T_link[static_cast<std::size_t>(l)].rotation);
      EXPECT_LT(dr, 1e-9) << hand.link(l).name << " at sigma " << sigma;
      if (sigma == 0.0 || sigma == 1.0) {
        EXPECT_LT(dp, 1e-9) << hand.link(l).name << " at sigma " << sigma;
      }
      EXPECT_LT(dp, 0.003) << hand.link(l).name << " at sigma " << sigma;
      worst_mid = std::max(worst_mid, dp);
    }
  }
  EXPECT_GT(worst_mid, 1e-4);  // the approximation is real (the test could fail)
}

// In free space (no gravity) the simulated hand settles at the free-space closing
// free_space_closing(σ), and its links where forward kinematics puts them.
TEST(Simulation, FreeSpaceClosingMatchesForwardKinematics) {
  const hand::HandModel& hand = softhand();
  hand::HandData data(hand);
  WorldOptions options;
  options.gravity = 0.0;
  const Pose wrist = some_wrist_pose();
  for (double sigma : {0.0, 0.5, 1.0}) {
    Simulation sim(hand, nullptr, options, wrist, 0.0);
    sim.set_motor(sigma);
    for (int k = 0; k < 1000; ++k) ASSERT_TRUE(sim.step()) << sim.failure_reason();
    const Eigen::VectorXd q_free = hand::free_space_closing(hand, sigma);
    const Eigen::VectorXd q = sim.configuration();
    EXPECT_LT((q - q_free).cwiseAbs().maxCoeff(), 1e-3) << "sigma " << sigma;
    EXPECT_NEAR(sim.tendon_tension(), sigma * hand.synergy().closing_multiplier, 1e-3);
    hand::forward_kinematics(hand, data, wrist, q_free);
    const std::vector<Pose> links = sim.link_poses();
    for (int l = 0; l < hand.num_links(); ++l) {
      EXPECT_LT((links[static_cast<std::size_t>(l)].position - data.world_T_link[static_cast<std::size_t>(l)].position).norm(), 0.004)
          << hand.link(l).name << " sigma " << sigma;
      EXPECT_LT(rotation_angle(links[static_cast<std::size_t>(l)].rotation, data.world_T_link[static_cast<std::size_t>(l)].rotation), 0.01)
          << hand.link(l).name << " sigma " << sigma;
    }
  }
}

// The kinematic wrist follows its targets exactly, and the hand moves with it.
TEST(Simulation, WristFollowsTargets) {
  const hand::HandModel& hand = softhand();
  Simulation sim(hand, nullptr, WorldOptions{}, Pose(), 0.0);
  Pose target = some_wrist_pose();
  for (int k = 0; k < 200; ++k) {
    Pose p;
    const double s = (k + 1) / 200.0;
    p.position = s * target.position;
    p.rotation = Eigen::Quaterniond::Identity().slerp(s, target.rotation);
    sim.set_wrist_target(p);
    ASSERT_TRUE(sim.step()) << sim.failure_reason();
  }
  EXPECT_LT((sim.wrist_pose().position - target.position).norm(), 1e-12);
  EXPECT_LT(rotation_angle(sim.wrist_pose().rotation, target.rotation), 1e-9);
  const Pose palm = sim.link_poses()[static_cast<std::size_t>(hand.link_index("palm"))];
  const Pose expected = target * hand::wrist_T_link(hand, hand.link_index("palm"), sim.configuration());
  EXPECT_LT((palm.position - expected.position).norm(), 1e-9);
  // Every chain hangs from its own kinematic twin of the wrist: all of them came along
  // (within the hinges' soft-constraint give after a 2.7 m/s move, well under a millimetre).
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(sim.step()) << sim.failure_reason();
  const std::vector<Pose> links = sim.link_poses();
  const std::vector<Pose> expect = simulated_link_poses(hand, target, sim.configuration());
  for (int l = 0; l < hand.num_links(); ++l)
    EXPECT_LT((links[static_cast<std::size_t>(l)].position - expect[static_cast<std::size_t>(l)].position).norm(), 1e-3) << hand.link(l).name;
}

// Puts a fixed 10 mm cube 1 mm in front of the index proximal phalanx of the open hand (its
// palmar face is at +x, the face's half thickness the link box's half extent along z),
// spanning the middle of the phalanx, clear of the knuckle and of the next phalanx. Returns
// the link's index.
int block_index_proximal(const hand::HandModel& hand, Simulation& sim) {
  const int index_proximal = hand.link_index("index_proximal");
  const hand::Shape& shape = hand.link(index_proximal).shapes[0];
  const Eigen::Vector3d centre = sim.link_poses()[static_cast<std::size_t>(index_proximal)] * shape.link_T_shape.position;
  const double front = centre.x() + shape.half_extents.z();
  sim.add_static_box(Pose(Eigen::Vector3d(front + 0.001 + 0.005, centre.y(), centre.z() - 0.003), Eigen::Quaterniond::Identity()),
                     Eigen::Vector3d(0.01, 0.010, 0.01));
  return index_proximal;
}

// Adaptivity: with the index proximal phalanx held by a fixed box, the index finger's
// inner joint stops while every other finger and the thumb still reach their free-space
// closure at σ = 1 (a tension-shared tendon, not independent joint servos).
TEST(Simulation, BlockedPhalanxStopsWhileOthersClose) {
  const hand::HandModel& hand = softhand();
  WorldOptions options;
  options.gravity = 0.0;
  Simulation sim(hand, nullptr, options, Pose(), 0.0);
  const int index_proximal = block_index_proximal(hand, sim);
  ASSERT_TRUE(sim.step());
  for (int l = 0; l < hand.num_links(); ++l) ASSERT_EQ(sim.contacts().obstacle_contacts_per_link[static_cast<std::size_t>(l)], 0) << hand.link(l).name;
  sim.set_motor(1.0);
  int touching_steps = 0;
  for (int k = 0; k < 1500; ++k) {
    ASSERT_TRUE(sim.step()) << sim.failure_reason();
    if (k >= 1300 && sim.contacts().obstacle_contacts_per_link[static_cast<std::size_t>(index_proximal)] > 0) ++touching_steps;
  }
  const Eigen::VectorXd q = sim.configuration();
  const Eigen::VectorXd q_free = hand::free_space_closing(hand, 1.0);
  const int blocked = hand.find_dof("index_inner_joint");
  EXPECT_LT(q[blocked], 0.25 * q_free[blocked]) << "the blocked joint kept closing";
  EXPECT_GT(touching_steps, 100) << "the index proximal link does not rest on the box";
  for (const char* finger : {"thumb", "middle", "ring", "little"})
    for (const char* joint : {"inner", "middle", "outer"}) {
      const std::string name = std::string(finger) + "_" + joint + "_joint";
      const int k = hand.find_dof(name);
      if (k < 0) continue;  // the thumb has no middle joint
      EXPECT_NEAR(q[k], q_free[k], 0.02) << name;
    }
  // The tendon tension rose above its free-space value: the blocked joint's share of the
  // tendon displacement is missing.
  EXPECT_GT(sim.tendon_tension(), hand.synergy().closing_multiplier + 0.1);
}

// The squeeze adds s·(λ_max − λ₁)/k_t to the tendon command: at the open hand (q = q_free(0))
// the first step's tension is exactly that times k_t; a blocked hand closed at σ = 1 sits
// well below the cap and, squeezed, pulls at the model's tension, just below the cap.
TEST(Simulation, SqueezeDrivesTheTendonToItsCap) {
  const hand::HandModel& hand = softhand();
  WorldOptions options;
  options.gravity = 0.0;
  const double lambda1 = hand.synergy().closing_multiplier;
  ASSERT_LT(lambda1 + 0.5, options.max_tendon_tension);
  {
    Simulation sim(hand, nullptr, options, Pose(), 0.0);
    sim.set_squeeze(0.5);
    EXPECT_EQ(sim.squeeze(), 0.5);
    ASSERT_TRUE(sim.step());
    EXPECT_NEAR(sim.tendon_tension(), 0.5 * (options.max_tendon_tension - lambda1), 1e-9);
    sim.set_squeeze(2.0);
    EXPECT_EQ(sim.squeeze(), 1.0);
    sim.set_squeeze(std::nan(""));
    EXPECT_EQ(sim.squeeze(), 0.0);
  }
  // The index blocked by a box in front of its proximal phalanx.
  Simulation sim(hand, nullptr, options, Pose(), 0.0);
  block_index_proximal(hand, sim);
  sim.set_motor(1.0);
  for (int k = 0; k < 1500; ++k) ASSERT_TRUE(sim.step()) << sim.failure_reason();
  const double closed = sim.tendon_tension();
  EXPECT_GT(closed, lambda1 + 0.1);
  EXPECT_LT(closed, options.max_tendon_tension - 0.5) << "blocked, the hand already pulls near the cap";
  sim.set_squeeze(1.0);
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(sim.step()) << sim.failure_reason();
  // Settled: the tension is the model's, min(λ_max, k_t·(t_cmd(1) + (λ_max − λ₁)/k_t − R·q)),
  // with q the hinges' raw angles: just below the cap, as the higher tension presses the
  // closed joints into their stops (limit_margin beyond the limits; R·q a few hundredths
  // above R·q_free(1)).
  const double k_t = options.tendon_stiffness;
  const double command = lambda1 / k_t + hand::tendon_displacement(hand, hand::free_space_closing(hand, 1.0)) +
                         (options.max_tendon_tension - lambda1) / k_t;
  const double model = std::min(options.max_tendon_tension, k_t * (command - hand.synergy().transmission.dot(sim.raw_configuration())));
  EXPECT_NEAR(sim.tendon_tension(), model, 1e-4);
  EXPECT_GT(sim.tendon_tension(), options.max_tendon_tension - 0.15);
  EXPECT_GT(sim.tendon_tension(), closed + 0.5);
}

// A body teleported into another is caught as deep interpenetration, not a crash.
TEST(Simulation, TeleportedObjectIsDetected) {
  const hand::HandModel& hand = softhand();
  const objects::Object pan = objects::make_object("saucepan");
  Simulation sim(hand, &pan, WorldOptions{}, Pose(Eigen::Vector3d(0, 0, 0.6), Eigen::Quaterniond::Identity()), 0.0);
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(sim.step()) << sim.failure_reason();
  Pose sunk = pan.table_T_object;
  sunk.position.z() -= 0.04;  // 4 cm into the table
  sim.teleport_object(sunk);
  EXPECT_FALSE(sim.step());
  EXPECT_FALSE(sim.ok());
  EXPECT_NE(sim.failure_reason().find("interpenetration"), std::string::npos) << sim.failure_reason();
  EXPECT_FALSE(sim.step());  // stays failed
}

// An object resting on the table stays at rest (contact parameters keep it still).
TEST(Simulation, ObjectRestsOnTable) {
  const hand::HandModel& hand = softhand();
  for (const char* name : {"saucepan", "colander"}) {
    const objects::Object o = objects::make_object(name);
    Simulation sim(hand, &o, WorldOptions{}, Pose(Eigen::Vector3d(0, 0, 0.8), Eigen::Quaterniond::Identity()), 0.0);
    for (int k = 0; k < 500; ++k) ASSERT_TRUE(sim.step()) << name << ": " << sim.failure_reason();
    EXPECT_LT((sim.object_pose().position - o.table_T_object.position).norm(), 0.002) << name;
    EXPECT_LT(rotation_angle(sim.object_pose().rotation, o.table_T_object.rotation), 0.01) << name;
    EXPECT_GT(sim.contacts().object_table_contacts, 0) << name;
  }
}

// Object–table contacts beyond max_object_table_contacts are thinned to the support
// polygon's extreme points: the colander's foot ring (84 points) rests where it rests with
// all of them, with at most 16 joints; an object with few points (saucepan, 4) is not
// touched at all — its run is the same bit for bit as with thinning switched off.
TEST(Simulation, ObjectTableContactsAreThinned) {
  const hand::HandModel& hand = softhand();
  const Pose far(Eigen::Vector3d(0, 0, 0.8), Eigen::Quaterniond::Identity());
  WorldOptions all;
  all.max_object_table_contacts = 0;
  for (const char* name : {"colander", "saucepan"}) {
    const objects::Object o = objects::make_object(name);
    Simulation thin(hand, &o, WorldOptions{}, far, 0.0), full(hand, &o, all, far, 0.0);
    int most_thin = 0, most_full = 0;
    for (int k = 0; k < 300; ++k) {
      ASSERT_TRUE(thin.step()) << name << ": " << thin.failure_reason();
      ASSERT_TRUE(full.step()) << name << ": " << full.failure_reason();
      most_thin = std::max(most_thin, thin.contacts().object_table_contacts);
      most_full = std::max(most_full, full.contacts().object_table_contacts);
    }
    EXPECT_LE(most_thin, 16) << name;
    EXPECT_GE(most_thin, 4) << name;
    EXPECT_LT((thin.object_pose().position - full.object_pose().position).norm(), 1e-4) << name;
    EXPECT_LT(rotation_angle(thin.object_pose().rotation, full.object_pose().rotation), 1e-3) << name;
    if (std::string(name) == "colander") {
      EXPECT_GT(most_full, 16);  // the thinning had something to do
    } else {
      EXPECT_EQ(most_thin, most_full);
      EXPECT_EQ(thin.object_pose().position, full.object_pose().position);
      EXPECT_EQ(thin.object_pose().rotation.coeffs(), full.object_pose().rotation.coeffs());
    }
  }
  WorldOptions bad;
  bad.max_object_table_contacts = 3;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// A user's mesh (no primitive shapes) is simulated as an ODE trimesh: a 6 × 6 × 10 cm box
// mesh rests where it was put.
TEST(Simulation, UserMeshRestsOnTable) {
  const hand::HandModel& hand = softhand();
  const objects::Object box = objects::object_from_mesh(objects::box_mesh(Eigen::Vector3d(0.06, 0.06, 0.10)), "box_mesh");
  ASSERT_TRUE(box.shapes.empty());
  Simulation sim(hand, &box, WorldOptions{}, Pose(Eigen::Vector3d(0, 0, 0.8), Eigen::Quaterniond::Identity()), 0.0);
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(sim.step()) << sim.failure_reason();
  EXPECT_LT((sim.object_pose().position - box.table_T_object.position).norm(), 0.002);
  EXPECT_GT(sim.contacts().object_table_contacts, 0);
}

// The open hand's palm as a table for the soft-pad tests: the wrist pose, the palm's inner
// direction and the centre of its box face there; and a uniform ball of radius r, mass m.
struct PalmFace {
  Pose wrist;
  Eigen::Vector3d inner, face;
};
PalmFace palm_face(const hand::HandModel& hand) {
  const int palm = hand.palm_link();
  EXPECT_GE(palm, 0);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(hand.num_dofs());
  PalmFace out{Pose(Eigen::Vector3d(0, 0, 0.5), Eigen::Quaterniond::Identity()), Eigen::Vector3d::Zero(),
               Eigen::Vector3d::Zero()};
  const Pose world_T_palm = simulated_link_poses(hand, out.wrist, q0)[static_cast<std::size_t>(palm)];
  const hand::Shape* box = nullptr;
  for (const hand::Shape& sh : hand.link(palm).shapes)
    if (sh.type == hand::ShapeType::kBox) box = &sh;
  EXPECT_NE(box, nullptr);
  if (!box) return out;
  const Pose world_T_box = world_T_palm * box->link_T_shape;
  out.inner = world_T_palm.rotation * Eigen::Vector3d::UnitX();  // the palm's inner side
  const Eigen::Matrix3d Rb = world_T_box.rotation.toRotationMatrix();
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(Rb.col(a).dot(out.inner)) > std::abs(Rb.col(axis).dot(out.inner))) axis = a;
  const double side = Rb.col(axis).dot(out.inner) > 0 ? 1.0 : -1.0;
  out.face = world_T_box.position + side * box->half_extents[axis] * Rb.col(axis);
  return out;
}
objects::Object ball_object(double r, double m) {
  objects::Object ball;
  ball.name = "ball";
  ball.set = "user";
  ball.shapes.push_back(objects::make_sphere(Eigen::Vector3d::Zero(), r));
  ball.mass_kg = m;
  ball.inertia = 0.4 * m * r * r * Eigen::Matrix3d::Identity();
  ball.bounds_min = Eigen::Vector3d::Constant(-r);
  ball.bounds_max = Eigen::Vector3d::Constant(r);
  return ball;
}

// Soft-pad friction (WorldOptions::pad_rolling_friction): a ball of radius r on the palm,
// tilted by θ. With rigid point contacts nothing stops it rolling (ρ = 0: it rolls off at
// 4°); with rolling friction ρ the contact resists a moment up to ρ·N, so the ball stays
// while m·g·r·sin θ ≤ ρ·m·g·cos θ, i.e. tan θ ≤ ρ/r (5.7° for ρ = 3 mm, r = 3 cm) — it stays
// at 4° (a limit that did not scale with N would let it go at 2.9°) and rolls at 8°. Over
// 0.2 s a free ball rolls ½·(5/7)·g·sin θ·t² = 9.8 mm at 4°, and 5.6 mm at 8° against ρ
// (its acceleration is (5/7)·g·(sin θ − (ρ/r)·cos θ)); the palm's edge stops it ~14 mm on.
TEST(Simulation, PadRollingFrictionHoldsABallBelowTheAnalyticTilt) {
  const hand::HandModel& hand = softhand();
  const PalmFace palm = palm_face(hand);
  const Pose& wrist0 = palm.wrist;
  const Eigen::Vector3d &inner = palm.inner, &face = palm.face;
  const double r = 0.03, m = 0.2;
  const objects::Object ball = ball_object(r, m);

  auto travel = [&](double tilt_deg, double rho) {
    const double t = tilt_deg * M_PI / 180.0;
    const Eigen::Vector3d up(std::sin(t), 0.0, std::cos(t));
    const Eigen::Quaterniond R = Eigen::Quaterniond::FromTwoVectors(inner, up);
    const Pose wrist(wrist0.position, R * wrist0.rotation);
    const Eigen::Vector3d centre = wrist0.position + R * (face - wrist0.position) + (r + 0.0002) * up;
    const Pose world_T_ball(centre, Eigen::Quaterniond::Identity());
    WorldOptions o;
    o.friction = 0.9;
    o.pad_rolling_friction = rho;
    o.pad_spinning_friction = 0.0;
    Simulation sim(hand, &ball, o, wrist, 0.0, &world_T_ball);
    for (int k = 0; k < 200; ++k) {
      sim.set_wrist_target(wrist);
      EXPECT_TRUE(sim.step()) << sim.failure_reason();
    }
    return (sim.object_pose().position - centre).norm();
  };
  const double free4 = travel(4.0, 0.0), pad4 = travel(4.0, 0.003), pad8 = travel(8.0, 0.003);
  RecordProperty("travel_mm", std::to_string(1000 * free4) + " " + std::to_string(1000 * pad4) + " " + std::to_string(1000 * pad8));
  EXPECT_NEAR(free4, 0.0098, 0.002);
  EXPECT_LT(pad4, 0.0005);
  EXPECT_NEAR(pad8, 0.0056, 0.0015);
  WorldOptions bad;
  bad.pad_rolling_friction = -0.001;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.pad_rolling_friction = 0.0;
  bad.pad_spinning_friction = std::nan("");
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// Spinning friction alone, against its analytic bound: a ball (r = 3 cm, 0.2 kg) rests on the
// horizontal palm, and the palm turns at ω = 1 rad/s about the vertical through the contact.
// A point contact on the axis has no moment about the normal, so without spinning friction
// the ball does not turn; with ρN its spin is driven by at most ρN·m·g, an angular
// acceleration α = ρN·g / (0.4·r²) (2.7 rad/s² at ρN = 0.1 mm: after t = 0.3 s the ball has
// turned ½·α·t² = 0.123 rad; at 3 mm it catches the palm within 12 ms and turns
// 0.3 − ω²/(2α) = 0.294 rad). Rolling friction alone must not turn it: the two are separate
// axes (ODE reads rhoN only with dContactAxisDep, which the simulator once left out).
TEST(Simulation, PadSpinningFrictionTurnsABallAtTheAnalyticRate) {
  const hand::HandModel& hand = softhand();
  const PalmFace palm = palm_face(hand);
  const Pose& wrist0 = palm.wrist;
  const Eigen::Vector3d &inner = palm.inner, &face = palm.face;
  const double r = 0.03, m = 0.2, g = 9.81, omega = 1.0, duration = 0.3;
  const objects::Object ball = ball_object(r, m);

  // The palm's inner side up; the ball just above its face; the wrist turned about the
  // vertical through the ball's centre (and so through the contact).
  const Eigen::Quaterniond up = Eigen::Quaterniond::FromTwoVectors(inner, Eigen::Vector3d::UnitZ());
  const Pose wrist_level(wrist0.position, up * wrist0.rotation);
  const Eigen::Vector3d centre = wrist0.position + up * (face - wrist0.position) + (r + 0.0002) * Eigen::Vector3d::UnitZ();
  auto turned = [&](double rolling, double spinning) {
    WorldOptions o;
    o.friction = 0.9;
    o.pad_rolling_friction = rolling;
    o.pad_spinning_friction = spinning;
    const Pose world_T_ball(centre, Eigen::Quaterniond::Identity());
    Simulation sim(hand, &ball, o, wrist_level, 0.0, &world_T_ball);
    const int steps = static_cast<int>(std::lround(duration / o.time_step));
    for (int k = 1; k <= steps; ++k) {
      const Eigen::Quaterniond R(Eigen::AngleAxisd(omega * k * o.time_step, Eigen::Vector3d::UnitZ()));
      sim.set_wrist_target(Pose(centre + R * (wrist_level.position - centre), R * wrist_level.rotation));
      EXPECT_TRUE(sim.step()) << sim.failure_reason();
    }
    EXPECT_LT((sim.object_pose().position - centre).norm(), 0.002) << "the ball stays on the axis";
    const Eigen::AngleAxisd turn(sim.object_pose().rotation);
    return turn.angle() * (turn.axis().z() >= 0 ? 1.0 : -1.0);
  };
  const double none = turned(0.0, 0.0), rolling_only = turned(0.003, 0.0);
  const double slow = turned(0.0, 0.0001), full = turned(0.0, 0.003);
  RecordProperty("turn_rad", std::to_string(none) + " " + std::to_string(rolling_only) + " " + std::to_string(slow) + " " +
                                 std::to_string(full));
  const double alpha_slow = 0.0001 * g / (0.4 * r * r);
  EXPECT_LT(std::abs(none), 0.01);
  EXPECT_LT(std::abs(rolling_only), 0.01);
  EXPECT_NEAR(slow, 0.5 * alpha_slow * duration * duration, 0.015);
  const double alpha_full = 0.003 * g / (0.4 * r * r);
  EXPECT_NEAR(full, omega * duration - omega * omega / (2 * alpha_full), 0.015);
}

// The joints' stability bound (world.hpp): 2·b / (max K + k_t·|R|²), the default 1 ms step
// inside it, and the bound moving with the damper and the tendon.
TEST(Simulation, StabilityBoundOfTheTimeStep) {
  const hand::HandModel& hand = softhand();
  const WorldOptions o;
  const hand::Synergy& syn = hand.synergy();
  double k = 0.0, r2 = 0.0;
  for (int i = 0; i < syn.stiffness.size(); ++i) k = std::max(k, syn.stiffness[i]);
  for (int i = 0; i < syn.transmission.size(); ++i) r2 += syn.transmission[i] * syn.transmission[i];
  const double bound = max_stable_time_step(hand, o);
  EXPECT_DOUBLE_EQ(bound, 2.0 * o.joint_damping / (k + o.tendon_stiffness * r2));
  EXPECT_NEAR(bound, 2.0 * 0.02 / 16.93, 1e-9);  // the SoftHand: 2.36 ms
  EXPECT_LT(o.time_step, bound);
  WorldOptions stiffer = o;
  stiffer.tendon_stiffness = 2.0 * o.tendon_stiffness;
  EXPECT_LT(max_stable_time_step(hand, stiffer), bound);
  WorldOptions damped = o;
  damped.joint_damping = 2.0 * o.joint_damping;
  EXPECT_DOUBLE_EQ(max_stable_time_step(hand, damped), 2.0 * bound);
}

TEST(Simulation, RejectsBadInput) {
  const hand::HandModel& hand = softhand();
  WorldOptions bad;
  bad.time_step = 0.002;
  EXPECT_THROW(Simulation(hand, nullptr, bad, Pose(), 0.0), std::invalid_argument);
  bad.allow_large_step = true;
  EXPECT_NO_THROW(Simulation(hand, nullptr, bad, Pose(), 0.0));
  EXPECT_THROW(Simulation(hand, nullptr, WorldOptions{}, Pose(), 1.5), std::invalid_argument);
  WorldOptions neg;
  neg.joint_damping = -1.0;
  EXPECT_THROW(neg.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace basin::sim
