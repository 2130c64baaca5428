// bench_infer — the grasp likelihood and the inference pipeline (infer/).
//
// Data: the models are, in this order of preference, (1) the models.json named by the
// environment variable BASIN_INFER_MODELS, (2) learned from the shipped demonstrations
// (data/demos/demos.json) if they exist, (3) synthetic models (tests/infer/
// synthetic_models.hpp: the teacher's nominal targets, contact models learned from the
// training objects' clouds, straight reaches). Each benchmark's label says which. The
// object is the catalogue's mug_round seen from the default single view (cloud::sense,
// seed 1).
//
//   BM_QueryDensityBuild     one query density (Alg. 1), K_Q = 10 000 (the first contact model
//                            of the first type, example 0; its label names the link)
//   BM_QueryDensitiesAll     every query density of the object (make_query_densities at the
//                            default options, K_Q = 10 000), wall time; arg = threads (2, the
//                            default; 1: the CPU time of all of them)
//   BM_ConditionalSelect / BM_ConditionalFullScan  the descriptor conditional's kernel choice
//                            and marginal (DescriptorConditional::select against the full scan
//                            it equals) for 10 000 descriptors drawn from the object; arg = the
//                            contact model's place in make_query_densities' order
//   BM_LikelihoodValue       GraspLikelihood::cost (Eq. 21) on one core, at 1 000 seeds of the
//                            rim type (start of annealing) and at the same after a greedy walk
//                            (optimised points); K_Q = 2 000 and 10 000
//   BM_LikelihoodValueReference  the same with the previous kernel sum (the ratio in one run)
//   BM_LikelihoodValueChains / LockStep  50-step chains per seed, chain by chain (as the
//                            annealing runs a stage) and in lock step: the cache's effect
//   BM_LikelihoodGradient    cost_and_gradient (the chain rule through the kinematics), same points
//   BM_LikelihoodGradientReference  the same by ceres::Jet (25 derivatives): the ratio in one run
//   BM_SelectionCost         normalised_cost (Eq. 24 with the collision expert over every
//                            waypoint), at the seeds
//   BM_TermConfig            −log C^g(h_c) alone (Eq. 17); arg 0 at seeds, 1 at optimised points
//   BM_TermQuery             −Σ_i log Q_i alone: forward kinematics and the query densities
//   BM_TermCollision         −log W alone: the warp and the penetration at every waypoint (Eq. 22;
//                            the counter `waypoints` says how many)
//   BM_TermWarp              the reach-to-grasp warp alone (Fig. 4, every waypoint)
//   BM_CeresManifoldGradient what Ceres evaluates on the quaternion manifold: the likelihood's
//                            value+gradient, the bound reparametrisation and ∂ω/∂q (Jet<4>)
//   BM_InferFull             infer() at the default workload (10 000 seeds per type, K_Q =
//                            10 000, 500 steps), wall time; arg = InferOptions::threads (0: one
//                            per grasp type, the default; 2: two); query densities on 2 threads
//   BM_InferFullAcrossTypes  the same with InferOptions::select_across_types (one population of
//                            all types); arg = threads of its steps (0: the hardware's; 1: one)
//
// Run: build-dir/bin/bench_infer --benchmark_format=json > infer.json
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "bench_models.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/core/io.hpp"
#include "basin/density/kde_eval.hpp"
#include "basin/density/samplers.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/learn/learner.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/objects/object.hpp"
#include "basin/optimizers/ceres_optimizer.hpp"

namespace {

using namespace basin;

struct Data {
  hand::HandModel hand = hand::HandModel::softhand();
  learn::GraspModels models;
  std::string source;
  cloud::PointCloud cloud;
  std::unique_ptr<cloud::ObjectModel> object;
  Data() {
    models = bench::benchmark_models(hand, source);
    const objects::Object mug = objects::make_object("mug_round");
    Rng rng(1);
    cloud = cloud::sense(objects::world_mesh(mug), objects::camera_looking_at(mug), rng).cloud;
    cloud::ObjectModelOptions oo;
    oo.features.radius = models.options.feature_radius;
    object = std::make_unique<cloud::ObjectModel>(cloud::make_object_model(cloud, oo));
  }
};

Data& data() {
  static Data d;
  return d;
}

/// The rim type's likelihoods at its seeds, and the same after a short annealing run.
struct Population {
  infer::QueryDensitySet queries;
  std::unique_ptr<density::VectorDensity> configuration;
  std::unique_ptr<hand::PointGrid> grid;
  std::vector<infer::LikelihoodContext> contexts;
  std::vector<infer::GraspLikelihood> likelihoods;
  std::vector<Eigen::VectorXd> seeds_x;
  std::vector<Eigen::VectorXd> annealed_x;
  explicit Population(int kernels) {
    Data& d = data();
    infer::QueryOptions qo;
    qo.kernels = kernels;
    queries = infer::make_query_densities(d.models, *d.object, qo, 1);
    int n_q_max = 0;
    for (const auto& t : queries)
      for (const auto& e : t) n_q_max = std::max(n_q_max, static_cast<int>(e.size()));
    const learn::TypeModel& type = d.models.types[0];
    configuration = std::make_unique<density::VectorDensity>(type.configuration_model());
    grid = std::make_unique<hand::PointGrid>(d.cloud.points, 0.01);
    for (std::size_t e = 0; e < type.examples.size(); ++e)
      contexts.push_back({&d.hand, configuration.get(), &queries[0][e], grid.get(),
                          double(n_q_max) / double(std::max<std::size_t>(1, queries[0][e].size()))});
    const std::vector<infer::Seed> seeds =
        infer::make_seeds(d.hand, type, queries[0], *configuration, 1000, 0.0, Rng(2));
    for (const infer::Seed& s : seeds) {
      likelihoods.emplace_back(contexts[static_cast<std::size_t>(s.example)],
                               type.examples[static_cast<std::size_t>(s.trajectory.example)]
                                   .trajectories[static_cast<std::size_t>(s.trajectory.trajectory)],
                               s.world_T_wrist);
      seeds_x.push_back(likelihoods.back().start(s.configuration));
    }
    // A greedy random walk of 200 steps per seed stands in for annealed points.
    Rng rng(3);
    for (std::size_t i = 0; i < likelihoods.size(); ++i) {
      Eigen::VectorXd x = seeds_x[i];
      double f = likelihoods[i].cost(x);
      const opt::Bounds b = likelihoods[i].bounds();
      for (int k = 0; k < 200; ++k) {
        Eigen::VectorXd y = x;
        for (int j = 0; j < 3; ++j) y[j] += 0.002 * rng.normal();
        for (int j = 3; j < 6; ++j) y[j] += 0.02 * rng.normal();
        for (int j = 6; j < y.size(); ++j) y[j] += 0.02 * rng.normal();
        y = b.clamp(y);
        const double g = likelihoods[i].cost(y);
        if (g < f) {
          f = g;
          x = y;
        }
      }
      annealed_x.push_back(x);
    }
  }
  /// Per seed, 50 points of a random walk from it (2 mm, 0.01 rad steps), made on first use.
  const std::vector<std::vector<Eigen::VectorXd>>& chains() {
    if (chains_.empty()) {
      Rng rng(4);
      for (std::size_t i = 0; i < likelihoods.size(); ++i) {
        const opt::Bounds b = likelihoods[i].bounds();
        std::vector<Eigen::VectorXd> chain;
        Eigen::VectorXd x = seeds_x[i];
        for (int k = 0; k < 50; ++k) {
          for (int j = 0; j < 3; ++j) x[j] += 0.002 * rng.normal();
          for (int j = 3; j < x.size(); ++j) x[j] += 0.01 * rng.normal();
          x = b.clamp(x);
          chain.push_back(x);
        }
        chains_.push_back(std::move(chain));
      }
    }
    return chains_;
  }

 private:
  std::vector<std::vector<Eigen::VectorXd>> chains_;
};

/// Populations by K_Q, the number of kernels per query density.
Population& population(int kernels = infer::QueryOptions{}.kernels) {
  static std::map<int, std::unique_ptr<Population>> populations;
  auto& p = populations[kernels];
  if (!p) p = std::make_unique<Population>(kernels);
  return *p;
}

std::string kernels_label(int kernels) { return ", K_Q = " + std::to_string(kernels); }

void BM_QueryDensityBuild(benchmark::State& state) {
  Data& d = data();
  const learn::ContactModel& cm = d.models.types[0].examples[0].contact_models[0];
  infer::QueryOptions qo;
  std::uint64_t k = 0;
  for (auto _ : state) {
    Rng rng(++k);
    benchmark::DoNotOptimize(infer::make_query_density(cm, *d.object, qo, rng));
  }
  state.SetLabel(d.source + ", link " + cm.link_name + ", " + std::to_string(cm.density.size()) + " model kernels");
}
BENCHMARK(BM_QueryDensityBuild)->Unit(benchmark::kMillisecond);

void BM_QueryDensitiesAll(benchmark::State& state) {
  Data& d = data();
  infer::QueryOptions qo;
  qo.threads = static_cast<int>(state.range(0));
  std::uint64_t k = 0;
  std::size_t count = 0;
  for (auto _ : state) {
    const infer::QueryDensitySet q = infer::make_query_densities(d.models, *d.object, qo, ++k);
    count = 0;
    for (const auto& t : q)
      for (const auto& e : t) count += e.size();
    benchmark::DoNotOptimize(q);
  }
  state.counters["densities"] = static_cast<double>(count);
  state.SetLabel(d.source + ", " + std::to_string(qo.threads) + " threads");
}
BENCHMARK(BM_QueryDensitiesAll)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The contact model at place `i` of make_query_densities' order (type, example, model).
const learn::ContactModel& contact_model_at(std::size_t i) {
  for (const auto& t : data().models.types)
    for (const auto& e : t.examples)
      for (const auto& c : e.contact_models)
        if (i-- == 0) return c;
  throw std::out_of_range("contact_model_at: no such contact model");
}

void conditional_selects(benchmark::State& state, bool full_scan) {
  Data& d = data();
  const learn::ContactModel& cm = contact_model_at(static_cast<std::size_t>(state.range(0)));
  const infer::DescriptorConditional conditional(cm.density);
  const infer::ObjectSampler sampler(d.object->density);
  Rng seed(7);
  density::FastRng rng(seed);
  std::vector<Eigen::Vector2d> r(10000);
  std::vector<double> u(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    r[i] = sampler.sample(rng).r;
    u[i] = rng.uniform();
  }
  std::size_t i = 0, evaluated = 0, total = 0, calls = 0;
  for (auto _ : state) {
    std::size_t j;
    double v;
    if (full_scan) {
      v = conditional.select_full_scan(r[i], u[i], &j);
    } else {
      v = conditional.select(r[i], u[i], &j, &evaluated);
      total += evaluated;
    }
    ++calls;
    benchmark::DoNotOptimize(v);
    benchmark::DoNotOptimize(j);
    i = (i + 1) % r.size();
  }
  if (!full_scan) state.counters["evaluated"] = double(total) / double(std::max<std::size_t>(1, calls));
  state.counters["slots"] = static_cast<double>(conditional.slots());
  state.SetLabel("link " + cm.link_name + ", " + std::to_string(cm.density.size()) + " model kernels");
}
void BM_ConditionalSelect(benchmark::State& state) { conditional_selects(state, false); }
void BM_ConditionalFullScan(benchmark::State& state) { conditional_selects(state, true); }
BENCHMARK(BM_ConditionalSelect)->Arg(0)->Arg(6)->Arg(10)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_ConditionalFullScan)->Arg(0)->Arg(6)->Arg(10)->Unit(benchmark::kNanosecond);

/// GraspLikelihood::cost at the population's seeds (range 0 = 0) or optimised points, K_Q =
/// range 1; with `reference`, through the previous kernel sum.
void likelihood_values(benchmark::State& state, bool reference) {
  Population& p = population(static_cast<int>(state.range(1)));
  const auto& xs = state.range(0) == 0 ? p.seeds_x : p.annealed_x;
  std::optional<density::detail::ScopedReferenceKernelSum> previous;
  if (reference) previous.emplace();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.likelihoods[i].cost(xs[i]));
    i = (i + 1) % xs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(data().source + (state.range(0) == 0 ? ", at seeds" : ", at optimised points") +
                 kernels_label(static_cast<int>(state.range(1))) + (reference ? ", reference kernel sum" : ""));
}

void BM_LikelihoodValue(benchmark::State& state) { likelihood_values(state, false); }
BENCHMARK(BM_LikelihoodValue)->ArgsProduct({{0, 1}, {2000, 10000}})->Unit(benchmark::kMicrosecond);

// The same with the previous kernel sum (density::detail::log_sum_kernels_reference), for
// the ratio in one run.
void BM_LikelihoodValueReference(benchmark::State& state) { likelihood_values(state, true); }
BENCHMARK(BM_LikelihoodValueReference)->ArgsProduct({{0, 1}, {10000}})->Unit(benchmark::kMicrosecond);

/// Each seed's 50-step chain (small moves), evaluated chain after chain as the annealing runs
/// a stage (optimizers/annealing.hpp), or the same points in lock step (one step of every
/// candidate in turn).
void chain_values(benchmark::State& state, bool chain_by_chain) {
  Population& p = population();
  const std::vector<std::vector<Eigen::VectorXd>>& chains = p.chains();
  std::size_t i = 0, s = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.likelihoods[i].cost(chains[i][s]));
    if (chain_by_chain) {
      if (++s == chains[i].size()) {
        s = 0;
        i = (i + 1) % chains.size();
      }
    } else if (++i == chains.size()) {
      i = 0;
      s = (s + 1) % chains[0].size();
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(data().source + (chain_by_chain ? ", chains of 50 steps from the seeds" : ", the same points in lock step"));
}

void BM_LikelihoodValueChains(benchmark::State& state) { chain_values(state, true); }
BENCHMARK(BM_LikelihoodValueChains)->Unit(benchmark::kMicrosecond);

void BM_LikelihoodValueLockStep(benchmark::State& state) { chain_values(state, false); }
BENCHMARK(BM_LikelihoodValueLockStep)->Unit(benchmark::kMicrosecond);

/// cost_and_gradient (or, with `reference`, cost_and_gradient_reference: ceres::Jet) at the
/// seeds (range 0 = 0) or optimised points.
void likelihood_gradients(benchmark::State& state, bool reference) {
  Population& p = population();
  const auto& xs = state.range(0) == 0 ? p.seeds_x : p.annealed_x;
  Eigen::VectorXd g;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(reference ? p.likelihoods[i].cost_and_gradient_reference(xs[i], g)
                                       : p.likelihoods[i].cost_and_gradient(xs[i], g));
    i = (i + 1) % xs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(data().source + (state.range(0) == 0 ? ", at seeds" : ", at optimised points") +
                 (reference ? ", ceres::Jet" : ""));
}

void BM_LikelihoodGradient(benchmark::State& state) { likelihood_gradients(state, false); }
BENCHMARK(BM_LikelihoodGradient)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The same by automatic differentiation (cost_and_gradient_reference), for the ratio in one run.
void BM_LikelihoodGradientReference(benchmark::State& state) { likelihood_gradients(state, true); }
BENCHMARK(BM_LikelihoodGradientReference)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_SelectionCost(benchmark::State& state) {
  Population& p = population();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.likelihoods[i].normalised_cost(p.seeds_x[i]));
    i = (i + 1) % p.seeds_x.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(data().source + ", at seeds");
}
BENCHMARK(BM_SelectionCost)->Unit(benchmark::kMicrosecond);

const std::vector<Eigen::VectorXd>& points(Population& p, std::int64_t which) { return which == 0 ? p.seeds_x : p.annealed_x; }
std::string points_label(std::int64_t which) { return which == 0 ? ", at seeds" : ", at optimised points"; }

void BM_TermConfig(benchmark::State& state) {
  Population& p = population();
  const auto& xs = points(p, state.range(0));
  const int dofs = data().hand.num_dofs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.configuration->log_pdf(xs[i].tail(dofs)));
    i = (i + 1) % xs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(data().source + points_label(state.range(0)));
}
BENCHMARK(BM_TermConfig)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_TermQuery(benchmark::State& state) {
  Population& p = population();
  const auto& xs = points(p, state.range(0));
  const hand::HandModel& hand = data().hand;
  hand::HandData hd(hand);
  std::size_t i = 0;
  for (auto _ : state) {
    const infer::GraspLikelihood& L = p.likelihoods[i];
    hand::forward_kinematics(hand, hd, L.world_T_wrist(xs[i]), L.configuration(xs[i]));
    double q = 0;
    for (const infer::QueryDensity& d : *L.context().queries) q -= d.log_pdf(hd.world_T_link[static_cast<std::size_t>(d.link())]);
    benchmark::DoNotOptimize(q);
    i = (i + 1) % xs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(data().source + points_label(state.range(0)));
}
BENCHMARK(BM_TermQuery)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_TermCollision(benchmark::State& state) {
  Population& p = population();
  const auto& xs = points(p, state.range(0));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.likelihoods[i].collision(xs[i]));
    i = (i + 1) % xs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["waypoints"] = static_cast<double>(p.likelihoods[0].collision_waypoints().size());
  state.SetLabel(data().source + points_label(state.range(0)));
}
BENCHMARK(BM_TermCollision)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_TermWarp(benchmark::State& state) {
  Population& p = population();
  const auto& xs = points(p, state.range(0));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.likelihoods[i].warped(xs[i]));
    i = (i + 1) % xs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(data().source + points_label(state.range(0)));
}
BENCHMARK(BM_TermWarp)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_CeresManifoldGradient(benchmark::State& state) {
  Population& p = population();
  const auto& xs = points(p, state.range(0));
  std::vector<infer::GraspProblem> problems;
  std::vector<Eigen::VectorXd> zs;
  const std::size_t n = std::min<std::size_t>(xs.size(), 200);
  problems.reserve(n);
  for (std::size_t i = 0; i < n; ++i) problems.emplace_back(p.likelihoods[i]);
  std::vector<opt::CeresObjective> objectives;
  objectives.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    objectives.emplace_back(problems[i], 3);
    zs.push_back(objectives.back().to_parameters(xs[i]));
  }
  Eigen::VectorXd g;
  double f;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(objectives[i].evaluate(zs[i], f, g));
    i = (i + 1) % n;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(data().source + points_label(state.range(0)));
}
BENCHMARK(BM_CeresManifoldGradient)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// infer() on the mug at the default workload; arg = InferOptions::threads.
void infer_full(benchmark::State& state, bool across_types) {
  Data& d = data();
  infer::InferOptions options;
  options.select_across_types = across_types;
  options.threads = static_cast<int>(state.range(0));
  std::size_t grasps = 0;
  infer::InferResult result;
  for (auto _ : state) {
    Rng rng(1);
    result = infer::infer(d.models, d.cloud, d.hand, options, rng);
    grasps = result.grasps.size();
  }
  // Where the time goes (wall seconds): the object model, the query densities, the search
  // by stage from the first type's trace (with selection across types, the one search's),
  // and what is left of the search (the seeds before it, the final ranking after it).
  state.counters["object_s"] = result.object_s;
  state.counters["query_s"] = result.query_s;
  state.counters["search_s"] = result.anneal_s;
  if (!result.types.empty()) {
    double e0 = 0, e1 = 0, e50 = 0, last = 0;
    for (const opt::TraceRow& row : result.types[0].annealing.trace) {
      if (row.iteration == 0) e0 = row.elapsed_s;
      if (row.iteration == 1) e1 = row.elapsed_s;
      if (row.iteration == 50) e50 = row.elapsed_s;
      last = row.elapsed_s;
    }
    state.counters["initial_s"] = e0;              // the seeds' first evaluation
    state.counters["step1_select_s"] = e1 - e0;    // step 1 and its selection (W, reachability)
    state.counters["steps2_50_select_s"] = e50 - e1;
    state.counters["steps51_500_s"] = last - e50;
    state.counters["outside_anneal_s"] = result.anneal_s - last;  // seeds, finishing the types
  }
  state.counters["total_s"] = result.total_s;
  state.SetLabel(d.source + ", mug_round, default workload, " + (across_types ? "selection across types, " : "") +
                 std::to_string(grasps) + " grasps");
}

void BM_InferFull(benchmark::State& state) { infer_full(state, false); }  // 0: one thread per grasp type
BENCHMARK(BM_InferFull)->Arg(0)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_InferFullAcrossTypes(benchmark::State& state) { infer_full(state, true); }  // 0: the hardware's threads
BENCHMARK(BM_InferFullAcrossTypes)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
