#include "basin/infer/candidates.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "basin/core/parallel.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"

namespace basin::infer {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("infer: " + what); }

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, " (%.2f s)", s);
  return buf;
}

/// reachable()'s first test alone: the open hand at the first waypoint holds no point of the
/// cloud deeper than options.start_penetration.
bool starts_clear(const hand::HandModel& hand, const GraspLikelihood& L, const Eigen::VectorXd& x,
                  const ReachabilityOptions& options, const hand::PointGrid& cloud) {
  if (!options.enabled || !std::isfinite(options.start_penetration) || L.trajectory().size() == 0) return true;
  hand::HandData data(hand);
  hand::forward_kinematics(hand, data, (L.world_T_wrist(x) * L.trajectory().final_T_wrist[0]).normalized(),
                           hand::free_space_closing(hand, 0.0));
  return !(hand::max_penetration(hand, data, cloud).depth > options.start_penetration);
}

/// reachable()'s other tests (the workspace, the table) for the warped trajectory of L at x,
/// from the hand's lowest points and wrist positions that W's pass recorded at every
/// waypoint (L.sweeps_warped_trajectory()), without posing the hand again.
bool reachable_after_sweep(const WaypointSweep& sweep, const ReachabilityOptions& options,
                           const Eigen::Vector3d& workspace_centre) {
  if (!options.enabled) return true;
  if (sweep.stopped) return false;
  for (std::size_t k = 0; k < sweep.waypoint.size(); ++k) {
    if (!((sweep.wrist[k] - workspace_centre).norm() <= options.workspace_radius)) return false;
    if (sweep.lowest_z[k] < options.table_z - options.table_margin) return false;
  }
  return true;
}

/// The cloud W scores against: options.collision_cloud (checked) or the sensed cloud.
const std::vector<Eigen::Vector3d>& collision_source(const cloud::PointCloud& cloud, const InferOptions& options) {
  if (options.collision_cloud == nullptr) return cloud.points;
  if (options.collision_cloud->points.empty()) bad("the collision cloud has no points");
  for (const Eigen::Vector3d& p : options.collision_cloud->points)
    if (!p.allFinite()) bad("the collision cloud has a non-finite point");
  return options.collision_cloud->points;
}

Eigen::Vector3d bounding_box_centre(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return 0.5 * (lo + hi);
}

}  // namespace

// One searched type's candidates. Held by pointer: the problems point into the contexts and
// the configuration model.
struct TypeCandidates {
  TypeCandidates(int index, const learn::TypeModel& model, const std::vector<std::vector<QueryDensity>>& densities)
      : t(index), type(&model), queries(&densities), configuration_model(model.configuration_model()) {}

  int t = 0;
  const learn::TypeModel* type = nullptr;
  const std::vector<std::vector<QueryDensity>>* queries = nullptr;
  density::VectorDensity configuration_model;
  std::vector<LikelihoodContext> contexts;
  std::vector<Seed> seeds;
  std::vector<GraspProblem> problems;
  std::vector<Eigen::VectorXd> starts;
  TypeReport report;
  std::size_t first = 0;
};

struct CandidateSet::Impl {
  Impl(const learn::GraspModels& m, const cloud::PointCloud& cloud, const hand::HandModel& h, const InferOptions& o,
       cloud::ObjectModel object_model, QueryDensitySet densities)
      : models(m),
        hand(h),
        options(o),
        object(std::move(object_model)),
        queries(std::move(densities)),
        grid(collision_source(cloud, o), 0.01),
        centre(bounding_box_centre(cloud.points)) {}

  const learn::GraspModels& models;
  const hand::HandModel& hand;
  InferOptions options;
  cloud::ObjectModel object;
  QueryDensitySet queries;
  int n_q_max = 0;
  hand::PointGrid grid;
  Eigen::Vector3d centre;
  std::vector<std::unique_ptr<TypeCandidates>> types;
  std::vector<std::size_t> slot_of;  // candidate → type slot
  double object_s = 0.0, query_s = 0.0;

  std::unique_ptr<TypeCandidates> set_up(int t, const Rng& rng) const;
  const TypeCandidates& of(std::size_t i, std::size_t* local) const {
    const TypeCandidates& c = *types[slot_of.at(i)];
    *local = i - c.first;
    return c;
  }
};

std::unique_ptr<TypeCandidates> CandidateSet::Impl::set_up(int t, const Rng& rng) const {
  const learn::TypeModel& type = models.types[static_cast<std::size_t>(t)];
  auto c = std::make_unique<TypeCandidates>(t, type, queries[static_cast<std::size_t>(t)]);
  c->report.type = type.name;
  c->contexts.resize(type.examples.size());
  for (std::size_t e = 0; e < type.examples.size(); ++e) {
    LikelihoodContext& context = c->contexts[e];
    const std::vector<QueryDensity>& example_queries = (*c->queries)[e];
    context.hand = &hand;
    context.configuration_model = &c->configuration_model;
    context.queries = &example_queries;
    context.object_points = options.use_collision_expert ? &grid : nullptr;  // null: W = 1
    context.query_weight = example_queries.empty() ? 1.0 : double(n_q_max) / double(example_queries.size());
    if (!example_queries.empty()) {
      ++c->report.examples;
      c->report.query_densities += static_cast<int>(example_queries.size());
    }
  }
  c->seeds = make_seeds(hand, type, *c->queries, c->configuration_model, options.seeds, options.trajectory_sigma,
                        rng.split(1).split(static_cast<std::uint64_t>(t)));
  c->problems.reserve(c->seeds.size());
  c->starts.reserve(c->seeds.size());
  for (const Seed& s : c->seeds) {
    const learn::ReachTrajectory& tr = type.examples[static_cast<std::size_t>(s.trajectory.example)]
                                           .trajectories[static_cast<std::size_t>(s.trajectory.trajectory)];
    c->problems.emplace_back(GraspLikelihood(c->contexts[static_cast<std::size_t>(s.example)], tr, s.world_T_wrist,
                                             options.likelihood));
    c->starts.push_back(c->problems.back().likelihood().start(s.configuration));
  }
  c->report.seeds = static_cast<int>(c->seeds.size());
  return c;
}

CandidateSet::CandidateSet(const learn::GraspModels& models, const cloud::PointCloud& cloud, const hand::HandModel& hand,
                           const InferOptions& options, const Rng& rng, const Progress& progress) {
  const auto t0 = Clock::now();
  options.validate();
  check_models_match_hand(models, hand);
  if (cloud.points.size() < options.min_cloud_points)
    bad("the cloud has " + std::to_string(cloud.points.size()) + " points; inference needs at least " +
        std::to_string(options.min_cloud_points));
  for (const std::string& name : options.types)
    if (!models.type(name)) bad("the models have no grasp type '" + name + "'");
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };

  // 1. Object model O (Eq. 12).
  cloud::ObjectModelOptions object_options = options.object;
  if (options.features_from_models) {
    object_options.features.radius = models.options.feature_radius;
    object_options.features.voxel = models.options.feature_voxel;
  }
  cloud::ObjectModel object = cloud::make_object_model(cloud, object_options);
  const double object_s = seconds_since(t0);
  say("infer: object model: " + std::to_string(cloud.points.size()) + " points, " +
      std::to_string(object.features.size()) + " features" + seconds(object_s));

  // 2. Query densities (Alg. 1).
  const auto t1 = Clock::now();
  QueryDensitySet queries = make_query_densities(models, object, options.query, rng.split(0).seed());
  const double query_s = seconds_since(t1);
  int n_q_max = 0, total = 0;
  for (const auto& t : queries)
    for (const auto& e : t) {
      n_q_max = std::max(n_q_max, static_cast<int>(e.size()));
      total += static_cast<int>(e.size());
    }
  if (n_q_max == 0) bad("no example of any grasp type has a contact model");
  say("infer: " + std::to_string(total) + " query densities of " + std::to_string(options.query.kernels) +
      " kernels, N_Q^max = " + std::to_string(n_q_max) + seconds(query_s));

  impl_ = std::make_unique<Impl>(models, cloud, hand, options, std::move(object), std::move(queries));
  Impl& s = *impl_;
  s.n_q_max = n_q_max;
  s.object_s = object_s;
  s.query_s = query_s;

  // 3. The searched types and their seeds.
  std::vector<int> type_ids;
  for (std::size_t t = 0; t < models.types.size(); ++t) {
    const learn::TypeModel& type = models.types[t];
    const bool wanted = options.types.empty() ||
                        std::find(options.types.begin(), options.types.end(), type.name) != options.types.end();
    bool usable = false;
    for (const auto& e : s.queries[t]) usable = usable || !e.empty();
    if (!usable) say("infer: type " + type.name + ": no example has a contact model; skipped");
    if (wanted && usable && !type_trajectories(type).empty()) type_ids.push_back(static_cast<int>(t));
  }
  if (type_ids.empty()) bad("no grasp type to search (none with contact models and trajectories)");
  s.types.resize(type_ids.size());
  const std::size_t threads = options.threads == 0 ? type_ids.size() : static_cast<std::size_t>(options.threads);
  parallel_for(type_ids.size(), threads, [&](std::size_t k) { s.types[k] = s.set_up(type_ids[k], rng); });
  for (std::size_t k = 0; k < s.types.size(); ++k) {
    s.types[k]->first = s.slot_of.size();
    s.slot_of.insert(s.slot_of.end(), s.types[k]->problems.size(), k);
  }
}

CandidateSet::~CandidateSet() = default;
CandidateSet::CandidateSet(CandidateSet&&) noexcept = default;
CandidateSet& CandidateSet::operator=(CandidateSet&&) noexcept = default;

std::size_t CandidateSet::size() const { return impl_->slot_of.size(); }
std::size_t CandidateSet::types() const { return impl_->types.size(); }
int CandidateSet::type_index(std::size_t k) const { return impl_->types.at(k)->t; }
std::size_t CandidateSet::first(std::size_t k) const { return impl_->types.at(k)->first; }
std::size_t CandidateSet::count(std::size_t k) const { return impl_->types.at(k)->problems.size(); }
const TypeReport& CandidateSet::report(std::size_t k) const { return impl_->types.at(k)->report; }
std::size_t CandidateSet::slot_of(std::size_t i) const { return impl_->slot_of.at(i); }

const GraspProblem& CandidateSet::problem(std::size_t i) const {
  std::size_t j;
  return impl_->of(i, &j).problems[j];
}

const Eigen::VectorXd& CandidateSet::start(std::size_t i) const {
  std::size_t j;
  return impl_->of(i, &j).starts[j];
}

const Seed& CandidateSet::seed(std::size_t i) const {
  std::size_t j;
  return impl_->of(i, &j).seeds[j];
}

bool CandidateSet::reachable(std::size_t i, const Eigen::VectorXd& x) const {
  const Impl& s = *impl_;
  return infer::reachable(s.hand, problem(i).likelihood().warped(x), s.options.reachability, s.centre, nullptr, &s.grid);
}

double CandidateSet::selection_cost(std::size_t i, const Eigen::VectorXd& x, double cost) const {
  const Impl& s = *impl_;
  const InferOptions& o = s.options;
  std::size_t j;
  const TypeCandidates& c = s.of(i, &j);
  const GraspLikelihood& L = c.problems[j].likelihood();
  const bool prune = o.reachability.enabled && o.reachability.at_selection;
  const bool eq21 = o.likelihood.objective == Objective::kEq21;
  if (prune && eq21 && L.sweeps_warped_trajectory()) {
    // One pass over the trajectory serves both W and the reachability test.
    if (!starts_clear(s.hand, L, x, o.reachability, s.grid)) return std::numeric_limits<double>::infinity();
    thread_local WaypointSweep sweep;
    sweep.stop_below_z = o.reachability.table_z - o.reachability.table_margin;
    const double w = L.collision(x, nullptr, &sweep);
    if (!reachable_after_sweep(sweep, o.reachability, s.centre)) return std::numeric_limits<double>::infinity();
    return L.normalised_cost_given_eq21_and_collision(x, cost, w);
  }
  if (prune && !reachable(i, x)) return std::numeric_limits<double>::infinity();
  // Under Eq. 21 the candidate's cost already holds config + query.
  return eq21 ? L.normalised_cost_given_eq21(x, cost) : L.normalised_cost(x);
}

RankedGrasp CandidateSet::grasp(std::size_t i, const Eigen::VectorXd& x, bool* is_reachable) const {
  const Impl& s = *impl_;
  const InferOptions& o = s.options;
  std::size_t j;
  const TypeCandidates& c = s.of(i, &j);
  const Seed& seed = c.seeds[j];
  const GraspLikelihood& L = c.problems[j].likelihood();
  const std::vector<QueryDensity>& example_queries = (*c.queries)[static_cast<std::size_t>(seed.example)];
  RankedGrasp g;
  g.type = c.type->name;
  g.type_index = c.t;
  g.example = seed.example;
  g.example_id = c.type->examples[static_cast<std::size_t>(seed.example)].index;
  g.seed = static_cast<int>(j);
  g.seed_link = example_queries[static_cast<std::size_t>(seed.contact)].link();
  g.trajectory = seed.trajectory;
  g.x = x;
  g.world_T_reference = L.reference();
  g.world_T_wrist = L.world_T_wrist(x);
  g.configuration = L.configuration(x);
  g.terms = L.terms(x);
  for (const QueryDensity& q : example_queries) g.query_links.push_back(q.link_name());
  g.cost = g.terms.normalised();
  if (std::isnan(g.cost)) g.cost = std::numeric_limits<double>::infinity();
  g.warped = L.warped(x);
  if (is_reachable) *is_reachable = infer::reachable(s.hand, g.warped, o.reachability, s.centre, nullptr, &s.grid);
  return g;
}

const cloud::ObjectModel& CandidateSet::object() const { return impl_->object; }
const QueryDensitySet& CandidateSet::queries() const { return impl_->queries; }
int CandidateSet::n_q_max() const { return impl_->n_q_max; }
const hand::PointGrid& CandidateSet::collision_points() const { return impl_->grid; }
const Eigen::Vector3d& CandidateSet::workspace_centre() const { return impl_->centre; }
double CandidateSet::object_seconds() const { return impl_->object_s; }
double CandidateSet::query_seconds() const { return impl_->query_s; }

}  // namespace basin::infer
