#include "basin/optimizers/population_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "basin/core/rng.hpp"
#include "basin/optimizers/ceres_optimizer.hpp"

namespace basin::opt {

namespace {

const std::vector<std::pair<SearchMethod, const char*>>& method_table() {
  static const std::vector<std::pair<SearchMethod, const char*>> t = {
      {SearchMethod::kAnnealing, "sa"},         {SearchMethod::kCrs2, "crs2"},
      {SearchMethod::kIsres, "isres"},          {SearchMethod::kEsch, "esch"},
      {SearchMethod::kDirect, "direct"},        {SearchMethod::kMlsl, "mlsl"},
      {SearchMethod::kCeres, "ceres"},          {SearchMethod::kAnnealingCeres, "sa+ceres"},
      {SearchMethod::kMultistartCeres, "multistart-ceres"}};
  return t;
}

bool is_nlopt(SearchMethod m) {
  return m == SearchMethod::kCrs2 || m == SearchMethod::kIsres || m == SearchMethod::kEsch || m == SearchMethod::kDirect ||
         m == SearchMethod::kMlsl;
}

NloptAlgorithm nlopt_of(SearchMethod m) {
  switch (m) {
    case SearchMethod::kCrs2: return NloptAlgorithm::kCrs2Lm;
    case SearchMethod::kIsres: return NloptAlgorithm::kIsres;
    case SearchMethod::kEsch: return NloptAlgorithm::kEsch;
    case SearchMethod::kDirect: return NloptAlgorithm::kDirectL;
    case SearchMethod::kMlsl: return NloptAlgorithm::kMlslLds;
    default: throw std::logic_error("not an NLopt search method");
  }
}

using Clock = std::chrono::steady_clock;

/// What every candidate's problem reports to: the population's totals, best and trace.
struct TraceState {
  std::int64_t evaluations = 0;
  std::int64_t gradient_evaluations = 0;
  double best = kInfinity;
  Eigen::VectorXd best_x;
  std::size_t best_origin = 0;
  bool record = true;
  int stage = 0;
  std::vector<TraceRow> rows;
  Clock::time_point start = Clock::now();
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start).count(); }
  void note(std::size_t origin, const Eigen::VectorXd& x, double f) {
    if (std::isnan(f)) f = kInfinity;
    if (f < best || best_x.size() == 0) {
      const bool improved = f < best;
      if (improved) best = f;
      best_x = x;
      best_origin = origin;
      if (improved && record)
        rows.push_back({static_cast<std::int64_t>(rows.size()), evaluations, best, f, double(stage), elapsed()});
    }
  }
};

/// One candidate's problem, reporting every call to the population's TraceState.
class TracedProblem final : public Problem {
 public:
  TracedProblem(const Problem& problem, std::size_t origin, TraceState& state) : problem_(problem), origin_(origin), state_(&state) {}
  int dimension() const override { return problem_.dimension(); }
  std::string name() const override { return problem_.name(); }
  Bounds bounds() const override { return problem_.bounds(); }
  bool has_gradient() const override { return problem_.has_gradient(); }
  double value(const Eigen::VectorXd& x) const override {
    ++state_->evaluations;
    const double f = problem_.value(x);
    state_->note(origin_, x, f);
    return f;
  }
  double value_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const override {
    ++state_->evaluations;
    ++state_->gradient_evaluations;
    const double f = problem_.value_and_gradient(x, gradient);
    state_->note(origin_, x, f);
    return f;
  }

 private:
  const Problem& problem_;
  std::size_t origin_;
  TraceState* state_;
};

struct Member {
  Eigen::VectorXd x;
  double cost = kInfinity;
  std::size_t origin = 0;
  bool evaluated = false;
};

double median_cost(const std::vector<Member>& pop) {
  std::vector<double> c;
  for (const Member& m : pop) c.push_back(m.cost);
  if (c.empty()) return kInfinity;
  const std::size_t mid = c.size() / 2;
  std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(mid), c.end());
  return c[mid];
}

/// The annealing's selection: stable ranking by the selection cost, the best ⌈keep·P⌉ kept.
void select(std::vector<Member>& pop, double keep_fraction, const SelectionCost& selection_cost) {
  std::vector<std::pair<double, std::size_t>> ranked;
  ranked.reserve(pop.size());
  for (std::size_t i = 0; i < pop.size(); ++i)
    ranked.emplace_back(selection_cost ? selection_cost(pop[i].origin, pop[i].x, pop[i].cost) : pop[i].cost, i);
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const std::size_t keep = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(keep_fraction * pop.size())));
  std::vector<Member> kept;
  for (std::size_t j = 0; j < keep && j < ranked.size(); ++j) kept.push_back(pop[ranked[j].second]);
  pop = std::move(kept);
}

/// ⌊a·b/c⌋ for a ≤ c (a stage's share of the budget b): exact while a·b < 2^63, else in
/// long double and clamped to b.
std::int64_t scale(std::int64_t a, std::int64_t b, std::int64_t c) {
  if (c <= 0) return 0;
  if (a == 0 || b <= std::numeric_limits<std::int64_t>::max() / a) return a * b / c;
  return std::min<std::int64_t>(b, static_cast<std::int64_t>(static_cast<long double>(a) * b / c));
}

class Searcher {
 public:
  Searcher(const std::vector<const Problem*>& problems, const PopulationSearchOptions& options)
      : options_(options), n_(problems[0]->dimension()) {
    traced_.reserve(problems.size());
    for (std::size_t i = 0; i < problems.size(); ++i) traced_.emplace_back(*problems[i], i, state_);
  }
  TraceState& state() { return state_; }
  const Problem& problem(std::size_t origin) const { return traced_[origin]; }
  std::vector<const Problem*> pointers() const {
    std::vector<const Problem*> p;
    for (const TracedProblem& t : traced_) p.push_back(&t);
    return p;
  }

  /// Runs the candidate's method with at most b evaluations; keeps the better point.
  void refine(Member& m, std::int64_t b, SearchMethod method, int stage) {
    if (b <= 0) return;
    const Problem& p = traced_[m.origin];
    const std::uint64_t seed = Rng(options_.annealing.seed).split(static_cast<std::uint64_t>(stage)).split(m.origin).seed();
    Result r;
    if (is_nlopt(method)) {
      if (b < 2) {
        if (!m.evaluated) evaluate(m);
        return;
      }
      const Eigen::VectorXd& h = options_.box_half_width;
      const BoxedProblem boxed(p, Bounds{m.x - h, m.x + h});
      NloptOptions o;
      o.algorithm = nlopt_of(method);
      o.local_algorithm = options_.mlsl_local;
      o.seed = seed;
      o.max_evaluations = b;
      if (method == SearchMethod::kCrs2 || method == SearchMethod::kIsres || method == SearchMethod::kEsch)
        o.population = options_.nlopt_population > 0 ? options_.nlopt_population
                                                     : static_cast<int>(std::max<std::int64_t>(n_ + 1, b / 4));
      r = minimize_nlopt(boxed, m.x, o);
    } else {
      CeresOptions o;
      o.seed = seed;
      o.max_evaluations = b;
      o.max_iterations = options_.ceres_max_iterations;
      o.rotation_offset = options_.rotation_offset;
      r = minimize_ceres(p, m.x, o);
    }
    if (!m.evaluated) initial_ = std::min(initial_, r.initial_cost);
    if (r.x.size() == n_ && (!m.evaluated || r.final_cost < m.cost)) {
      m.x = r.x;
      m.cost = r.final_cost;
    }
    m.evaluated = m.evaluated || r.evaluations > 0;
  }

  void evaluate(Member& m) {
    m.cost = traced_[m.origin].value(m.x);
    m.evaluated = true;
    initial_ = std::min(initial_, m.cost);
  }

  /// Spends `budget` evenly over the population (the better ranked first for the rest).
  void run_stage(std::vector<Member>& pop, std::int64_t budget, SearchMethod method, int stage) {
    state_.stage = stage;
    const auto p = static_cast<std::int64_t>(pop.size());
    if (p == 0) return;
    const std::int64_t base = budget / p, extra = budget % p;
    for (std::int64_t r = 0; r < p; ++r) refine(pop[static_cast<std::size_t>(r)], base + (r < extra ? 1 : 0), method, stage);
    end_stage(pop);
  }

  void end_stage(const std::vector<Member>& pop) {
    state_.rows.push_back({static_cast<std::int64_t>(state_.rows.size()), state_.evaluations, state_.best, median_cost(pop),
                           double(state_.stage), state_.elapsed()});
  }

  double initial() const { return initial_; }

 private:
  const PopulationSearchOptions& options_;
  int n_;
  TraceState state_;
  std::vector<TracedProblem> traced_;
  double initial_ = kInfinity;
};

PopulationResult finish(Searcher& s, std::vector<Member> pop, const PopulationSearchOptions& options, std::int64_t budget) {
  TraceState& st = s.state();
  if (st.evaluations > budget)
    throw std::logic_error("population search: " + std::to_string(st.evaluations) + " evaluations for a budget of " +
                           std::to_string(budget));
  std::stable_sort(pop.begin(), pop.end(), [](const Member& a, const Member& b) { return a.cost < b.cost; });
  PopulationResult out;
  Result& r = out.summary;
  r.optimizer = search_method_name(options.method);
  r.termination = st.evaluations >= budget ? Termination::kBudgetExhausted : Termination::kConverged;
  r.message = st.evaluations >= budget ? "evaluation budget spent"
                                       : "every run stopped before its share of the budget (" +
                                             std::to_string(st.evaluations) + " of " + std::to_string(budget) + ")";
  r.initial_cost = s.initial();
  r.final_cost = st.best;
  r.x = st.best_x;
  r.evaluations = st.evaluations;
  r.gradient_evaluations = st.gradient_evaluations;
  r.wall_s = st.elapsed();
  r.trace = std::move(st.rows);
  out.best_origin = st.best_origin;
  for (Member& m : pop) out.population.push_back({std::move(m.x), m.cost, m.origin});
  return out;
}

}  // namespace

SearchMethod search_method_from_name(const std::string& name) {
  for (const auto& [m, n] : method_table())
    if (name == n) return m;
  std::string known;
  for (const auto& [m, n] : method_table()) known += (known.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown optimizer '" + name + "' (known: " + known + ")");
}

std::string search_method_name(SearchMethod method) {
  for (const auto& [m, n] : method_table())
    if (m == method) return n;
  return "unknown";
}

std::vector<std::string> search_method_names() {
  std::vector<std::string> out;
  for (const auto& [m, n] : method_table()) out.push_back(n);
  return out;
}

StagePlan stage_plan(std::size_t starts, int steps, const std::vector<int>& selection_steps, double keep) {
  if (starts == 0) throw std::invalid_argument("stage plan: no starts");
  if (steps < 1) throw std::invalid_argument("stage plan: steps must be >= 1, got " + std::to_string(steps));
  if (!(keep > 0 && keep <= 1)) throw std::invalid_argument("stage plan: keep must be in (0, 1], got " + std::to_string(keep));
  StagePlan plan;
  plan.selection_steps = selection_steps;
  std::sort(plan.selection_steps.begin(), plan.selection_steps.end());
  plan.selection_steps.erase(std::unique(plan.selection_steps.begin(), plan.selection_steps.end()), plan.selection_steps.end());
  for (int s : plan.selection_steps)
    if (s < 1 || s > steps) throw std::invalid_argument("stage plan: selection step " + std::to_string(s) + " outside 1.." + std::to_string(steps));
  std::size_t p = starts;
  int previous = 0;
  for (std::size_t j = 0; j <= plan.selection_steps.size(); ++j) {
    const int until = j < plan.selection_steps.size() ? plan.selection_steps[j] : steps;
    std::int64_t e = static_cast<std::int64_t>(p) * (until - previous);
    if (j == 0) e += static_cast<std::int64_t>(starts);
    plan.population.push_back(p);
    plan.annealing.push_back(e);
    plan.annealing_total += e;
    previous = until;
    p = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(keep * p)));
  }
  return plan;
}

void PopulationSearchOptions::validate(int dimension) const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("population search: " + what); };
  annealing.validate(dimension);
  if (budget < 0) bad("budget must be >= 0 (0: what annealing spends), got " + std::to_string(budget));
  if (is_nlopt(method)) {
    if (box_half_width.size() != dimension)
      bad("box_half_width has " + std::to_string(box_half_width.size()) + " entries for dimension " + std::to_string(dimension));
    if ((box_half_width.array().isNaN()).any() || (box_half_width.array() <= 0).any()) bad("box_half_width must be > 0");
  }
  if (nlopt_population < 0) bad("nlopt_population must be >= 0, got " + std::to_string(nlopt_population));
  if (rotation_offset < -1 || rotation_offset > dimension - 3) bad("rotation_offset " + std::to_string(rotation_offset) + " out of range");
  if (ceres_max_iterations < 1) bad("ceres_max_iterations must be >= 1");
  if (!(refine_fraction >= 0 && refine_fraction < 1)) bad("refine_fraction must be in [0, 1), got " + std::to_string(refine_fraction));
}

PopulationResult search_population(const std::vector<const Problem*>& problems, const std::vector<Eigen::VectorXd>& starts,
                                   const PopulationSearchOptions& options, const SelectionCost& selection_cost) {
  if (starts.empty()) throw std::invalid_argument("population search: no starting points");
  if (problems.size() != starts.size())
    throw std::invalid_argument("population search: " + std::to_string(problems.size()) + " problems for " +
                                std::to_string(starts.size()) + " starts");
  for (const Problem* p : problems)
    if (!p) throw std::invalid_argument("population search: null problem");
  const int n = problems[0]->dimension();
  options.validate(n);
  const AnnealingOptions& a = options.annealing;

  if (options.method == SearchMethod::kAnnealing) {
    AnnealingOptions ao = a;
    ao.max_evaluations = options.budget;  // 0: unlimited, the annealing's own spend
    return anneal(problems, starts, ao, selection_cost);
  }

  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (problems[i]->dimension() != n) throw std::invalid_argument("population search: problems of different dimensions");
    if (starts[i].size() != n)
      throw std::invalid_argument("population search: start " + std::to_string(i) + " has size " + std::to_string(starts[i].size()));
  }
  const StagePlan plan = stage_plan(starts.size(), a.steps, a.selection_steps, a.selection_keep);
  const std::int64_t budget = options.budget > 0 ? options.budget : plan.annealing_total;
  Searcher s(problems, options);
  std::vector<Member> pop;
  pop.reserve(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) pop.push_back({problems[i]->bounds().clamp(starts[i]), kInfinity, i, false});
  const std::size_t m = plan.selection_steps.size();

  switch (options.method) {
    case SearchMethod::kAnnealingCeres: {
      // The annealing on a compressed schedule, then Ceres from the survivors.
      const std::int64_t share = static_cast<std::int64_t>(std::floor((1.0 - options.refine_fraction) * double(budget)));
      std::int64_t before_last = 0;
      for (std::size_t j = 0; j < m; ++j) before_last += plan.annealing[j];
      const int s_m = m > 0 ? plan.selection_steps.back() : 0;
      const auto p_m = static_cast<std::int64_t>(plan.population.back());
      std::int64_t last_steps = share > before_last ? (share - before_last) / p_m : 0;
      if (m == 0) last_steps = std::max<std::int64_t>(1, (share - static_cast<std::int64_t>(starts.size())) / p_m);
      AnnealingOptions ao = a;
      ao.steps = static_cast<int>(std::clamp<std::int64_t>(s_m + last_steps, std::max(1, s_m), a.steps));
      ao.selection_steps = plan.selection_steps;
      ao.max_evaluations = std::max<std::int64_t>(1, share);  // a budget too small for the stages truncates it
      s.state().record = false;     // the annealing's own rows stand for this phase
      const PopulationResult pr = anneal(s.pointers(), starts, ao, selection_cost);
      s.state().record = true;
      s.state().rows = pr.summary.trace;
      std::vector<Member> survivors;
      for (const Candidate& c : pr.population) survivors.push_back({c.x, c.cost, c.origin, true});
      s.run_stage(survivors, budget - s.state().evaluations, SearchMethod::kCeres, static_cast<int>(m) + 1);
      PopulationResult out = finish(s, std::move(survivors), options, budget);
      out.summary.initial_cost = pr.summary.initial_cost;
      return out;
    }
    case SearchMethod::kMultistartCeres: {
      // Select, then refine.
      const std::int64_t first = std::min<std::int64_t>(budget, static_cast<std::int64_t>(pop.size()));
      for (std::int64_t i = 0; i < first; ++i) s.evaluate(pop[static_cast<std::size_t>(i)]);
      s.end_stage(pop);
      for (std::size_t j = 0; j < m; ++j) select(pop, a.selection_keep, selection_cost);
      s.run_stage(pop, budget - s.state().evaluations, SearchMethod::kCeres, 1);
      return finish(s, std::move(pop), options, budget);
    }
    default: {
      // The staged strategy: the annealing's stages, another optimiser inside them.
      for (std::size_t j = 0; j <= m; ++j) {
        s.run_stage(pop, scale(plan.annealing[j], budget, plan.annealing_total), options.method, static_cast<int>(j));
        if (j < m) select(pop, a.selection_keep, selection_cost);
      }
      return finish(s, std::move(pop), options, budget);
    }
  }
}

}  // namespace basin::opt
