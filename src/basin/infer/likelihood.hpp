// basin/infer/likelihood.hpp — the grasp likelihood cost functor (paper Sec. VI.C–E,
// Eq. 21–24) and the opt::Problem that wraps it.
//
// One GraspLikelihood scores one CANDIDATE of one grasp type g and one of its examples b:
// the query densities Q^g_b (query_density.hpp), the type's configuration model C^g
// (Eq. 17), a reach-to-grasp trajectory chosen for the candidate (Sec. VI.C, fixed for it)
// and a reference wrist pose world_T_reference (the seed's wrist). It knows nothing of any
// optimiser.
//
// Variables (what optimisers see): x ∈ R^{6+D},
//   x[0..3) translation t (m) and x[3..6) rotation vector ω (rad) of the wrist about the
//           reference:  world_T_wrist = world_T_reference · (t, exp(ω))  (core/pose.hpp
//           pose_exp_about), i.e. in the reference wrist frame;
//   x[6..6+D) the equilibrium configuration h_c (the hand's coordinate order).
// Bounds: |t_i| ≤ translation_bound (0.05 m), |ω_i| ≤ rotation_bound (0.5 rad), h_c within
// the joint limits. value(x) is +∞ outside the bounds (beyond 1e-9) or for non-finite x.
//
// Terms, each a negative log, reported separately (LikelihoodTerms):
//   config    = −log C^g(h_c)                                                     (Eq. 17)
//   query     = −Σ_i log Q_i(k_i^for(h_w, h_c))   (and each −log Q_i, per_link)   (Eq. 21)
//   collision = −log W = Σ_k ω_k (exp(α d_k) − 1)                                 (Eq. 22)
// with k_i^for the forward kinematics of link i (hand/kinematics.hpp), d_k the deepest
// penetration of the object's cloud into any hand link (hand::max_penetration over a
// PointGrid built once per cloud) with the hand at waypoint k of the warped trajectory.
// Which waypoints: by default (collision_waypoints = 0) every waypoint k = 0..N−1 of the
// warped trajectory, weights rising linearly ω_k = (k + 1)/N (the approach matters less than
// the equilibrium), as the paper says: W penalises collisions "for the entire reach to grasp
// trajectory". That includes the closing phase: the recorded trajectories run on through
// closing and settling with the wrist still (about the last 45 % of the shipped
// trajectories' waypoints), and it is there that the fingers and the thumb sweep towards
// the object. Measured on the 15 test objects (seed 1, one run, top grasp, full
// trial): 4/15 lifted with every waypoint scored, 2/15 with the earlier choice below; in
// the failures the thumb was often blocked at zero abduction by the object while closing.
// collision_waypoints = n > 0 keeps that earlier choice: the last n − 1 waypoints of the
// REACH and the final waypoint, ω = 1/n, 2/n, …, 1. The reach ends at the first waypoint a
// whose wrist is within 1 mm and 0.01 rad of the final wrist pose; scored: a − n + 2, …, a
// and N − 1 (clamped to ≥ 0, repeats dropped; the last n waypoints when the wrist moves to
// the end).
// α = collision_alpha = 100 /m (DESIGN.md: a 1 cm penetration costs e − 1 ≈ 1.7 nats at
// the final waypoint, 3 cm costs 19).
// Costs (−log of):
//   Eq. 21  config + query                          (the paper's annealing objective)
//   Eq. 22  collision + config + query              (the selection criterion of one type)
//   Eq. 24  collision + config + (N_Q^max/N_Q^g)·query  (normalised: ranks across types)
// N_Q^g is the number of query densities of the example scored, N_Q^max the largest number
// over every example of every type (LikelihoodContext::query_weight = N_Q^max / N_Q^g).
// cost(x) (the Problem's value) is the configured `objective`, Eq. 21 by default as in the
// paper; normalised_cost(x) is always Eq. 24 with W: the selection cost.
//
// The reach-to-grasp trajectory (Sec. VI.C, Fig. 4), recomputed in every evaluation from x:
// for waypoint k = 0..N−1 of the trajectory (N waypoints at equal fractions f_k = k/(N−1)
// of its duration), with h_w, h_c the candidate's wrist and configuration,
//   world_T_wrist(k) = h_w · final_T_wrist(k)                 (re-based onto the candidate)
//   h_c(k)           = clamp(h_c^traj(k) + s(f_k)·(h_c − h_c^traj(N−1)))  s(f) = 3f² − 2f³
//   motor(k)         = the recorded h_m^traj(k)
// so the configuration shifts smoothly from the recorded start h_c^traj(0) to the candidate's
// h_c at the end (s(0) = 0, s(1) = 1, s' = 0 at both ends); clamp = the joint limits.
//
// Implementation. config and query are written once, templated on the scalar
// (differentiable_cost): double for the hot path, ceres::Jet for automatic differentiation.
// cost_and_gradient takes the gradient of config + query by the chain rule through the
// kinematics instead: forward kinematics in double, each query density's value and gradient
// with respect to its link's pose in the density module's vector code
// (QueryDensity::log_pdf_gradient), then one reverse pass over the hand's joints (each
// joint's derivative is its axis against the force and moment of the links it moves) and
// the wrist's exponential map (likelihood.cpp); 2–2.5× faster than the Jet (bench_infer,
// BM_LikelihoodGradient against BM_LikelihoodGradientReference). The Jet path
// (cost_and_gradient_reference: all 6 + D derivatives at once when 6 + D = 25, the
// SoftHand, else passes of 8; each density's kernel sum differentiated with respect to its
// link pose only) is the oracle the tests compare it with, to 1e-8 of the gradient's size.
// The collision term is double only; when the objective includes it, its gradient is taken
// by central differences (step 1e-6 per variable; W is piecewise smooth, the max over
// points switching between points).
// Numerical trouble (NaN, an exception from below) gives +∞; nothing throws in the hot path.
//
// Threads: a GraspLikelihood is immutable; evaluate it from any number of threads.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "basin/core/pose.hpp"
#include "basin/density/kde.hpp"
#include "basin/hand/geometry.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/infer/query_density.hpp"
#include "basin/learn/grasp_model.hpp"
#include "basin/optimizers/problem.hpp"

namespace basin::infer {

/// Which cost the Problem minimises (see the header comment).
enum class Objective { kEq21, kEq22, kEq24 };
/// "eq21", "eq22", "eq24".
const char* to_string(Objective objective);
/// Parses "eq21" | "eq22" | "eq24" (std::invalid_argument otherwise).
Objective objective_from_string(const std::string& name);

struct LikelihoodOptions {
  double translation_bound = 0.05;  ///< m, ± about the reference wrist, per axis
  double rotation_bound = 0.5;      ///< rad, ± per rotation-vector coordinate
  double collision_alpha = 100.0;   ///< α, 1/m
  int collision_waypoints = 0;      ///< 0: W scores every waypoint; n > 0: the last n − 1 of the reach and the final
  Objective objective = Objective::kEq21;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// The terms of Eq. 21–24 at one point, as negative logs.
struct LikelihoodTerms {
  double config = 0.0;            ///< −log C^g(h_c)
  double query = 0.0;             ///< −Σ_i log Q_i
  double collision = 0.0;         ///< −log W
  std::vector<double> per_link;   ///< −log Q_i, in the order of the example's query densities
  std::vector<double> penetration;  ///< d_k (m) at the collision waypoints, earliest first
  double query_weight = 1.0;      ///< N_Q^max / N_Q^g

  double eq21() const { return config + query; }
  double eq22() const { return collision + config + query; }
  /// −log ‖L^g‖ of Eq. 24.
  double normalised() const { return collision + config + query_weight * query; }
  double cost(Objective objective) const;
};

/// The hand as W's pass posed it at each of its waypoints (GraspLikelihood::collision).
struct WaypointSweep {
  /// Set by the caller: the pass stops, returning +∞, at the first waypoint where the posed
  /// hand reaches below this height (world z, m; −∞: never), e.g. a plan that goes through
  /// the table, which the caller would reject whatever W is.
  double stop_below_z = -std::numeric_limits<double>::infinity();
  std::vector<std::size_t> waypoint;   ///< index into the trajectory
  std::vector<double> lowest_z;        ///< the posed hand's lowest point (its shapes' bounds), world z (m)
  std::vector<Eigen::Vector3d> wrist;  ///< the wrist's position in the world (m)
  bool stopped = false;                ///< the pass stopped at stop_below_z
  void clear() {
    stopped = false;
    waypoint.clear();
    lowest_z.clear();
    wrist.clear();
  }
};

/// A reach-to-grasp trajectory warped onto a candidate (see the header comment).
struct WarpedTrajectory {
  std::vector<double> t;                       ///< s, t_k = duration · k/(N−1)
  std::vector<Pose> world_T_wrist;
  std::vector<Eigen::VectorXd> configuration;  ///< clamped to the joint limits
  std::vector<double> motor;
  std::size_t size() const { return t.size(); }
};

/// s(f) = 3f² − 2f³ for f ∈ [0, 1] (clamped outside).
double warp_ramp(double fraction);

/// Fig. 4's warp of `trajectory` onto the equilibrium (world_T_wrist, configuration).
/// Throws std::invalid_argument for an empty trajectory or mismatched sizes.
WarpedTrajectory warp_trajectory(const hand::HandModel& hand, const learn::ReachTrajectory& trajectory,
                                 const Pose& world_T_wrist, const Eigen::VectorXd& configuration);

/// What every candidate of one (type, example) shares; all pointers must outlive the
/// likelihoods that use them.
struct LikelihoodContext {
  const hand::HandModel* hand = nullptr;
  const density::VectorDensity* configuration_model = nullptr;  ///< C^g
  const std::vector<QueryDensity>* queries = nullptr;            ///< Q^g_b (at least one)
  const hand::PointGrid* object_points = nullptr;                ///< the object's cloud; null: W = 1
  double query_weight = 1.0;                                     ///< N_Q^max / N_Q^g (≥ 1)
};

class GraspLikelihood {
 public:
  /// Throws std::invalid_argument for null pointers, no query density, a configuration
  /// model of the wrong dimension, a query density on an unknown link, an empty trajectory,
  /// a trajectory whose configurations have the wrong size, or bad options.
  GraspLikelihood(const LikelihoodContext& context, const learn::ReachTrajectory& trajectory,
                  const Pose& world_T_reference, const LikelihoodOptions& options = {});

  int dimension() const { return 6 + dofs_; }
  opt::Bounds bounds() const;
  const Pose& reference() const { return world_T_reference_; }
  const learn::ReachTrajectory& trajectory() const { return *trajectory_; }
  const LikelihoodContext& context() const { return context_; }
  const LikelihoodOptions& options() const { return options_; }

  /// x with the wrist at the reference (t = ω = 0) and the given configuration (clamped).
  Eigen::VectorXd start(const Eigen::VectorXd& configuration) const;
  Pose world_T_wrist(const Eigen::VectorXd& x) const;
  Eigen::VectorXd configuration(const Eigen::VectorXd& x) const;
  WarpedTrajectory warped(const Eigen::VectorXd& x) const;

  /// Every term at x (collision included). Outside the bounds or non-finite: all +∞.
  LikelihoodTerms terms(const Eigen::VectorXd& x) const;
  /// The configured objective (hot path).
  double cost(const Eigen::VectorXd& x) const;
  /// Eq. 24 with W (the selection cost).
  double normalised_cost(const Eigen::VectorXd& x) const;
  /// The same given eq21 = config + query at x (e.g. the annealing's current cost under the
  /// Eq. 21 objective): W + w·eq21 − (w − 1)·config, so the query densities are not
  /// evaluated again (equal to normalised_cost up to rounding). Non-finite eq21 → +∞.
  double normalised_cost_given_eq21(const Eigen::VectorXd& x, double eq21) const;
  /// The same given also W at x (−log W, as collision(x) returns it): no pass over the
  /// trajectory.
  double normalised_cost_given_eq21_and_collision(const Eigen::VectorXd& x, double eq21, double collision) const;
  /// The waypoints W scores and their weights ω (see the header comment), earliest first.
  const std::vector<std::pair<std::size_t, double>>& collision_waypoints() const { return collision_waypoints_; }
  /// −log W at x; `depths` (optional) receives d_k per collision waypoint.
  double collision(const Eigen::VectorXd& x, std::vector<double>* depths = nullptr) const;
  /// The same, and what the pass posed at each of W's waypoints (`sweep`, earliest first).
  double collision(const Eigen::VectorXd& x, std::vector<double>* depths, WaypointSweep* sweep) const;
  /// Whether W's pass poses the hand at every waypoint exactly as warped(x) does (every
  /// waypoint scored, an object cloud to score against), so that its sweep can stand for a
  /// pass over the warped trajectory (the reachability test).
  bool sweeps_warped_trajectory() const;
  /// The objective and its gradient (see the header comment); +∞ (gradient zero) where
  /// the value is not finite. `gradient` is resized to dimension().
  double cost_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const;
  /// The same with the differentiable part by automatic differentiation (ceres::Jet through
  /// differentiable_cost): the oracle of tests and benchmarks.
  double cost_and_gradient_reference(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const;

  /// config + query (Eq. 21) for any scalar T (double, ceres::Jet); per_link (optional,
  /// one per query density) receives −log Q_i. Defined in likelihood.cpp and instantiated
  /// there for double and the Jets the gradient uses.
  template <typename T>
  T differentiable_cost(const T* x, T* config, T* per_link) const;

 private:
  bool inside(const Eigen::VectorXd& x) const;
  /// config + query (Eq. 21) and its gradient (and the config term's) by the chain rule
  /// through the kinematics (likelihood.cpp); +∞ where not finite.
  double eq21_and_gradient(const Eigen::VectorXd& x, double* config, Eigen::VectorXd& g_total,
                           Eigen::VectorXd& g_config) const;
  double objective_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient, bool reference) const;

  LikelihoodContext context_;
  const learn::ReachTrajectory* trajectory_ = nullptr;
  Pose world_T_reference_;
  LikelihoodOptions options_;
  int dofs_ = 0;
  std::vector<std::pair<std::size_t, double>> collision_waypoints_;
};

/// One candidate as an opt::Problem: value = GraspLikelihood::cost, gradient by automatic
/// differentiation, bounds as above. Counts nothing itself (opt::EvaluationCounter does).
class GraspProblem final : public opt::Problem {
 public:
  explicit GraspProblem(GraspLikelihood likelihood);
  int dimension() const override { return likelihood_.dimension(); }
  std::string name() const override { return "grasp"; }
  opt::Bounds bounds() const override { return bounds_; }
  double value(const Eigen::VectorXd& x) const override { return likelihood_.cost(x); }
  bool has_gradient() const override { return true; }
  double value_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const override {
    return likelihood_.cost_and_gradient(x, gradient);
  }
  const GraspLikelihood& likelihood() const { return likelihood_; }

 private:
  GraspLikelihood likelihood_;
  opt::Bounds bounds_;
};

}  // namespace basin::infer
