// The adaptive synergy: free-space closing against the least-energy oracle, monotone in σ,
// within limits, closed at σ = 1; torques vanish at the free-space equilibrium.
#include <gtest/gtest.h>

#include <cmath>

#include "basin/core/rng.hpp"
#include "basin/hand/synergy.hpp"
#include "hand_test_util.hpp"

namespace basin::hand {
namespace {

using test::softhand;

TEST(Synergy, OpenAtZeroAndClosedAtOne) {
  const HandModel& m = softhand();
  EXPECT_TRUE(free_space_closing(m, 0.0).isZero(0.0));
  const Eigen::VectorXd q1 = free_space_closing(m, 1.0);
  for (int c : m.synergy().closed_dofs)
    EXPECT_NEAR(q1[c], m.upper_limits()[c], 1e-12) << m.dof_name(c);
  const double lambda1 = M_PI / 4;  // ≈ 0.785398163
  EXPECT_NEAR(q1[m.find_dof("thumb_abd_joint")], 1.3 * lambda1, 1e-8);
  EXPECT_NEAR(q1[m.find_dof("index_abd_joint")], -0.2 * lambda1, 1e-8);
  EXPECT_NEAR(q1[m.find_dof("middle_abd_joint")], 0.0, 1e-15);
  EXPECT_NEAR(q1[m.find_dof("ring_abd_joint")], 0.2 * lambda1, 1e-8);
  EXPECT_NEAR(q1[m.find_dof("little_abd_joint")], 0.4 * lambda1, 1e-8);
}

TEST(Synergy, MonotoneInSigmaAndWithinLimits) {
  const HandModel& m = softhand();
  const Eigen::VectorXd& R = m.synergy().transmission;
  Eigen::VectorXd previous = free_space_closing(m, 0.0);
  double previous_tendon = tendon_displacement(m, previous);
  for (int i = 1; i <= 200; ++i) {
    const double sigma = i / 200.0;
    const Eigen::VectorXd q = free_space_closing(m, sigma);
    EXPECT_NO_THROW(m.check_configuration(q, 0.0));
    for (int k = 0; k < m.num_dofs(); ++k) {
      if (R[k] > 0) {
        EXPECT_GE(q[k], previous[k]) << m.dof_name(k);
      } else if (R[k] < 0) {
        EXPECT_LE(q[k], previous[k]) << m.dof_name(k);
      } else {
        EXPECT_EQ(q[k], previous[k]) << m.dof_name(k);
      }
    }
    const double tendon = tendon_displacement(m, q);
    EXPECT_GT(tendon, previous_tendon);
    previous = q;
    previous_tendon = tendon;
  }
}

TEST(Synergy, FreeSpaceClosingIsTheLeastEnergyConfiguration) {
  // Oracle 1 (no limit active, σ < 1 for the SoftHand): the closed form
  //   q = K⁻¹Rᵀ (R K⁻¹ Rᵀ)⁻¹ t  for the same tendon displacement t = R·q.
  const HandModel& m = softhand();
  const Eigen::VectorXd& R = m.synergy().transmission;
  const Eigen::VectorXd Kinv = m.synergy().stiffness.cwiseInverse();
  for (double sigma : {0.1, 0.37, 0.8, 0.99}) {
    const Eigen::VectorXd q = free_space_closing(m, sigma);
    const double t = R.dot(q);
    const Eigen::VectorXd oracle = Kinv.cwiseProduct(R) * (t / R.dot(Kinv.cwiseProduct(R)));
    EXPECT_LT((q - oracle).norm(), 1e-12) << sigma;
  }
}

TEST(Synergy, WithLimitsActiveNoFeasibleNeighbourHasLessEnergy) {
  // Oracle 2 (limits active): a hand with unequal stiffness, so joints saturate at different
  // σ. For random directions δ with R·δ = 0 that keep q + εδ within limits, the elastic
  // energy ½ qᵀKq must not decrease.
  const std::string urdf = R"(<robot name="two_fingers">
    <link name="base"/><link name="a"/><link name="b"/><link name="c"/>
    <joint name="ja" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 1 0"/>
      <limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
    <joint name="jb" type="revolute"><parent link="base"/><child link="b"/><axis xyz="0 1 0"/>
      <limit lower="-0.3" upper="1.2" effort="1" velocity="1"/></joint>
    <joint name="jc" type="revolute"><parent link="base"/><child link="c"/><axis xyz="1 0 0"/>
      <limit lower="-0.4" upper="0.4" effort="1" velocity="1"/></joint>
  </robot>)";
  const std::string synergy =
      R"({"format_version": 1, "wrist_link": "base", "actuator_reduction": 2,
    "joints": [{"name": "ja", "transmission": 1.0, "stiffness": 0.5},
               {"name": "jb", "transmission": 2.0, "stiffness": 3.0},
               {"name": "jc", "transmission": -0.5, "stiffness": 1.0}],
    "contact_links": []})";
  const HandModel m = HandModel::from_strings(urdf, synergy);
  // λ₁ = max(0.5·0.5/1, 1.2·3/2, −0.4·1/−0.5) = 1.8
  EXPECT_NEAR(m.synergy().closing_multiplier, 1.8, 1e-12);
  const Eigen::VectorXd& R = m.synergy().transmission;
  const Eigen::VectorXd& K = m.synergy().stiffness;
  const auto energy = [&](const Eigen::VectorXd& q) { return 0.5 * q.dot(K.cwiseProduct(q)); };
  Rng rng(29);
  for (double sigma : {0.1, 0.2, 0.3, 0.5, 0.7, 0.9, 1.0}) {
    const Eigen::VectorXd q = free_space_closing(m, sigma);
    EXPECT_NO_THROW(m.check_configuration(q, 0.0));
    for (int trial = 0; trial < 2000; ++trial) {
      Eigen::VectorXd delta(3);
      for (int k = 0; k < 3; ++k) delta[k] = rng.normal();
      delta -= R * (R.dot(delta) / R.squaredNorm());  // keep the tendon displacement
      const Eigen::VectorXd candidate = q + 1e-3 * delta;
      if ((candidate.array() < m.lower_limits().array()).any() ||
          (candidate.array() > m.upper_limits().array()).any())
        continue;
      EXPECT_GE(energy(candidate), energy(q) - 1e-15) << "sigma " << sigma;
    }
  }
  // at σ = 1 every closed joint (default: all with R ≠ 0) is at its limit
  const Eigen::VectorXd q1 = free_space_closing(m, 1.0);
  EXPECT_DOUBLE_EQ(q1[0], 0.5);
  EXPECT_DOUBLE_EQ(q1[1], 1.2);
  EXPECT_DOUBLE_EQ(q1[2], -0.4);
}

TEST(Synergy, TorquesVanishAtTheFreeSpaceEquilibrium) {
  const HandModel& m = softhand();
  const Synergy& s = m.synergy();
  for (double sigma : {0.2, 0.6, 0.95}) {
    const Eigen::VectorXd q = free_space_closing(m, sigma);
    const double motor_torque = sigma * s.closing_multiplier / s.actuator_reduction;  // λ = a_r τ_σ
    EXPECT_LT(synergy_torques(m, q, motor_torque).norm(), 1e-12);
    // more motor torque closes: the torque on every driven joint points along R
    const Eigen::VectorXd tau = synergy_torques(m, q, motor_torque + 0.1);
    for (int k = 0; k < m.num_dofs(); ++k)
      EXPECT_NEAR(tau[k], s.transmission[k] * s.actuator_reduction * 0.1, 1e-12);
  }
}

TEST(Synergy, BadArguments) {
  const HandModel& m = softhand();
  EXPECT_THROW(free_space_closing(m, -0.01), std::invalid_argument);
  EXPECT_THROW(free_space_closing(m, 1.01), std::invalid_argument);
  EXPECT_THROW(free_space_closing(m, std::nan("")), std::invalid_argument);
  EXPECT_THROW(tendon_displacement(m, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(synergy_torques(m, Eigen::VectorXd::Zero(20), 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace basin::hand
