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
#include <memory>
#include <optional>
#include <set>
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
#include "bench_summary.hpp"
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

void print_table(const std::vector<BenchRow>& rows, const std::vector<std::string>& optimizers, const std::string& title,
                 const std::function<bool(const BenchRow&)>& keep) {
  std::printf("%s\n", title.c_str());
  std::printf("  %-17s %5s %12s %9s %10s %10s %14s %9s %9s\n", "optimizer", "runs", "evaluations", "wall_s", "best_nll",
              "objective", "evals_to_sa", "lift", "strict");
  for (const std::string& o : optimizers) {
    std::vector<double> ev, wall, nll, obj, to_sa;
    int runs = 0, reached = 0, trials = 0, lift = 0, strict = 0;
    for (const BenchRow& r : rows) {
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

/// --optimizers as a list, each a known optimiser listed once (UsageError otherwise).
std::vector<std::string> optimizer_list(const std::string& list) {
  std::vector<std::string> optimizers;
  for (const std::string& name : split_list(list)) {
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
  return optimizers;
}

/// What every run of one bench shares: the models, the hand, the inference and trial options,
/// the budget per type its rows record, and where the traces go.
struct Workload {
  std::vector<std::string> optimizers;
  std::vector<std::string> names, paths;  // catalogue names, or mesh files (then names = paths)
  infer::InferOptions infer;
  sim::TrialOptions trial;
  formats::MotorProfile motor = formats::MotorProfile::kCloseAfterArrival;
  learn::GraspModels models;
  hand::HandModel hand = hand::HandModel::softhand();
  std::int64_t budget = 0;
  std::filesystem::path traces;
  std::string summary;  // OUT/summary.csv
};

/// The workload of the flags, every flag checked before any file is read (UsageError naming it).
Workload prepare(const BenchOptions& o) {
  if (o.objects.empty() == o.meshes.empty()) throw UsageError("bench: give exactly one of --objects NAMES or --meshes DIR");
  check_mesh_import_options(o.import, !o.meshes.empty(), "bench", "--meshes");
  if (o.repetitions < 1) throw UsageError("bench: --repetitions must be >= 1, got " + std::to_string(o.repetitions));
  if (o.budget < 0) throw UsageError("bench: --budget must be >= 0 (0: what the annealing spends), got " + std::to_string(o.budget));
  if (o.out.empty()) throw UsageError("bench: --out DIR is required");
  Workload w;
  w.optimizers = optimizer_list(o.optimizers);
  if (!o.objects.empty()) {
    w.names = catalogue_selection(o.objects);
  } else {
    w.paths = mesh_files_in(o.meshes);
    w.names = w.paths;
  }
  w.infer = workload_options(o.seeds_per_type, o.query_kernels, o.steps, o.threads, o.collision_alpha);
  w.infer.top = 1;
  w.infer.budget = o.budget;
  // Across types (the default) one population gets budget x types; per type each type's gets the budget.
  w.infer.select_across_types = selection_across_types(o.selection);
  w.infer.validate();
  w.trial.disturbances = !o.no_disturbances;
  apply_pad_options(o.pad, &w.trial);
  w.trial.record_interval = 0.0;
  w.trial.validate();
  w.motor = motor_profile_option(o.motor);
  w.models = learn::load_models(models_file(o.models));
  infer::check_models_match_hand(w.models, w.hand);
  w.budget = o.budget > 0 ? o.budget
                          : opt::stage_plan(static_cast<std::size_t>(w.infer.seeds), w.infer.steps,
                                            w.infer.selection_steps, w.infer.selection_keep)
                                .annealing_total;
  const std::filesystem::path out_dir(o.out);
  w.traces = out_dir / "traces";
  std::error_code ec;
  std::filesystem::create_directories(w.traces, ec);
  if (ec) throw FileError(w.traces.string(), "cannot create the folder: " + ec.message());
  w.summary = (out_dir / "summary.csv").string();
  return w;
}

std::string run_key(const std::string& optimizer, const std::string& object, std::uint64_t seed) {
  return optimizer + "|" + object + "|" + std::to_string(seed);
}

/// --resume: the rows of an existing summary, each of this run's budget per type, pad friction
/// and selection (else a FileError naming the file and the value).
std::vector<BenchRow> kept_rows(const BenchOptions& o, const Workload& w) {
  if (!o.resume || !std::filesystem::exists(w.summary)) return {};
  std::vector<BenchRow> rows = read_bench_summary(w.summary);
  const sim::WorldOptions& world = w.trial.world;
  for (const BenchRow& r : rows) {
    const std::string row = "--resume: a row (" + r.optimizer + ", " + r.object + ", seed " + std::to_string(r.seed) + ")";
    if (r.budget != w.budget)
      throw FileError(w.summary, row + " has budget " + std::to_string(r.budget) + ", this run's is " +
                                     std::to_string(w.budget) + "; use another --out");
    if (csv_number(r.pad_rolling_m) != csv_number(world.pad_rolling_friction) ||
        csv_number(r.pad_spinning_m) != csv_number(world.pad_spinning_friction))  // as written (%.6g)
      throw FileError(w.summary, row + " has pad friction " + csv_number(r.pad_rolling_m, "%.6g") + "/" +
                                     csv_number(r.pad_spinning_m, "%.6g") + " m, this run's is " +
                                     csv_number(world.pad_rolling_friction, "%.6g") + "/" +
                                     csv_number(world.pad_spinning_friction, "%.6g") + "; use another --out");
    if (r.selection != o.selection)
      throw FileError(w.summary, row + " has selection " + r.selection + ", this run's is " + o.selection + "; use another --out");
  }
  std::fprintf(stderr, "bench: --resume: %zu runs kept from %s\n", rows.size(), w.summary.c_str());
  return rows;
}

/// One object on the table at its rest pose and its one view.
struct Scene {
  std::string name;  // the catalogue's name, or the mesh file's (safe_name)
  objects::Object placed;
  cloud::SensedCloud sensed;
};

Scene sense_object(const BenchOptions& o, const Workload& w, std::size_t i) {
  const objects::Object object = w.paths.empty() ? named_object(w.names[i], o.pad, "bench")
                                                 : load_user_mesh(w.names[i], o.import, "bench");
  Scene s{w.paths.empty() ? object.name : safe_name(w.names[i]), eval::place_object(object, 0, o.seed), {}};
  Rng sense_rng = Rng(o.seed).split(kSenseStream).split(i);
  s.sensed = cloud::sense(objects::world_mesh(s.placed), objects::camera_looking_at(s.placed, cloud::CameraParams{}), sense_rng);
  std::fprintf(stderr, "bench: %s: %zu points, coverage %.3f\n", s.name.c_str(), s.sensed.cloud.points.size(),
               s.sensed.coverage);
  return s;
}

/// Inference with `optimizer` on the object's cloud (stream Rng(seed).split(index)) into `row`;
/// the top grasp's plan, if any.
std::optional<formats::Grasp> infer_row(const Workload& w, const Scene& s, std::size_t index, BenchRow* row) {
  infer::InferOptions io = w.infer;
  io.optimizer = row->optimizer;
  Rng rng = Rng(row->seed).split(index);
  try {
    const infer::InferResult result = infer::infer(w.models, s.sensed.cloud, w.hand, io, rng);
    for (const infer::TypeReport& t : result.types) {
      row->evaluations += t.annealing.evaluations;
      row->gradient_evaluations += t.annealing.gradient_evaluations;
    }
    row->budget = w.budget;
    row->wall_s = result.anneal_s;
    row->infer_s = result.total_s;
    row->trace = merged_trace(result);
    if (!row->trace.empty()) row->objective_best = row->trace.back().best;
    if (result.grasps.empty()) {
      row->reason = "no reachable grasp found";
      return std::nullopt;
    }
    row->has_grasp = true;
    row->best_nll = result.grasps.front().cost;
    row->grasp_type = result.grasps.front().type;
    return infer::to_grasp_plan(result, w.hand, s.name, w.motor).grasps.front();
  } catch (const std::invalid_argument& e) {
    row->reason = std::string("planning failed: ") + e.what();
    return std::nullopt;
  }
}

/// The top grasp executed on the placed object (sim::run_trial) into `row`.
void execute_row(const Workload& w, const Scene& s, const formats::Grasp& grasp, BenchRow* row) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const sim::TrialResult verdict = sim::run_trial(w.hand, s.placed, grasp, w.trial);
    row->executed = true;
    row->success_lift = verdict.success_lift;
    row->success_strict = verdict.success_strict;
    row->displacement_m = verdict.displacement_m;
    row->rotation_deg = verdict.rotation_deg;
    row->reason = verdict.reason;
  } catch (const std::invalid_argument& e) {
    row->reason = std::string("trial failed: ") + e.what();
  }
  row->trial_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// One run: inference with `optimizer`, its trace written, the top grasp executed (unless --no-trials).
BenchRow run_one(const BenchOptions& o, const Workload& w, const Scene& s, std::size_t index, const std::string& optimizer,
                 std::uint64_t seed) {
  BenchRow row;
  row.pad_rolling_m = w.trial.world.pad_rolling_friction;
  row.pad_spinning_m = w.trial.world.pad_spinning_friction;
  row.selection = o.selection;
  row.optimizer = optimizer;
  row.object = s.name;
  row.seed = seed;
  const std::optional<formats::Grasp> grasp = infer_row(w, s, index, &row);
  write_file_atomic((w.traces / (optimizer + "__" + s.name + "__seed" + std::to_string(seed) + ".csv")).string(),
                    [&](std::ostream& out) { opt::write_trace_csv(out, row.trace); });
  if (grasp && !o.no_trials) execute_row(w, s, *grasp, &row);
  return row;
}

/// Evaluations to reach the annealing's final best, same object and seed (the sa run of the
/// group, or a kept one): each of the group's rows' first trace row at or below it.
void mark_evals_to_sa(const std::vector<BenchRow>& kept, const std::string& object, std::uint64_t seed,
                      std::vector<BenchRow>* group) {
  auto is_sa = [&](const BenchRow& r) { return r.optimizer == "sa" && r.object == object && r.seed == seed; };
  const BenchRow* sa = nullptr;
  if (auto it = std::find_if(group->begin(), group->end(), is_sa); it != group->end()) sa = &*it;
  if (auto it = std::find_if(kept.begin(), kept.end(), is_sa); sa == nullptr && it != kept.end()) sa = &*it;
  if (sa == nullptr || !std::isfinite(sa->objective_best)) return;
  const double target = sa->objective_best + 1e-9 * std::max(1.0, std::abs(sa->objective_best));
  for (BenchRow& r : *group)
    for (const opt::TraceRow& t : r.trace)
      if (t.best <= target) {
        r.evals_to_sa_final = t.evaluations;
        break;
      }
}

void print_tables(const std::vector<BenchRow>& rows, const Workload& w, int repetitions) {
  std::printf("wrote %s: %zu runs (%zu objects x %d seeds x %zu optimizers); traces in %s\n", w.summary.c_str(),
              rows.size(), w.names.size(), repetitions, w.optimizers.size(), w.traces.string().c_str());
  std::printf("medians over runs; evals_to_sa: median evaluations to reach the sa run's final best (runs that did); "
              "lift/strict: successes/trials\n");
  print_table(rows, w.optimizers, "all objects:", [](const BenchRow&) { return true; });
  if (w.names.size() > 1) {
    std::set<std::string> seen;
    for (const BenchRow& r : rows) {
      if (!seen.insert(r.object).second) continue;
      const std::string obj = r.object;
      print_table(rows, w.optimizers, obj + ":", [obj](const BenchRow& x) { return x.object == obj; });
    }
  }
  std::fflush(stdout);
}

void run_bench(const BenchOptions& o) {
  const Workload w = prepare(o);
  std::vector<BenchRow> rows = kept_rows(o, w);
  std::set<std::string> have;  // the kept runs
  for (const BenchRow& r : rows) have.insert(run_key(r.optimizer, r.object, r.seed));
  const int total = static_cast<int>(w.names.size()) * o.repetitions * static_cast<int>(w.optimizers.size());
  int done = 0;
  for (std::size_t i = 0; i < w.names.size(); ++i) {
    const Scene s = sense_object(o, w, i);
    for (int k = 0; k < o.repetitions; ++k) {
      const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(k);
      std::vector<BenchRow> group;
      for (const std::string& optimizer : w.optimizers) {
        ++done;
        if (have.count(run_key(optimizer, s.name, seed)) > 0) continue;
        BenchRow row = run_one(o, w, s, i, optimizer, seed);
        std::fprintf(stderr, "bench: [%d/%d] %s seed %llu %s: %lld evaluations, %.2f s, best -log L %s, lift %s (trial %.1f s)\n",
                     done, total, s.name.c_str(), static_cast<unsigned long long>(seed), optimizer.c_str(),
                     static_cast<long long>(row.evaluations), row.wall_s,
                     row.has_grasp ? csv_number(row.best_nll, "%.3f").c_str() : "-",
                     row.executed ? (row.success_lift ? "yes" : "no") : "-", row.trial_s);
        group.push_back(std::move(row));
      }
      mark_evals_to_sa(rows, s.name, seed, &group);
      if (group.empty()) continue;
      for (BenchRow& r : group) {
        r.trace.clear();
        rows.push_back(std::move(r));
      }
      write_file_atomic(w.summary, bench_summary_csv(rows));
    }
  }
  print_tables(rows, w, o.repetitions);
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto opts = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand("bench", "optimisers compared on the grasp likelihood: objects x seeds x optimisers");
  const std::string known = optimizer_names();
  sub->footer(
      "Each object is sensed once; for every seed and optimiser, grasps are inferred with the same cloud,\n"
      "query densities, seeds, selection steps and budget per grasp type (infer/pipeline.hpp, step 4), and the\n"
      "top grasp is executed in simulation, without reproduce's verification and refinement (they would\n"
      "mix the choice's proxy trials into the optimisers' comparison), at the nominal physics.\n"
      "Writes OUT/traces/OPT__OBJ__seedS.csv (plot with\n"
      "paper/scripts/plot-traces OUT) and OUT/summary.csv, and prints medians over seeds per optimiser.\n"
      "Optimizers: " + known + ".\n"
      "Examples:\n"
      "  basin bench --models models --objects test --repetitions 5 --out bench\n"
      "  basin bench --models models --objects mug_round,jug,cup --optimizers sa,ceres,sa+ceres --repetitions 2 \\\n"
      "              --seeds-per-type 1000 --query-kernels 2000 --no-disturbances --out bench-small\n"
      "  basin bench --models models --meshes scans/ --scale 0.001 --optimizers sa,crs2 --budget 50000 --out bench-scans");
  sub->add_option("--models", opts->models, "folder holding models.json (or the file itself)")->required();
  sub->add_option("--objects", opts->objects, "object names, comma separated (the catalogue's, or the real scanned meshes' of data/objects/real), or train | test | extra | dev | validation | all | real");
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
