// src/cli/bench_summary.hpp — basin bench's summary.csv: one row per (optimiser, object, seed),
// written after each object and seed and read back by --resume. The columns are described in
// cmd_bench.cpp's header comment.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "basin/optimizers/result.hpp"

namespace basin::cli {

/// One run of basin bench: an optimiser on an object with one seed.
struct BenchRow {
  std::string optimizer, object;
  std::uint64_t seed = 0;
  std::int64_t evaluations = 0, gradient_evaluations = 0, budget = 0;
  double wall_s = 0, infer_s = 0, trial_s = 0;
  double best_nll = std::numeric_limits<double>::infinity(), objective_best = std::numeric_limits<double>::infinity();  ///< +inf: no grasp, no trace
  bool has_grasp = false, executed = false, success_lift = false, success_strict = false;
  std::int64_t evals_to_sa_final = -1;
  std::string grasp_type, reason;
  double displacement_m = std::numeric_limits<double>::infinity(), rotation_deg = std::numeric_limits<double>::infinity();
  double pad_rolling_m = 0, pad_spinning_m = 0;
  std::string selection = "per-type";  ///< older summaries have no column: all were per type
  std::vector<opt::TraceRow> trace;  ///< the run's merged trace (traces/), not in summary.csv
};


/// The summary's text: the header and one row per run, in order.
std::string bench_summary_csv(const std::vector<BenchRow>& rows);

/// The rows of a summary.csv basin bench wrote (older ones without the selection column are
/// read as per-type); the traces are not read back. Throws basin::FileError naming the file and
/// the field for a file that is not such a summary or a value that is not one.
std::vector<BenchRow> read_bench_summary(const std::string& path);

}  // namespace basin::cli
