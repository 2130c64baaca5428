// `basin bench` — optimisers compared on one objective: objects × seeds × optimisers.
//
//   basin bench --models DIR (--objects NAMES | --meshes DIR [--scale S])
//               [--optimizers sa,crs2,...] [--budget N] [--repetitions K] [--seed S]
//               [--seeds-per-type N] [--query-kernels K] [--steps N] [--collision-alpha A]
//               [--threads N] [--selection across-types|per-type] [--no-disturbances] [--no-trials] --out DIR
//
// Workload. Each object rests on the table at its rest pose (eval::place_object, placement 0)
// and is sensed ONCE by the default camera (objects::camera_looking_at, cloud::sense) with the
// stream Rng(S).split(kSenseStream).split(object index) — not eval's own per-object stream,
// which is internal to eval, so the cloud's sensor noise differs from `basin evaluate`'s
// placement 0. Then for every repetition k = 0..K−1 (seed s = S + k) and every optimiser,
// inference (infer::infer) with InferOptions::optimizer set to it and the stream
// Rng(s).split(object index): every optimiser sees the same cloud, the same query densities,
// the same seeds, the same selection steps and the same budget per grasp type (--budget; 0:
// what the annealing spends at this workload) — see infer/pipeline.hpp, step 4. The top grasp
// is executed in simulation (sim::run_trial, the trial protocol of `basin execute`) unless
// --no-trials.
// Selection. The default is the paper's --selection across-types, as in infer, evaluate and
// reproduce: one population of every type's candidates, which gets budget × types;
// `--selection per-type` runs one population per grasp type, each with the budget, as the
// shipped optimiser tables (paper/results/bench, bench-default) were made.
//
// Outputs (every file written atomically; summary.csv rewritten after each object and seed):
//   DIR/traces/OPT__OBJ__seedS.csv  iteration,evaluations,best,current,control,elapsed_s
//       (optimizers/result.hpp), the run's grasp types merged: `evaluations` is the total over
//       the types, their traces merged as if they advanced in lock step (ordered by each
//       type's own evaluations, ties by type); `best` the mean over the types of each type's
//       best −log L so far (the optimisers' objective, Eq. 21); `current` the same mean of
//       the types' latest `current`; `control` the row's own (temperature or stage);
//       `elapsed_s` the largest of the types' elapsed times (they run in parallel). Rows start
//       once every type that has a trace has one. Across types there is one search and one
//       trace (on the first type): its rows as they are, `best` the best over every type's
//       candidates. paper/scripts/plot-traces DIR plots them.
//   DIR/summary.csv  optimizer,object,seed,evaluations,wall_s,best_nll,success_lift,
//       success_strict,evals_to_sa_final,objective_best,gradient_evaluations,budget,infer_s,
//       trial_s,grasp_type,displacement_m,rotation_deg,reason,pad_rolling_m,pad_spinning_m,
//       selection
//       evaluations: likelihood evaluations over all types (one value+gradient = one);
//       wall_s: the search (seeds, optimisation, selection; infer's anneal_s); best_nll: −log‖L‖
//       (Eq. 24 with W) of the top grasp, the one executed; success_*: 1/0 (empty with
//       --no-trials or without a grasp); evals_to_sa_final: the first trace row whose best is
//       at or below the final best of the "sa" run of the same object and seed (empty if
//       never, or without an sa run); objective_best: the trace's final best; budget: per type;
//       pad_*: the trials' soft-pad friction (sim::WorldOptions; summaries written before the
//       pads existed lack the two columns and are not read by --resume); selection:
//       per-type or across-types (older summaries without the column are read as per-type,
//       which they all were).
// --resume keeps the rows of an existing DIR/summary.csv and runs only the (optimizer, object,
// seed) runs it lacks, so a long sweep can be stopped and continued (the streams depend only
// on the seed and the object's index in the list, not on what ran before). The kept rows must
// have this run's budget per type, pad friction and selection (else: one line naming the file
// and the value, exit 1).
// A table of medians over seeds (all objects pooled, then per object) is printed at the end.
// Progress goes to stderr. Unknown optimiser names: one line, exit 2.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "basin/cloud/sensor.hpp"
#include "basin/core/error.hpp"
#include "basin/core/csv.hpp"
#include "basin/core/io.hpp"
#include "basin/core/rng.hpp"
#include "basin/eval/experiment.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/learn/grasp_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/optimizers/population_search.hpp"
#include "basin/optimizers/result.hpp"
#include "basin/sim/trial.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {
namespace {

constexpr std::uint64_t kSenseStream = 0x62656e6368;  // "bench"
constexpr double kInf = std::numeric_limits<double>::infinity();

struct BenchOptions {
  std::string models;
  std::string objects;
  std::string meshes;
  objects::MeshImport import;
  std::string optimizers = "sa,crs2,isres,esch,direct,mlsl,ceres,sa+ceres";
  std::int64_t budget = 0;
  int repetitions = 5;
  std::uint64_t seed = 1;
  int seeds_per_type = infer::InferOptions{}.seeds;
  int query_kernels = 10000;
  int steps = 500;
  double collision_alpha = 100.0;
  int threads = 0;
  bool no_disturbances = false;
  PadFriction pad;
  bool no_trials = false;
  bool resume = false;
  std::string motor = "after-arrival";
  std::string selection = kDefaultSelection;
  std::string out;
};

struct Row {
  std::string optimizer, object;
  std::uint64_t seed = 0;
  std::int64_t evaluations = 0, gradient_evaluations = 0, budget = 0;
  double wall_s = 0, infer_s = 0, trial_s = 0;
  double best_nll = kInf, objective_best = kInf;
  bool has_grasp = false, executed = false, success_lift = false, success_strict = false;
  std::int64_t evals_to_sa_final = -1;
  std::string grasp_type, reason;
  double displacement_m = kInf, rotation_deg = kInf;
  double pad_rolling_m = 0, pad_spinning_m = 0;
  std::string selection = "per-type";
  std::vector<opt::TraceRow> trace;
};

/// The types' traces merged (see the header comment).
std::vector<opt::TraceRow> merged_trace(const infer::InferResult& r) {
  struct Event {
    std::int64_t evaluations;
    std::size_t type;
    const opt::TraceRow* row;
  };
  std::vector<Event> events;
  std::size_t n = 0;  // the types that have a trace (across types: the first alone)
  for (std::size_t t = 0; t < r.types.size(); ++t) {
    if (r.types[t].annealing.trace.empty()) continue;
    for (const opt::TraceRow& row : r.types[t].annealing.trace) events.push_back({row.evaluations, n, &row});
    ++n;
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.evaluations != b.evaluations ? a.evaluations < b.evaluations : a.type < b.type;
  });
  std::vector<std::int64_t> evaluations(n, 0);
  std::vector<double> best(n, kInf), current(n, kInf);
  std::vector<bool> seen(n, false);
  double elapsed = 0;
  std::vector<opt::TraceRow> out;
  for (const Event& e : events) {
    evaluations[e.type] = e.row->evaluations;
    best[e.type] = std::min(best[e.type], e.row->best);
    current[e.type] = e.row->current;
    seen[e.type] = true;
    elapsed = std::max(elapsed, e.row->elapsed_s);
    if (std::find(seen.begin(), seen.end(), false) != seen.end()) continue;
    opt::TraceRow m;
    m.iteration = static_cast<std::int64_t>(out.size());
    for (std::size_t t = 0; t < n; ++t) {
      m.evaluations += evaluations[t];
      m.best += best[t] / double(n);
      m.current += current[t] / double(n);
    }
    m.control = e.row->control;
    m.elapsed_s = elapsed;
    out.push_back(m);
  }
  return out;
}

std::string summary_csv(const std::vector<Row>& rows) {
  CsvWriter csv(
      "optimizer,object,seed,evaluations,wall_s,best_nll,success_lift,success_strict,evals_to_sa_final,objective_best,"
      "gradient_evaluations,budget,infer_s,trial_s,grasp_type,displacement_m,rotation_deg,reason,pad_rolling_m,"
      "pad_spinning_m,selection");
  for (const Row& r : rows) {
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

/// The rows of a summary.csv this command wrote (for --resume); traces are not read back.
std::vector<Row> read_summary(const std::string& path) {
  const std::string text = read_file(path);
  std::istringstream in(text);
  std::string line;
  const std::string header = summary_csv({});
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
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> f = csv_fields(line, path);
    if (f.size() != fields)
      throw FileError(path, "a row has " + std::to_string(f.size()) + " fields, expected " + std::to_string(fields) + ": '" + line + "'");
    Row r;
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

/// A file-name-safe object name: [A-Za-z0-9_.-], no "__" (the trace names' separator).
std::string safe_name(const std::string& name) {
  std::string s = std::filesystem::path(name).stem().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.' && c != '-') c = '_';
  std::string out;
  for (char c : s)
    if (!(c == '_' && !out.empty() && out.back() == '_')) out += c;
  return out.empty() ? "object" : out;
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void print_table(const std::vector<Row>& rows, const std::vector<std::string>& optimizers, const std::string& title,
                 const std::function<bool(const Row&)>& keep) {
  std::printf("%s\n", title.c_str());
  std::printf("  %-17s %5s %12s %9s %10s %10s %14s %9s %9s\n", "optimizer", "runs", "evaluations", "wall_s", "best_nll",
              "objective", "evals_to_sa", "lift", "strict");
  for (const std::string& o : optimizers) {
    std::vector<double> ev, wall, nll, obj, to_sa;
    int runs = 0, reached = 0, trials = 0, lift = 0, strict = 0;
    for (const Row& r : rows) {
      if (r.optimizer != o || !keep(r)) continue;
      ++runs;
      ev.push_back(double(r.evaluations));
      wall.push_back(r.wall_s);
      nll.push_back(r.has_grasp ? r.best_nll : std::nan(""));
      obj.push_back(std::isfinite(r.objective_best) ? r.objective_best : std::nan(""));
      if (r.evals_to_sa_final >= 0) {
        ++reached;
        to_sa.push_back(double(r.evals_to_sa_final));
      }
      if (r.executed) {
        ++trials;
        lift += r.success_lift;
        strict += r.success_strict;
      }
    }
    if (runs == 0) continue;
    char to_sa_text[64];
    if (to_sa.empty()) {
      std::snprintf(to_sa_text, sizeof to_sa_text, "- (0/%d)", runs);
    } else {
      std::snprintf(to_sa_text, sizeof to_sa_text, "%.0f (%d/%d)", median(to_sa), reached, runs);
    }
    char lift_text[32] = "-", strict_text[32] = "-";
    if (trials > 0) {
      std::snprintf(lift_text, sizeof lift_text, "%d/%d", lift, trials);
      std::snprintf(strict_text, sizeof strict_text, "%d/%d", strict, trials);
    }
    std::printf("  %-17s %5d %12.0f %9.2f %10.3f %10.3f %14s %9s %9s\n", o.c_str(), runs, median(ev), median(wall), median(nll),
                median(obj), to_sa_text, lift_text, strict_text);
  }
}

void run_bench(const BenchOptions& o) {
  if (o.objects.empty() == o.meshes.empty()) throw UsageError("bench: give exactly one of --objects NAMES or --meshes DIR");
  check_mesh_import_options(o.import, !o.meshes.empty(), "bench", "--meshes");
  if (o.repetitions < 1) throw UsageError("bench: --repetitions must be >= 1, got " + std::to_string(o.repetitions));
  if (o.budget < 0) throw UsageError("bench: --budget must be >= 0 (0: what the annealing spends), got " + std::to_string(o.budget));
  if (o.out.empty()) throw UsageError("bench: --out DIR is required");
  std::vector<std::string> optimizers;
  for (const std::string& name : split_list(o.optimizers)) {
    try {
      opt::search_method_from_name(name);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("bench: ") + e.what());
    }
    if (std::find(optimizers.begin(), optimizers.end(), name) != optimizers.end())
      throw UsageError("bench: optimizer '" + name + "' is listed twice");
    optimizers.push_back(name);
  }
  if (optimizers.empty()) throw UsageError("bench: --optimizers names no optimizer");

  std::vector<std::string> names, paths;
  if (!o.objects.empty()) {
    names = catalogue_selection(o.objects);
  } else {
    paths = mesh_files_in(o.meshes);
    names = paths;
  }

  infer::InferOptions options = workload_options(o.seeds_per_type, o.query_kernels, o.steps, o.threads, o.collision_alpha);
  options.top = 1;
  options.budget = o.budget;
  // Across types (the default) one population gets budget x types; per type each type's gets the budget.
  options.select_across_types = selection_across_types(o.selection);
  options.validate();
  sim::TrialOptions trial_options;
  trial_options.disturbances = !o.no_disturbances;
  apply_pad_options(o.pad, &trial_options);
  trial_options.record_interval = 0.0;
  trial_options.validate();

  const sim::MotorProfile motor = motor_profile_option(o.motor);
  const learn::GraspModels models = learn::load_models(models_file(o.models));
  const hand::HandModel hand = hand::HandModel::softhand();
  infer::check_models_match_hand(models, hand);

  const std::filesystem::path out_dir(o.out), traces_dir = out_dir / "traces";
  std::error_code ec;
  std::filesystem::create_directories(traces_dir, ec);
  if (ec) throw FileError(traces_dir.string(), "cannot create the folder: " + ec.message());
  const std::string summary_path = (out_dir / "summary.csv").string();

  const std::int64_t budget =
      o.budget > 0 ? o.budget
                   : opt::stage_plan(static_cast<std::size_t>(options.seeds), options.steps, options.selection_steps,
                                     options.selection_keep)
                         .annealing_total;
  std::vector<Row> rows;
  std::set<std::string> have;  // optimizer|object|seed of the kept rows
  auto key = [](const std::string& optimizer, const std::string& object, std::uint64_t seed) {
    return optimizer + "|" + object + "|" + std::to_string(seed);
  };
  if (o.resume && std::filesystem::exists(summary_path)) {
    rows = read_summary(summary_path);
    for (const Row& r : rows) {
      if (r.budget != budget)
        throw FileError(summary_path, "--resume: a row (" + r.optimizer + ", " + r.object + ", seed " + std::to_string(r.seed) +
                                          ") has budget " + std::to_string(r.budget) + ", this run's is " +
                                          std::to_string(budget) + "; use another --out");
      if (csv_number(r.pad_rolling_m) != csv_number(trial_options.world.pad_rolling_friction) ||
          csv_number(r.pad_spinning_m) != csv_number(trial_options.world.pad_spinning_friction))  // as written (%.6g)
        throw FileError(summary_path, "--resume: a row (" + r.optimizer + ", " + r.object + ", seed " + std::to_string(r.seed) +
                                          ") has pad friction " + csv_number(r.pad_rolling_m, "%.6g") + "/" + csv_number(r.pad_spinning_m, "%.6g") +
                                          " m, this run's is " + csv_number(trial_options.world.pad_rolling_friction, "%.6g") + "/" +
                                          csv_number(trial_options.world.pad_spinning_friction, "%.6g") + "; use another --out");
      if (r.selection != o.selection)
        throw FileError(summary_path, "--resume: a row (" + r.optimizer + ", " + r.object + ", seed " + std::to_string(r.seed) +
                                          ") has selection " + r.selection + ", this run's is " + o.selection + "; use another --out");
      have.insert(key(r.optimizer, r.object, r.seed));
    }
    std::fprintf(stderr, "bench: --resume: %zu runs kept from %s\n", rows.size(), summary_path.c_str());
  }
  const int total = static_cast<int>(names.size()) * o.repetitions * static_cast<int>(optimizers.size());
  int done = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const objects::Object object = paths.empty() ? objects::make_object(names[i], catalogue_options(o.pad)) : load_user_mesh(names[i], o.import, "bench");
    const std::string object_name = paths.empty() ? object.name : safe_name(names[i]);
    const objects::Object placed = eval::place_object(object, 0, o.seed);
    Rng sense_rng = Rng(o.seed).split(kSenseStream).split(i);
    const cloud::SensedCloud sensed =
        cloud::sense(objects::world_mesh(placed), objects::camera_looking_at(placed, cloud::CameraParams{}), sense_rng);
    std::fprintf(stderr, "bench: %s: %zu points, coverage %.3f\n", object_name.c_str(), sensed.cloud.points.size(), sensed.coverage);
    for (int k = 0; k < o.repetitions; ++k) {
      const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(k);
      std::vector<Row> group;
      for (const std::string& optimizer : optimizers) {
        if (have.count(key(optimizer, object_name, seed)) > 0) {
          ++done;
          continue;
        }
        Row row;
        row.pad_rolling_m = trial_options.world.pad_rolling_friction;
        row.pad_spinning_m = trial_options.world.pad_spinning_friction;
        row.selection = o.selection;
        row.optimizer = optimizer;
        row.object = object_name;
        row.seed = seed;
        infer::InferOptions io = options;
        io.optimizer = optimizer;
        Rng rng = Rng(seed).split(i);
        sim::Grasp grasp;
        try {
          const infer::InferResult result = infer::infer(models, sensed.cloud, hand, io, rng);
          for (const infer::TypeReport& t : result.types) {
            row.evaluations += t.annealing.evaluations;
            row.gradient_evaluations += t.annealing.gradient_evaluations;
          }
          row.budget = budget;
          row.wall_s = result.anneal_s;
          row.infer_s = result.total_s;
          row.trace = merged_trace(result);
          if (!row.trace.empty()) row.objective_best = row.trace.back().best;
          if (!result.grasps.empty()) {
            row.has_grasp = true;
            row.best_nll = result.grasps.front().cost;
            row.grasp_type = result.grasps.front().type;
            grasp = infer::to_grasp_plan(result, hand, object_name, motor).grasps.front();
          } else {
            row.reason = "no reachable grasp found";
          }
        } catch (const std::invalid_argument& e) {
          row.reason = std::string("planning failed: ") + e.what();
        }
        write_file_atomic((traces_dir / (optimizer + "__" + object_name + "__seed" + std::to_string(seed) + ".csv")).string(),
                          [&](std::ostream& out) { opt::write_trace_csv(out, row.trace); });
        if (row.has_grasp && !o.no_trials) {
          const auto t0 = std::chrono::steady_clock::now();
          try {
            const sim::TrialResult verdict = sim::run_trial(hand, placed, grasp, trial_options);
            row.executed = true;
            row.success_lift = verdict.success_lift;
            row.success_strict = verdict.success_strict;
            row.displacement_m = verdict.displacement_m;
            row.rotation_deg = verdict.rotation_deg;
            row.reason = verdict.reason;
          } catch (const std::invalid_argument& e) {
            row.reason = std::string("trial failed: ") + e.what();
          }
          row.trial_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        ++done;
        std::fprintf(stderr, "bench: [%d/%d] %s seed %llu %s: %lld evaluations, %.2f s, best -log L %s, lift %s (trial %.1f s)\n",
                     done, total, object_name.c_str(), static_cast<unsigned long long>(seed), optimizer.c_str(),
                     static_cast<long long>(row.evaluations), row.wall_s, row.has_grasp ? csv_number(row.best_nll, "%.3f").c_str() : "-",
                     row.executed ? (row.success_lift ? "yes" : "no") : "-", row.trial_s);
        group.push_back(std::move(row));
      }
      // Evaluations to reach the annealing's final best, same object and seed (the sa run of
      // this group, or a kept one).
      auto is_sa = [&](const Row& r) { return r.optimizer == "sa" && r.object == object_name && r.seed == seed; };
      const Row* sa = nullptr;
      if (auto it = std::find_if(group.begin(), group.end(), is_sa); it != group.end()) sa = &*it;
      if (auto it = std::find_if(rows.begin(), rows.end(), is_sa); sa == nullptr && it != rows.end()) sa = &*it;
      if (sa != nullptr && std::isfinite(sa->objective_best)) {
        const double target = sa->objective_best + 1e-9 * std::max(1.0, std::abs(sa->objective_best));
        for (Row& r : group)
          for (const opt::TraceRow& t : r.trace)
            if (t.best <= target) {
              r.evals_to_sa_final = t.evaluations;
              break;
            }
      }
      if (group.empty()) continue;
      for (Row& r : group) {
        r.trace.clear();
        rows.push_back(std::move(r));
      }
      write_file_atomic(summary_path, summary_csv(rows));
    }
  }

  std::printf("wrote %s: %zu runs (%zu objects x %d seeds x %zu optimizers); traces in %s\n", summary_path.c_str(), rows.size(),
              names.size(), o.repetitions, optimizers.size(), traces_dir.string().c_str());
  std::printf("medians over runs; evals_to_sa: median evaluations to reach the sa run's final best (runs that did); "
              "lift/strict: successes/trials\n");
  print_table(rows, optimizers, "all objects:", [](const Row&) { return true; });
  if (names.size() > 1) {
    std::set<std::string> seen;
    for (const Row& r : rows) {
      if (!seen.insert(r.object).second) continue;
      const std::string obj = r.object;
      print_table(rows, optimizers, obj + ":", [obj](const Row& x) { return x.object == obj; });
    }
  }
  std::fflush(stdout);
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto opts = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand("bench", "optimisers compared on the grasp likelihood: objects x seeds x optimisers");
  const std::string known = optimizer_names();
  sub->footer(
      "Each object is sensed once; for every seed and optimiser, grasps are inferred with the same cloud,\n"
      "query densities, seeds, selection steps and budget per grasp type (infer/pipeline.hpp, step 4), and the\n"
      "top grasp is executed in simulation. Writes OUT/traces/OPT__OBJ__seedS.csv (plot with\n"
      "paper/scripts/plot-traces OUT) and OUT/summary.csv, and prints medians over seeds per optimiser.\n"
      "Optimizers: " + known + ".\n"
      "Examples:\n"
      "  basin bench --models models --objects test --repetitions 5 --out bench\n"
      "  basin bench --models models --objects mug_round,jug,cup --optimizers sa,ceres,sa+ceres --repetitions 2 \\\n"
      "              --seeds-per-type 1000 --query-kernels 2000 --no-disturbances --out bench-small\n"
      "  basin bench --models models --meshes scans/ --scale 0.001 --optimizers sa,crs2 --budget 50000 --out bench-scans");
  sub->add_option("--models", opts->models, "folder holding models.json (or the file itself)")->required();
  sub->add_option("--objects", opts->objects, "catalogue names, comma separated, or train | test | extra | dev | validation | all");
  sub->add_option("--meshes", opts->meshes, "a folder of meshes (.obj, .stl, .ply), metres after --scale, up along --up (default +z)");
  add_mesh_import_options(sub, &opts->import, "--meshes");
  sub->add_option("--optimizers", opts->optimizers, "comma separated: " + known)->capture_default_str();
  sub->add_option("--budget", opts->budget,
                  "likelihood evaluations per grasp type (across types the one population gets budget x types); 0: "
                  "what the annealing spends")
      ->capture_default_str();
  sub->add_option("--repetitions", opts->repetitions, "repetitions K, with seeds S, S+1, ..., S+K-1")->capture_default_str();
  sub->add_option("--seed", opts->seed, "first seed (sensing uses it too)")->capture_default_str();
  sub->add_option("--seeds-per-type", opts->seeds_per_type, "initial candidates per grasp type")->capture_default_str();
  sub->add_option("--query-kernels", opts->query_kernels, "kernels per query density (K_Q)")->capture_default_str();
  sub->add_option("--steps", opts->steps, "annealing steps (the strategy's schedule for every optimiser)")->capture_default_str();
  sub->add_option("--collision-alpha", opts->collision_alpha, "collision expert: cost exp(alpha * depth) - 1, alpha in 1/m")
      ->capture_default_str();
  sub->add_option("--threads", opts->threads, "inference threads, 0: one per grasp type")->capture_default_str();
  sub->add_flag("--no-disturbances", opts->no_disturbances, "trials: lift test only");
  add_pad_options(sub, &opts->pad);
  sub->add_flag("--no-trials", opts->no_trials, "do not execute the grasps (success columns empty)");
  sub->add_option("--motor", opts->motor,
                  "how the motor signal is executed: after-arrival (hold the hand open until the wrist arrives, then close; basin's default) or recorded (the warped demonstration's signal, as in the paper)")
      ->capture_default_str();
  add_selection_option(sub, &opts->selection);
  sub->add_flag("--resume", opts->resume, "keep OUT/summary.csv's rows and run only the missing ones");
  sub->add_option("--out", opts->out, "output folder")->required();
  sub->callback([opts] { run_bench(*opts); });
}

}  // namespace basin::cli
