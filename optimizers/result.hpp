// basin/optimizers/result.hpp — what every optimiser returns (Ceres' Summary, pagmo's log).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace basin::opt {

enum class Termination {
  kConverged,          ///< a tolerance was met (gradient, step, function change)
  kBudgetExhausted,    ///< the evaluation budget was spent
  kMaxIterations,      ///< the iteration (or step) limit was reached
  kTimeLimit,          ///< the wall-time limit was reached
  kNoProgress,         ///< the back end stopped without meeting a tolerance (e.g. roundoff)
  kFailure,            ///< the back end failed (invalid arguments, out of memory, ...)
};

const char* to_string(Termination t);

/// One row of an optimiser's trace: fixed shape, ready to plot.
struct TraceRow {
  std::int64_t iteration = 0;    ///< iteration or annealing step
  std::int64_t evaluations = 0;  ///< evaluations charged so far
  double best = 0.0;             ///< best cost seen so far
  double current = 0.0;          ///< cost of the current iterate (median over a population)
  double control = 0.0;          ///< temperature (annealing), step or gradient norm (others)
  double elapsed_s = 0.0;        ///< wall time since the start
};

struct Result {
  Termination termination = Termination::kFailure;
  std::string message;
  std::string optimizer;
  double initial_cost = 0.0;
  double final_cost = 0.0;          ///< cost at x (the best point evaluated)
  Eigen::VectorXd x;
  std::int64_t evaluations = 0;
  std::int64_t gradient_evaluations = 0;
  double wall_s = 0.0;
  std::vector<TraceRow> trace;
};

/// Trace as CSV: header `iteration,evaluations,best,current,control,elapsed_s`.
void write_trace_csv(std::ostream& out, const std::vector<TraceRow>& trace);

}  // namespace basin::opt
