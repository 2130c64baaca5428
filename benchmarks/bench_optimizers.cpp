// bench_optimizers — what the optimisers themselves cost, on objectives cheap enough that the
// machinery dominates (optimizers/). On the grasp likelihood (30–170 µs an evaluation) these
// overheads are small; `basin bench` measures the whole.
//
//   BM_CeresRosenbrock25    minimize_ceres (LBFGS, bound reparametrisation) on the 25-D
//                           Rosenbrock from the classic start, to convergence
//   BM_NloptWells/<method>  minimize_nlopt on a 7-D mixture of Gaussian wells in [−3, 3]^7,
//                           5 000 evaluations; arg = crs2, isres, esch, direct, mlsl (0..4)
//   BM_Search/<method>      opt::search_population, 1 000 starts of a 7-D problem whose
//                           x[3..6) is a rotation vector, 200 steps, selections at 1 and 50,
//                           keep 10 % (13 000 evaluations): the population strategy's overhead
//                           per evaluation for each method (search_method_names() order)
// Items per second = evaluations per second.
//
// Run: build-dir/bin/bench_optimizers --benchmark_format=json --benchmark_out=optimizers.json
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"
#include "basin/optimizers/ceres_optimizer.hpp"
#include "basin/optimizers/nlopt_optimizer.hpp"
#include "basin/optimizers/population_search.hpp"

namespace {

using namespace basin;
using namespace basin::opt;

class Rosenbrock final : public Problem {
 public:
  explicit Rosenbrock(int n) : n_(n) {}
  int dimension() const override { return n_; }
  double value(const Eigen::VectorXd& x) const override {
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
    return value(x);
  }

 private:
  int n_;
};

/// −log Σ_k w_k exp(−|x − μ_k|²/(2 s²)) with 8 wells in [−3, 3]^n, analytic gradient.
class Wells final : public Problem {
 public:
  explicit Wells(int n, double box = 3.0) : n_(n), box_(box) {
    Rng rng(5);
    for (int k = 0; k < 8; ++k) {
      Eigen::VectorXd c(n);
      for (int d = 0; d < n; ++d) c[d] = rng.uniform(-0.8 * box, 0.8 * box);
      centres_.push_back(c);
      weights_.push_back(rng.uniform(0.2, 1.0));
    }
  }
  int dimension() const override { return n_; }
  Bounds bounds() const override { return {Eigen::VectorXd::Constant(n_, -box_), Eigen::VectorXd::Constant(n_, box_)}; }
  double value(const Eigen::VectorXd& x) const override {
    return evaluate(x, nullptr);
  }
  bool has_gradient() const override { return true; }
  double value_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override { return evaluate(x, &g); }

 private:
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* g) const {
    const double s2 = 0.25 * box_ * box_ / 9.0;
    double total = 1e-300;
    Eigen::VectorXd dg = Eigen::VectorXd::Zero(n_);
    for (std::size_t k = 0; k < centres_.size(); ++k) {
      const Eigen::VectorXd d = x - centres_[k];
      const double e = weights_[k] * std::exp(-d.squaredNorm() / (2 * s2));
      total += e;
      if (g) dg += e * d / s2;
    }
    if (g) *g = dg / total;
    return -std::log(total);
  }
  int n_;
  double box_;
  std::vector<Eigen::VectorXd> centres_;
  std::vector<double> weights_;
};

void BM_CeresRosenbrock25(benchmark::State& state) {
  const Rosenbrock f(25);
  Eigen::VectorXd x0(25);
  for (int i = 0; i < 25; ++i) x0[i] = i % 2 == 0 ? -1.2 : 1.0;
  CeresOptions o;
  o.max_iterations = 2000;
  std::int64_t evaluations = 0;
  for (auto _ : state) {
    const Result r = minimize_ceres(f, x0, o);
    evaluations += r.evaluations;
    benchmark::DoNotOptimize(r.final_cost);
  }
  state.SetItemsProcessed(evaluations);
}
BENCHMARK(BM_CeresRosenbrock25)->Unit(benchmark::kMillisecond);

void BM_NloptWells(benchmark::State& state) {
  const NloptAlgorithm methods[] = {NloptAlgorithm::kCrs2Lm, NloptAlgorithm::kIsres, NloptAlgorithm::kEsch,
                                    NloptAlgorithm::kDirectL, NloptAlgorithm::kMlslLds};
  const Wells f(7);
  NloptOptions o;
  o.algorithm = methods[state.range(0)];
  o.max_evaluations = 5000;
  std::int64_t evaluations = 0;
  for (auto _ : state) {
    const Result r = minimize_nlopt(f, Eigen::VectorXd::Zero(7), o);
    evaluations += r.evaluations;
    benchmark::DoNotOptimize(r.final_cost);
  }
  state.SetItemsProcessed(evaluations);
  state.SetLabel(nlopt_algorithm_name(o.algorithm));
}
BENCHMARK(BM_NloptWells)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

void BM_Search(benchmark::State& state) {
  const SearchMethod method = search_method_from_name(search_method_names()[static_cast<std::size_t>(state.range(0))]);
  const Wells f(7, 0.5);  // x[3..6) read as a rotation vector: |ω_i| ≤ 0.5
  std::vector<const Problem*> problems(1000, &f);
  std::vector<Eigen::VectorXd> starts;
  Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    Eigen::VectorXd x(7);
    for (int d = 0; d < 7; ++d) x[d] = rng.uniform(-0.5, 0.5);
    starts.push_back(x);
  }
  PopulationSearchOptions o;
  o.method = method;
  o.annealing.steps = 200;
  o.annealing.step_scale = Eigen::VectorXd::Constant(7, 0.02);
  o.box_half_width = Eigen::VectorXd::Constant(7, 0.2);
  o.rotation_offset = 3;
  std::int64_t evaluations = 0;
  for (auto _ : state) {
    const PopulationResult r = search_population(problems, starts, o);
    evaluations += r.summary.evaluations;
    benchmark::DoNotOptimize(r.summary.final_cost);
  }
  state.SetItemsProcessed(evaluations);
  state.SetLabel(search_method_name(method));
}
BENCHMARK(BM_Search)->DenseRange(0, 8)->Unit(benchmark::kMillisecond);

}  // namespace
