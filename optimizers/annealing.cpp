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

}  // namespace

PopulationResult anneal(const Problem& problem, const std::vector<Eigen::VectorXd>& starts,
                        const AnnealingOptions& options, const SelectionCost& selection_cost) {
  return anneal(std::vector<const Problem*>(starts.size(), &problem), starts, options, selection_cost);
}

PopulationResult anneal(const std::vector<const Problem*>& problems, const std::vector<Eigen::VectorXd>& starts,
                        const AnnealingOptions& options, const SelectionCost& selection_cost) {
  if (starts.empty()) throw std::invalid_argument("annealing: no starting points");
  if (problems.size() != starts.size())
    throw std::invalid_argument("annealing: " + std::to_string(problems.size()) + " problems for " +
                                std::to_string(starts.size()) + " starts");
  for (const Problem* p : problems)
    if (!p) throw std::invalid_argument("annealing: null problem");
  const int n = problems[0]->dimension();
  options.validate(n);
  // One counter per distinct problem (unlimited), and the budget over their total.
  std::vector<EvaluationCounter> counters;
  std::vector<std::size_t> counter_of(problems.size());
  {
    std::vector<const Problem*> distinct;
    std::unordered_map<const Problem*, std::size_t> index_of;
    for (std::size_t i = 0; i < problems.size(); ++i) {
      if (problems[i]->dimension() != n) throw std::invalid_argument("annealing: problems of different dimensions");
      const auto [it, inserted] = index_of.emplace(problems[i], distinct.size());
      counter_of[i] = it->second;
      if (inserted) distinct.push_back(problems[i]);
    }
    counters.reserve(distinct.size());
    for (const Problem* p : distinct) counters.emplace_back(*p, 0);
  }
  // Parallel only where it cannot change the result: one problem (and counter) per
  // candidate, and no budget that the evaluation order would decide.
  const std::size_t threads =
      options.threads > 1 && options.max_evaluations <= 0 && counters.size() == problems.size()
          ? static_cast<std::size_t>(options.threads) : 1;
  constexpr std::size_t kChunk = 32;  // candidates per job
  // The schedule order (a hint) applies while the population is the starts, in their order.
  const std::vector<std::size_t>& order = options.schedule_order;
  if (!order.empty()) {
    std::vector<char> seen(starts.size(), 0);
    if (order.size() != starts.size())
      throw std::invalid_argument("annealing: schedule_order has " + std::to_string(order.size()) + " entries for " +
                                  std::to_string(starts.size()) + " starts");
    for (std::size_t i : order) {
      if (i >= starts.size() || seen[i]) throw std::invalid_argument("annealing: schedule_order is not a permutation of the starts");
      seen[i] = 1;
    }
  }
  bool initial_population = true;
  auto for_chunks = [&](std::size_t count, const std::function<void(std::size_t)>& job) {
    const bool reorder = initial_population && !order.empty() && count == order.size();
    parallel_for((count + kChunk - 1) / kChunk, threads, [&](std::size_t c) {
      for (std::size_t i = c * kChunk; i < std::min(count, (c + 1) * kChunk); ++i) job(reorder ? order[i] : i);
    });
  };
  const std::int64_t budget = options.max_evaluations;
  std::int64_t evaluations = 0;
  double best = kInfinity;
  Eigen::VectorXd best_x;
  std::size_t best_origin = 0;
  const auto start_time = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count(); };
  auto exhausted = [&] { return budget > 0 && evaluations >= budget; };
  // The best point so far, updated in evaluation order.
  auto note = [&](std::size_t origin, const Eigen::VectorXd& x, double f) {
    ++evaluations;
    if (f < best || best_x.size() == 0) {
      if (f < best) best = f;
      best_x = x;
      best_origin = origin;
    }
  };
  auto evaluate = [&](std::size_t origin, const Eigen::VectorXd& x) {
    const double f = counters[counter_of[origin]].value(x);
    note(origin, x, f);
    return f;
  };
  const Rng root(options.seed);

  PopulationResult out;
  Result& res = out.summary;
  res.optimizer = "sa";

  std::vector<Candidate> pop;
  std::vector<Rng> rngs;
  pop.reserve(starts.size());
  rngs.reserve(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) {
    if (starts[i].size() != n)
      throw std::invalid_argument("annealing: start " + std::to_string(i) + " has size " + std::to_string(starts[i].size()));
  }
  if (threads > 1) {
    pop.resize(starts.size());
    for_chunks(starts.size(), [&](std::size_t i) {
      pop[i] = Candidate{problems[i]->bounds().clamp(starts[i]), kInfinity, i};
      pop[i].cost = counters[counter_of[i]].value(pop[i].x);
    });
    for (std::size_t i = 0; i < starts.size(); ++i) {
      note(i, pop[i].x, pop[i].cost);
      rngs.push_back(root.split(i));
    }
  } else {
    for (std::size_t i = 0; i < starts.size() && !exhausted(); ++i) {
      Candidate c{problems[i]->bounds().clamp(starts[i]), kInfinity, i};
      c.cost = evaluate(i, c.x);
      pop.push_back(std::move(c));
      rngs.push_back(root.split(i));
    }
  }
  res.initial_cost = best;
  res.trace.push_back({0, evaluations, best, median_cost(pop), options.temperature_start, elapsed()});

  Termination termination = Termination::kMaxIterations;
  Eigen::VectorXd proposal(n);
  std::vector<Eigen::VectorXd> proposals;  // threads > 1: each candidate's proposal of this step
  std::vector<double> values;
  std::vector<char> evaluated;
  auto temperature = [&](int k) {
    return options.steps == 1 ? options.temperature_start
                              : options.temperature_start + (options.temperature_end - options.temperature_start) *
                                                                (k - 1) / double(options.steps - 1);
  };
  auto is_selection = [&](int k) {
    return std::find(options.selection_steps.begin(), options.selection_steps.end(), k) != options.selection_steps.end();
  };
  // One Metropolis step at temperature t; returns whether the proposal was evaluated (false:
  // the feasibility constraint refused it).
  auto metropolis = [&](Candidate& c, Rng& rng, double t, Eigen::VectorXd& x, double* f_out, bool serial) -> bool {
    for (int d = 0; d < n; ++d) x[d] = c.x[d] + t * options.step_scale[d] * rng.normal();
    x = problems[c.origin]->bounds().clamp(x);
    const double u = rng.uniform();  // drawn every step so streams stay aligned
    if (options.feasible && !options.feasible(c.origin, x)) return false;
    const double f = serial ? evaluate(c.origin, x) : counters[counter_of[c.origin]].value(x);
    *f_out = f;
    if (f <= c.cost || (std::isfinite(f) && u < std::exp(-(f - c.cost) / t))) {
      c.x = x;
      c.cost = f;
    }
    return true;
  };
  auto select = [&]() {
    std::vector<std::pair<double, std::size_t>> ranked;
    ranked.resize(pop.size());
    for_chunks(pop.size(), [&](std::size_t i) {
      ranked[i] = {selection_cost ? selection_cost(pop[i].origin, pop[i].x, pop[i].cost) : pop[i].cost, i};
    });
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    const std::size_t keep = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(options.selection_keep * pop.size())));
    std::vector<Candidate> kept;
    std::vector<Rng> kept_rngs;
    for (std::size_t j = 0; j < keep && j < ranked.size(); ++j) {
      kept.push_back(pop[ranked[j].second]);
      kept_rngs.push_back(rngs[ranked[j].second]);
    }
    pop = std::move(kept);
    rngs = std::move(kept_rngs);
    initial_population = false;
  };
  // Chain by chain: with one counter per candidate and no budget, the candidates' chains do
  // not interact between two selection steps, so each runs all the steps of a stage in a row
  // (its likelihood's data stay in cache) and the notes, trace rows and medians are replayed
  // afterwards in the lock-step order: the same result, bit for bit, as step by step.
  const bool chain_major = options.max_evaluations <= 0 && counters.size() == problems.size();
  struct Record {
    int step;
    Eigen::VectorXd x;
  };
  for (int k = 1; k <= options.steps;) {
    int last = k;  // the stage: steps k..last, last a selection step or the final step
    while (last < options.steps && !is_selection(last)) ++last;
    if (chain_major) {
      const std::size_t m = pop.size(), len = static_cast<std::size_t>(last - k + 1);
      std::vector<double> f_of(m * len), cost_after(m * len);
      std::vector<char> done(m * len);
      std::vector<std::vector<Record>> records(m);  // proposals better than every earlier one of the chain
      for_chunks(m, [&](std::size_t i) {
        Eigen::VectorXd x(n);
        double chain_best = kInfinity;
        for (std::size_t s = 0; s < len; ++s) {
          const int step = k + static_cast<int>(s);
          double f = 0.0;
          done[i * len + s] = metropolis(pop[i], rngs[i], temperature(step), x, &f, false);
          f_of[i * len + s] = f;
          cost_after[i * len + s] = pop[i].cost;
          if (done[i * len + s] && f < chain_best) {
            chain_best = f;
            records[i].push_back({step, x});
          }
        }
      });
      std::vector<std::size_t> next_record(m, 0);
      std::vector<double> costs(m);
      for (std::size_t s = 0; s < len; ++s) {
        const int step = k + static_cast<int>(s);
        for (std::size_t i = 0; i < m; ++i) {
          if (!done[i * len + s]) continue;
          const double f = f_of[i * len + s];
          ++evaluations;
          // A new best must beat every earlier proposal of its chain: it is a record.
          while (next_record[i] < records[i].size() && records[i][next_record[i]].step < step) ++next_record[i];
          if (f < best) {
            best = f;
            best_x = records[i][next_record[i]].x;
            best_origin = pop[i].origin;
          }
        }
        if (step == last && is_selection(step)) select();
        if (step == last && is_selection(step)) {
          res.trace.push_back({step, evaluations, best, median_cost(pop), temperature(step), elapsed()});
        } else {
          for (std::size_t i = 0; i < m; ++i) costs[i] = cost_after[i * len + s];
          const std::size_t mid = m / 2;
          std::nth_element(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(mid), costs.end());
          res.trace.push_back({step, evaluations, best, m == 0 ? kInfinity : costs[mid], temperature(step), elapsed()});
        }
      }
      k = last + 1;
      continue;
    }
    // Step by step (a budget, or candidates sharing a problem's counter).
    for (; k <= last; ++k) {
      const double t = temperature(k);
      if (threads > 1) {
        proposals.resize(pop.size());
        values.resize(pop.size());
        evaluated.resize(pop.size());
        for_chunks(pop.size(), [&](std::size_t i) {
          proposals[i].resize(n);
          evaluated[i] = metropolis(pop[i], rngs[i], t, proposals[i], &values[i], false);
        });
        for (std::size_t i = 0; i < pop.size(); ++i)
          if (evaluated[i]) note(pop[i].origin, proposals[i], values[i]);
      } else {
        for (std::size_t i = 0; i < pop.size(); ++i) {
          if (exhausted()) break;
          double f = 0.0;
          metropolis(pop[i], rngs[i], t, proposal, &f, true);
        }
      }
      if (is_selection(k)) select();
      res.trace.push_back({k, evaluations, best, median_cost(pop), t, elapsed()});
      if (exhausted()) {
        termination = Termination::kBudgetExhausted;
        break;
      }
    }
    if (termination == Termination::kBudgetExhausted) break;
  }

  std::stable_sort(pop.begin(), pop.end(), [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
  res.termination = termination;
  res.message = termination == Termination::kBudgetExhausted ? "evaluation budget spent" : "all annealing steps done";
  res.x = best_x;
  res.final_cost = best;
  res.evaluations = evaluations;
  res.wall_s = elapsed();
  out.best_origin = best_origin;
  out.population = std::move(pop);
  return out;
}

}  // namespace basin::opt
