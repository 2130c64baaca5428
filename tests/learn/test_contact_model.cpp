// Contact and configuration models (Eq. 14–17) against synthetic contacts with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "basin/core/rng.hpp"
#include "basin/learn/configuration_model.hpp"
#include "basin/learn/contact_model.hpp"
#include "../support/tiny_hand.hpp"

namespace basin::learn {
namespace {

// The one-finger hand of tests/support/tiny_hand.hpp: a fingertip box 20 × 16 × 30 mm (half
// extents 10, 8, 15) centred 5 cm above the wrist, on a hinge about x (q = 0 in the tests).
struct Fixture {
  hand::HandModel model = basin::testing::tiny_hand();
  hand::HandData data{model};
  int tip = model.link_index("tip");
  Pose world_T_wrist{Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()))};
  Fixture() { hand::forward_kinematics(model, data, world_T_wrist, Eigen::VectorXd::Zero(1)); }
  const Pose& world_T_tip() const { return data.world_T_link[static_cast<std::size_t>(tip)]; }
};

/// A feature below the tip's −z face (the pad), `gap` metres from it, at face coordinates
/// (x, y), with its normal towards the pad (+z of the tip) and its k1 direction along tip x.
density::Feature pad_feature(const Fixture& f, double x, double y, double gap, Eigen::Vector2d r = {10, 0}) {
  const Pose tip_T_feature(Eigen::Vector3d(x, y, -0.015 - gap), Eigen::Quaterniond::Identity());
  density::Feature feat;
  feat.pose = f.world_T_tip() * tip_T_feature;
  feat.r = r;
  return feat;
}

ContactOptions plain_options() {
  ContactOptions o;
  o.min_features = 1;
  o.symmetrise_half_turn = false;
  o.sigma_descriptor = 2.0;
  o.truncation.cutoff_sigmas = 0;  // exact evaluation
  return o;
}

TEST(ContactWeight, FollowsEq14AndVanishesPastTheCutOff) {
  ContactOptions o;
  EXPECT_DOUBLE_EQ(o.effective_lambda(), 3.0 / (0.01 * 0.01));
  EXPECT_DOUBLE_EQ(contact_weight(0.0, o), 1.0);
  EXPECT_NEAR(contact_weight(0.005, o), std::exp(-0.75), 1e-15);
  EXPECT_NEAR(contact_weight(0.0099999, o), std::exp(-3.0), 1e-4);  // ≈ 0.05 at δ
  EXPECT_EQ(contact_weight(0.01, o), 0.0);
  EXPECT_EQ(contact_weight(0.02, o), 0.0);
  EXPECT_EQ(contact_weight(std::nan(""), o), 0.0);
  o.lambda = 50;
  EXPECT_NEAR(contact_weight(0.004, o), std::exp(-50 * 0.004 * 0.004), 1e-15);
}

TEST(ContactModel, KernelsAreRelativePosesOfEq15WithWeightsOfEq14) {
  Fixture f;
  const std::vector<double> gaps = {0.0, 0.002, 0.005, 0.0095, 0.0105, 0.02};
  std::vector<density::Feature> features;
  for (double g : gaps) features.push_back(pad_feature(f, 0.001, -0.002, g));
  const ContactOptions o = plain_options();
  const auto m = learn_contact_model(f.model, f.data, f.tip, features, o);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->feature_count, 4);  // the two beyond δ = 1 cm are dropped
  ASSERT_EQ(m->density.size(), 4u);
  double z = 0;
  for (int i = 0; i < 4; ++i) z += std::exp(-o.effective_lambda() * gaps[i] * gaps[i]);
  for (int i = 0; i < 4; ++i) {
    // Oracle: u = v⁻¹ ∘ s, computed here from the construction: the feature sits at
    // tip_T_feature = (x, y, −15 mm − gap) with identity rotation, so feature_T_tip is its inverse.
    const Eigen::Vector3d expected(-0.001, 0.002, 0.015 + gaps[i]);
    EXPECT_LT((m->density.kernels()[i].pose.position - expected).norm(), 1e-12);
    EXPECT_LT(rotation_angle(m->density.kernels()[i].pose.rotation, Eigen::Quaterniond::Identity()), 1e-9);
    EXPECT_NEAR(m->density.weights()[i], std::exp(-o.effective_lambda() * gaps[i] * gaps[i]) / z, 1e-12);
  }
}

TEST(ContactModel, FeaturesInsideTheLinkCountByTheirDistanceToTheSurface) {
  Fixture f;
  // 3 mm inside the pad: distance to the surface 3 mm, weight exp(−λ 9e−6).
  const auto m = learn_contact_model(f.model, f.data, f.tip, {pad_feature(f, 0, 0, -0.003), pad_feature(f, 0, 0, 0.0)},
                                     plain_options());
  ASSERT_TRUE(m.has_value());
  ASSERT_EQ(m->density.size(), 2u);
  const double w_in = std::exp(-plain_options().effective_lambda() * 9e-6);
  EXPECT_NEAR(m->density.weights()[0], w_in / (w_in + 1.0), 1e-9);
}

TEST(ContactModel, ModeIsAtTheKnownRelativePoseOnACurvedPatch) {
  // A convex knob (a sphere of radius 1 cm) touching the pad at its centre; features on a
  // regular (θ, φ) grid of the sphere, mirror-symmetric about the tip's xz and yz planes,
  // with analytic outward normals and curvature (100, 100); δ = 5 mm. The tip's pose
  // relative to the feature at the touching point, u* = v*⁻¹ ∘ s = ((0, 0, 15 mm), I), must be
  // (a) the weighted mean of the kernels in x, y and rotation (by the symmetry), and
  // (b) the mode: the density falls when u moves 3 mm or turns 0.2 rad away in any direction.
  Fixture f;
  const double radius = 0.01;
  const Eigen::Vector3d centre_tip(0, 0, -0.015 - radius);
  std::vector<density::Feature> features;
  for (int it = 0; it <= 30; ++it) {
    const double theta = 1.2 * it / 30.0;
    const int nphi = it == 0 ? 1 : 32;
    for (int ip = 0; ip < nphi; ++ip) {
      const double phi = 2 * M_PI * ip / nphi;
      const Eigen::Vector3d n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      Eigen::Vector3d x = Eigen::Vector3d::UnitX() - n.x() * n;  // tip x projected on the tangent plane
      x.normalize();
      Eigen::Matrix3d rot;
      rot.col(0) = x;
      rot.col(1) = n.cross(x);
      rot.col(2) = n;
      density::Feature feat;
      feat.pose = f.world_T_tip() * Pose(centre_tip + radius * n, Eigen::Quaterniond(rot));
      feat.r = Eigen::Vector2d(100, 100);
      features.push_back(feat);
    }
  }
  ContactOptions o = plain_options();
  o.cutoff_m = 0.005;
  o.min_features = 30;
  const auto m = learn_contact_model(f.model, f.data, f.tip, features, o);
  ASSERT_TRUE(m.has_value());
  EXPECT_GT(m->feature_count, 30);
  EXPECT_LT(m->feature_count, static_cast<int>(features.size()));  // the far side is beyond δ
  const Pose u_star(Eigen::Vector3d(0, 0, 0.015), Eigen::Quaterniond::Identity());
  // (a) weighted mean
  Eigen::Vector3d mean_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_w = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < m->density.size(); ++k) {
    mean_p += m->density.weights()[k] * m->density.kernels()[k].pose.position;
    mean_w += m->density.weights()[k] * quaternion_log(m->density.kernels()[k].pose.rotation);
  }
  EXPECT_LT(std::abs(mean_p.x()), 1e-9);
  EXPECT_LT(std::abs(mean_p.y()), 1e-9);
  // Off-centre features see the tip lower along their normals (|c| cos θ − R < 15 mm): the
  // mean height lies below u*'s, while the mode, (b), is at u*.
  EXPECT_LT(mean_p.z(), 0.015);
  EXPECT_GT(mean_p.z(), 0.010);
  EXPECT_LT(mean_w.norm(), 1e-9);
  // (b) local maximum in every direction
  auto log_pdf_at = [&](const Pose& u) { return m->density.log_pdf(density::Feature{u, Eigen::Vector2d(100, 100)}); };
  const double at_star = log_pdf_at(u_star);
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0}) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[axis] = sign;
      EXPECT_GT(at_star, log_pdf_at(Pose(u_star.position + 0.003 * d, u_star.rotation))) << axis << sign;
      EXPECT_GT(at_star, log_pdf_at(Pose(u_star.position, quaternion_exp<double>(0.2 * d)))) << axis << sign;
    }
}

TEST(ContactModel, PrunedBelowTheMinimumCount) {
  Fixture f;
  std::vector<density::Feature> features;
  for (int i = 0; i < 29; ++i) features.push_back(pad_feature(f, 0.0003 * i - 0.004, 0, 0.001));
  ContactOptions o = plain_options();
  o.min_features = 30;
  EXPECT_FALSE(learn_contact_model(f.model, f.data, f.tip, features, o).has_value());
  features.push_back(pad_feature(f, 0.005, 0, 0.001));
  EXPECT_TRUE(learn_contact_model(f.model, f.data, f.tip, features, o).has_value());
  features.push_back(pad_feature(f, 0.005, 0, 0.03));  // far: does not count
  o.min_features = 31;
  EXPECT_FALSE(learn_contact_model(f.model, f.data, f.tip, features, o).has_value());
  EXPECT_TRUE(learn_contact_models(f.model, f.data, features, o).empty());
}

TEST(ContactModel, SymmetrisedModelIsInvariantToTheHalfTurn) {
  Fixture f;
  std::vector<density::Feature> features;
  Rng rng(5);
  for (int i = 0; i < 40; ++i) features.push_back(pad_feature(f, rng.uniform(-0.008, 0.008), rng.uniform(-0.006, 0.006), rng.uniform(0, 0.006)));
  ContactOptions o = plain_options();
  o.symmetrise_half_turn = true;
  const auto m = learn_contact_model(f.model, f.data, f.tip, features, o);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->density.size(), 80u);
  // Features whose frames are turned by H give the same model, kernel for kernel up to order.
  std::vector<density::Feature> turned = features;
  for (auto& x : turned) x.pose = x.pose * half_turn_about_normal();
  const auto mt = learn_contact_model(f.model, f.data, f.tip, turned, o);
  ASSERT_TRUE(mt.has_value());
  for (int i = 0; i < 20; ++i) {
    density::Feature q{Pose(Eigen::Vector3d(rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(0.01, 0.025)),
                            Eigen::Quaterniond(Eigen::AngleAxisd(rng.uniform(-3, 3), Eigen::Vector3d::UnitZ()))),
                       Eigen::Vector2d(10, 0)};
    EXPECT_NEAR(m->density.log_pdf(q), mt->density.log_pdf(q), 1e-9);
    density::Feature qh = q;
    qh.pose = half_turn_about_normal().inverse() * q.pose;
    EXPECT_NEAR(m->density.log_pdf(q), m->density.log_pdf(qh), 1e-9);
  }
}

TEST(ContactModel, RejectsBadArguments) {
  Fixture f;
  ContactOptions o = plain_options();
  EXPECT_THROW(learn_contact_model(f.model, f.data, 99, {}, o), std::invalid_argument);
  EXPECT_THROW(learn_contact_model(f.model, f.data, f.model.link_index("wrist"), {}, o), std::invalid_argument);
  o.cutoff_m = -1;
  EXPECT_THROW(learn_contact_model(f.model, f.data, f.tip, {}, o), std::invalid_argument);
}

TEST(ConfigurationModel, IsTheNormalisedMixtureOfEq17) {
  const std::vector<Eigen::VectorXd> eq = {Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.2, 0.1, 0.5),
                                          Eigen::Vector3d(0.0, 0.4, 0.4)};
  const density::VectorDensity c = learn_configuration_model(eq, {0.1});
  const Eigen::Vector3d h(0.12, 0.22, 0.35);
  double direct = 0;
  for (const auto& e : eq) direct += std::exp(-(h - e).squaredNorm() / (2 * 0.01)) / std::pow(2 * M_PI * 0.01, 1.5) / 3.0;
  EXPECT_NEAR(c.log_pdf(Eigen::VectorXd(h)), std::log(direct), 1e-9);
  EXPECT_THROW(learn_configuration_model({}, {0.1}), std::invalid_argument);
  EXPECT_THROW(learn_configuration_model(eq, {0.0}), std::invalid_argument);
  EXPECT_THROW(learn_configuration_model({Eigen::Vector3d(0, 0, 0), Eigen::Vector2d(0, 0)}, {0.1}), std::invalid_argument);
}

}  // namespace
}  // namespace basin::learn
