// The grasp likelihood (Eq. 21–24) against brute force on a hand whose kinematics the test
// writes out (tiny_hand.hpp): each term, the collision expert on points placed at known
// depths, the trajectory warp of Fig. 4, the gradient against central differences (the
// chunked Jet path on the tiny hand, the 25-derivative path on the SoftHand), and the
// Problem wrapper.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"
#include "basin/infer/likelihood.hpp"
#include "tiny_hand.hpp"

namespace basin::infer {
namespace {

using testing::brute_log_pose_density;
using testing::tiny_wrist_T_tip;

constexpr double kSigma = 0.005, kKappa = 200;

Eigen::Quaterniond small_rotation(Rng& rng, double scale) {
  const Eigen::Vector3d w = scale * rng.normal_vector<3>();
  return quaternion_exp<double>(w);
}

/// The pose the optimiser's x describes, composed by hand: reference · (t, exp(ω)).
Pose wrist_by_hand(const Pose& reference, const Eigen::VectorXd& x) {
  const Eigen::Vector3d w = x.segment<3>(3);
  const double angle = w.norm();
  const Eigen::Quaterniond r = angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle)) : Eigen::Quaterniond::Identity();
  return reference * Pose(x.head<3>(), r);
}

struct TinyScene {
  hand::HandModel hand = testing::tiny_hand();
  int tip = hand.link_index("tip");
  Pose reference{Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, -2, 0.5).normalized()))};
  density::VectorDensity configuration_model{{Eigen::VectorXd::Constant(1, 0.2), Eigen::VectorXd::Constant(1, 0.5)}, {1.0, 1.0}, 0.1};
  std::vector<Pose> kernels;
  std::vector<double> weights;
  std::vector<QueryDensity> queries;
  learn::ReachTrajectory trajectory;
  std::vector<Eigen::Vector3d> points;
  std::unique_ptr<hand::PointGrid> grid;
  LikelihoodOptions options;

  TinyScene() {
    Rng rng(4);
    const Pose s0 = reference * tiny_wrist_T_tip(0.3);
    for (int j = 0; j < 5; ++j) {
      kernels.push_back(Pose(s0.position + 0.003 * rng.normal_vector<3>(), s0.rotation * small_rotation(rng, 0.05)));
      weights.push_back(rng.uniform(0.5, 1.5));
    }
    QueryOptions qo;
    qo.cutoff_sigmas = 40;  // everything within the cut-off: exact in range
    queries.emplace_back(kernels, weights, kSigma, kKappa, tip, "tip", qo);
    // Four waypoints 4 cm apart along the final wrist x, configuration 0 → 0.25.
    trajectory.duration = 2.0;
    for (int k = 0; k < 4; ++k) {
      trajectory.final_T_wrist.push_back(Pose(Eigen::Vector3d(0.04 * (3 - k), 0, 0), Eigen::Quaterniond::Identity()));
      trajectory.configuration.push_back(Eigen::VectorXd::Constant(1, std::vector<double>{0.0, 0.1, 0.2, 0.25}[k]));
      trajectory.motor.push_back(0.2 * k);
    }
    options.collision_waypoints = 2;
  }
  LikelihoodContext context(bool with_cloud = true, double query_weight = 2.0) const {
    return {&hand, &configuration_model, &queries, with_cloud ? grid.get() : nullptr, query_weight};
  }
  void set_points(std::vector<Eigen::Vector3d> p) {
    points = std::move(p);
    grid = std::make_unique<hand::PointGrid>(points, 0.01);
  }
  /// x near the query kernels.
  Eigen::VectorXd random_x(Rng& rng) const {
    Eigen::VectorXd x(7);
    x.head<3>() = 0.003 * rng.normal_vector<3>();
    x.segment<3>(3) = 0.05 * rng.normal_vector<3>();
    x[6] = 0.3 + 0.1 * rng.normal();
    return x;
  }
};

double brute_config(double q) {
  auto n = [](double x, double mu) { return std::exp(-(x - mu) * (x - mu) / (2 * 0.01)) / std::sqrt(2 * M_PI * 0.01); };
  return -std::log(0.5 * n(q, 0.2) + 0.5 * n(q, 0.5));
}

TEST(GraspLikelihood, TermsAgreeWithBruteForce) {
  TinyScene s;
  s.set_points({Eigen::Vector3d(5, 5, 5)});  // nothing near the hand: W = 1
  const GraspLikelihood L(s.context(), s.trajectory, s.reference, s.options);
  EXPECT_EQ(L.dimension(), 7);
  Rng rng(1);
  for (int i = 0; i < 30; ++i) {
    const Eigen::VectorXd x = s.random_x(rng);
    const LikelihoodTerms t = L.terms(x);
    const Pose world_T_tip = wrist_by_hand(s.reference, x) * tiny_wrist_T_tip(x[6]);  // FK by hand
    const double query = -brute_log_pose_density(s.kernels, s.weights, kSigma, kKappa, world_T_tip);
    EXPECT_NEAR(t.config, brute_config(x[6]), 1e-10);
    EXPECT_NEAR(t.query, query, 1e-9 * std::max(1.0, std::abs(query)));
    ASSERT_EQ(t.per_link.size(), 1u);
    EXPECT_NEAR(t.per_link[0], query, 1e-9 * std::max(1.0, std::abs(query)));
    EXPECT_EQ(t.collision, 0.0);
    EXPECT_EQ(t.query_weight, 2.0);
    EXPECT_NEAR(L.cost(x), t.config + t.query, 1e-9);                       // Eq. 21
    EXPECT_NEAR(L.normalised_cost(x), t.config + 2 * t.query, 1e-9);        // Eq. 24
    EXPECT_NEAR(L.normalised_cost_given_eq21(x, L.cost(x)), L.normalised_cost(x), 1e-9);
    EXPECT_NEAR(L.world_T_wrist(x).position.x(), wrist_by_hand(s.reference, x).position.x(), 1e-12);
  }
}

TEST(GraspLikelihood, CollisionExpertSumsRisingWeightsOverTheLastWaypoints) {
  TinyScene s;
  const Eigen::VectorXd x = (Eigen::VectorXd(7) << 0.002, -0.001, 0.003, 0.02, -0.03, 0.01, 0.35).finished();
  // The hand at waypoint k, by hand: wrist(x) · final_T_wrist(k), configuration warped.
  const Pose wrist = wrist_by_hand(s.reference, x);
  auto tip_at = [&](int k) {
    const double f = k / 3.0, ramp = f * f * (3 - 2 * f);
    const double q = s.trajectory.configuration[k][0] + ramp * (x[6] - 0.25);
    return wrist * s.trajectory.final_T_wrist[static_cast<std::size_t>(k)] * tiny_wrist_T_tip(q);
  };
  // 3 mm inside the −z face at waypoint 3; 2 mm inside the +x face at waypoint 2; one far.
  s.set_points({tip_at(3) * Eigen::Vector3d(0, 0, -0.015 + 0.003), tip_at(2) * Eigen::Vector3d(0.01 - 0.002, 0, 0),
                Eigen::Vector3d(1, 1, 1)});
  const GraspLikelihood L(s.context(), s.trajectory, s.reference, s.options);
  std::vector<double> depths;
  const double w = L.collision(x, &depths);
  ASSERT_EQ(depths.size(), 2u);
  EXPECT_NEAR(depths[0], 0.002, 1e-9);
  EXPECT_NEAR(depths[1], 0.003, 1e-9);
  EXPECT_NEAR(w, 0.5 * std::expm1(100 * 0.002) + 1.0 * std::expm1(100 * 0.003), 1e-9);  // ω = ½, 1; α = 100
  const LikelihoodTerms t = L.terms(x);
  EXPECT_NEAR(t.collision, w, 1e-12);
  EXPECT_NEAR(t.normalised(), w + t.config + 2 * t.query, 1e-9);
  EXPECT_NEAR(L.normalised_cost(x), t.normalised(), 1e-9);
  // Eq. 22 and 24 as objectives.
  LikelihoodOptions o = s.options;
  o.objective = Objective::kEq22;
  EXPECT_NEAR(GraspLikelihood(s.context(), s.trajectory, s.reference, o).cost(x), t.eq22(), 1e-9);
  o.objective = Objective::kEq24;
  EXPECT_NEAR(GraspLikelihood(s.context(), s.trajectory, s.reference, o).cost(x), t.normalised(), 1e-9);
  // α doubles: each term (e^{αd} − 1) follows.
  o = s.options;
  o.collision_alpha = 200;
  EXPECT_NEAR(GraspLikelihood(s.context(), s.trajectory, s.reference, o).collision(x),
              0.5 * std::expm1(0.4) + std::expm1(0.6), 1e-9);
  // All waypoints scored: weights 1/4 … 1, the first two hit nothing.
  o = s.options;
  o.collision_waypoints = 10;
  EXPECT_NEAR(GraspLikelihood(s.context(), s.trajectory, s.reference, o).collision(x),
              0.75 * std::expm1(0.2) + std::expm1(0.3), 1e-9);
}

/// 10 waypoints over 2 s: the wrist arrives at waypoint 5 and holds while the hand closes.
learn::ReachTrajectory arrive_then_close() {
  learn::ReachTrajectory tr;
  tr.duration = 2;
  for (int k = 0; k < 10; ++k) {
    tr.final_T_wrist.push_back(Pose(Eigen::Vector3d(0.01 * std::max(0, 5 - k), 0, 0), Eigen::Quaterniond::Identity()));
    tr.configuration.push_back(Eigen::VectorXd::Constant(1, 0.03 * k));
    tr.motor.push_back(0.1 * k);
  }
  return tr;
}

TEST(GraspLikelihood, CollisionWaypointsAreTheEndOfTheReachAndTheEquilibrium) {
  // The wrist arrives at waypoint 5 of 10 and holds while the hand closes: W scores the
  // last n − 1 waypoints of the reach and the final one.
  TinyScene s;
  s.set_points({Eigen::Vector3d(5, 5, 5)});
  const learn::ReachTrajectory tr = arrive_then_close();
  LikelihoodOptions o;
  o.collision_waypoints = 3;
  const auto w = GraspLikelihood(s.context(), tr, s.reference, o).collision_waypoints();
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].first, 4u);
  EXPECT_EQ(w[1].first, 5u);
  EXPECT_EQ(w[2].first, 9u);
  EXPECT_NEAR(w[0].second, 1.0 / 3, 1e-15);
  EXPECT_NEAR(w[2].second, 1.0, 1e-15);
  // One waypoint: the equilibrium only; more than the reach has: all of it, then the final.
  o.collision_waypoints = 1;
  EXPECT_EQ(GraspLikelihood(s.context(), tr, s.reference, o).collision_waypoints().size(), 1u);
  o.collision_waypoints = 20;
  EXPECT_EQ(GraspLikelihood(s.context(), tr, s.reference, o).collision_waypoints().size(), 7u);  // 0..5 and 9
}

// The default scores the whole trajectory, closing phase included (the paper's "entire reach
// to grasp trajectory"): every waypoint, weights (k + 1)/N rising to 1 at the equilibrium.
TEST(GraspLikelihood, DefaultCollisionWaypointsAreTheWholeTrajectory) {
  TinyScene s;
  s.set_points({Eigen::Vector3d(5, 5, 5)});
  const learn::ReachTrajectory tr = arrive_then_close();
  const LikelihoodOptions o;
  EXPECT_EQ(o.collision_waypoints, 0);
  const auto w = GraspLikelihood(s.context(), tr, s.reference, o).collision_waypoints();
  ASSERT_EQ(w.size(), 10u);
  for (std::size_t k = 0; k < w.size(); ++k) {
    EXPECT_EQ(w[k].first, k);
    EXPECT_NEAR(w[k].second, static_cast<double>(k + 1) / 10.0, 1e-15);
  }
  LikelihoodOptions bad;
  bad.collision_waypoints = -1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// W poses the warped configuration at every waypoint, the reach included, with one α.
// Oracle: the hand posed by hand at every waypoint, the brute-force penetration over the
// point list, the weights (k + 1)/N.
TEST(GraspLikelihood, CollisionPosesTheWarpedHandAtEveryWaypoint) {
  TinyScene s;
  const learn::ReachTrajectory tr = arrive_then_close();  // arrives at waypoint 5 of 10
  const Eigen::VectorXd x = (Eigen::VectorXd(7) << 0.002, -0.001, 0.003, 0.02, -0.03, 0.01, 0.35).finished();
  const Pose wrist = wrist_by_hand(s.reference, x);
  auto warped_q = [&](int k) {
    const double f = k / 9.0, ramp = f * f * (3 - 2 * f);
    return tr.configuration[static_cast<std::size_t>(k)][0] + ramp * (x[6] - tr.configuration.back()[0]);
  };
  auto tip = [&](int k, double q) { return wrist * tr.final_T_wrist[static_cast<std::size_t>(k)] * tiny_wrist_T_tip(q); };
  // Off-centre points inside the warped tip at waypoints 4 and 9 (the final).
  std::vector<Eigen::Vector3d> pts = {tip(4, warped_q(4)) * Eigen::Vector3d(0.003, -0.006, 0.011),
                                      tip(9, warped_q(9)) * Eigen::Vector3d(0.0, 0.005, -0.013)};
  s.set_points(pts);
  double brute = 0.0;
  hand::HandData data(s.hand);
  for (int k = 0; k < 10; ++k) {
    Eigen::VectorXd q(1);
    q[0] = warped_q(k);
    hand::forward_kinematics(s.hand, data, wrist * tr.final_T_wrist[static_cast<std::size_t>(k)], q);
    brute += (k + 1) / 10.0 * std::expm1(100.0 * hand::max_penetration(s.hand, data, pts).depth);
  }
  std::vector<double> depths;
  const double w = GraspLikelihood(s.context(), tr, s.reference, LikelihoodOptions{}).collision(x, &depths);
  ASSERT_EQ(depths.size(), 10u);
  EXPECT_NEAR(depths[9], 0.002, 1e-9);  // 15 − 13 mm from the −z face, the warped final tip
  EXPECT_NEAR(w, brute, 1e-9 * std::max(1.0, w));
  EXPECT_GT(w, 0.0);
}

TEST(WarpTrajectory, RebasesTheWristAndRampsTheConfigurationToTheCandidate) {
  TinyScene s;
  s.set_points({Eigen::Vector3d(5, 5, 5)});
  const GraspLikelihood L(s.context(), s.trajectory, s.reference, s.options);
  const Eigen::VectorXd x = (Eigen::VectorXd(7) << 0.01, 0, 0, 0, 0.1, 0, 0.6).finished();
  const WarpedTrajectory w = L.warped(x);
  ASSERT_EQ(w.size(), 4u);
  const Pose candidate = wrist_by_hand(s.reference, x);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(w.t[k], 2.0 * k / 3.0, 1e-12);
    const Pose expected = candidate * s.trajectory.final_T_wrist[k];
    EXPECT_LT((w.world_T_wrist[k].position - expected.position).norm(), 1e-12);
    const double f = k / 3.0;
    EXPECT_NEAR(w.configuration[k][0], s.trajectory.configuration[k][0] + (3 * f * f - 2 * f * f * f) * (0.6 - 0.25), 1e-12);
    EXPECT_EQ(w.motor[k], 0.2 * k);
  }
  EXPECT_NEAR(w.configuration.front()[0], 0.0, 1e-15);  // the recorded start
  EXPECT_NEAR(w.configuration.back()[0], 0.6, 1e-15);   // the candidate's h_c
  EXPECT_DOUBLE_EQ(warp_ramp(0.0), 0.0);
  EXPECT_DOUBLE_EQ(warp_ramp(1.0), 1.0);
  EXPECT_DOUBLE_EQ(warp_ramp(0.5), 0.5);
  // Clamped to the joint limits: a candidate at the upper limit pushes early waypoints past it.
  const Eigen::VectorXd y = (Eigen::VectorXd(7) << 0, 0, 0, 0, 0, 0, 1.0).finished();
  for (const Eigen::VectorXd& q : L.warped(y).configuration) EXPECT_LE(q[0], 1.0);
}

TEST(GraspLikelihood, BoundsNonFiniteAndWrongSizes) {
  TinyScene s;
  s.set_points({Eigen::Vector3d(5, 5, 5)});
  const GraspLikelihood L(s.context(), s.trajectory, s.reference, s.options);
  const opt::Bounds b = L.bounds();
  EXPECT_EQ(b.lower[0], -0.05);
  EXPECT_EQ(b.upper[2], 0.05);
  EXPECT_EQ(b.lower[3], -0.5);
  EXPECT_EQ(b.upper[5], 0.5);
  EXPECT_EQ(b.lower[6], -1.0);
  EXPECT_EQ(b.upper[6], 1.0);
  Eigen::VectorXd x = L.start(Eigen::VectorXd::Constant(1, 0.3));
  EXPECT_TRUE(std::isfinite(L.cost(x)));
  x[0] = 0.06;
  EXPECT_EQ(L.cost(x), INFINITY);
  x[0] = 0;
  x[6] = 1.2;
  EXPECT_EQ(L.cost(x), INFINITY);
  EXPECT_EQ(L.normalised_cost(x), INFINITY);
  x[6] = NAN;
  EXPECT_EQ(L.cost(x), INFINITY);
  Eigen::VectorXd g;
  EXPECT_EQ(L.cost_and_gradient(x, g), INFINITY);
  EXPECT_EQ(g.size(), 7);
  EXPECT_TRUE((g.array() == 0).all());
  EXPECT_THROW(L.cost(Eigen::VectorXd::Zero(6)), std::invalid_argument);
  // Construction errors.
  LikelihoodContext c = s.context();
  c.configuration_model = nullptr;
  EXPECT_THROW(GraspLikelihood(c, s.trajectory, s.reference), std::invalid_argument);
  c = s.context();
  const std::vector<QueryDensity> none;
  c.queries = &none;
  EXPECT_THROW(GraspLikelihood(c, s.trajectory, s.reference), std::invalid_argument);
  const density::VectorDensity two_d({Eigen::Vector2d(0, 0)}, {1.0}, 0.1);
  c = s.context();
  c.configuration_model = &two_d;
  EXPECT_THROW(GraspLikelihood(c, s.trajectory, s.reference), std::invalid_argument);
  learn::ReachTrajectory bad = s.trajectory;
  bad.configuration[1] = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(GraspLikelihood(s.context(), bad, s.reference), std::invalid_argument);
  LikelihoodOptions o;
  o.collision_alpha = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_EQ(objective_from_string("eq24"), Objective::kEq24);
  EXPECT_THROW(objective_from_string("eq23"), std::invalid_argument);
}

/// max |g − central difference| relative to max(1, |fd|), over random points.
void expect_gradient_matches_differences(const GraspLikelihood& L, const std::vector<Eigen::VectorXd>& points,
                                         double tolerance) {
  for (const Eigen::VectorXd& x : points) {
    Eigen::VectorXd g;
    const double v = L.cost_and_gradient(x, g);
    ASSERT_TRUE(std::isfinite(v));
    EXPECT_NEAR(v, L.cost(x), 1e-9 * std::max(1.0, std::abs(v)));
    for (int i = 0; i < x.size(); ++i) {
      const double h = 1e-6;
      Eigen::VectorXd xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      const double fd = (L.cost(xp) - L.cost(xm)) / (2 * h);
      EXPECT_NEAR(g[i], fd, tolerance * std::max(1.0, std::abs(fd))) << "variable " << i;
    }
  }
}

TEST(GraspLikelihood, GradientMatchesCentralDifferencesOnTheTinyHand) {
  TinyScene s;
  s.set_points({Eigen::Vector3d(5, 5, 5)});
  Rng rng(2);
  std::vector<Eigen::VectorXd> points;
  for (int i = 0; i < 10; ++i) points.push_back(s.random_x(rng));
  for (Objective objective : {Objective::kEq21, Objective::kEq24}) {
    LikelihoodOptions o = s.options;
    o.objective = objective;
    const GraspLikelihood L(s.context(false, 2.0), s.trajectory, s.reference, o);
    expect_gradient_matches_differences(L, points, 1e-5);
    // Far from the kernels (the fallback region) too.
    Eigen::VectorXd far = L.start(Eigen::VectorXd::Constant(1, -0.8));
    far.head<3>() << 0.045, -0.045, 0.04;
    expect_gradient_matches_differences(L, {far}, 1e-5);
  }
}

TEST(GraspLikelihood, GradientMatchesCentralDifferencesOnTheSoftHand) {
  const hand::HandModel hand = hand::HandModel::softhand();
  Rng rng(3);
  const Pose reference(Eigen::Vector3d(0.05, -0.02, 0.15), Eigen::Quaterniond(Eigen::AngleAxisd(2.0, Eigen::Vector3d(0.3, 1, 0.2).normalized())));
  const Eigen::VectorXd q0 = hand::free_space_closing(hand, 0.5);
  hand::HandData data(hand);
  hand::forward_kinematics(hand, data, reference, q0);
  // Query densities of four links, kernels scattered around the links' poses.
  std::vector<QueryDensity> queries;
  for (const char* name : {"palm", "thumb_distal", "index_distal", "little_middle"}) {
    const int link = hand.link_index(name);
    const Pose& s = data.world_T_link[static_cast<std::size_t>(link)];
    std::vector<Pose> k;
    for (int j = 0; j < 50; ++j) k.push_back(Pose(s.position + 0.004 * rng.normal_vector<3>(), s.rotation * small_rotation(rng, 0.1)));
    queries.emplace_back(k, std::vector<double>(50, 1.0), kSigma, kKappa, link, name);
  }
  const density::VectorDensity configuration_model({q0, hand.clamp(q0 + Eigen::VectorXd::Constant(hand.num_dofs(), 0.1))},
                                                   {1.0, 2.0}, 0.1);
  learn::ReachTrajectory tr;
  tr.duration = 1;
  for (int k = 0; k < 5; ++k) {
    tr.final_T_wrist.push_back(Pose(Eigen::Vector3d(0, 0, -0.01 * (4 - k)), Eigen::Quaterniond::Identity()));
    tr.configuration.push_back(q0 * (k / 4.0));
    tr.motor.push_back(0.1 * k);
  }
  const LikelihoodContext context{&hand, &configuration_model, &queries, nullptr, 11.0 / 4.0};
  std::vector<Eigen::VectorXd> points;
  for (int i = 0; i < 4; ++i) {
    Eigen::VectorXd x(25);
    x.head<3>() = 0.002 * rng.normal_vector<3>();
    x.segment<3>(3) = 0.02 * rng.normal_vector<3>();
    Eigen::VectorXd q = q0;
    for (int k = 0; k < 19; ++k) q[k] += 0.02 * rng.normal();
    x.tail(19) = q.array().max(hand.lower_limits().array() + 1e-3).min(hand.upper_limits().array() - 1e-3).matrix();
    points.push_back(x);
  }
  for (Objective objective : {Objective::kEq21, Objective::kEq24}) {
    LikelihoodOptions o;
    o.objective = objective;
    const GraspLikelihood L(context, tr, reference, o);
    EXPECT_EQ(L.dimension(), 25);
    expect_gradient_matches_differences(L, points, 1e-4);
    // The chain rule through the kinematics against automatic differentiation (the oracle),
    // at these points and at larger turns of the wrist (the exponential's Jacobian).
    std::vector<Eigen::VectorXd> more = points;
    for (int i = 0; i < 6; ++i) {
      Eigen::VectorXd x = points[static_cast<std::size_t>(i % 4)];
      x.segment<3>(3) = (i < 3 ? 0.4 : 1e-7) * rng.unit_vector();
      more.push_back(x);
    }
    for (const Eigen::VectorXd& x : more) {
      Eigen::VectorXd g, g_ref;
      const double v = L.cost_and_gradient(x, g), v_ref = L.cost_and_gradient_reference(x, g_ref);
      if (!std::isfinite(v_ref)) continue;
      EXPECT_NEAR(v, v_ref, 1e-12 * std::max(1.0, std::abs(v_ref)));
      for (int i = 0; i < 25; ++i) EXPECT_NEAR(g[i], g_ref[i], 1e-8 * std::max(1.0, g_ref.cwiseAbs().maxCoeff())) << "variable " << i;
    }
  }
}

TEST(GraspProblem, WrapsTheLikelihood) {
  TinyScene s;
  s.set_points({Eigen::Vector3d(5, 5, 5)});
  const GraspProblem p(GraspLikelihood(s.context(), s.trajectory, s.reference, s.options));
  EXPECT_EQ(p.dimension(), 7);
  EXPECT_TRUE(p.has_gradient());
  EXPECT_EQ(p.name(), "grasp");
  Rng rng(6);
  const Eigen::VectorXd x = s.random_x(rng);
  EXPECT_EQ(p.value(x), p.likelihood().cost(x));
  Eigen::VectorXd g1, g2;
  EXPECT_EQ(p.value_and_gradient(x, g1), p.likelihood().cost_and_gradient(x, g2));
  EXPECT_EQ(g1, g2);
  EXPECT_EQ(p.bounds().lower, p.likelihood().bounds().lower);
  // Charged through the optimisers' counter like any problem.
  opt::EvaluationCounter counter(p, 2);
  EXPECT_EQ(counter.value(x), p.value(x));
}

}  // namespace
}  // namespace basin::infer
