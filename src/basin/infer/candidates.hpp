// basin/infer/candidates.hpp — the search space of one inference: every initial candidate
// of every grasp type searched, each as an opt::Problem, with the selection cost and the
// decoding of a point into a grasp.
//
// A CandidateSet is steps 1–3 of infer() (pipeline.hpp): the object model O of the cloud,
// the query densities of every contact model (Alg. 1), and per searched grasp type its
// `options.seeds` initial candidates (Sec. VI.B–C), each a GraspProblem (likelihood.hpp)
// about its seed's wrist with its reach-to-grasp trajectory fixed. infer() runs the
// population search over them and ranks what survives; a user's own optimiser can run on
// the same problems instead, with the same selection cost and the same decoding:
//
//   basin::infer::CandidateSet set(models, cloud, hand, options, basin::Rng(1));
//   const basin::infer::GraspProblem& p = set.problem(0);
//   Eigen::VectorXd x = set.start(0);                 // the seed (wrist at its reference)
//   double cost = p.value(x);                          // Eq. 21, −log of the likelihood
//   basin::infer::RankedGrasp g = set.grasp(0, x);     // wrist, configuration, terms, plan
//
// Candidates are numbered over the searched types in the models' type order, each type's
// seeds in their order: type slot k holds [first(k), first(k) + count(k)). The streams are
// infer()'s (pipeline.hpp, "Randomness"): the same options and seed give the same problems
// as infer() searches, bit for bit.
//
// Threads: a built CandidateSet is immutable; evaluate its problems, selection costs and
// decodings from any number of threads. It holds the query densities (tens of MB at the
// defaults) and one problem per seed, and refers to the models, the hand and
// options.collision_cloud, which must outlive it (the cloud is copied); movable, not copyable.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "basin/cloud/object_model.hpp"
#include "basin/core/rng.hpp"
#include "basin/hand/geometry.hpp"
#include "basin/infer/likelihood.hpp"
#include "basin/infer/pipeline.hpp"

namespace basin::infer {

class CandidateSet {
 public:
  /// Steps 1–3 of infer() (pipeline.hpp): validates the options and the models against the
  /// hand, and throws std::invalid_argument as infer() does (too few points, an unknown type,
  /// no contact model, no type to search). Types are set up on options.threads threads (0:
  /// one per type). `progress` receives the stages' one-line messages.
  CandidateSet(const learn::GraspModels& models, const cloud::PointCloud& cloud, const hand::HandModel& hand,
               const InferOptions& options, const Rng& rng, const Progress& progress = {});
  ~CandidateSet();
  CandidateSet(CandidateSet&&) noexcept;
  CandidateSet& operator=(CandidateSet&&) noexcept;
  CandidateSet(const CandidateSet&) = delete;
  CandidateSet& operator=(const CandidateSet&) = delete;

  /// Candidates over every searched type.
  std::size_t size() const;
  /// Searched types (slots), in the models' order.
  std::size_t types() const;
  /// The models' index (GraspModels::types) of type slot k.
  int type_index(std::size_t k) const;
  /// The first candidate of type slot k and how many it has.
  std::size_t first(std::size_t k) const;
  std::size_t count(std::size_t k) const;
  /// What step 3 reports of type slot k: examples with query densities, their densities, the
  /// seeds (survivors, unreachable and the search's result are left for the search to fill).
  const TypeReport& report(std::size_t k) const;
  /// The type slot of candidate i.
  std::size_t slot_of(std::size_t i) const;

  const GraspProblem& problem(std::size_t i) const;
  /// The seed's point: the wrist at its reference (t = ω = 0), the seed's configuration.
  const Eigen::VectorXd& start(std::size_t i) const;
  const Seed& seed(std::size_t i) const;

  /// The selection cost of candidate i at x (Sec. VI.E): Eq. 24 with W, +∞ if the plan is
  /// unreachable and the options prune at the selection steps; `cost` is the problem's own
  /// value at x (under the Eq. 21 objective it saves evaluating the query densities again).
  double selection_cost(std::size_t i, const Eigen::VectorXd& x, double cost) const;
  /// Whether candidate i's plan at x passes step 5's reachability test.
  bool reachable(std::size_t i, const Eigen::VectorXd& x) const;
  /// Candidate i at x as a ranked grasp (its cost the final ranking cost: Eq. 24 with W);
  /// `reachable` (optional) receives step 5's test.
  RankedGrasp grasp(std::size_t i, const Eigen::VectorXd& x, bool* reachable = nullptr) const;

  const cloud::ObjectModel& object() const;
  const QueryDensitySet& queries() const;
  /// N_Q^max of Eq. 24.
  int n_q_max() const;
  /// What W scores penetration against (the sensed cloud, or options.collision_cloud).
  const hand::PointGrid& collision_points() const;
  /// The centre of the cloud's bounding box (the workspace test's centre).
  const Eigen::Vector3d& workspace_centre() const;
  /// Wall times of steps 1 and 2, seconds.
  double object_seconds() const;
  double query_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace basin::infer
