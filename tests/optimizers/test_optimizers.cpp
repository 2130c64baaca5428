// Optimisers against analytic functions with known optima (oracles), budget accounting by an
// independent call counter, and seed reproducibility.
// GCC 12 reports a false -Warray-bounds inside Eigen for 2-element dynamic vectors here.
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <sstream>

#include "basin/optimizers/annealing.hpp"
#include "basin/optimizers/ceres_optimizer.hpp"
#include "basin/optimizers/nlopt_optimizer.hpp"
#include "basin/core/rng.hpp"

namespace basin::opt {
namespace {

/// Extended Rosenbrock: Σ_{i<n-1} 100 (x_{i+1} − x_i²)² + (1 − x_i)²; minimum 0 at x = 1.
class Rosenbrock : public Problem {
 public:
  explicit Rosenbrock(int n, double box = 0) : n_(n), box_(box) {}
  int dimension() const override { return n_; }
  std::string name() const override { return "rosenbrock"; }
  Bounds bounds() const override {
    if (box_ <= 0) return Bounds::unbounded(n_);
    return {Eigen::VectorXd::Constant(n_, -box_), Eigen::VectorXd::Constant(n_, box_)};
  }
  double value(const Eigen::VectorXd& x) const override {
    ++calls;
    double f = 0;
    for (int i = 0; i + 1 < n_; ++i) f += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
    return f;
  }
  bool has_gradient() const override { return true; }
  double value_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override {
    g.setZero(n_);
    for (int i = 0; i + 1 < n_; ++i) {
      const double a = x[i + 1] - x[i] * x[i];
      g[i] += -400 * a * x[i] - 2 * (1 - x[i]);
      g[i + 1] += 200 * a;
    }
    const double f = value(x);
    return f;
  }
  mutable std::atomic<long> calls{0};

 private:
  int n_;
  double box_;
};

/// Rastrigin: 10 n + Σ (x_i² − 10 cos 2π x_i) on [−5.12, 5.12]^n; global minimum 0 at 0,
/// local minima near every integer point.
class Rastrigin : public Problem {
 public:
  explicit Rastrigin(int n) : n_(n) {}
  int dimension() const override { return n_; }
  Bounds bounds() const override { return {Eigen::VectorXd::Constant(n_, -5.12), Eigen::VectorXd::Constant(n_, 5.12)}; }
  double value(const Eigen::VectorXd& x) const override {
    ++calls;
    double f = 10.0 * n_;
    for (int i = 0; i < n_; ++i) f += x[i] * x[i] - 10 * std::cos(2 * M_PI * x[i]);
    return f;
  }
  mutable std::atomic<long> calls{0};

 private:
  int n_;
};

/// Negative log of a mixture of `count` separated Gaussian wells in [−3, 3]^n, shaped like a
/// grasp likelihood: f(x) = −log Σ_k w_k exp(−|x − μ_k|² / (2 s_k²)). The wells are ≥ 1.5
/// apart with s ≤ 0.3, so the cross terms are below e^−12 and the global minimum is at the
/// heaviest well's centre μ_0 with value −log w_0 to within 1e−5 (the analytic oracle).
class Wells : public Problem {
 public:
  Wells(int n, std::size_t count) : n_(n) {
    Rng rng(99);
    centres_.push_back(Eigen::VectorXd::Constant(n, 1.1));
    weights_.push_back(1.0);
    widths_.push_back(0.3);
    for (int attempt = 0; centres_.size() < count; ++attempt) {
      if (attempt > 100000) throw std::logic_error("Wells: cannot place the wells");
      Eigen::VectorXd c(n);
      for (int d = 0; d < n; ++d) c[d] = rng.uniform(-2.5, 2.5);
      bool far = true;
      for (const auto& o : centres_) far &= (c - o).norm() >= 1.5;
      if (!far) continue;
      centres_.push_back(c);
      weights_.push_back(rng.uniform(0.2, 0.5));
      widths_.push_back(rng.uniform(0.15, 0.3));
    }
  }
  int dimension() const override { return n_; }
  Bounds bounds() const override { return {Eigen::VectorXd::Constant(n_, -3), Eigen::VectorXd::Constant(n_, 3)}; }
  double value(const Eigen::VectorXd& x) const override {
    ++calls;
    double s = 1e-300;
    for (std::size_t k = 0; k < centres_.size(); ++k)
      s += weights_[k] * std::exp(-(x - centres_[k]).squaredNorm() / (2 * widths_[k] * widths_[k]));
    return -std::log(s);
  }
  const Eigen::VectorXd& optimum() const { return centres_[0]; }
  double optimum_value() const { return -std::log(weights_[0]); }
  mutable std::atomic<long> calls{0};

 private:
  int n_;
  std::vector<Eigen::VectorXd> centres_;
  std::vector<double> weights_, widths_;
};

Eigen::VectorXd rosenbrock_start(int n) {
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = (i % 2 == 0) ? -1.2 : 1.0;  // the classic start
  return x;
}

TEST(Ceres, Rosenbrock25ReachesOptimum) {
  Rosenbrock f(25);
  CeresOptions o;
  o.max_iterations = 2000;
  const Result r = minimize_ceres(f, rosenbrock_start(25), o);
  EXPECT_EQ(r.termination, Termination::kConverged) << r.message;
  EXPECT_LT(r.final_cost, 1e-8);
  EXPECT_LT((r.x - Eigen::VectorXd::Ones(25)).lpNorm<Eigen::Infinity>(), 1e-4);
  EXPECT_EQ(r.evaluations, f.calls.load());
  EXPECT_FALSE(r.trace.empty());
}

TEST(Ceres, BoundsAreRespectedAndActiveBoundIsFound) {
  // Minimum of Rosenbrock is at 1, outside the box [-0.5, 0.5]^4: the solution must stay in
  // the box, and x_0 must sit at its upper bound... which a projected oracle confirms:
  // brute-force the 2-D version on a grid.
  Rosenbrock f(2, 0.5);
  CeresOptions o;
  o.max_iterations = 500;
  const Result r = minimize_ceres(f, Eigen::Vector2d(-0.3, 0.2), o);
  ASSERT_TRUE(f.bounds().contains(r.x));
  double best = kInfinity;
  for (int i = 0; i <= 1000; ++i)
    for (int j = 0; j <= 1000; ++j) best = std::min(best, f.value(Eigen::Vector2d(-0.5 + i / 1000.0, -0.5 + j / 1000.0)));
  EXPECT_NEAR(r.final_cost, best, 2e-3);
  EXPECT_NEAR(r.x[0], 0.5, 1e-3);
}

TEST(Ceres, BudgetIsNeverExceeded) {
  Rosenbrock f(25);
  CeresOptions o;
  o.max_iterations = 10000;
  o.max_evaluations = 37;
  const Result r = minimize_ceres(f, rosenbrock_start(25), o);
  EXPECT_EQ(r.termination, Termination::kBudgetExhausted);
  EXPECT_LE(f.calls.load(), 37);
  EXPECT_EQ(r.evaluations, f.calls.load());
}

TEST(Ceres, Rosenbrock25OnTheQuaternionManifold) {
  // x[3..6) read as a rotation vector solved on the unit quaternion: the optimum ω = (1, 1, 1)
  // (|ω| = 1.73 < π) is reached through ω = log(q), to the same tolerance.
  Rosenbrock f(25);
  CeresOptions o;
  o.max_iterations = 4000;
  o.rotation_offset = 3;
  const Result r = minimize_ceres(f, rosenbrock_start(25), o);
  EXPECT_EQ(r.termination, Termination::kConverged) << r.message;
  EXPECT_LT(r.final_cost, 1e-8);
  EXPECT_LT((r.x - Eigen::VectorXd::Ones(25)).lpNorm<Eigen::Infinity>(), 1e-4);
  EXPECT_EQ(r.evaluations, f.calls.load());
  // The parameter block: 26 numbers, a unit quaternion at 3..7, x → z → x.
  const CeresObjective objective(f, 3);
  const Eigen::VectorXd z = objective.to_parameters(rosenbrock_start(25));
  ASSERT_EQ(z.size(), 26);
  EXPECT_NEAR(z.segment<4>(3).norm(), 1.0, 1e-12);
  EXPECT_LT((objective.to_x(z) - rosenbrock_start(25)).norm(), 1e-12);
  o.rotation_offset = 22;  // the last three variables
  EXPECT_NO_THROW(minimize_ceres(f, rosenbrock_start(25), o));
  o.rotation_offset = 23;
  EXPECT_THROW(minimize_ceres(f, rosenbrock_start(25), o), std::invalid_argument);
}

TEST(BoxedProblem, IntersectsTheBoundsAndForwardsTheObjective) {
  Rosenbrock f(3, 1.0);
  const BoxedProblem b(f, Bounds{Eigen::Vector3d(-2, 0.5, -0.1), Eigen::Vector3d(0, 2, 0.1)});
  EXPECT_EQ(b.bounds().lower, Eigen::Vector3d(-1, 0.5, -0.1));
  EXPECT_EQ(b.bounds().upper, Eigen::Vector3d(0, 1, 0.1));
  EXPECT_EQ(b.value(Eigen::Vector3d(0.3, 0.2, 0.1)), f.value(Eigen::Vector3d(0.3, 0.2, 0.1)));
  EXPECT_TRUE(b.has_gradient());
  EXPECT_THROW(BoxedProblem(f, Bounds{Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(3, 1, 1)}), std::invalid_argument);
  EXPECT_THROW(BoxedProblem(f, Bounds{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)}), std::invalid_argument);
}

TEST(Ceres, NeedsGradient) {
  Rastrigin f(2);
  EXPECT_THROW(minimize_ceres(f, Eigen::Vector2d(1, 1), CeresOptions{}), std::invalid_argument);
}

TEST(Nlopt, LocalMethodsSolveRosenbrock) {
  for (NloptAlgorithm a : {NloptAlgorithm::kLbfgs, NloptAlgorithm::kBobyqa}) {
    const int n = a == NloptAlgorithm::kLbfgs ? 25 : 6;
    Rosenbrock f(n, 10.0);
    NloptOptions o;
    o.algorithm = a;
    o.max_evaluations = 200000;
    o.ftol_rel = 1e-14;
    o.xtol_rel = 1e-10;
    const Result r = minimize_nlopt(f, rosenbrock_start(n), o);
    EXPECT_LT(r.final_cost, 1e-6) << nlopt_algorithm_name(a) << ": " << r.message;
    EXPECT_LT((r.x - Eigen::VectorXd::Ones(n)).lpNorm<Eigen::Infinity>(), 1e-2) << nlopt_algorithm_name(a);
    EXPECT_EQ(r.evaluations, f.calls.load());
  }
}

// Global methods on 4-D Gaussian wells (12 minima): each must reach the global minimum
// (value within 0.02, position within 0.1) at a fixed seed and budget, starting from the
// centre of another well.
TEST(Nlopt, GlobalMethodsFindTheGlobalWell) {
  for (const char* name : {"crs2", "isres", "esch", "direct", "mlsl"}) {
    Wells f(4, 12);
    NloptOptions o;
    o.algorithm = nlopt_algorithm_from_name(name);
    o.max_evaluations = 20000;
    o.seed = 3;
    const Result r = minimize_nlopt(f, Eigen::VectorXd::Constant(4, -2.0), o);
    EXPECT_NEAR(r.final_cost, f.optimum_value(), 0.02) << name << ": " << r.message;
    EXPECT_LT((r.x - f.optimum()).norm(), 0.1) << name;
    EXPECT_LE(f.calls.load(), 20000) << name;
    EXPECT_EQ(r.evaluations, f.calls.load()) << name;
  }
}

TEST(Nlopt, BudgetIsNeverExceededAndMapped) {
  Rastrigin f(5);
  NloptOptions o;
  o.algorithm = NloptAlgorithm::kIsres;
  o.max_evaluations = 500;
  const Result r = minimize_nlopt(f, Eigen::VectorXd::Constant(5, 2.0), o);
  EXPECT_EQ(r.termination, Termination::kBudgetExhausted);
  EXPECT_EQ(f.calls.load(), 500);
}

TEST(Nlopt, SameSeedSameTraceDifferentSeedDifferent) {
  auto run = [](std::uint64_t seed) {
    Rastrigin f(3);
    NloptOptions o;
    o.algorithm = NloptAlgorithm::kCrs2Lm;
    o.max_evaluations = 2000;
    o.seed = seed;
    return minimize_nlopt(f, Eigen::Vector3d(1, 2, 3), o);
  };
  const Result a = run(5), b = run(5), c = run(6);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) EXPECT_EQ(a.trace[i].best, b.trace[i].best);
  EXPECT_EQ(a.x, b.x);
  EXPECT_NE(a.x, c.x);
}

TEST(Nlopt, RejectsBadInput) {
  Rosenbrock unbounded(3);
  NloptOptions o;
  EXPECT_THROW(minimize_nlopt(unbounded, Eigen::Vector3d::Zero(), o), std::invalid_argument);  // global, infinite bounds
  Rastrigin f(3);
  EXPECT_THROW(minimize_nlopt(f, Eigen::Vector2d::Zero(), o), std::invalid_argument);  // wrong size
  o.max_evaluations = 0;
  EXPECT_THROW(minimize_nlopt(f, Eigen::Vector3d::Zero(), o), std::invalid_argument);
  EXPECT_THROW(nlopt_algorithm_from_name("simplex2"), std::invalid_argument);
}

AnnealingOptions sa_options(int n) {
  AnnealingOptions o;
  o.steps = 300;
  o.step_scale = Eigen::VectorXd::Constant(n, 0.3);
  o.selection_steps = {1, 50};
  o.selection_keep = 0.1;
  o.seed = 11;
  return o;
}

std::vector<Eigen::VectorXd> grid_starts(int count, int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::VectorXd> s;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd x(n);
    for (int d = 0; d < n; ++d) x[d] = rng.uniform(-5.12, 5.12);
    s.push_back(x);
  }
  return s;
}

TEST(Annealing, FindsTheGlobalWellFromAPopulation) {
  Wells f(2, 6);
  const PopulationResult r = anneal(f, grid_starts(200, 2, 1), sa_options(2));
  EXPECT_NEAR(r.summary.final_cost, f.optimum_value(), 0.01);
  EXPECT_LT((r.summary.x - f.optimum()).norm(), 0.05);
  // Selection at steps 1 and 50 keeps ceil(10 %) twice: 200 → 20 → 2.
  EXPECT_EQ(r.population.size(), 2u);
  // Evaluations: 200 starts + 200 at step 1 + 20 × 49 + 2 × 250.
  EXPECT_EQ(r.summary.evaluations, 200 + 200 + 20 * 49 + 2 * 250);
  EXPECT_EQ(r.summary.evaluations, f.calls.load());
  EXPECT_EQ(r.summary.trace.size(), 301u);
  // Temperature falls linearly from T1 to TK.
  EXPECT_DOUBLE_EQ(r.summary.trace[1].control, 1.0);
  EXPECT_DOUBLE_EQ(r.summary.trace.back().control, 0.1);
  EXPECT_NEAR(r.summary.trace[151].control - r.summary.trace[150].control, -0.9 / 299, 1e-12);
  // The best is monotone non-increasing along the trace.
  for (std::size_t i = 1; i < r.summary.trace.size(); ++i) EXPECT_LE(r.summary.trace[i].best, r.summary.trace[i - 1].best);
}

TEST(Annealing, SelectionUsesTheSelectionCost) {
  // The selection criterion penalises x_0 > 0: survivors of step 1 must all have x_0 <= 0
  // although the objective alone does not care about the sign.
  Rastrigin f(2);
  AnnealingOptions o = sa_options(2);
  o.steps = 1;
  o.selection_steps = {1};
  o.selection_keep = 0.25;
  const PopulationResult r = anneal(f, grid_starts(100, 2, 2), o,
                                    [](std::size_t, const Eigen::VectorXd& x, double cost) { return cost + (x[0] > 0 ? 1e6 : 0.0); });
  ASSERT_EQ(r.population.size(), 25u);
  for (const Candidate& c : r.population) EXPECT_LE(c.x[0], 0.0);
}

TEST(Annealing, SameSeedSameTraceAndBudgetRespected) {
  Rastrigin f1(3), f2(3), f3(3);
  AnnealingOptions o = sa_options(3);
  o.max_evaluations = 400;  // < 50 + 50 + 5 × 49 + 1 × 250 = 595 that the run would take
  const auto starts = grid_starts(50, 3, 3);
  const PopulationResult a = anneal(f1, starts, o), b = anneal(f2, starts, o);
  o.seed = 12;
  const PopulationResult c = anneal(f3, starts, o);
  EXPECT_EQ(a.summary.evaluations, 400);
  EXPECT_EQ(f1.calls.load(), 400);
  EXPECT_EQ(a.summary.termination, Termination::kBudgetExhausted);
  ASSERT_EQ(a.summary.trace.size(), b.summary.trace.size());
  for (std::size_t i = 0; i < a.summary.trace.size(); ++i) {
    EXPECT_EQ(a.summary.trace[i].best, b.summary.trace[i].best);
    EXPECT_EQ(a.summary.trace[i].current, b.summary.trace[i].current);
  }
  EXPECT_EQ(a.summary.x, b.summary.x);
  EXPECT_NE(a.summary.x, c.summary.x);
}

TEST(Annealing, ThreadsChangeNothingWithOneProblemPerCandidate) {
  // One problem per candidate (as the grasp search has): the candidates' steps and the
  // selection costs run on threads, and the result must be the serial one, bit for bit.
  const auto starts = grid_starts(150, 2, 4);
  auto run = [&](int threads, std::int64_t budget, std::int64_t* calls, std::vector<std::size_t> order = {}) {
    std::vector<std::unique_ptr<Wells>> own;
    std::vector<const Problem*> problems;
    for (std::size_t i = 0; i < starts.size(); ++i) {
      own.push_back(std::make_unique<Wells>(2, 6));
      problems.push_back(own.back().get());
    }
    AnnealingOptions o = sa_options(2);
    o.threads = threads;
    o.max_evaluations = budget;
    o.schedule_order = std::move(order);
    // The selection cost prefers even origins, so the ranking is not the objective's.
    const PopulationResult r = anneal(problems, starts, o, [](std::size_t origin, const Eigen::VectorXd&, double cost) {
      return cost + (origin % 2 == 0 ? 0.0 : 1e6);
    });
    *calls = 0;
    for (const auto& w : own) *calls += w->calls.load();
    return r;
  };
  auto expect_same = [](const PopulationResult& a, const PopulationResult& b, const char* what) {
    EXPECT_EQ(a.summary.evaluations, b.summary.evaluations) << what;
    EXPECT_EQ(a.summary.x, b.summary.x) << what;
    EXPECT_EQ(a.summary.final_cost, b.summary.final_cost) << what;
    EXPECT_EQ(a.best_origin, b.best_origin) << what;
    ASSERT_EQ(a.population.size(), b.population.size()) << what;
    for (std::size_t i = 0; i < a.population.size(); ++i) {
      EXPECT_EQ(a.population[i].origin, b.population[i].origin) << what;
      EXPECT_EQ(a.population[i].x, b.population[i].x) << what;
      EXPECT_EQ(a.population[i].cost, b.population[i].cost) << what;
    }
    ASSERT_EQ(a.summary.trace.size(), b.summary.trace.size()) << what;
    for (std::size_t i = 0; i < a.summary.trace.size(); ++i) {
      EXPECT_EQ(a.summary.trace[i].iteration, b.summary.trace[i].iteration) << what << ", row " << i;
      EXPECT_EQ(a.summary.trace[i].best, b.summary.trace[i].best) << what << ", row " << i;
      EXPECT_EQ(a.summary.trace[i].current, b.summary.trace[i].current) << what << ", row " << i;
      EXPECT_EQ(a.summary.trace[i].evaluations, b.summary.trace[i].evaluations) << what << ", row " << i;
      EXPECT_EQ(a.summary.trace[i].control, b.summary.trace[i].control) << what << ", row " << i;
    }
  };
  std::int64_t serial_calls = 0, threaded_calls = 0, lock_step_calls = 0;
  const PopulationResult a = run(1, 0, &serial_calls), b = run(4, 0, &threaded_calls);
  EXPECT_EQ(serial_calls, a.summary.evaluations);
  EXPECT_EQ(threaded_calls, b.summary.evaluations);
  expect_same(a, b, "1 thread against 4");
  // Without a budget the chains run stage by stage, one after the other; a budget too large
  // to run out keeps the lock-step order (step by step over the population): the same result.
  const PopulationResult l = run(1, std::int64_t{1} << 60, &lock_step_calls);
  EXPECT_EQ(lock_step_calls, l.summary.evaluations);
  expect_same(a, l, "chain by chain against lock step");
  // A schedule order (a hint for the first stage's order of work) changes nothing either; a
  // wrong one is refused.
  std::vector<std::size_t> reversed(starts.size());
  for (std::size_t i = 0; i < reversed.size(); ++i) reversed[i] = reversed.size() - 1 - i;
  std::int64_t ordered_calls = 0;
  for (int threads : {1, 4}) expect_same(a, run(threads, 0, &ordered_calls, reversed), "with a schedule order");
  EXPECT_THROW(run(1, 0, &ordered_calls, {0, 1}), std::invalid_argument);
  EXPECT_THROW(run(1, 0, &ordered_calls, std::vector<std::size_t>(starts.size(), 0)), std::invalid_argument);
  // The selection cost decided: after step 50, 150 → 15 → 2 survivors, both of even origin.
  for (const Candidate& c : a.population) EXPECT_EQ(c.origin % 2, 0u);
  // With a budget the steps stay serial (the order decides where it runs out): still exact.
  std::int64_t c1 = 0, c4 = 0;
  const PopulationResult d = run(1, 500, &c1), e = run(4, 500, &c4);
  EXPECT_EQ(d.summary.evaluations, 500);
  EXPECT_EQ(c4, 500);
  EXPECT_EQ(d.summary.x, e.summary.x);
}

/// Wells that count the evaluations beyond x_0 = 0.5 (the fence of the test below).
class FencedWells : public Wells {
 public:
  FencedWells() : Wells(2, 6) {}
  double value(const Eigen::VectorXd& x) const override {
    if (x[0] > 0.5) ++outside;
    return Wells::value(x);
  }
  mutable std::atomic<long> outside{0};
};

TEST(Annealing, FeasibilityConstraintRefusesProposalsWithoutEvaluatingThem) {
  // Oracle: the global well is at x_0 = 1.1. With the constraint x_0 <= 0.5 no evaluated
  // point and no survivor may lie beyond it (the same run unconstrained evaluates points
  // there), and the best is no better than the brute-force minimum of the fenced box; a
  // constraint that allows everything changes nothing, bit for bit (each candidate's stream
  // advances as before); threads give the serial result.
  std::vector<Eigen::VectorXd> starts;
  for (const Eigen::VectorXd& x : grid_starts(400, 2, 5))
    if (x[0] <= 0.5) starts.push_back(x);
  ASSERT_GT(starts.size(), 100u);
  FencedWells free_f, all_f;
  const PopulationResult free = anneal(free_f, starts, sa_options(2));
  EXPECT_GT(free_f.outside.load(), 0);
  AnnealingOptions all = sa_options(2);
  all.feasible = [](std::size_t, const Eigen::VectorXd&) { return true; };
  const PopulationResult same = anneal(all_f, starts, all);
  EXPECT_EQ(same.summary.x, free.summary.x);
  EXPECT_EQ(same.summary.evaluations, free.summary.evaluations);
  ASSERT_EQ(same.population.size(), free.population.size());
  for (std::size_t i = 0; i < same.population.size(); ++i) EXPECT_EQ(same.population[i].x, free.population[i].x);

  auto run = [&](int threads, long* calls, long* outside) {
    std::vector<std::unique_ptr<FencedWells>> own;
    std::vector<const Problem*> problems;
    for (std::size_t i = 0; i < starts.size(); ++i) {
      own.push_back(std::make_unique<FencedWells>());
      problems.push_back(own.back().get());
    }
    AnnealingOptions o = sa_options(2);
    o.threads = threads;
    o.feasible = [](std::size_t, const Eigen::VectorXd& x) { return x[0] <= 0.5; };
    const PopulationResult r = anneal(problems, starts, o);
    *calls = *outside = 0;
    for (const auto& w : own) {
      *calls += w->calls.load();
      *outside += w->outside.load();
    }
    return r;
  };
  long calls1 = 0, outside1 = 0, calls4 = 0, outside4 = 0;
  const PopulationResult a = run(1, &calls1, &outside1), b = run(4, &calls4, &outside4);
  EXPECT_EQ(outside1, 0);
  EXPECT_EQ(outside4, 0);
  EXPECT_EQ(calls1, a.summary.evaluations);
  EXPECT_LT(a.summary.evaluations, free.summary.evaluations) << "some proposals were refused";
  EXPECT_LE(a.summary.x[0], 0.5);
  double fenced_min = kInfinity;
  const Wells oracle(2, 6);
  for (double x0 = -3; x0 <= 0.5; x0 += 0.005)
    for (double x1 = -3; x1 <= 3; x1 += 0.005) fenced_min = std::min(fenced_min, oracle.value(Eigen::Vector2d(x0, x1)));
  EXPECT_GE(a.summary.final_cost, fenced_min - 1e-3);
  EXPECT_GT(fenced_min, oracle.optimum_value() + 0.5) << "the fence keeps the global well out";
  for (const Candidate& c : a.population) EXPECT_LE(c.x[0], 0.5);
  EXPECT_EQ(a.summary.x, b.summary.x);
  EXPECT_EQ(a.summary.evaluations, b.summary.evaluations);
  EXPECT_EQ(calls4, b.summary.evaluations);
  ASSERT_EQ(a.population.size(), b.population.size());
  for (std::size_t i = 0; i < a.population.size(); ++i) EXPECT_EQ(a.population[i].x, b.population[i].x);
}

TEST(Annealing, ValidatesOptions) {
  Rastrigin f(2);
  AnnealingOptions o = sa_options(2);
  o.step_scale = Eigen::VectorXd::Constant(3, 0.1);
  EXPECT_THROW(anneal(f, grid_starts(5, 2, 1), o), std::invalid_argument);
  o = sa_options(2);
  o.selection_steps = {400};
  EXPECT_THROW(anneal(f, grid_starts(5, 2, 1), o), std::invalid_argument);
  o = sa_options(2);
  o.temperature_end = std::nan("");
  EXPECT_THROW(anneal(f, grid_starts(5, 2, 1), o), std::invalid_argument);
  EXPECT_THROW(anneal(f, {}, sa_options(2)), std::invalid_argument);
}

TEST(Result, TraceCsvHasFixedHeader) {
  std::ostringstream s;
  write_trace_csv(s, {{1, 2, 3.0, 4.0, 0.5, 0.1}});
  EXPECT_EQ(s.str().substr(0, s.str().find('\n')), "iteration,evaluations,best,current,control,elapsed_s");
}

}  // namespace
}  // namespace basin::opt
