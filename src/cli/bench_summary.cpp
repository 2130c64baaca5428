// basin bench's summary.csv (bench_summary.hpp).
#include "bench_summary.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "basin/core/csv.hpp"
#include "basin/core/error.hpp"
#include "basin/core/io.hpp"

namespace basin::cli {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One line of a CSV file split into fields (RFC 4180 quoting; no newlines inside fields).
std::vector<std::string> csv_fields(const std::string& line, const std::string& path) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"' && out.back().empty()) {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  if (quoted) throw FileError(path, "unterminated quoted field in '" + line + "'");
  return out;
}

}  // namespace

std::string bench_summary_csv(const std::vector<BenchRow>& rows) {
  CsvWriter csv(
      "optimizer,object,seed,evaluations,wall_s,best_nll,success_lift,success_strict,evals_to_sa_final,objective_best,"
      "gradient_evaluations,budget,infer_s,trial_s,grasp_type,displacement_m,rotation_deg,reason,pad_rolling_m,"
      "pad_spinning_m,selection");
  for (const BenchRow& r : rows) {
    const bool trial = r.executed;
    csv.text(r.optimizer).text(r.object).integer(r.seed).integer(r.evaluations).number(r.wall_s, "%.4f");
    csv.number_if(r.has_grasp, r.best_nll, "%.9g").flag_if(trial, r.success_lift).flag_if(trial, r.success_strict);
    csv.integer_if(r.evals_to_sa_final >= 0, r.evals_to_sa_final).number(r.objective_best, "%.9g");
    csv.integer(r.gradient_evaluations).integer(r.budget).number(r.infer_s, "%.4f").number_if(trial, r.trial_s, "%.3f");
    csv.text(r.grasp_type).number_if(trial, r.displacement_m).number_if(trial, r.rotation_deg).text(r.reason);
    csv.number(r.pad_rolling_m, "%.6g").number(r.pad_spinning_m, "%.6g").text(r.selection).end_row();
  }
  return csv.str();
}

std::vector<BenchRow> read_bench_summary(const std::string& path) {
  const std::string text = read_file(path);
  std::istringstream in(text);
  std::string line;
  const std::string header = bench_summary_csv({});
  // Older summaries lack the last column (selection); those runs were all per type.
  const std::string per_type_header = header.substr(0, header.size() - std::string(",selection\n").size()) + "\n";
  if (!std::getline(in, line) || (line + "\n" != header && line + "\n" != per_type_header))
    throw FileError(path, "not a basin bench summary (header '" + line.substr(0, 80) + "')");
  const std::size_t fields = line + "\n" == header ? 21 : 20;
  auto real = [&](const std::string& v, const char* key, double empty) {
    if (v.empty()) return empty;
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.size() || !std::isfinite(x)) throw FileError(path, std::string(key) + " = '" + v + "' is not a finite number");
    return x;
  };
  auto integer = [&](const std::string& v, const char* key, std::int64_t empty) {
    const double x = real(v, key, double(empty));
    if (x != std::floor(x) || std::abs(x) > 9e15) throw FileError(path, std::string(key) + " = '" + v + "' is not an integer");
    return static_cast<std::int64_t>(x);
  };
  std::vector<BenchRow> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> f = csv_fields(line, path);
    if (f.size() != fields)
      throw FileError(path, "a row has " + std::to_string(f.size()) + " fields, expected " + std::to_string(fields) + ": '" + line + "'");
    BenchRow r;
    r.optimizer = f[0];
    r.object = f[1];
    const std::int64_t seed = integer(f[2], "seed", -1);
    if (seed < 0) throw FileError(path, "seed = '" + f[2] + "' is not a seed");
    r.seed = static_cast<std::uint64_t>(seed);
    r.evaluations = integer(f[3], "evaluations", 0);
    r.wall_s = real(f[4], "wall_s", 0);
    r.has_grasp = !f[5].empty();
    r.best_nll = real(f[5], "best_nll", kInf);
    r.executed = !f[6].empty();
    r.success_lift = integer(f[6], "success_lift", 0) != 0;
    r.success_strict = integer(f[7], "success_strict", 0) != 0;
    r.evals_to_sa_final = integer(f[8], "evals_to_sa_final", -1);
    r.objective_best = real(f[9], "objective_best", kInf);
    r.gradient_evaluations = integer(f[10], "gradient_evaluations", 0);
    r.budget = integer(f[11], "budget", 0);
    r.infer_s = real(f[12], "infer_s", 0);
    r.trial_s = real(f[13], "trial_s", 0);
    r.grasp_type = f[14];
    r.displacement_m = real(f[15], "displacement_m", kInf);
    r.rotation_deg = real(f[16], "rotation_deg", kInf);
    r.reason = f[17];
    r.pad_rolling_m = real(f[18], "pad_rolling_m", 0);
    r.pad_spinning_m = real(f[19], "pad_spinning_m", 0);
    r.selection = fields == 21 ? f[20] : "per-type";
    if (r.selection != "per-type" && r.selection != "across-types")
      throw FileError(path, "selection = '" + r.selection + "' is not per-type or across-types");
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace basin::cli
