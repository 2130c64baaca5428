#include "basin/infer/pipeline.hpp"

#include "basin/core/parallel.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <optional>
#include <ostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "basin/core/log_math.hpp"
#include "basin/hand/geometry.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"
#include "basin/optimizers/annealing.hpp"
#include "basin/optimizers/population_search.hpp"

namespace basin::infer {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

[[noreturn]] void bad(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

std::string fmt(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c, d);
  return buf;
}

}  // namespace

void ReachabilityOptions::validate() const {
  const char* w = "ReachabilityOptions";
  if (!std::isfinite(table_z)) bad(w, "table_z must be finite");
  if (!(table_margin >= 0) || !std::isfinite(table_margin)) bad(w, "table_margin must be finite and >= 0");
  if (!(workspace_radius > 0)) bad(w, "workspace_radius must be > 0 (may be infinite)");
  if (!(start_penetration >= 0)) bad(w, "start_penetration must be >= 0 (may be infinite)");
}

void SearchOptions::validate() const {
  const char* w = "SearchOptions";
  for (double h : {box_translation, box_rotation, box_joint})
    if (!(h > 0)) bad(w, "box half widths must be > 0 (may be infinite)");
  if (nlopt_population < 0) bad(w, "nlopt_population must be >= 0, got " + std::to_string(nlopt_population));
  if (ceres_max_iterations < 1) bad(w, "ceres_max_iterations must be >= 1, got " + std::to_string(ceres_max_iterations));
  if (!(refine_fraction >= 0 && refine_fraction < 1)) bad(w, "refine_fraction must be in [0, 1)");
}

void InferOptions::validate() const {
  const char* w = "InferOptions";
  if (!(surface_match_weight >= 0) || !std::isfinite(surface_match_weight))
    bad(w, "surface_match_weight must be finite and >= 0, got " + std::to_string(surface_match_weight));
  if (!(upright_weight >= 0) || !std::isfinite(upright_weight))
    bad(w, "upright_weight must be finite and >= 0, got " + std::to_string(upright_weight));
  if (!(upright_kappa > 0) || !std::isfinite(upright_kappa))
    bad(w, "upright_kappa must be finite and > 0, got " + std::to_string(upright_kappa));
  try {
    opt::search_method_from_name(optimizer);
  } catch (const std::invalid_argument& e) {
    bad(w, e.what());
  }
  if (budget < 0) bad(w, "budget must be >= 0 (0: what the annealing spends), got " + std::to_string(budget));
  search.validate();
  query.validate();
  likelihood.validate();
  object.validate();
  reachability.validate();
  if (seeds < 1) bad(w, "seeds must be >= 1, got " + std::to_string(seeds));
  if (!(trajectory_sigma >= 0) || !std::isfinite(trajectory_sigma))
    bad(w, "trajectory_sigma must be finite and >= 0 (0: the type's configuration sigma)");
  if (steps < 1) bad(w, "steps must be >= 1, got " + std::to_string(steps));
  if (!(temperature_start > 0) || !std::isfinite(temperature_start)) bad(w, "temperature_start must be finite and > 0");
  if (!(temperature_end > 0) || !std::isfinite(temperature_end)) bad(w, "temperature_end must be finite and > 0");
  for (double s : {step_translation, step_rotation, step_joint})
    if (!(s >= 0) || !std::isfinite(s)) bad(w, "step scales must be finite and >= 0");
  for (int s : selection_steps)
    if (s < 1 || s > steps) bad(w, "selection step " + std::to_string(s) + " is outside 1.." + std::to_string(steps));
  if (!(selection_keep > 0 && selection_keep <= 1)) bad(w, "selection_keep must be in (0, 1]");
  if (top < 1) bad(w, "top must be >= 1, got " + std::to_string(top));
  if (threads < 0) bad(w, "threads must be >= 0 (0: one per grasp type), got " + std::to_string(threads));
}

// --- seeds and trajectories (Sec. VI.B–C) ------------------------------------------------------

double upright_cost(const learn::TypeModel& type, const Pose& world_T_wrist, double kappa) {
  if (type.examples.empty()) throw std::invalid_argument("upright_cost: type '" + type.name + "' has no example");
  if (!(kappa > 0) || !std::isfinite(kappa)) throw std::invalid_argument("upright_cost: kappa must be finite and > 0");
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d u = world_T_wrist.rotation.conjugate() * up;
  // log-sum-exp of κ(u·u_b − 1) ≤ 0, stable for any κ
  std::vector<double> e;
  e.reserve(type.examples.size());
  for (const learn::ExampleModel& ex : type.examples)
    e.push_back(kappa * (u.dot(ex.object_T_wrist.rotation.conjugate() * up) - 1.0));
  const double m = *std::max_element(e.begin(), e.end());
  double sum = 0.0;
  for (double v : e) sum += std::exp(v - m);
  return -(m + std::log(sum / double(e.size())));
}

std::vector<TrajectoryRef> type_trajectories(const learn::TypeModel& type) {
  std::vector<TrajectoryRef> out;
  for (std::size_t e = 0; e < type.examples.size(); ++e)
    for (std::size_t j = 0; j < type.examples[e].trajectories.size(); ++j)
      if (type.examples[e].trajectories[j].size() > 0) out.push_back({static_cast<int>(e), static_cast<int>(j)});
  return out;
}

std::vector<double> trajectory_probabilities(const learn::TypeModel& type, const Eigen::VectorXd& configuration,
                                             double sigma) {
  const char* w = "trajectory_probabilities";
  if (!(sigma > 0) || !std::isfinite(sigma)) bad(w, "sigma must be finite and > 0");
  const std::vector<TrajectoryRef> refs = type_trajectories(type);
  if (refs.empty()) bad(w, "grasp type '" + type.name + "' has no trajectory");
  std::vector<double> log_p;
  log_p.reserve(refs.size());
  for (const TrajectoryRef& r : refs) {
    const learn::ReachTrajectory& tr =
        type.examples[static_cast<std::size_t>(r.example)].trajectories[static_cast<std::size_t>(r.trajectory)];
    const Eigen::VectorXd& final_configuration = tr.configuration.back();
    if (final_configuration.size() != configuration.size())
      bad(w, "trajectory configurations have " + std::to_string(final_configuration.size()) + " entries, h_c " +
                 std::to_string(configuration.size()));
    log_p.push_back(-(final_configuration - configuration).squaredNorm() / (2 * sigma * sigma));
  }
  const double total = log_sum_exp(log_p);
  for (double& p : log_p) p = std::exp(p - total);
  return log_p;
}

std::vector<Seed> make_seeds(const hand::HandModel& hand, const learn::TypeModel& type,
                             const std::vector<std::vector<QueryDensity>>& queries,
                             const density::VectorDensity& configuration_model, int count, double trajectory_sigma,
                             const Rng& rng) {
  const char* w = "make_seeds";
  if (count < 0) bad(w, "count must be >= 0");
  std::vector<int> usable;
  for (std::size_t e = 0; e < queries.size() && e < type.examples.size(); ++e)
    if (!queries[e].empty()) usable.push_back(static_cast<int>(e));
  if (usable.empty()) bad(w, "grasp type '" + type.name + "' has no example with a contact model");
  const double sigma = trajectory_sigma > 0 ? trajectory_sigma : type.configuration_sigma;
  const std::vector<TrajectoryRef> refs = type_trajectories(type);
  std::vector<Seed> seeds;
  seeds.reserve(static_cast<std::size_t>(count));
  for (int n = 0; n < count; ++n) {
    Rng r = rng.split(static_cast<std::uint64_t>(n));
    Seed s;
    s.example = usable[r.index(usable.size())];
    const std::vector<QueryDensity>& q = queries[static_cast<std::size_t>(s.example)];
    s.contact = static_cast<int>(r.index(q.size()));
    const QueryDensity& seed_density = q[static_cast<std::size_t>(s.contact)];
    s.world_T_link = seed_density.density().sample(r);  // s ~ Q_i
    s.configuration = hand.clamp(configuration_model.sample(r));  // h_c ~ C^g
    s.world_T_wrist = hand::wrist_pose_from_link(hand, seed_density.link(), s.world_T_link, s.configuration);
    const std::vector<double> p = trajectory_probabilities(type, s.configuration, sigma);  // Sec. VI.C
    s.trajectory = refs[density::sample_index(p, r)];
    seeds.push_back(std::move(s));
  }
  return seeds;
}

bool reachable(const hand::HandModel& hand, const WarpedTrajectory& trajectory, const ReachabilityOptions& options,
               const Eigen::Vector3d& workspace_centre, std::string* reason, const hand::PointGrid* cloud) {
  if (!options.enabled) return true;
  hand::HandData data(hand);
  if (cloud != nullptr && trajectory.size() > 0 && std::isfinite(options.start_penetration)) {
    hand::forward_kinematics(hand, data, trajectory.world_T_wrist[0], hand::free_space_closing(hand, 0.0));
    const hand::Penetration p = hand::max_penetration(hand, data, *cloud);
    if (p.depth > options.start_penetration) {
      if (reason)
        *reason = fmt("waypoint 0: the plan starts in collision, the cloud is %.1f mm inside ", 1e3 * p.depth) +
                  hand.links()[static_cast<std::size_t>(p.link)].name;
      return false;
    }
  }
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const double r = (trajectory.world_T_wrist[k].position - workspace_centre).norm();
    if (!(r <= options.workspace_radius)) {
      if (reason) *reason = fmt("waypoint %.0f: the wrist is %.3f m from the object, beyond the workspace", double(k), r);
      return false;
    }
    hand::forward_kinematics(hand, data, trajectory.world_T_wrist[k], trajectory.configuration[k]);
    hand::update_geometry(hand, data);
    const double lowest = data.aabb_min.z();
    if (lowest < options.table_z - options.table_margin) {
      if (reason) *reason = fmt("waypoint %.0f: the hand reaches %.3f m below the table", double(k), options.table_z - lowest);
      return false;
    }
  }
  return true;
}

namespace {

/// reachable() for the warped trajectory of likelihood L at x, given the hand's lowest points
/// and wrist positions that W's pass recorded at every waypoint (L.sweeps_warped_trajectory()):
/// the same tests without posing the hand again, but the open hand at the first waypoint.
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

}  // namespace

void check_models_match_hand(const learn::GraspModels& models, const hand::HandModel& hand) {
  const char* w = "models";
  if (static_cast<int>(models.joint_names.size()) != hand.num_dofs())
    bad(w, "the models are for a hand with " + std::to_string(models.joint_names.size()) + " joints ('" + models.hand +
               "'), the hand '" + hand.name() + "' has " + std::to_string(hand.num_dofs()));
  for (int k = 0; k < hand.num_dofs(); ++k)
    if (models.joint_names[static_cast<std::size_t>(k)] != hand.dof_name(k))
      bad(w, "joint " + std::to_string(k) + " of the models is '" + models.joint_names[static_cast<std::size_t>(k)] +
                 "', the hand's is '" + hand.dof_name(k) + "' (models learned for another hand?)");
  for (const learn::TypeModel& t : models.types)
    for (const learn::ExampleModel& e : t.examples) {
      if (e.configuration.size() != hand.num_dofs())
        bad(w, "type '" + t.name + "' example " + std::to_string(e.index) + ": configuration has the wrong size");
      for (const learn::ContactModel& c : e.contact_models)
        if (c.link < 0 || c.link >= hand.num_links() || hand.link(c.link).name != c.link_name)
          bad(w, "type '" + t.name + "' example " + std::to_string(e.index) + ": contact link '" + c.link_name +
                     "' (index " + std::to_string(c.link) + ") is not that link of the hand '" + hand.name() + "'");
      for (const learn::ReachTrajectory& tr : e.trajectories)
        for (const Eigen::VectorXd& q : tr.configuration)
          if (q.size() != hand.num_dofs())
            bad(w, "type '" + t.name + "' example " + std::to_string(e.index) + ": a trajectory configuration has " +
                       std::to_string(q.size()) + " entries");
    }
}

// --- the pipeline ----------------------------------------------------------------------------

namespace {

struct TypeOutcome {
  TypeReport report;
  std::vector<RankedGrasp> grasps;  // every survivor, reachable or not
  std::vector<bool> reachable;
};

}  // namespace

namespace {

/// A schedule order for the annealing's first stage (AnnealingOptions::schedule_order):
/// candidates grouped by grasp type and example, then by the seed link's position along a
/// Z-order curve over 2 cm cells, so that consecutive candidates read the same query
/// densities' kernels from the cache. Changes the order of work only, never the result.
std::vector<std::size_t> locality_order(const std::vector<std::pair<int, const Seed*>>& seeds) {
  auto spread = [](std::uint64_t v) {  // 21 bits → every third bit
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  std::vector<std::uint64_t> key(seeds.size());
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const Eigen::Vector3d p = seeds[i].second->world_T_link.position;
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const double cell = std::floor(p[a] / 0.02) + double(1 << 20);
      code |= spread(static_cast<std::uint64_t>(std::clamp(cell, 0.0, double((1 << 21) - 1)))) << a;
    }
    key[i] = code;
  }
  std::vector<std::size_t> order(seeds.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const int ta = seeds[a].first, tb = seeds[b].first;
    if (ta != tb) return ta < tb;
    const int ea = seeds[a].second->example, eb = seeds[b].second->example;
    if (ea != eb) return ea < eb;
    return key[a] < key[b];
  });
  return order;
}

}  // namespace

InferResult infer(const learn::GraspModels& models, const cloud::PointCloud& cloud, const hand::HandModel& hand,
                  const InferOptions& options, Rng& rng, const Progress& progress) {
  const auto t0 = Clock::now();
  options.validate();
  check_models_match_hand(models, hand);
  if (cloud.points.size() < options.min_cloud_points)
    bad("infer", "the cloud has " + std::to_string(cloud.points.size()) + " points; inference needs at least " +
                     std::to_string(options.min_cloud_points));
  for (const std::string& name : options.types)
    if (!models.type(name)) bad("infer", "the models have no grasp type '" + name + "'");
  std::mutex progress_mutex;
  auto say = [&](const std::string& s) {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress(s);
  };
  InferResult result;
  result.cloud_points = cloud.points.size();

  // 1. Object model O (Eq. 12).
  cloud::ObjectModelOptions object_options = options.object;
  if (options.features_from_models) {
    object_options.features.radius = models.options.feature_radius;
    object_options.features.voxel = models.options.feature_voxel;
  }
  const cloud::ObjectModel object = cloud::make_object_model(cloud, object_options);
  result.object_features = object.features.size();
  result.object_s = seconds_since(t0);
  say("infer: object model: " + std::to_string(cloud.points.size()) + " points, " +
      std::to_string(object.features.size()) + " features" + fmt(" (%.2f s)", result.object_s));

  // 2. Query densities (Alg. 1).
  const auto t1 = Clock::now();
  const QueryDensitySet queries = make_query_densities(models, object, options.query, rng.split(0).seed());
  result.query_s = seconds_since(t1);
  int total_queries = 0;
  for (const auto& t : queries)
    for (const auto& e : t) {
      result.n_q_max = std::max(result.n_q_max, static_cast<int>(e.size()));
      total_queries += static_cast<int>(e.size());
    }
  if (result.n_q_max == 0) bad("infer", "no example of any grasp type has a contact model");
  say("infer: " + std::to_string(total_queries) + " query densities of " + std::to_string(options.query.kernels) +
      " kernels, N_Q^max = " + std::to_string(result.n_q_max) + fmt(" (%.2f s)", result.query_s));

  if (options.collision_cloud != nullptr) {
    if (options.collision_cloud->points.empty()) bad("infer", "the collision cloud has no points");
    for (const Eigen::Vector3d& p : options.collision_cloud->points)
      if (!p.allFinite()) bad("infer", "the collision cloud has a non-finite point");
  }
  const hand::PointGrid grid(options.collision_cloud != nullptr ? options.collision_cloud->points : cloud.points, 0.01);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Eigen::Vector3d& p : cloud.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d workspace_centre = 0.5 * (lo + hi);

  // 3–4. Seeds and annealing, one population per grasp type.
  std::vector<int> type_ids;
  for (std::size_t t = 0; t < models.types.size(); ++t) {
    const learn::TypeModel& type = models.types[t];
    const bool wanted = options.types.empty() ||
                        std::find(options.types.begin(), options.types.end(), type.name) != options.types.end();
    bool usable = false;
    for (const auto& e : queries[t]) usable = usable || !e.empty();
    if (!usable) say("infer: type " + type.name + ": no example has a contact model; skipped");
    if (wanted && usable && !type_trajectories(type).empty()) type_ids.push_back(static_cast<int>(t));
  }
  if (type_ids.empty()) bad("infer", "no grasp type to search (none with contact models and trajectories)");

  const int dofs = hand.num_dofs();
  // One type's candidates: its likelihood contexts, seeds, one problem per seed, the starts.
  // Held by pointer: the problems point into the contexts and the configuration model.
  struct TypeSetup {
    int t = 0;
    const learn::TypeModel* type = nullptr;
    const std::vector<std::vector<QueryDensity>>* queries = nullptr;
    density::VectorDensity configuration_model;
    std::vector<LikelihoodContext> contexts;
    std::vector<Seed> seeds;
    std::vector<GraspProblem> problems;
    std::vector<Eigen::VectorXd> starts;
    TypeReport report;
    Clock::time_point started;
  };
  auto setup_type = [&](int t) {
    const learn::TypeModel& type = models.types[static_cast<std::size_t>(t)];
    auto setup = std::unique_ptr<TypeSetup>(new TypeSetup{t, &type, &queries[static_cast<std::size_t>(t)],
                                                          type.configuration_model(), {}, {}, {}, {}, {}, Clock::now()});
    const std::vector<std::vector<QueryDensity>>& type_queries = *setup->queries;
    setup->report.type = type.name;
    setup->contexts.resize(type.examples.size());
    for (std::size_t e = 0; e < type.examples.size(); ++e) {
      LikelihoodContext& c = setup->contexts[e];
      c.hand = &hand;
      c.configuration_model = &setup->configuration_model;
      c.queries = &type_queries[e];
      c.object_points = options.use_collision_expert ? &grid : nullptr;  // null: W = 1
      c.query_weight = type_queries[e].empty() ? 1.0 : double(result.n_q_max) / double(type_queries[e].size());
      if (!type_queries[e].empty()) {
        ++setup->report.examples;
        setup->report.query_densities += static_cast<int>(type_queries[e].size());
      }
    }
    setup->seeds = make_seeds(hand, type, type_queries, setup->configuration_model, options.seeds, options.trajectory_sigma,
                              rng.split(1).split(static_cast<std::uint64_t>(t)));
    setup->problems.reserve(setup->seeds.size());
    setup->starts.reserve(setup->seeds.size());
    for (const Seed& s : setup->seeds) {
      const learn::ReachTrajectory& tr = type.examples[static_cast<std::size_t>(s.trajectory.example)]
                                             .trajectories[static_cast<std::size_t>(s.trajectory.trajectory)];
      setup->problems.emplace_back(GraspLikelihood(setup->contexts[static_cast<std::size_t>(s.example)], tr, s.world_T_wrist,
                                                   options.likelihood));
      setup->starts.push_back(setup->problems.back().likelihood().start(s.configuration));
    }
    setup->report.seeds = static_cast<int>(setup->seeds.size());
    return setup;
  };
  const bool prune_at_selection = options.reachability.enabled && options.reachability.at_selection;
  const bool reachable_during_search = options.reachability.enabled && options.reachability.during_search;
  // Whether candidate `i` of a type would be reachable at x (step 5's test).
  auto stays_reachable = [&](const TypeSetup& setup, std::size_t i, const Eigen::VectorXd& x) {
    return reachable(hand, setup.problems[i].likelihood().warped(x), options.reachability, workspace_centre, nullptr, &grid);
  };
  const bool cost_is_eq21 = options.likelihood.objective == Objective::kEq21;
  // The selection cost of candidate `i` of a type (Sec. VI.E): Eq. 24 with W, +∞ if unreachable.
  auto selection_cost = [&](const TypeSetup& setup, std::size_t i, const Eigen::VectorXd& x, double cost) {
    const GraspLikelihood& L = setup.problems[i].likelihood();
    double c;
    if (prune_at_selection && cost_is_eq21 && L.sweeps_warped_trajectory()) {
      // One pass over the trajectory serves both W and the reachability test.
      if (!starts_clear(hand, L, x, options.reachability, grid)) return std::numeric_limits<double>::infinity();
      thread_local WaypointSweep sweep;
      sweep.stop_below_z = options.reachability.table_z - options.reachability.table_margin;
      const double w = L.collision(x, nullptr, &sweep);
      if (!reachable_after_sweep(sweep, options.reachability, workspace_centre)) return std::numeric_limits<double>::infinity();
      c = L.normalised_cost_given_eq21_and_collision(x, cost, w);
    } else {
      if (prune_at_selection && !stays_reachable(setup, i, x)) return std::numeric_limits<double>::infinity();
      // Under Eq. 21 the candidate's cost already holds config + query.
      c = cost_is_eq21 ? L.normalised_cost_given_eq21(x, cost) : L.normalised_cost(x);
    }
    if (options.upright_weight > 0)
      c += options.upright_weight * upright_cost(*setup.type, L.world_T_wrist(x), options.upright_kappa);
    return c;
  };
  auto search_options = [&](std::uint64_t seed, int threads) {
    opt::AnnealingOptions ao;
    ao.seed = seed;
    ao.steps = options.steps;
    ao.temperature_start = options.temperature_start;
    ao.temperature_end = options.temperature_end;
    ao.step_scale.resize(6 + dofs);
    ao.step_scale.head<3>().setConstant(options.step_translation);
    ao.step_scale.segment<3>(3).setConstant(options.step_rotation);
    ao.step_scale.tail(dofs).setConstant(options.step_joint);
    ao.selection_steps = options.selection_steps;
    ao.selection_keep = options.selection_keep;
    ao.threads = threads;
    opt::PopulationSearchOptions so;
    so.method = opt::search_method_from_name(options.optimizer);
    so.annealing = ao;
    so.budget = options.budget;  // "sa" with 0: opt::anneal exactly as before
    so.box_half_width.resize(6 + dofs);
    so.box_half_width.head<3>().setConstant(options.search.box_translation);
    so.box_half_width.segment<3>(3).setConstant(options.search.box_rotation);
    so.box_half_width.tail(dofs).setConstant(options.search.box_joint);
    so.nlopt_population = options.search.nlopt_population;
    so.rotation_offset = 3;  // the wrist's rotation vector (likelihood.hpp)
    so.ceres_max_iterations = options.search.ceres_max_iterations;
    so.refine_fraction = options.search.refine_fraction;
    return so;
  };
  // The survivors of one type (candidates with their origin among its seeds) as ranked grasps.
  auto finish_type = [&](TypeSetup& setup, const std::vector<opt::Candidate>& population) {
    const learn::TypeModel& type = *setup.type;
    const std::vector<std::vector<QueryDensity>>& type_queries = *setup.queries;
    TypeOutcome out;
    out.report = setup.report;
    out.report.survivors = static_cast<int>(population.size());
    for (const opt::Candidate& c : population) {
      const Seed& s = setup.seeds[c.origin];
      const GraspLikelihood& L = setup.problems[c.origin].likelihood();
      RankedGrasp g;
      g.type = type.name;
      g.type_index = setup.t;
      g.example = s.example;
      g.example_id = type.examples[static_cast<std::size_t>(s.example)].index;
      g.seed = static_cast<int>(c.origin);
      g.seed_link = type_queries[static_cast<std::size_t>(s.example)][static_cast<std::size_t>(s.contact)].link();
      g.trajectory = s.trajectory;
      g.x = c.x;
      g.world_T_reference = L.reference();
      g.world_T_wrist = L.world_T_wrist(c.x);
      g.configuration = L.configuration(c.x);
      g.terms = L.terms(c.x);
      for (const QueryDensity& q : type_queries[static_cast<std::size_t>(s.example)]) g.query_links.push_back(q.link_name());
      g.cost = g.terms.normalised();
      if (options.surface_match_weight > 0) {
        double mismatch = 0.0;
        for (const QueryDensity& q : type_queries[static_cast<std::size_t>(s.example)]) mismatch -= q.log_mass();
        g.cost += options.surface_match_weight * g.terms.query_weight * mismatch;
      }
      if (options.upright_weight > 0)
        g.cost += options.upright_weight * upright_cost(type, g.world_T_wrist, options.upright_kappa);
      if (std::isnan(g.cost)) g.cost = std::numeric_limits<double>::infinity();
      g.warped = L.warped(c.x);
      const bool ok = reachable(hand, g.warped, options.reachability, workspace_centre, nullptr, &grid);
      if (!ok) ++out.report.unreachable;
      out.reachable.push_back(ok);
      out.grasps.push_back(std::move(g));
    }
    out.report.wall_s = seconds_since(setup.started);
    double best = std::numeric_limits<double>::infinity();
    for (const RankedGrasp& g : out.grasps) best = std::min(best, g.cost);
    say("infer: type " + type.name + ": " + std::to_string(setup.seeds.size()) + " seeds, " +
        (options.optimizer == "sa" ? std::string() : options.optimizer + ", ") +
        (options.select_across_types ? std::string("selected with every type, ")
                                     : std::to_string(out.report.annealing.evaluations) + " evaluations, ") +
        std::to_string(out.report.survivors) + " survivors (" + std::to_string(out.report.unreachable) +
        " unreachable), best -log L " + fmt("%.3f (%.2f s)", best, out.report.wall_s));
    return out;
  };

  const auto t2 = Clock::now();
  std::vector<std::optional<TypeOutcome>> outcomes(type_ids.size());
  const std::size_t type_threads = options.threads == 0 ? type_ids.size() : static_cast<std::size_t>(options.threads);
  if (!options.select_across_types) {
    // One population per grasp type, the types in parallel.
    parallel_for(type_ids.size(), type_threads, [&](std::size_t k) {
      const int t = type_ids[k];
      std::unique_ptr<TypeSetup> setup = setup_type(t);
      std::vector<const opt::Problem*> pointers;
      pointers.reserve(setup->problems.size());
      for (const GraspProblem& p : setup->problems) pointers.push_back(&p);
      const opt::SelectionCost selection = [&](std::size_t origin, const Eigen::VectorXd& x, double cost) {
        return selection_cost(*setup, origin, x, cost);
      };
      opt::PopulationSearchOptions so = search_options(rng.split(2).split(static_cast<std::uint64_t>(t)).seed(), 1);
      {
        std::vector<std::pair<int, const Seed*>> seeds;
        for (const Seed& seed : setup->seeds) seeds.emplace_back(0, &seed);
        so.annealing.schedule_order = locality_order(seeds);
      }
      if (reachable_during_search)
        so.annealing.feasible = [&](std::size_t origin, const Eigen::VectorXd& x) { return stays_reachable(*setup, origin, x); };
      const opt::PopulationResult pr = opt::search_population(pointers, setup->starts, so, selection);
      setup->report.annealing = pr.summary;
      outcomes[k] = finish_type(*setup, pr.population);
    });
  } else {
    // The paper's selection (Sec. VI.E): one population of every type's candidates, ranked
    // together by Eq. 24 at the selection steps; the candidates' steps run on the threads.
    std::vector<std::unique_ptr<TypeSetup>> setups(type_ids.size());
    parallel_for(type_ids.size(), type_threads, [&](std::size_t k) { setups[k] = setup_type(type_ids[k]); });
    std::vector<const opt::Problem*> pointers;
    std::vector<Eigen::VectorXd> starts;
    std::vector<std::pair<std::size_t, std::size_t>> origin_of;  // merged index → (type k, its seed)
    for (std::size_t k = 0; k < setups.size(); ++k)
      for (std::size_t i = 0; i < setups[k]->problems.size(); ++i) {
        pointers.push_back(&setups[k]->problems[i]);
        starts.push_back(setups[k]->starts[i]);
        origin_of.emplace_back(k, i);
      }
    const opt::SelectionCost selection = [&](std::size_t origin, const Eigen::VectorXd& x, double cost) {
      const auto [k, i] = origin_of[origin];
      return selection_cost(*setups[k], i, x, cost);
    };
    const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
    const int search_threads = static_cast<int>(options.threads == 0 ? hw : static_cast<std::size_t>(options.threads));
    // With one type both selections are the same search: the same stream, the same result.
    const std::uint64_t stream =
        type_ids.size() == 1 ? rng.split(2).split(static_cast<std::uint64_t>(type_ids[0])).seed() : rng.split(3).seed();
    opt::PopulationSearchOptions so = search_options(stream, search_threads);
    so.budget = options.budget * static_cast<std::int64_t>(setups.size());  // options.budget is per type
    {
      std::vector<std::pair<int, const Seed*>> seeds;
      for (const auto& [k, i] : origin_of) seeds.emplace_back(static_cast<int>(k), &setups[k]->seeds[i]);
      so.annealing.schedule_order = locality_order(seeds);
    }
    if (reachable_during_search)
      so.annealing.feasible = [&](std::size_t origin, const Eigen::VectorXd& x) {
        const auto [k, i] = origin_of[origin];
        return stays_reachable(*setups[k], i, x);
      };
    const opt::PopulationResult pr = opt::search_population(pointers, starts, so, selection);
    std::vector<std::vector<opt::Candidate>> populations(setups.size());
    for (const opt::Candidate& c : pr.population) {
      const auto [k, i] = origin_of[c.origin];
      opt::Candidate local = c;
      local.origin = i;
      populations[k].push_back(std::move(local));
    }
    for (std::size_t k = 0; k < setups.size(); ++k) {
      // The one search's summary (evaluations, trace) is reported on the first type only.
      if (k == 0) setups[k]->report.annealing = pr.summary;
      outcomes[k] = finish_type(*setups[k], populations[k]);
    }
  }
  result.anneal_s = seconds_since(t2);

  // 5–6. Rank every survivor of every type by Eq. 24, prune the unreachable, keep the top.
  std::vector<RankedGrasp> all;
  for (std::optional<TypeOutcome>& o : outcomes) {
    result.types.push_back(o->report);
    result.ranked += static_cast<int>(o->grasps.size());
    for (std::size_t i = 0; i < o->grasps.size(); ++i) {
      if (o->reachable[i]) {
        all.push_back(std::move(o->grasps[i]));
      } else {
        ++result.unreachable;
      }
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const RankedGrasp& a, const RankedGrasp& b) {
    if (a.cost != b.cost) return a.cost < b.cost;
    if (a.type_index != b.type_index) return a.type_index < b.type_index;
    return a.seed < b.seed;
  });
  if (all.size() > static_cast<std::size_t>(options.top)) all.resize(static_cast<std::size_t>(options.top));
  result.grasps = std::move(all);
  result.total_s = seconds_since(t0);
  say("infer: " + std::to_string(result.ranked) + " grasps ranked, " + std::to_string(result.unreachable) +
      " unreachable pruned, " + std::to_string(result.grasps.size()) + " kept" + fmt(" (%.2f s in total)", result.total_s));
  return result;
}

InferOptions matched_to_motor(InferOptions options, sim::MotorProfile motor, double reach_alpha) {
  if (!(reach_alpha >= 0) || !std::isfinite(reach_alpha))
    throw std::invalid_argument("InferOptions: reach_alpha must be finite and >= 0 (0: off), got " + std::to_string(reach_alpha));
  if (motor == sim::MotorProfile::kCloseAfterArrival && reach_alpha > 0) {
    options.likelihood.reach_hand = ReachHand::kOpen;
    options.likelihood.reach_alpha = reach_alpha;
  } else {
    options.likelihood.reach_hand = ReachHand::kWarped;
    options.likelihood.reach_alpha = 0.0;
  }
  return options;
}

// --- output ----------------------------------------------------------------------------------

namespace {

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace

sim::GraspPlan to_grasp_plan(const InferResult& result, const hand::HandModel& hand, const std::string& object,
                             sim::MotorProfile motor) {
  sim::GraspPlan plan;
  std::vector<std::string> joint_names;
  for (int k = 0; k < hand.num_dofs(); ++k) joint_names.push_back(hand.dof_name(k));
  for (const RankedGrasp& g : result.grasps) {
    sim::Grasp out;
    out.type = g.type;
    out.object = object;
    const WarpedTrajectory& w = g.warped;
    bool increasing = true;
    for (std::size_t k = 1; k < w.size(); ++k) increasing = increasing && w.t[k] > w.t[k - 1];
    for (std::size_t k = 0; k < w.size(); ++k) {
      const double t = increasing ? w.t[k] : 0.05 * static_cast<double>(k);  // a degenerate duration
      out.wrist_trajectory.push_back({t, w.world_T_wrist[k]});
      out.motor.push_back({t, std::clamp(w.motor[k], 0.0, 1.0)});
    }
    out.has_score = std::isfinite(g.likelihood());
    out.score = out.has_score ? g.likelihood() : 0.0;
    out.configuration = g.configuration;
    out.joint_names = joint_names;
    out.comment = "basin infer: normalised log-likelihood (Eq. 24) " + fmt("%.6g", g.likelihood());
    nlohmann::json terms;
    terms["config"] = number_or_null(g.terms.config);
    terms["query"] = number_or_null(g.terms.query);
    terms["collision"] = number_or_null(g.terms.collision);
    terms["query_weight"] = g.terms.query_weight;
    terms["normalised_query"] = number_or_null(g.terms.query_weight * g.terms.query);
    nlohmann::json per_link = nlohmann::json::object();
    for (std::size_t i = 0; i < g.terms.per_link.size() && i < g.query_links.size(); ++i)
      per_link[g.query_links[i]] = number_or_null(g.terms.per_link[i]);
    terms["per_link"] = per_link;
    terms["penetration_m"] = g.terms.penetration;
    const Pose& p = g.world_T_wrist;
    const nlohmann::json wrist = {p.position.x(),   p.position.y(),   p.position.z(),  p.rotation.w(),
                                  p.rotation.x(), p.rotation.y(), p.rotation.z()};
    out.extra.emplace_back("example", nlohmann::json(g.example_id).dump());
    out.extra.emplace_back("trajectory",
                           nlohmann::json{{"example", g.trajectory.example}, {"index", g.trajectory.trajectory}}.dump());
    out.extra.emplace_back("likelihood", number_or_null(g.likelihood()).dump());
    out.extra.emplace_back("terms", terms.dump());
    out.extra.emplace_back("wrist_pose", wrist.dump());
    out.extra.emplace_back("seed", nlohmann::json{{"index", g.seed}, {"link", hand.link(g.seed_link).name}}.dump());
    plan.grasps.push_back(with_motor_profile(std::move(out), motor));
  }
  return plan;
}

void write_trace_csv(std::ostream& out, const InferResult& result) {
  out << "type,step,temperature,evaluations,best,median\n";
  char buf[512];
  for (const TypeReport& t : result.types)
    for (const opt::TraceRow& r : t.annealing.trace) {
      std::snprintf(buf, sizeof buf, "%s,%lld,%.17g,%lld,%.17g,%.17g\n", t.type.c_str(), static_cast<long long>(r.iteration),
                    r.control, static_cast<long long>(r.evaluations), r.best, r.current);
      out << buf;
    }
}

}  // namespace basin::infer
