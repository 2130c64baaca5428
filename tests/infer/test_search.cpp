// The optimisers inside the inference's population strategy (optimizers/population_search.hpp,
// InferOptions::optimizer): option validation; the annealing's stage budgets written out and
// checked against what opt::anneal actually spends; every method on a population of grasp
// problems with an analytic optimum (the tiny hand, tiny_hand.hpp) — the budget never
// exceeded (an independent call counter), the same seed giving the same result, no candidate
// worse than its start, the local methods reaching the optimum; the gradient that Ceres uses on
// the quaternion manifold against central differences (tiny hand and SoftHand); and the
// pipeline with each optimiser: per-type budgets, thread-count independence, the default
// unchanged.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <sstream>
#include <vector>

#include "basin/formats/grasp_plan.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/optimizers/ceres_optimizer.hpp"
#include "basin/optimizers/population_search.hpp"
#include "tiny_hand.hpp"
#include "tip_models.hpp"

namespace basin::infer {
namespace {

using testing::flat_cloud;
using testing::kDown;
using testing::straight_reach;
using testing::tiny_models;
using testing::tiny_wrist_T_tip;



/// Counts the calls made to the problem it wraps, whoever makes them.
class CallCounter final : public opt::Problem {
 public:
  explicit CallCounter(const opt::Problem& p) : p_(p) {}
  int dimension() const override { return p_.dimension(); }
  opt::Bounds bounds() const override { return p_.bounds(); }
  bool has_gradient() const override { return true; }
  double value(const Eigen::VectorXd& x) const override {
    ++calls;
    return p_.value(x);
  }
  double value_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override {
    ++calls;
    return p_.value_and_gradient(x, g);
  }
  mutable std::atomic<long> calls{0};

 private:
  const opt::Problem& p_;
};

/// A population of grasp problems with one optimum: Q is one kernel at s*, C one kernel at
/// q* = 0.3, so the minimum of Eq. 21 puts the tip at s* with q = q* (as in test_pipeline's
/// annealing test), value −log N1(0 | 0.1) − log(N3(0 | 5 mm) Θ(μ | μ, 200)).
struct Population {
  hand::HandModel hand = testing::tiny_hand();
  Pose s_star{Eigen::Vector3d(0.02, -0.01, 0.12), Eigen::Quaterniond(Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, 1, 0).normalized()))};
  std::vector<QueryDensity> queries;
  density::VectorDensity c{{Eigen::VectorXd::Constant(1, 0.3)}, {1.0}, 0.1};
  learn::ReachTrajectory tr = straight_reach(5, 0.3);
  std::vector<GraspProblem> problems;
  std::vector<std::unique_ptr<CallCounter>> counters;
  std::vector<Eigen::VectorXd> starts;
  double optimum = 0;

  explicit Population(int n) {
    queries.emplace_back(std::vector<Pose>{s_star}, std::vector<double>{1.0}, 0.005, 200, hand.link_index("tip"), "tip", QueryOptions{});
    const LikelihoodContext context{&hand, &c, &queries, nullptr, 1.0};
    const Pose wrist_star = s_star * tiny_wrist_T_tip(0.3).inverse();
    Rng rng(4);
    problems.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const Pose reference = wrist_star * Pose(0.01 * rng.normal_vector<3>(), quaternion_exp<double>(0.1 * rng.normal_vector<3>()));
      problems.emplace_back(GraspLikelihood(context, tr, reference));
      starts.push_back(problems.back().likelihood().start(Eigen::VectorXd::Constant(1, rng.uniform(-0.2, 0.8))));
    }
    for (const GraspProblem& p : problems) counters.push_back(std::make_unique<CallCounter>(p));
    optimum = 0.5 * std::log(2 * M_PI * 0.01) -
              (-1.5 * std::log(2 * M_PI * 25e-6) +
               testing::brute_log_theta(Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), 200));
  }
  std::vector<const opt::Problem*> pointers() const {
    std::vector<const opt::Problem*> p;
    for (const auto& c : counters) p.push_back(c.get());
    return p;
  }
  long calls() const {
    long n = 0;
    for (const auto& c : counters) n += c->calls.load();
    return n;
  }
  void reset() {
    for (auto& c : counters) c->calls = 0;
  }
};

opt::PopulationSearchOptions search_options(opt::SearchMethod method) {
  opt::PopulationSearchOptions o;
  o.method = method;
  o.annealing.seed = 17;
  o.annealing.steps = 200;
  o.annealing.selection_steps = {1, 50};
  o.annealing.selection_keep = 0.2;
  o.annealing.step_scale = (Eigen::VectorXd(7) << 0.003, 0.003, 0.003, 0.0447, 0.0447, 0.0447, 0.05).finished();
  o.box_half_width = (Eigen::VectorXd(7) << 0.02, 0.02, 0.02, 0.2, 0.2, 0.2, 0.3).finished();
  o.rotation_offset = 3;
  return o;
}

TEST(SearchStrategy, NamesAndOptionsAreValidated) {
  for (const std::string& name : opt::search_method_names())
    EXPECT_EQ(opt::search_method_name(opt::search_method_from_name(name)), name);
  EXPECT_EQ(opt::search_method_names().size(), 9u);
  try {
    opt::search_method_from_name("annealing");
    FAIL() << "no error for an unknown name";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'annealing'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sa+ceres"), std::string::npos) << "lists the known names: " << e.what();
  }
  InferOptions o;
  EXPECT_EQ(o.optimizer, "sa");
  EXPECT_EQ(o.budget, 0);
  EXPECT_TRUE(o.select_across_types) << "the paper's selection (Sec. VI.E) is the default";
  EXPECT_NO_THROW(o.validate());
  for (const std::string& name : opt::search_method_names()) {
    o.optimizer = name;
    EXPECT_NO_THROW(o.validate()) << name;
  }
  o.optimizer = "nosuch";
  try {
    o.validate();
    FAIL() << "no error for optimizer 'nosuch'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nosuch"), std::string::npos) << e.what();
  }
  o = {};
  o.budget = -1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.search.box_rotation = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.search.refine_fraction = 1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.search.box_joint = std::numeric_limits<double>::infinity();  // the joint limits
  EXPECT_NO_THROW(o.validate());
  // The generic options: an NLopt method needs the box.
  opt::PopulationSearchOptions so = search_options(opt::SearchMethod::kCrs2);
  so.box_half_width.resize(3);
  EXPECT_THROW(so.validate(7), std::invalid_argument);
}

TEST(SearchStrategy, StagePlanIsTheAnnealingsOwnSpend) {
  // The paper's defaults, written out: 10 000 starts + 10 000 at step 1, 1 000 × 49, 100 × 450.
  const opt::StagePlan p = opt::stage_plan(10000, 500, {50, 1}, 0.1);
  EXPECT_EQ(p.selection_steps, (std::vector<int>{1, 50}));
  EXPECT_EQ(p.population, (std::vector<std::size_t>{10000, 1000, 100}));
  EXPECT_EQ(p.annealing, (std::vector<std::int64_t>{20000, 49000, 45000}));
  EXPECT_EQ(p.annealing_total, 114000);
  EXPECT_EQ(opt::stage_plan(10, 7, {}, 0.5).annealing_total, 10 + 70);
  EXPECT_THROW(opt::stage_plan(10, 7, {8}, 0.5), std::invalid_argument);
  // Against what the annealing really spends on a population.
  Population pop(100);
  const opt::PopulationSearchOptions o = search_options(opt::SearchMethod::kAnnealing);
  const opt::PopulationResult r = opt::search_population(pop.pointers(), pop.starts, o);
  const opt::StagePlan plan = opt::stage_plan(100, 200, {1, 50}, 0.2);
  EXPECT_EQ(plan.annealing_total, 100 + 100 + 20 * 49 + 4 * 150);
  EXPECT_EQ(r.summary.evaluations, plan.annealing_total);
  EXPECT_EQ(pop.calls(), plan.annealing_total);
  EXPECT_EQ(r.population.size(), plan.population.back());
  // "sa" through the strategy is opt::anneal itself.
  opt::AnnealingOptions ao = o.annealing;
  const opt::PopulationResult direct = opt::anneal(pop.pointers(), pop.starts, ao);
  EXPECT_EQ(direct.summary.x, r.summary.x);
  EXPECT_EQ(direct.summary.final_cost, r.summary.final_cost);
}

struct MethodCase {
  opt::SearchMethod method;
  bool local;  ///< a local refinement: must reach the optimum
};

class EveryMethod : public ::testing::TestWithParam<MethodCase> {};

TEST_P(EveryMethod, RespectsTheBudgetIsDeterministicAndNeverWorsensAStart) {
  const MethodCase mc = GetParam();
  Population pop(100);
  opt::PopulationSearchOptions o = search_options(mc.method);
  for (std::int64_t budget : {std::int64_t(0), std::int64_t(900)}) {
    o.budget = budget;
    const std::int64_t limit = budget > 0 ? budget : opt::stage_plan(100, 200, {1, 50}, 0.2).annealing_total;
    pop.reset();
    const opt::PopulationResult a = opt::search_population(pop.pointers(), pop.starts, o);
    SCOPED_TRACE(opt::search_method_name(mc.method) + ", budget " + std::to_string(limit));
    EXPECT_EQ(a.summary.optimizer, opt::search_method_name(mc.method));
    EXPECT_EQ(a.summary.evaluations, pop.calls()) << "every call is charged";
    EXPECT_LE(pop.calls(), limit) << "the budget is never exceeded";
    if (!mc.local) {
      EXPECT_GT(pop.calls(), limit / 3) << "and is used (local runs may stop early, converged)";
    }
    // The same seed, the same result (wall times aside).
    pop.reset();
    const opt::PopulationResult b = opt::search_population(pop.pointers(), pop.starts, o);
    EXPECT_EQ(a.summary.x, b.summary.x);
    EXPECT_EQ(a.summary.final_cost, b.summary.final_cost);
    EXPECT_EQ(a.summary.evaluations, b.summary.evaluations);
    ASSERT_EQ(a.population.size(), b.population.size());
    for (std::size_t i = 0; i < a.population.size(); ++i) {
      EXPECT_EQ(a.population[i].origin, b.population[i].origin);
      EXPECT_EQ(a.population[i].x, b.population[i].x);
    }
    ASSERT_EQ(a.summary.trace.size(), b.summary.trace.size());
    for (std::size_t i = 0; i < a.summary.trace.size(); ++i) {
      EXPECT_EQ(a.summary.trace[i].evaluations, b.summary.trace[i].evaluations);
      EXPECT_EQ(a.summary.trace[i].best, b.summary.trace[i].best);
    }
    // The trace's best only falls, and ends at the result.
    for (std::size_t i = 1; i < a.summary.trace.size(); ++i) EXPECT_LE(a.summary.trace[i].best, a.summary.trace[i - 1].best);
    EXPECT_EQ(a.summary.trace.back().best, a.summary.final_cost);
    // Survivors: sorted, inside the bounds, never worse than their own start, and the
    // reported cost is the problem's value there.
    ASSERT_FALSE(a.population.empty());
    for (std::size_t i = 0; i < a.population.size(); ++i) {
      const opt::Candidate& c = a.population[i];
      const GraspProblem& p = pop.problems[c.origin];
      if (i > 0) {
        EXPECT_LE(a.population[i - 1].cost, c.cost);
      }
      EXPECT_TRUE(p.bounds().contains(c.x));
      // (Ceres' costs come from the value+gradient path: equal up to rounding.)
      EXPECT_NEAR(c.cost, p.value(c.x), 1e-12 * std::max(1.0, std::abs(c.cost)));
      // Annealing chains may move uphill; every other method keeps the best point it saw.
      if (mc.method != opt::SearchMethod::kAnnealing && mc.method != opt::SearchMethod::kAnnealingCeres) {
        EXPECT_LE(c.cost, p.value(pop.starts[c.origin]));
      }
    }
    double best_start = opt::kInfinity;
    for (std::size_t i = 0; i < pop.starts.size(); ++i) best_start = std::min(best_start, pop.problems[i].value(pop.starts[i]));
    EXPECT_LE(a.summary.final_cost, best_start);
    EXPECT_GE(a.summary.final_cost, pop.optimum - 1e-9) << "no point beats the analytic optimum";
    if (mc.local && budget == 0) {
      EXPECT_LT(a.summary.final_cost, pop.optimum + 0.01) << "a local refinement reaches the optimum";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, EveryMethod,
                         ::testing::Values(MethodCase{opt::SearchMethod::kAnnealing, false},
                                           MethodCase{opt::SearchMethod::kCrs2, false},
                                           MethodCase{opt::SearchMethod::kIsres, false},
                                           MethodCase{opt::SearchMethod::kEsch, false},
                                           MethodCase{opt::SearchMethod::kDirect, false},
                                           MethodCase{opt::SearchMethod::kMlsl, false},
                                           MethodCase{opt::SearchMethod::kCeres, true},
                                           MethodCase{opt::SearchMethod::kAnnealingCeres, true},
                                           MethodCase{opt::SearchMethod::kMultistartCeres, true}),
                         [](const auto& info) {
                           std::string n = opt::search_method_name(info.param.method);
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(SearchStrategy, CeresRefinementOfOneCandidateNeverWorsensItAndStopsAtItsBudget) {
  Population pop(5);
  opt::CeresOptions o;
  o.rotation_offset = 3;
  o.max_iterations = 500;
  for (std::size_t i = 0; i < pop.problems.size(); ++i) {
    const double start = pop.problems[i].value(pop.starts[i]);
    pop.reset();
    const opt::Result r = opt::minimize_ceres(*pop.counters[i], pop.starts[i], o);
    EXPECT_LE(r.final_cost, start);
    EXPECT_LT(r.final_cost, pop.optimum + 0.01) << r.message;
    EXPECT_EQ(r.evaluations, pop.calls());
  }
  o.max_evaluations = 7;
  pop.reset();
  const opt::Result r = opt::minimize_ceres(*pop.counters[0], pop.starts[0], o);
  EXPECT_LE(pop.calls(), 7);
  EXPECT_EQ(r.termination, opt::Termination::kBudgetExhausted);
}

/// The Ceres objective's gradient (ambient, and in the manifold's tangent space) against
/// central differences at random points.
void expect_manifold_gradient_matches(const opt::Problem& problem, const std::vector<Eigen::VectorXd>& xs, double tolerance) {
  const opt::CeresObjective objective(problem, 3);
  ASSERT_EQ(objective.ambient_size(), problem.dimension() + 1);
  ASSERT_EQ(objective.tangent_size(), problem.dimension());
  for (const Eigen::VectorXd& x : xs) {
    const Eigen::VectorXd z = objective.to_parameters(x);
    EXPECT_LT((objective.to_x(z) - x).lpNorm<Eigen::Infinity>(), 1e-9) << "x → z → x";
    EXPECT_NEAR(z.segment<4>(3).norm(), 1.0, 1e-12);
    double f;
    Eigen::VectorXd g;
    ASSERT_TRUE(objective.evaluate(z, f, g));
    EXPECT_NEAR(f, problem.value(x), 1e-9 * std::max(1.0, std::abs(f)));
    // Ambient: every coordinate of z (the quaternion's too: x(z) normalises it).
    const double h = 1e-6;
    for (int i = 0; i < z.size(); ++i) {
      Eigen::VectorXd zp = z, zm = z, gp;
      zp[i] += h;
      zm[i] -= h;
      double fp, fm;
      ASSERT_TRUE(objective.evaluate(zp, fp, gp));
      ASSERT_TRUE(objective.evaluate(zm, fm, gp));
      const double fd = (fp - fm) / (2 * h);
      EXPECT_NEAR(g[i], fd, tolerance * std::max(1.0, std::abs(fd))) << "ambient coordinate " << i;
    }
    // Tangent: along z ⊞ (±h e_i), what the line search steps along.
    const Eigen::VectorXd gt = objective.tangent_gradient(z, g);
    for (int i = 0; i < objective.tangent_size(); ++i) {
      Eigen::VectorXd d = Eigen::VectorXd::Zero(objective.tangent_size()), gp;
      d[i] = h;
      double fp, fm;
      ASSERT_TRUE(objective.evaluate(objective.plus(z, d), fp, gp));
      ASSERT_TRUE(objective.evaluate(objective.plus(z, -d), fm, gp));
      const double fd = (fp - fm) / (2 * h);
      EXPECT_NEAR(gt[i], fd, tolerance * std::max(1.0, std::abs(fd))) << "tangent coordinate " << i;
    }
  }
}

TEST(CeresManifold, GradientMatchesCentralDifferencesOnTheTinyHand) {
  Population pop(3);
  Rng rng(21);
  std::vector<Eigen::VectorXd> xs;
  for (int i = 0; i < 8; ++i) {
    Eigen::VectorXd x(7);
    x.head<3>() = 0.01 * rng.normal_vector<3>();
    x.segment<3>(3) = 0.15 * rng.normal_vector<3>();
    x[6] = rng.uniform(-0.6, 0.8);
    xs.push_back(x);
  }
  expect_manifold_gradient_matches(pop.problems[1], xs, 1e-5);
  // No rotation block: the plain reparametrisation, tangent = ambient.
  const opt::CeresObjective plain(pop.problems[1], -1);
  EXPECT_EQ(plain.ambient_size(), 7);
  EXPECT_THROW(opt::CeresObjective(pop.problems[1], 5), std::invalid_argument);
}

TEST(CeresManifold, GradientMatchesCentralDifferencesOnTheSoftHand) {
  const hand::HandModel hand = hand::HandModel::softhand();
  Rng rng(3);
  const Pose reference(Eigen::Vector3d(0.05, -0.02, 0.15), Eigen::Quaterniond(Eigen::AngleAxisd(2.0, Eigen::Vector3d(0.3, 1, 0.2).normalized())));
  const Eigen::VectorXd q0 = hand::free_space_closing(hand, 0.5);
  hand::HandData data(hand);
  hand::forward_kinematics(hand, data, reference, q0);
  std::vector<QueryDensity> queries;
  for (const char* name : {"palm", "thumb_distal", "index_distal"}) {
    const int link = hand.link_index(name);
    const Pose& s = data.world_T_link[static_cast<std::size_t>(link)];
    std::vector<Pose> k;
    for (int j = 0; j < 30; ++j)
      k.push_back(Pose(s.position + 0.004 * rng.normal_vector<3>(), s.rotation * quaternion_exp<double>(0.1 * rng.normal_vector<3>())));
    queries.emplace_back(k, std::vector<double>(30, 1.0), 0.005, 200, link, name);
  }
  const density::VectorDensity configuration_model({q0}, {1.0}, 0.1);
  learn::ReachTrajectory tr;
  tr.duration = 1;
  for (int k = 0; k < 4; ++k) {
    tr.final_T_wrist.push_back(Pose(Eigen::Vector3d(0, 0, -0.01 * (3 - k)), Eigen::Quaterniond::Identity()));
    tr.configuration.push_back(q0 * (k / 3.0));
    tr.motor.push_back(0.1 * k);
  }
  const LikelihoodContext context{&hand, &configuration_model, &queries, nullptr, 1.0};
  const GraspProblem problem{GraspLikelihood(context, tr, reference)};
  std::vector<Eigen::VectorXd> xs;
  for (int i = 0; i < 2; ++i) {
    Eigen::VectorXd x(25);
    x.head<3>() = 0.002 * rng.normal_vector<3>();
    x.segment<3>(3) = 0.05 * rng.normal_vector<3>();
    Eigen::VectorXd q = q0;
    for (int k = 0; k < 19; ++k) q[k] += 0.02 * rng.normal();
    x.tail(19) = q.array().max(hand.lower_limits().array() + 1e-3).min(hand.upper_limits().array() - 1e-3).matrix();
    xs.push_back(x);
  }
  expect_manifold_gradient_matches(problem, xs, 1e-4);
}

// --- the pipeline with each optimiser ---------------------------------------------------------



InferOptions small_options(const std::string& optimizer) {
  InferOptions o;
  o.query.kernels = 500;
  o.seeds = 60;
  o.steps = 60;
  o.top = 4;
  o.optimizer = optimizer;
  o.select_across_types = false;  // the per-type search with a budget per type, as `basin bench` runs it
  return o;
}

TEST(InferWithOptimizer, EveryOptimizerKeepsTheBudgetAndIsIndependentOfThreads) {
  const hand::HandModel hand = testing::tiny_hand();
  const learn::GraspModels models = tiny_models(hand, {"tip", "tip_again"});
  const cloud::PointCloud cloud = flat_cloud(0.05);
  const std::int64_t sa_total = opt::stage_plan(60, 60, {1, 50}, 0.1).annealing_total;  // 60 + 60 + 6·49 + 1·10
  ASSERT_EQ(sa_total, 424);
  for (const std::string& name : opt::search_method_names()) {
    SCOPED_TRACE(name);
    InferOptions o = small_options(name);
    o.threads = 0;
    Rng a(5), b(5);
    const InferResult ra = infer(models, cloud, hand, o, a);
    o.threads = 1;
    o.query.threads = 1;
    const InferResult rb = infer(models, cloud, hand, o, b);
    ASSERT_EQ(ra.types.size(), 2u);
    for (const TypeReport& t : ra.types) {
      EXPECT_LE(t.annealing.evaluations, sa_total);
      EXPECT_EQ(t.annealing.optimizer, name);
      EXPECT_EQ(t.seeds, 60);
    }
    ASSERT_FALSE(ra.grasps.empty());
    EXPECT_EQ(formats::grasp_plan_to_json(to_grasp_plan(ra, hand)), formats::grasp_plan_to_json(to_grasp_plan(rb, hand)));
    std::ostringstream ta, tb;
    write_trace_csv(ta, ra);
    write_trace_csv(tb, rb);
    EXPECT_EQ(ta.str(), tb.str());
    for (std::size_t i = 1; i < ra.grasps.size(); ++i) EXPECT_LE(ra.grasps[i - 1].cost, ra.grasps[i].cost);
    // An explicit budget per type is kept too.
    o.budget = 300;
    Rng c(5);
    const InferResult rc = infer(models, cloud, hand, o, c);
    for (const TypeReport& t : rc.types) EXPECT_LE(t.annealing.evaluations, 300);
  }
}

TEST(InferWithOptimizer, TheDefaultIsTheAnnealingAndItsBudgetChangesNothing) {
  const hand::HandModel hand = testing::tiny_hand();
  const learn::GraspModels models = tiny_models(hand, {"tip", "tip_again"});
  const cloud::PointCloud cloud = flat_cloud(0.05);
  InferOptions o = small_options("sa");
  Rng a(8), b(8);
  const InferResult ra = infer(models, cloud, hand, o, a);
  o.budget = opt::stage_plan(60, 60, {1, 50}, 0.1).annealing_total;  // exactly what it spends
  const InferResult rb = infer(models, cloud, hand, o, b);
  EXPECT_EQ(formats::grasp_plan_to_json(to_grasp_plan(ra, hand)), formats::grasp_plan_to_json(to_grasp_plan(rb, hand)));
  for (const TypeReport& t : ra.types) {
    EXPECT_EQ(t.annealing.evaluations, o.budget);
    EXPECT_EQ(t.annealing.optimizer, "sa");
  }
}

}  // namespace
}  // namespace basin::infer
