#include "basin/optimizers/annealing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <unordered_map>
#include <stdexcept>
#include <string>

#include "basin/core/parallel.hpp"
#include "basin/core/rng.hpp"

namespace basin::opt {

void AnnealingOptions::validate(int dimension) const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("annealing: " + what); };
  if (steps < 1) bad("steps must be >= 1, got " + std::to_string(steps));
  if (!(temperature_start > 0) || !std::isfinite(temperature_start))
    bad("temperature_start must be finite and > 0, got " + std::to_string(temperature_start));
  if (!(temperature_end > 0) || !std::isfinite(temperature_end))
    bad("temperature_end must be finite and > 0, got " + std::to_string(temperature_end));
  if (step_scale.size() != dimension)
    bad("step_scale has " + std::to_string(step_scale.size()) + " entries for dimension " + std::to_string(dimension));
  if (!step_scale.allFinite() || (step_scale.array() < 0).any()) bad("step_scale must be finite and >= 0");
  if (!(selection_keep > 0 && selection_keep <= 1)) bad("selection_keep must be in (0, 1], got " + std::to_string(selection_keep));
  for (int s : selection_steps)
    if (s < 1 || s > steps) bad("selection step " + std::to_string(s) + " outside 1.." + std::to_string(steps));
}

namespace {

double median_cost(const std::vector<Candidate>& pop) {
  std::vector<double> c;
  c.reserve(pop.size());
  for (const Candidate& m : pop) c.push_back(m.cost);
  if (c.empty()) return kInfinity;
  const std::size_t mid = c.size() / 2;
  std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(mid), c.end());
  return c[mid];
}

/// The arguments' checks that come before any counter exists.
void check_problems(const std::vector<const Problem*>& problems, const std::vector<Eigen::VectorXd>& starts) {
  if (starts.empty()) throw std::invalid_argument("annealing: no starting points");
  if (problems.size() != starts.size())
    throw std::invalid_argument("annealing: " + std::to_string(problems.size()) + " problems for " +
                                std::to_string(starts.size()) + " starts");
  for (const Problem* p : problems)
    if (!p) throw std::invalid_argument("annealing: null problem");
}

/// A chain's proposal better than every earlier one of its chain, at its step.
struct ChainRecord {
  int step;
  Eigen::VectorXd x;
};

/// One run of the annealing: the population, its streams and counters, the best point so
/// far and the trace. run() is the schedule: the starts, then stage by stage (a stage ends
/// at a selection step or the last step), each stage chain by chain or in lock step.
class Annealer {
 public:
  Annealer(const std::vector<const Problem*>& problems, const std::vector<Eigen::VectorXd>& starts,
           const AnnealingOptions& options, const SelectionCost& selection_cost)
      : problems_(problems), starts_(starts), options_(options), selection_cost_(selection_cost),
        n_(problems[0]->dimension()), counter_of_(problems.size()), root_(options.seed), proposal_(n_) {
    options_.validate(n_);
    make_counters();
    // Parallel only where it cannot change the result: one problem (and counter) per
    // candidate, and no budget that the evaluation order would decide.
    threads_ = options_.threads > 1 && options_.max_evaluations <= 0 && counters_.size() == problems_.size()
                   ? static_cast<std::size_t>(options_.threads) : 1;
    check_schedule_order();
    start_time_ = std::chrono::steady_clock::now();
    // Chain by chain: with one counter per candidate and no budget, the candidates' chains do
    // not interact between two selection steps, so each runs all the steps of a stage in a row
    // (its likelihood's data stay in cache) and the notes, trace rows and medians are replayed
    // afterwards in the lock-step order: the same result, bit for bit, as step by step.
    chain_major_ = options_.max_evaluations <= 0 && counters_.size() == problems_.size();
    out_.summary.optimizer = "sa";
  }

  PopulationResult run() {
    evaluate_starts();
    Result& res = out_.summary;
    res.initial_cost = best_;
    res.trace.push_back({0, evaluations_, best_, median_cost(pop_), options_.temperature_start, elapsed()});
    for (int k = 1; k <= options_.steps;) {
      int last = k;  // the stage: steps k..last, last a selection step or the final step
      while (last < options_.steps && !is_selection(last)) ++last;
      if (chain_major_) {
        run_stage_by_chains(k, last);
        k = last + 1;
        continue;
      }
      k = run_stage_in_lock_step(k, last);
      if (termination_ == Termination::kBudgetExhausted) break;
    }
    return finish();
  }

 private:
  static constexpr std::size_t kChunk = 32;  // candidates per job

  /// One counter per distinct problem (unlimited), and the budget over their total.
  void make_counters() {
    std::vector<const Problem*> distinct;
    std::unordered_map<const Problem*, std::size_t> index_of;
    for (std::size_t i = 0; i < problems_.size(); ++i) {
      if (problems_[i]->dimension() != n_) throw std::invalid_argument("annealing: problems of different dimensions");
      const auto [it, inserted] = index_of.emplace(problems_[i], distinct.size());
      counter_of_[i] = it->second;
      if (inserted) distinct.push_back(problems_[i]);
    }
    counters_.reserve(distinct.size());
    for (const Problem* p : distinct) counters_.emplace_back(*p, 0);
  }

  /// The schedule order (a hint) applies while the population is the starts, in their order.
  void check_schedule_order() const {
    const std::vector<std::size_t>& order = options_.schedule_order;
    if (order.empty()) return;
    std::vector<char> seen(starts_.size(), 0);
    if (order.size() != starts_.size())
      throw std::invalid_argument("annealing: schedule_order has " + std::to_string(order.size()) + " entries for " +
                                  std::to_string(starts_.size()) + " starts");
    for (std::size_t i : order) {
      if (i >= starts_.size() || seen[i])
        throw std::invalid_argument("annealing: schedule_order is not a permutation of the starts");
      seen[i] = 1;
    }
  }

  /// job(i) for i in [0, count), in chunks over the threads; in the schedule order while
  /// the population is the starts.
  void for_chunks(std::size_t count, const std::function<void(std::size_t)>& job) const {
    const std::vector<std::size_t>& order = options_.schedule_order;
    const bool reorder = initial_population_ && !order.empty() && count == order.size();
    parallel_for((count + kChunk - 1) / kChunk, threads_, [&](std::size_t c) {
      for (std::size_t i = c * kChunk; i < std::min(count, (c + 1) * kChunk); ++i) job(reorder ? order[i] : i);
    });
  }

  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
  }
  bool exhausted() const { return options_.max_evaluations > 0 && evaluations_ >= options_.max_evaluations; }

  /// The best point so far, updated in evaluation order.
  void note(std::size_t origin, const Eigen::VectorXd& x, double f) {
    ++evaluations_;
    if (f < best_ || best_x_.size() == 0) {
      if (f < best_) best_ = f;
      best_x_ = x;
      best_origin_ = origin;
    }
  }

  double evaluate(std::size_t origin, const Eigen::VectorXd& x) {
    const double f = counters_[counter_of_[origin]].value(x);
    note(origin, x, f);
    return f;
  }

  /// The population of the clamped starts, each evaluated, each with its own stream
  /// root.split(i); serially, until the budget is spent.
  void evaluate_starts() {
    pop_.reserve(starts_.size());
    rngs_.reserve(starts_.size());
    for (std::size_t i = 0; i < starts_.size(); ++i) {
      if (starts_[i].size() != n_)
        throw std::invalid_argument("annealing: start " + std::to_string(i) + " has size " +
                                    std::to_string(starts_[i].size()));
    }
    if (threads_ > 1) {
      pop_.resize(starts_.size());
      for_chunks(starts_.size(), [&](std::size_t i) {
        pop_[i] = Candidate{problems_[i]->bounds().clamp(starts_[i]), kInfinity, i};
        pop_[i].cost = counters_[counter_of_[i]].value(pop_[i].x);
      });
      for (std::size_t i = 0; i < starts_.size(); ++i) {
        note(i, pop_[i].x, pop_[i].cost);
        rngs_.push_back(root_.split(i));
      }
    } else {
      for (std::size_t i = 0; i < starts_.size() && !exhausted(); ++i) {
        Candidate c{problems_[i]->bounds().clamp(starts_[i]), kInfinity, i};
        c.cost = evaluate(i, c.x);
        pop_.push_back(std::move(c));
        rngs_.push_back(root_.split(i));
      }
    }
  }

  /// T_k, linear from temperature_start at k = 1 to temperature_end at k = steps.
  double temperature(int k) const {
    return options_.steps == 1 ? options_.temperature_start
                               : options_.temperature_start + (options_.temperature_end - options_.temperature_start) *
                                                                  (k - 1) / double(options_.steps - 1);
  }

  bool is_selection(int k) const {
    return std::find(options_.selection_steps.begin(), options_.selection_steps.end(), k) !=
           options_.selection_steps.end();
  }

  /// One Metropolis step at temperature t: the proposal x (n normal draws, then one uniform
  /// drawn every step so streams stay aligned), accepted if not worse or with probability
  /// exp(−Δf / t). Returns whether the proposal was evaluated (false: the feasibility
  /// constraint refused it); `serial` notes the evaluation at once.
  bool metropolis(Candidate& c, Rng& rng, double t, Eigen::VectorXd& x, double* f_out, bool serial) {
    for (int d = 0; d < n_; ++d) x[d] = c.x[d] + t * options_.step_scale[d] * rng.normal();
    x = problems_[c.origin]->bounds().clamp(x);
    const double u = rng.uniform();  // drawn every step so streams stay aligned
    if (options_.feasible && !options_.feasible(c.origin, x)) return false;
    const double f = serial ? evaluate(c.origin, x) : counters_[counter_of_[c.origin]].value(x);
    *f_out = f;
    if (f <= c.cost || (std::isfinite(f) && u < std::exp(-(f - c.cost) / t))) {
      c.x = x;
      c.cost = f;
    }
    return true;
  }

  /// A selection step: the population ranked by the selection cost (stable), the best
  /// selection_keep of it (at least one) kept with their streams.
  void select() {
    std::vector<std::pair<double, std::size_t>> ranked;
    ranked.resize(pop_.size());
    for_chunks(pop_.size(), [&](std::size_t i) {
      ranked[i] = {selection_cost_ ? selection_cost_(pop_[i].origin, pop_[i].x, pop_[i].cost) : pop_[i].cost, i};
    });
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    const std::size_t keep =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(options_.selection_keep * pop_.size())));
    std::vector<Candidate> kept;
    std::vector<Rng> kept_rngs;
    for (std::size_t j = 0; j < keep && j < ranked.size(); ++j) {
      kept.push_back(pop_[ranked[j].second]);
      kept_rngs.push_back(rngs_[ranked[j].second]);
    }
    pop_ = std::move(kept);
    rngs_ = std::move(kept_rngs);
    initial_population_ = false;
  }

  /// What each chain did at each step s of a stage of `len` steps, at [i * len + s].
  struct StageChains {
    std::vector<double> f_of, cost_after;
    std::vector<char> done;
    std::vector<std::vector<ChainRecord>> records;  // proposals better than every earlier one of the chain
  };

  /// Steps k..last chain by chain, then the stage replayed in lock-step order.
  void run_stage_by_chains(int k, int last) {
    const std::size_t m = pop_.size(), len = static_cast<std::size_t>(last - k + 1);
    StageChains chains{std::vector<double>(m * len), std::vector<double>(m * len), std::vector<char>(m * len),
                       std::vector<std::vector<ChainRecord>>(m)};
    for_chunks(m, [&](std::size_t i) {
      Eigen::VectorXd x(n_);
      double chain_best = kInfinity;
      for (std::size_t s = 0; s < len; ++s) {
        const int step = k + static_cast<int>(s);
        double f = 0.0;
        chains.done[i * len + s] = metropolis(pop_[i], rngs_[i], temperature(step), x, &f, false);
        chains.f_of[i * len + s] = f;
        chains.cost_after[i * len + s] = pop_[i].cost;
        if (chains.done[i * len + s] && f < chain_best) {
          chain_best = f;
          chains.records[i].push_back({step, x});
        }
      }
    });
    replay_stage(k, last, chains);
  }

  /// The stage's evaluations noted, its selection made and its trace rows written in
  /// lock-step order, as if the population had stepped together.
  void replay_stage(int k, int last, const StageChains& chains) {
    const std::size_t m = pop_.size(), len = static_cast<std::size_t>(last - k + 1);
    std::vector<std::size_t> next_record(m, 0);
    std::vector<double> costs(m);
    for (std::size_t s = 0; s < len; ++s) {
      const int step = k + static_cast<int>(s);
      for (std::size_t i = 0; i < m; ++i) {
        if (!chains.done[i * len + s]) continue;
        const double f = chains.f_of[i * len + s];
        ++evaluations_;
        // A new best must beat every earlier proposal of its chain: it is a record.
        const std::vector<ChainRecord>& records = chains.records[i];
        while (next_record[i] < records.size() && records[next_record[i]].step < step) ++next_record[i];
        if (f < best_) {
          best_ = f;
          best_x_ = records[next_record[i]].x;
          best_origin_ = pop_[i].origin;
        }
      }
      if (step == last && is_selection(step)) select();
      if (step == last && is_selection(step)) {
        out_.summary.trace.push_back({step, evaluations_, best_, median_cost(pop_), temperature(step), elapsed()});
      } else {
        for (std::size_t i = 0; i < m; ++i) costs[i] = chains.cost_after[i * len + s];
        const std::size_t mid = m / 2;
        std::nth_element(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(mid), costs.end());
        out_.summary.trace.push_back(
            {step, evaluations_, best_, m == 0 ? kInfinity : costs[mid], temperature(step), elapsed()});
      }
    }
  }

  /// Steps k..last step by step (a budget, or candidates sharing a problem's counter);
  /// returns the next step, and stops early when the budget is spent.
  int run_stage_in_lock_step(int k, int last) {
    for (; k <= last; ++k) {
      const double t = temperature(k);
      step_population(t);
      if (is_selection(k)) select();
      out_.summary.trace.push_back({k, evaluations_, best_, median_cost(pop_), t, elapsed()});
      if (exhausted()) {
        termination_ = Termination::kBudgetExhausted;
        break;
      }
    }
    return k;
  }

  /// Every candidate's Metropolis step at t: in parallel with the notes in index order
  /// afterwards, or serially until the budget is spent.
  void step_population(double t) {
    if (threads_ > 1) {
      proposals_.resize(pop_.size());
      values_.resize(pop_.size());
      evaluated_.resize(pop_.size());
      for_chunks(pop_.size(), [&](std::size_t i) {
        proposals_[i].resize(n_);
        evaluated_[i] = metropolis(pop_[i], rngs_[i], t, proposals_[i], &values_[i], false);
      });
      for (std::size_t i = 0; i < pop_.size(); ++i)
        if (evaluated_[i]) note(pop_[i].origin, proposals_[i], values_[i]);
    } else {
      for (std::size_t i = 0; i < pop_.size(); ++i) {
        if (exhausted()) break;
        double f = 0.0;
        metropolis(pop_[i], rngs_[i], t, proposal_, &f, true);
      }
    }
  }

  /// The survivors sorted by cost and the summary of the run.
  PopulationResult finish() {
    std::stable_sort(pop_.begin(), pop_.end(), [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
    Result& res = out_.summary;
    res.termination = termination_;
    res.message =
        termination_ == Termination::kBudgetExhausted ? "evaluation budget spent" : "all annealing steps done";
    res.x = best_x_;
    res.final_cost = best_;
    res.evaluations = evaluations_;
    res.wall_s = elapsed();
    out_.best_origin = best_origin_;
    out_.population = std::move(pop_);
    return std::move(out_);
  }

  const std::vector<const Problem*>& problems_;
  const std::vector<Eigen::VectorXd>& starts_;
  const AnnealingOptions& options_;
  const SelectionCost& selection_cost_;
  const int n_;
  std::vector<EvaluationCounter> counters_;
  std::vector<std::size_t> counter_of_;
  std::size_t threads_ = 1;
  bool chain_major_ = false;
  bool initial_population_ = true;
  std::chrono::steady_clock::time_point start_time_;
  const Rng root_;

  std::int64_t evaluations_ = 0;
  double best_ = kInfinity;
  Eigen::VectorXd best_x_;
  std::size_t best_origin_ = 0;
  Termination termination_ = Termination::kMaxIterations;

  std::vector<Candidate> pop_;
  std::vector<Rng> rngs_;
  Eigen::VectorXd proposal_;               // threads = 1: the proposal of the current step
  std::vector<Eigen::VectorXd> proposals_;  // threads > 1: each candidate's proposal of this step
  std::vector<double> values_;
  std::vector<char> evaluated_;
  PopulationResult out_;
};

}  // namespace

PopulationResult anneal(const Problem& problem, const std::vector<Eigen::VectorXd>& starts,
                        const AnnealingOptions& options, const SelectionCost& selection_cost) {
  return anneal(std::vector<const Problem*>(starts.size(), &problem), starts, options, selection_cost);
}

PopulationResult anneal(const std::vector<const Problem*>& problems, const std::vector<Eigen::VectorXd>& starts,
                        const AnnealingOptions& options, const SelectionCost& selection_cost) {
  check_problems(problems, starts);
  return Annealer(problems, starts, options, selection_cost).run();
}

}  // namespace basin::opt
