// Forward kinematics against poses computed by hand from the URDF origins, the templated
// path against the fast one, Jet derivatives against central finite differences, and the
// seed-grasp inverse against the wrist it came from.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <ceres/jet.h>

#include "basin/core/error.hpp"
#include "basin/core/rng.hpp"
#include "basin/hand/kinematics.hpp"
#include "hand_test_util.hpp"

namespace basin::hand {
namespace {

using test::random_configuration;
using test::random_pose;
using test::softhand;

// The distal link's box reaches 0.023323 m along its x axis: the fingertip.
constexpr double kTip = 0.023323;
const Eigen::Vector3d kWristToPalm(0.002, 0.00695, 0.0905);

Eigen::Vector3d palm_point(const HandModel& m, const HandData& d, const std::string& link,
                           const Eigen::Vector3d& p_link) {
  const Pose& world_T_palm = d.world_T_link[static_cast<std::size_t>(m.palm_link())];
  return world_T_palm.inverse() *
         (d.world_T_link[static_cast<std::size_t>(m.link_index(link))] * p_link);
}

TEST(Kinematics, FingertipsAtTheOpenPoseByHand) {
  const HandModel& m = softhand();
  HandData d(m);
  forward_kinematics(m, d, Pose::identity(), Eigen::VectorXd::Zero(19));
  // palm: three fixed offsets of the wrist stack
  EXPECT_TRUE(d.world_T_link[static_cast<std::size_t>(m.palm_link())].position.isApprox(
      kWristToPalm, 1e-12));

  // Middle finger: knuckle at (−0.0033, 0, 0.100699) with rpy (≈π, −π/2, 0), which turns the
  // knuckle's x into the palm's z; at q = 0 the chain is 3 × (9 + 13) mm along that x.
  const Eigen::Vector3d middle_tip = palm_point(m, d, "middle_distal", Eigen::Vector3d(kTip, 0, 0));
  EXPECT_NEAR(middle_tip.x(), -0.0033, 1e-6);
  EXPECT_NEAR(middle_tip.y(), 0.0, 1e-6);
  EXPECT_NEAR(middle_tip.z(), 0.100699 + 0.066 + kTip, 1e-9);

  // Index finger: rpy (π/2, β, π/2), β = −1.4835299: knuckle x → (0, cos β, −sin β).
  const double beta = -1.4835299330931884, reach = 0.066 + kTip;
  const Eigen::Vector3d index_tip = palm_point(m, d, "index_distal", Eigen::Vector3d(kTip, 0, 0));
  EXPECT_NEAR(index_tip.x(), -0.0033, 1e-9);
  EXPECT_NEAR(index_tip.y(), 0.0195 + reach * std::cos(beta), 1e-9);
  EXPECT_NEAR(index_tip.z(), 0.0936994 - reach * std::sin(beta), 1e-9);

  // Thumb: abduction frame rpy (0, −γ, π/2), γ = 0.383972758: its x is (0, cos γ, sin γ), its
  // y is (−1, 0, 0); the inner joint sits at (0.0225, −0.0033, 0) and only rolls about x;
  // then 13 + 9 + 13 mm and the tip along x.
  const double gamma = 0.38397275793662144, thumb_reach = 0.0225 + 0.035 + kTip;
  const Eigen::Vector3d thumb_tip = palm_point(m, d, "thumb_distal", Eigen::Vector3d(kTip, 0, 0));
  EXPECT_NEAR(thumb_tip.x(), 0.00566972 + 0.0033, 1e-9);
  EXPECT_NEAR(thumb_tip.y(), 0.029616 + thumb_reach * std::cos(gamma), 1e-9);
  EXPECT_NEAR(thumb_tip.z(), 0.055314 + thumb_reach * std::sin(gamma), 1e-9);
}

TEST(Kinematics, MiddleFingerWithOneRollingJointBentByHand) {
  // Bending middle_inner by θ turns each of its two hinges (13 mm apart) by θ about −y of
  // the knuckle frame: in that frame the tip is
  //   x = 0.009 + 0.013 cos θ + L cos 2θ,  z = 0.013 sin θ + L sin 2θ,  L = 2·0.022 + tip,
  // and the knuckle frame's x, z are the palm's z, x.
  const HandModel& m = softhand();
  HandData d(m);
  for (double theta : {0.2, 0.5, 0.785398163}) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(19);
    q[m.find_dof("middle_inner_joint")] = theta;
    forward_kinematics(m, d, Pose::identity(), q);
    const double L = 0.044 + kTip;
    const double kx = 0.009 + 0.013 * std::cos(theta) + L * std::cos(2 * theta);
    const double kz = 0.013 * std::sin(theta) + L * std::sin(2 * theta);
    const Eigen::Vector3d tip = palm_point(m, d, "middle_distal", Eigen::Vector3d(kTip, 0, 0));
    EXPECT_NEAR(tip.x(), -0.0033 + kz, 1e-6) << theta;
    EXPECT_NEAR(tip.y(), 0.0, 1e-6) << theta;
    EXPECT_NEAR(tip.z(), 0.100699 + kx, 1e-6) << theta;
    // the distal link is turned by 2θ about the palm's y: its x axis is (sin 2θ, 0, cos 2θ)
    const Pose& world_T_distal =
        d.world_T_link[static_cast<std::size_t>(m.link_index("middle_distal"))];
    const Eigen::Vector3d x_axis = world_T_distal.rotation * Eigen::Vector3d::UnitX();
    EXPECT_NEAR(x_axis.x(), std::sin(2 * theta), 1e-6);
    EXPECT_NEAR(x_axis.z(), std::cos(2 * theta), 1e-6);
  }
}

TEST(Kinematics, FingertipsAreAboutNineteenCentimetresFromThePalmWhenOpen) {
  const HandModel& m = softhand();
  HandData d(m);
  forward_kinematics(m, d, Pose::identity(), Eigen::VectorXd::Zero(19));
  for (const char* tip : {"index_distal", "middle_distal", "ring_distal", "little_distal"}) {
    const double r = palm_point(m, d, tip, Eigen::Vector3d(kTip, 0, 0)).norm();
    EXPECT_GT(r, 0.17) << tip;
    EXPECT_LT(r, 0.21) << tip;
  }
}

TEST(Kinematics, WristPoseMovesTheWholeHandRigidly) {
  const HandModel& m = softhand();
  Rng rng(11);
  HandData at_identity(m), moved(m);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_configuration(m, rng);
    const Pose world_T_wrist = random_pose(rng);
    forward_kinematics(m, at_identity, Pose::identity(), q);
    forward_kinematics(m, moved, world_T_wrist, q);
    for (int l = 0; l < m.num_links(); ++l) {
      const Pose expected = world_T_wrist * at_identity.world_T_link[static_cast<std::size_t>(l)];
      EXPECT_TRUE(moved.world_T_link[static_cast<std::size_t>(l)].position.isApprox(
          expected.position, 1e-12));
      EXPECT_LT(test::angle_between(moved.world_T_link[static_cast<std::size_t>(l)].rotation,
                                    expected.rotation),
                1e-9);
    }
  }
}

TEST(Kinematics, RollingJointHingesStayThirteenMillimetresApart) {
  const HandModel& m = softhand();
  Rng rng(5);
  HandData d(m);
  for (int trial = 0; trial < 10; ++trial) {
    forward_kinematics(m, d, random_pose(rng), random_configuration(m, rng));
    for (const Joint& j : m.joints()) {
      if (!j.is_mimic) continue;
      const double gap = (d.world_T_link[static_cast<std::size_t>(j.child_link)].position -
                          d.world_T_link[static_cast<std::size_t>(j.parent_link)].position)
                             .norm();
      EXPECT_NEAR(gap, 0.013, 1e-12) << j.name;
    }
  }
}

TEST(Kinematics, TemplatedDoubleEqualsTheFastPath) {
  const HandModel& m = softhand();
  Rng rng(3);
  HandData d(m);
  std::vector<Pose> poses;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_configuration(m, rng);
    const Pose world_T_wrist = random_pose(rng);
    forward_kinematics(m, d, world_T_wrist, q);
    forward_kinematics_t<double>(m, world_T_wrist, q.data(), poses);
    ASSERT_EQ(poses.size(), d.world_T_link.size());
    for (std::size_t l = 0; l < poses.size(); ++l) {
      EXPECT_LT((poses[l].position - d.world_T_link[l].position).norm(), 1e-14);
      EXPECT_LT(test::angle_between(poses[l].rotation, d.world_T_link[l].rotation), 1e-12);
      const Pose single = link_pose_t<double>(m, static_cast<int>(l), world_T_wrist, q.data());
      EXPECT_LT((single.position - d.world_T_link[l].position).norm(), 1e-14);
    }
  }
}

TEST(Kinematics, JetDerivativesMatchCentralDifferences) {
  // x = (6 wrist tangent coordinates about a reference, 19 joint values); outputs: the
  // position of a point on each contact link and the link's rotated x axis.
  constexpr int kN = 25;
  using Jet = ceres::Jet<double, kN>;
  const HandModel& m = softhand();
  Rng rng(17);
  const Pose reference = random_pose(rng);
  Eigen::Matrix<double, kN, 1> x0;
  x0.head<6>() << 0.01, -0.02, 0.015, 0.1, -0.2, 0.05;
  // configuration inside the limits, away from them by more than the difference step
  Eigen::VectorXd q0(19);
  for (int k = 0; k < 19; ++k)
    q0[k] =
        m.lower_limits()[k] + rng.uniform(0.2, 0.8) * (m.upper_limits()[k] - m.lower_limits()[k]);
  x0.tail<19>() = q0;

  const auto outputs = [&](const auto& x) {
    using T = typename std::decay_t<decltype(x)>::Scalar;
    const Eigen::Matrix<T, 6, 1> xi = x.template head<6>();
    const PoseT<T> world_T_wrist = pose_exp_about<T>(reference.cast<T>(), xi);
    const Eigen::Matrix<T, Eigen::Dynamic, 1> q = x.template tail<19>();
    std::vector<PoseT<T>> poses;
    forward_kinematics_t<T>(m, world_T_wrist, q, poses);
    std::vector<T> out;
    for (int l : m.contact_links()) {
      const PoseT<T>& p = poses[static_cast<std::size_t>(l)];
      const Eigen::Matrix<T, 3, 1> point = p * Eigen::Matrix<T, 3, 1>(T(0.01), T(0.005), T(-0.003));
      const Eigen::Matrix<T, 3, 1> axis = p.rotation * Eigen::Matrix<T, 3, 1>(T(1), T(0), T(0));
      for (int i = 0; i < 3; ++i) out.push_back(point[i]);
      for (int i = 0; i < 3; ++i) out.push_back(axis[i]);
    }
    return out;
  };

  Eigen::Matrix<Jet, kN, 1> xj;
  for (int i = 0; i < kN; ++i) xj[i] = Jet(x0[i], i);
  const std::vector<Jet> jets = outputs(xj);
  const double h = 1e-6;
  double worst = 0.0;
  for (int i = 0; i < kN; ++i) {
    Eigen::Matrix<double, kN, 1> xp = x0, xm = x0;
    xp[i] += h;
    xm[i] -= h;
    const std::vector<double> fp = outputs(xp), fm = outputs(xm);
    for (std::size_t o = 0; o < jets.size(); ++o) {
      const double fd = (fp[o] - fm[o]) / (2 * h);
      worst = std::max(worst, std::abs(jets[o].v[i] - fd));
      ASSERT_NEAR(jets[o].v[i], fd, 1e-7) << "output " << o << " wrt x" << i;
    }
  }
  // and the values themselves equal the double path
  const std::vector<double> f0 = outputs(x0);
  for (std::size_t o = 0; o < jets.size(); ++o) EXPECT_NEAR(jets[o].a, f0[o], 1e-15);
  EXPECT_LT(worst, 1e-7);
}

TEST(Kinematics, InverseFromOneLinkReproducesTheWrist) {
  const HandModel& m = softhand();
  Rng rng(23);
  HandData d(m);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_configuration(m, rng);
    const Pose world_T_wrist = random_pose(rng);
    forward_kinematics(m, d, world_T_wrist, q);
    for (int l = 0; l < m.num_links(); ++l) {
      const Pose wrist = wrist_pose_from_link(m, l, d.world_T_link[static_cast<std::size_t>(l)], q);
      EXPECT_LT((wrist.position - world_T_wrist.position).norm(), 1e-12);
      EXPECT_LT(test::angle_between(wrist.rotation, world_T_wrist.rotation), 1e-9);
      const Pose templated = wrist_pose_from_link_t<double>(
          m, l, d.world_T_link[static_cast<std::size_t>(l)], q.data());
      EXPECT_LT((templated.position - world_T_wrist.position).norm(), 1e-12);
    }
  }
  EXPECT_THROW(wrist_pose_from_link(m, m.num_links(), Pose(), Eigen::VectorXd::Zero(19)),
               std::invalid_argument);
}

TEST(Kinematics, AnotherHandWithAnOffsetWristMimicAndPrismaticJointsByHand) {
  // root "arm" —fixed (0, 0, 0.1), yaw π/2→ "wrist" —revolute about z at (0.05, 0, 0)→ "a"
  // —mimic of it (×−0.5, +0.1) about x at (0.02, 0, 0)→ "b" —prismatic along y→ "c".
  const std::string urdf = R"(<robot name="toy">
    <link name="arm"/><link name="wrist"/><link name="a"/><link name="b"/><link name="c"/>
    <joint name="mount" type="fixed"><parent link="arm"/><child link="wrist"/>
      <origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/></joint>
    <joint name="ja" type="revolute"><parent link="wrist"/><child link="a"/><origin xyz="0.05 0 0"/>
      <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="jb" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.02 0 0"/>
      <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
      <mimic joint="ja" multiplier="-0.5" offset="0.1"/></joint>
    <joint name="jc" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="0.01 0 0"/>
      <axis xyz="0 1 0"/><limit lower="0" upper="0.05" effort="1" velocity="1"/></joint>
  </robot>)";
  const std::string synergy =
      R"({"format_version": 1, "wrist_link": "wrist", "actuator_reduction": 1,
    "joints": [{"name": "ja", "transmission": 1, "stiffness": 1}, {"name": "jc", "transmission": 0.1, "stiffness": 1}],
    "contact_links": []})";
  const HandModel m = HandModel::from_strings(urdf, synergy);
  ASSERT_EQ(m.num_dofs(), 2);
  EXPECT_TRUE(m.root_T_wrist().position.isApprox(Eigen::Vector3d(0, 0, 0.1)));
  HandData d(m);
  const double qa = 0.4, qc = 0.03;
  forward_kinematics(m, d, Pose::identity(), (Eigen::VectorXd(2) << qa, qc).finished());
  // the wrist link sits at world_T_wrist (identity), the root below it
  EXPECT_LT(d.world_T_link[static_cast<std::size_t>(m.link_index("wrist"))].position.norm(), 1e-15);
  EXPECT_TRUE(d.world_T_link[0].position.isApprox(Eigen::Vector3d(0, 0, -0.1)));  // yaw leaves z
  // by hand, in the wrist frame: a at (0.05, 0, 0) turned by qa about z; b 2 cm along a's x,
  // turned by θb = −0.5·qa + 0.1 about x; c 1 cm along b's x, then qc along b's y.
  const double tb = -0.5 * qa + 0.1;
  const Eigen::Matrix3d Ra = Eigen::AngleAxisd(qa, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Rb =
      Ra * Eigen::AngleAxisd(tb, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d pb = Eigen::Vector3d(0.05, 0, 0) + Ra * Eigen::Vector3d(0.02, 0, 0);
  const Eigen::Vector3d pc = pb + Rb * Eigen::Vector3d(0.01, qc, 0);
  const Pose& c = d.world_T_link[static_cast<std::size_t>(m.link_index("c"))];
  EXPECT_LT((c.position - pc).norm(), 1e-15);
  EXPECT_TRUE(c.rotation.toRotationMatrix().isApprox(Rb, 1e-14));
  std::vector<Pose> poses;
  const Eigen::VectorXd q = (Eigen::VectorXd(2) << qa, qc).finished();
  forward_kinematics_t<double>(m, Pose::identity(), q.data(), poses);
  EXPECT_LT((poses.back().position - pc).norm(), 1e-15);
  // the mimic's limits [−1, 1] for −0.5·qa + 0.1 allow qa ∈ [−1.8, 2.2]: ja's own limits win
  EXPECT_DOUBLE_EQ(m.lower_limits()[0], -1.0);
  EXPECT_DOUBLE_EQ(m.upper_limits()[0], 1.0);
  EXPECT_DOUBLE_EQ(m.upper_limits()[1], 0.05);
  // a wrist behind a movable joint is refused
  std::string behind = synergy;
  behind.replace(behind.find("\"wrist\""), 7, "\"b\"");
  EXPECT_THROW(HandModel::from_strings(urdf, behind), FileError);
}

TEST(Kinematics, BadConfigurationsAreRejectedNamingTheJoint) {
  const HandModel& m = softhand();
  HandData d(m);
  const auto message = [&](const Eigen::VectorXd& q) -> std::string {
    try {
      forward_kinematics(m, d, Pose::identity(), q);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(Eigen::VectorXd::Zero(18)).find("18 values"), std::string::npos);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(19);
  q[5] = 0.9;  // index_middle_joint beyond π/4
  EXPECT_NE(message(q).find("index_middle_joint"), std::string::npos);
  q[5] = std::nan("");
  EXPECT_NE(message(q).find("not finite"), std::string::npos);
  q[5] = 0.0;
  q[3] = -0.6;  // index abduction below −π/6
  EXPECT_NE(message(q).find("index_abd_joint"), std::string::npos);
  Pose bad;
  bad.position.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(forward_kinematics(m, d, bad, Eigen::VectorXd::Zero(19)), std::invalid_argument);
  // clamp brings it back
  EXPECT_NO_THROW(forward_kinematics(m, d, Pose::identity(), m.clamp(q)));
}

}  // namespace
}  // namespace basin::hand
