#include "basin/infer/pipeline.hpp"

#include "basin/infer/candidates.hpp"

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
#include "basin/formats/json_io.h"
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

/// One searched type's survivors as ranked grasps (every survivor, reachable or not).
struct TypeOutcome {
  TypeReport report;
  std::vector<RankedGrasp> grasps;
  std::vector<bool> reachable;
};

/// Candidates [begin, begin + n) of the set searched as one population: the problems, their
/// starts, and the order of the first stage (by type slot, example and place).
struct Population {
  std::size_t begin = 0;
  std::vector<const opt::Problem*> problems;
  std::vector<Eigen::VectorXd> starts;
  std::vector<std::size_t> order;
};

Population population_of(const CandidateSet& set, std::size_t begin, std::size_t n) {
  Population p;
  p.begin = begin;
  std::vector<std::pair<int, const Seed*>> seeds;
  for (std::size_t i = begin; i < begin + n; ++i) {
    p.problems.push_back(&set.problem(i));
    p.starts.push_back(set.start(i));
    seeds.emplace_back(static_cast<int>(set.slot_of(i)), &set.seed(i));
  }
  p.order = locality_order(seeds);
  return p;
}

/// The population search's options for the inference's options (step 4).
opt::PopulationSearchOptions search_options(const InferOptions& options, int dofs, std::uint64_t seed, int threads) {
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
}

/// Searches one population of the set (candidate numbers relative to p.begin).
opt::PopulationResult search(const CandidateSet& set, const Population& p, const InferOptions& options,
                             opt::PopulationSearchOptions so) {
  so.annealing.schedule_order = p.order;
  if (options.reachability.enabled && options.reachability.during_search)
    so.annealing.feasible = [&](std::size_t origin, const Eigen::VectorXd& x) { return set.reachable(p.begin + origin, x); };
  const opt::SelectionCost selection = [&](std::size_t origin, const Eigen::VectorXd& x, double cost) {
    return set.selection_cost(p.begin + origin, x, cost);
  };
  return opt::search_population(p.problems, p.starts, so, selection);
}

/// The survivors of type slot k (candidates numbered over the whole set) as ranked grasps.
TypeOutcome finish_type(const CandidateSet& set, std::size_t k, const std::vector<opt::Candidate>& survivors,
                        const opt::Result& summary, const InferOptions& options, Clock::time_point started,
                        const Progress& say) {
  TypeOutcome out;
  out.report = set.report(k);
  out.report.annealing = summary;
  out.report.survivors = static_cast<int>(survivors.size());
  for (const opt::Candidate& c : survivors) {
    bool ok = false;
    out.grasps.push_back(set.grasp(c.origin, c.x, &ok));
    if (!ok) ++out.report.unreachable;
    out.reachable.push_back(ok);
  }
  out.report.wall_s = seconds_since(started);
  double best = std::numeric_limits<double>::infinity();
  for (const RankedGrasp& g : out.grasps) best = std::min(best, g.cost);
  if (say)
    say("infer: type " + out.report.type + ": " + std::to_string(set.count(k)) + " seeds, " +
        (options.optimizer == "sa" ? std::string() : options.optimizer + ", ") +
        (options.select_across_types ? std::string("selected with every type, ")
                                     : std::to_string(out.report.annealing.evaluations) + " evaluations, ") +
        std::to_string(out.report.survivors) + " survivors (" + std::to_string(out.report.unreachable) +
        " unreachable), best -log L " + fmt("%.3f (%.2f s)", best, out.report.wall_s));
  return out;
}

/// One population per grasp type, the types in parallel; each keeps its own best 10 %.
std::vector<TypeOutcome> search_per_type(const CandidateSet& set, const InferOptions& options, const Rng& rng,
                                         int dofs, const Progress& say) {
  std::vector<TypeOutcome> outcomes(set.types());
  const std::size_t threads = options.threads == 0 ? set.types() : static_cast<std::size_t>(options.threads);
  parallel_for(set.types(), threads, [&](std::size_t k) {
    const auto started = Clock::now();
    const Population p = population_of(set, set.first(k), set.count(k));
    const std::uint64_t stream = rng.split(2).split(static_cast<std::uint64_t>(set.type_index(k))).seed();
    const opt::PopulationResult pr = search(set, p, options, search_options(options, dofs, stream, 1));
    std::vector<opt::Candidate> survivors = pr.population;
    for (opt::Candidate& c : survivors) c.origin += p.begin;
    outcomes[k] = finish_type(set, k, survivors, pr.summary, options, started, say);
  });
  return outcomes;
}

/// The paper's selection (Sec. VI.E): one population of every type's candidates, ranked
/// together by Eq. 24 at the selection steps; the candidates' steps run on the threads.
std::vector<TypeOutcome> search_across_types(const CandidateSet& set, const InferOptions& options, const Rng& rng,
                                             int dofs, const Progress& say) {
  const auto started = Clock::now();
  const Population p = population_of(set, 0, set.size());
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = static_cast<int>(options.threads == 0 ? hw : static_cast<std::size_t>(options.threads));
  // With one type both selections are the same search: the same stream, the same result.
  const std::uint64_t stream =
      set.types() == 1 ? rng.split(2).split(static_cast<std::uint64_t>(set.type_index(0))).seed() : rng.split(3).seed();
  opt::PopulationSearchOptions so = search_options(options, dofs, stream, threads);
  so.budget = options.budget * static_cast<std::int64_t>(set.types());  // options.budget is per type
  const opt::PopulationResult pr = search(set, p, options, so);
  std::vector<std::vector<opt::Candidate>> survivors(set.types());
  for (const opt::Candidate& c : pr.population) survivors[set.slot_of(c.origin)].push_back(c);
  std::vector<TypeOutcome> outcomes;
  for (std::size_t k = 0; k < set.types(); ++k)  // the one search's summary (evaluations, trace) on the first type only
    outcomes.push_back(finish_type(set, k, survivors[k], k == 0 ? pr.summary : opt::Result{}, options, started, say));
  return outcomes;
}

/// Steps 5–6: every survivor of every type ranked by Eq. 24, the unreachable pruned, the top kept.
void rank(std::vector<TypeOutcome>& outcomes, int top, InferResult& result) {
  std::vector<RankedGrasp> all;
  for (TypeOutcome& o : outcomes) {
    result.types.push_back(o.report);
    result.ranked += static_cast<int>(o.grasps.size());
    for (std::size_t i = 0; i < o.grasps.size(); ++i) {
      if (o.reachable[i]) {
        all.push_back(std::move(o.grasps[i]));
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
  if (all.size() > static_cast<std::size_t>(top)) all.resize(static_cast<std::size_t>(top));
  result.grasps = std::move(all);
}

}  // namespace

InferResult infer(const learn::GraspModels& models, const cloud::PointCloud& cloud, const hand::HandModel& hand,
                  const InferOptions& options, Rng& rng, const Progress& progress) {
  const auto t0 = Clock::now();
  std::mutex progress_mutex;
  const Progress say = [&](const std::string& s) {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress(s);
  };
  const CandidateSet set(models, cloud, hand, options, rng, say);
  InferResult result;
  result.cloud_points = cloud.points.size();
  result.object_features = set.object().features.size();
  result.n_q_max = set.n_q_max();
  result.object_s = set.object_seconds();
  result.query_s = set.query_seconds();

  const auto t2 = Clock::now();
  std::vector<TypeOutcome> outcomes = options.select_across_types
                                          ? search_across_types(set, options, rng, hand.num_dofs(), say)
                                          : search_per_type(set, options, rng, hand.num_dofs(), say);
  result.anneal_s = seconds_since(t2);
  rank(outcomes, options.top, result);
  result.total_s = seconds_since(t0);
  say("infer: " + std::to_string(result.ranked) + " grasps ranked, " + std::to_string(result.unreachable) +
      " unreachable pruned, " + std::to_string(result.grasps.size()) + " kept" + fmt(" (%.2f s in total)", result.total_s));
  return result;
}

// --- output ----------------------------------------------------------------------------------

formats::GraspPlan to_grasp_plan(const InferResult& result, const hand::HandModel& hand, const std::string& object,
                             formats::MotorProfile motor) {
  formats::GraspPlan plan;
  std::vector<std::string> joint_names;
  for (int k = 0; k < hand.num_dofs(); ++k) joint_names.push_back(hand.dof_name(k));
  for (const RankedGrasp& g : result.grasps) {
    formats::Grasp out;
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
    terms["config"] = formats::number_or_null(g.terms.config);
    terms["query"] = formats::number_or_null(g.terms.query);
    terms["collision"] = formats::number_or_null(g.terms.collision);
    terms["query_weight"] = g.terms.query_weight;
    terms["normalised_query"] = formats::number_or_null(g.terms.query_weight * g.terms.query);
    nlohmann::json per_link = nlohmann::json::object();
    for (std::size_t i = 0; i < g.terms.per_link.size() && i < g.query_links.size(); ++i)
      per_link[g.query_links[i]] = formats::number_or_null(g.terms.per_link[i]);
    terms["per_link"] = per_link;
    terms["penetration_m"] = g.terms.penetration;
    out.extra.emplace_back("example", nlohmann::json(g.example_id).dump());
    out.extra.emplace_back("trajectory",
                           nlohmann::json{{"example", g.trajectory.example}, {"index", g.trajectory.trajectory}}.dump());
    out.extra.emplace_back("likelihood", formats::number_or_null(g.likelihood()).dump());
    out.extra.emplace_back("terms", terms.dump());
    out.extra.emplace_back("wrist_pose", formats::pose_json(g.world_T_wrist).dump());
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
