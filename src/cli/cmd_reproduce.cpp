// basin reproduce — the paper's experiment end to end on the shipped data (the main job).
//
//   basin reproduce [--out results/reproduce] [--placements N] [--seed S] [--optimizer sa] [--budget N]
//                   [--objects NAMES|test] [--ablations] [--seeds-per-type N]
//                   [--sigma-position M] [--cutoff N] [--plans-out DIR] [--replay DIR]
//                   [--selection across-types|per-type] [--tendon-stiffness K] [--joint-damping B]
//                   [--reachable-search] [--squeeze S] [--types a,b]
//                   [--wrist-error M --wrist-error-deg D --wrist-error-seed K] [--verify K]
//                   [--audit K] [--refine M --refine-errors E] [--config FILE]
//
// 1. learn from the shipped demonstration set (data/demos: 9 grasps, 3 types, 2 objects);
// 2. for each novel test object (default: the first 15 of the catalogue's test set, as the
//    paper's 15; `--objects test` for all of them) and placement: one view, inference with
//    the paper's annealing, then (basin's verification step; --verify 0 for the paper's
//    "execute the best grasp") the first of the best 5 grasps that lifts a proxy
//    body guessed from the view executed in simulation (eval/experiment.hpp, choice/choice.hpp);
// 3. executes each plan twice: at the nominal physics and under the randomised judge (a draw
//    of physics and wrist error per trial, docs/trial-protocol.md; --no-judge: the first only);
// 4. prints a table (object, grasp type, likelihood, lift, strict, coverage), both judges'
//    rates and, last, `success: lift N/15 (P%), strict N/15 (P%) under the randomised judge`
//    beside the paper's 12/15 (80 %); writes OUT/reproduce.csv,
//    OUT/summary.json and OUT/config.toml (the run's effective configuration: --config of it
//    repeats the run, src/cli/config.hpp); with --ablations also the ablations (single
//    trajectory per example, one example per type, no collision expert, random grasps, and the
//    paper's own method: the best grasp, the recorded motor, no verification or refinement) to
//    OUT/ablations.csv;
// 5. unless --no-scenes, one scene per trial (eval::scene_json: the cloud, the predicted and
//    the simulated hand, the object, the verdict) to OUT/scenes/<object>__p<k>.json, the
//    ablations' to OUT/scenes/<variant>/; paper/scripts/render-grasps draws them.
// 6. --plans-out DIR keeps each trial's plan (eval::PlanRecord); --replay DIR executes those
//    plans again instead of inferring (the same objects, placements and seed), e.g. under
//    other trial options (--pad-*, --friction, --tendon-max, --squeeze, --motor), without inference,
//    or with an error of execution (--wrist-error, --wrist-error-deg; --wrist-error-seed for
//    another draw of the same size): how sensitive each verdict is to its plan.
// 7. --audit K (a diagnostic that changes no verdict): each trial's first K ranked grasps are
//    also tried once, lift test only, on the proxy and on the object itself, one row each in
//    OUT/audit.csv (eval::audit_csv); paper/scripts/audit-rules scores choice rules on it.
//    --refine M (M = 0.02 m by default; 0: off): the plan about to be
//    executed and six copies moved by +-M along its final wrist frame's axes are tried on the
//    proxy (also under --refine-errors wrist errors each) and the one that lifts it most often
//    is executed.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "basin/choice/options.hpp"
#include "basin/core/csv.hpp"
#include "basin/core/io.hpp"
#include "basin/eval/baselines.hpp"
#include "basin/eval/experiment.hpp"
#include "basin/eval/records.hpp"
#include "basin/eval/scene.hpp"
#include "basin/eval/statistics.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/learn/learner.hpp"
#include "basin/objects/object.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {

namespace {

struct ReproduceOptions {
  std::string out = "results/reproduce";
  std::string demos;
  std::string objects;
  int placements = 1;
  int jobs = 2;
  std::uint64_t seed = 1;
  int seeds_per_type = infer::InferOptions{}.seeds;
  infer::ReachabilityOptions reachability;  // --start-penetration, --reachable-search
  bool ablations = false;
  std::string optimizer = "sa";
  std::int64_t budget = 0;
  bool no_scenes = false;
  std::string motor = "after-arrival";
  PadFriction pad;
  WristErrorOptions wrist_error;
  bool no_judge = false;
  VerifyOptions verify{kDefaultVerifyTop};
  RefineOptions refine;
  learn::LearnOptions learn;  // only --sigma-position is exposed
  double cutoff = infer::QueryOptions{}.cutoff_sigmas;
  std::string plans_out;
  std::string replay;
  int audit = 0;
  std::string selection = kDefaultSelection;
  std::vector<std::string> types;  // empty: every type of the models
};

/// What one run works on: the test objects, the hand, the models learned and the experiment's options.
struct Workload {
  std::vector<std::string> names;
  std::vector<objects::Object> objects;
  hand::HandModel hand = hand::HandModel::softhand();
  learn::GraspModels models;
  eval::EvaluationOptions evaluation;
};

/// summary.json's form of a rate: successes, trials, rate and the 95 % Wilson interval.
nlohmann::json rate_json(const eval::Rate& r) {
  return {{"successes", r.successes}, {"trials", r.trials}, {"rate", r.rate}, {"wilson95", {r.low, r.high}}};
}

/// summary.json's "judge": the randomised judge's ranges and its lift and strict rates.
nlohmann::json judge_json(const sim::JudgeRanges& r, const std::vector<eval::TrialRecord>& records) {
  return {{"friction", {r.friction_min, r.friction_max}},
          {"mass_fraction", r.mass_fraction},
          {"com_offset_m", r.com_offset},
          {"pad_max_m", r.pad_max},
          {"wrist_error", {{"m", r.wrist_error_m}, {"deg", r.wrist_error_deg}}},
          {"lift", rate_json(eval::judged_lift_rate(records))},
          {"strict", rate_json(eval::judged_strict_rate(records))}};
}

void add_options(CLI::App* sub, ReproduceOptions* o) {
  sub->add_option("--out", o->out,
                  "folder for reproduce.csv, summary.json, ablations.csv and config.toml (the shipped results are "
                  "paper/results: regenerate them with --out paper/results)")
      ->capture_default_str();
  sub->add_option("--demos", o->demos, "demonstration set folder (default: the shipped data/demos)");
  sub->add_option("--objects", o->objects, "comma-separated object names or sets (train, test, extra, dev, validation, all, real: the real scanned meshes); "
                                           "default: the paper's 15, the first 15 test objects; validation: the "
                                           "others (train, extra, the rest of test), for deciding on changes");
  sub->add_option("--placements", o->placements, "poses and views per object (> 1: rates with 95% Wilson intervals)")
      ->capture_default_str();
  sub->add_option("--jobs", o->jobs, "placements run at once, each with its own threads (the results do not depend on it)")
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "seed of every random choice")->capture_default_str();
  sub->add_option("--seeds-per-type", o->seeds_per_type, "initial candidates per grasp type")->capture_default_str();
  add_reachability_options(sub, &o->reachability);
  add_optimizer_options(sub, &o->optimizer, &o->budget);
  add_selection_option(sub, &o->selection);
  sub->add_option("--types", o->types,
                  "grasp types to search, comma separated (default: every type of the models; one type searches it "
                  "alone, e.g. to measure each type's success on the same placements)")
      ->delimiter(',');
  sub->add_option("--motor", o->motor,
                  "how the motor signal is executed: after-arrival (hold the hand open until the wrist arrives, then close; basin's default) or recorded (the warped demonstration's signal, as in the paper)")
      ->capture_default_str();
  add_pad_options(sub, &o->pad);
  add_wrist_error_options(sub, &o->wrist_error);
  add_judge_option(sub, &o->no_judge);
  add_verify_options(sub, &o->verify);
  add_refine_options(sub, &o->refine);
  sub->add_option("--sigma-position", o->learn.contact.sigma_position,
                  "contact-model (and query-density) position bandwidth sigma_p of the models learned, m (Eq. 16)")
      ->capture_default_str();
  sub->add_option("--cutoff", o->cutoff, "query-density kernel cut-off, in sigma_p (as infer --cutoff)")
      ->capture_default_str();
  sub->add_option("--plans-out", o->plans_out, "keep each trial's plan in this folder (for --replay)");
  sub->add_option("--replay", o->replay,
                  "execute the plans an earlier run kept (--plans-out) instead of inferring: same objects, "
                  "placements and seed; other trial options allowed");
  sub->add_option("--audit", o->audit,
                  "diagnostic (changes no verdict): also try each trial's first K ranked grasps, lift test only, on "
                  "the proxy and on the object itself; OUT/audit.csv")
      ->capture_default_str();
  sub->add_flag("--ablations", o->ablations, "also run the ablations, the paper's own method among them (about 5x the time)");
  sub->add_flag("--no-scenes", o->no_scenes, "do not write OUT/scenes/*.json (pictures of the trials)");
}

/// The flags that combine (--replay, --plans-out, --audit, --ablations), and the learning's
/// values, checked before anything is learned.
void check_run_options(const ReproduceOptions& o) {
  if (o.placements < 1) throw UsageError("--placements must be >= 1, got " + std::to_string(o.placements));
  if (o.jobs < 1) throw UsageError("--jobs must be >= 1, got " + std::to_string(o.jobs));
  try {
    o.learn.contact.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--sigma-position: ") + e.what());
  }
  infer::QueryOptions query;
  query.cutoff_sigmas = o.cutoff;
  try {
    query.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--cutoff: ") + e.what());
  }
  if (!o.replay.empty() && o.ablations)
    throw UsageError("--replay executes the main run's kept plans; the ablations plan their own (drop --ablations)");
  if (!o.replay.empty() && !o.plans_out.empty())
    throw UsageError("--replay and --plans-out together: a replay keeps no plans (they are in " + o.replay + ")");
  if (o.audit < 0) throw UsageError("--audit must be >= 0, got " + std::to_string(o.audit));
  if (o.audit > 0 && !o.replay.empty())
    throw UsageError("--audit with --replay: a replay keeps only the executed plan, not the ranked grasps to audit");
  if (!o.replay.empty() && !std::filesystem::is_directory(o.replay))
    throw UsageError("--replay: '" + o.replay + "' is not a folder");
}

/// The experiment's options from the flags, every value checked (UsageError naming the flag).
eval::EvaluationOptions evaluation_options(const ReproduceOptions& o) {
  check_optimizer_options(o.optimizer, o.budget);
  check_reachability_options(o.reachability);
  eval::EvaluationOptions eo;
  eo.placements = o.placements;
  eo.jobs = o.jobs;
  eo.seed = o.seed;
  eo.infer.seeds = o.seeds_per_type;
  eo.infer.reachability = o.reachability;
  eo.infer.optimizer = o.optimizer;
  eo.infer.budget = o.budget;
  eo.infer.select_across_types = selection_across_types(o.selection);
  eo.infer.types = o.types;
  eo.infer.query.cutoff_sigmas = o.cutoff;
  eo.plans_out = o.plans_out;
  eo.replay_plans = o.replay;
  eo.motor_profile = motor_profile_option(o.motor);
  apply_pad_options(o.pad, &eo.trial);
  apply_wrist_error_options(o.wrist_error, &eo);
  eo.judge = !o.no_judge;
  apply_verify_options(o.verify, &eo.choice);
  eo.choice.proxy.wall_box_width = o.pad.wall_box_width;  // the proxy's walls are the objects'
  apply_refine_options(o.refine, &eo.choice);
  eo.choice.audit_top = o.audit;
  eo.validate();
  return eo;
}

/// The test objects (an unknown name: exit 2), the models learned from the demonstrations and
/// the experiment's options; every flag is checked before anything is learned.
Workload prepare(const ReproduceOptions& o) {
  check_run_options(o);
  Workload w;
  w.evaluation = evaluation_options(o);
  w.names = o.objects.empty() ? objects::paper_test_names() : catalogue_selection(o.objects);  // names and sets
  for (const std::string& n : w.names) w.objects.push_back(named_object(n, o.pad, "reproduce"));
  const std::string demos = o.demos.empty() ? data_path("demos") : o.demos;
  std::cerr << "basin reproduce: learning from " << demos << "\n";
  w.models = learn::learn_models(demos, w.hand, o.learn);
  for (const std::string& t : o.types)
    if (!w.models.type(t)) {
      std::string have;
      for (const learn::TypeModel& m : w.models.types) have += (have.empty() ? "" : ", ") + m.name;
      throw UsageError("--types: the models learned from " + demos + " have no grasp type '" + t + "' (they have " +
                       have + ")");
    }
  return w;
}

/// One scene file per trial in `dir`, written as the trial ends (nothing with --no-scenes).
eval::TrialObserver scene_writer(const ReproduceOptions& o, const hand::HandModel& hand, const std::string& dir) {
  if (o.no_scenes) return {};
  std::filesystem::create_directories(dir);
  const std::uint64_t seed = o.seed;
  return [dir, seed, &hand](const eval::TrialRecord& r, const eval::TrialDetail& d) {
    write_file_atomic(dir + "/" + eval::scene_file_name(r.object, r.placement),
                      eval::scene_json(eval::make_scene(hand, r, d, seed), hand));
  };
}

void progress(const std::string& line) { std::cerr << "basin reproduce: " << line << "\n"; }

void print_trials(const std::vector<eval::TrialRecord>& records) {
  std::printf("%-14s %-4s %-7s %10s %5s %7s %9s %5s\n", "object", "pl.", "type", "likelihood", "lift", "strict", "coverage",
              "held");
  for (const eval::TrialRecord& r : records)
    std::printf("%-14s %-4d %-7s %10.2f %5s %7s %9.3f %5s\n", r.object.c_str(), r.placement,
                r.grasp_type.empty() ? "-" : r.grasp_type.c_str(), r.likelihood, r.success_lift ? "yes" : "no",
                r.success_strict ? "yes" : "no", r.coverage, r.held ? "yes" : "no");
}

/// summary.json: the options the run used and its rates (the ablations and the wall time are added later).
nlohmann::json summary_json(const ReproduceOptions& o, const Workload& w, const std::vector<eval::TrialRecord>& records) {
  const eval::EvaluationOptions& eo = w.evaluation;
  const sim::WorldOptions& world = eo.trial.world;
  return {{"objects", w.names},
          {"placements", o.placements},
          {"jobs", o.jobs},
          {"seed", o.seed},
          {"optimizer", o.optimizer},
          {"budget", o.budget},
          {"selection", o.selection},
          // the grasp types searched (every type of the models unless --types)
          {"types", o.types.empty() ? nlohmann::json("all") : nlohmann::json(o.types)},
          {"motor", o.motor},
          {"ablations", o.ablations},
          // the hand-object μ: --friction, or "object" (each object's own, 1.0 in the catalogue)
          {"friction", world.friction >= 0.0 ? nlohmann::json(world.friction) : nlohmann::json("object")},
          {"pad_rolling_m", world.pad_rolling_friction},
          {"pad_spinning_m", world.pad_spinning_friction},
          {"tendon_max_nm", world.max_tendon_tension},
          {"tendon_stiffness_nm_per_rad", world.tendon_stiffness},
          {"joint_damping_nms_per_rad", world.joint_damping},
          // the squeeze's ramp after closing (0: none)
          {"squeeze_s", eo.trial.squeeze_duration},
          // the walls' box width, objects' and proxy's (m)
          {"wall_box_width_m", o.pad.wall_box_width},
          // an error of execution (0 and 0: the plans as planned)
          {"wrist_error", {{"m", o.wrist_error.metres}, {"deg", o.wrist_error.degrees}, {"seed", o.wrist_error.seed}}},
          // the verification step's K (0: the paper's best grasp)
          {"verify_top", o.verify.top},
          // the candidate audit's K (a diagnostic; 0: none, OUT/audit.csv otherwise)
          {"audit_top", o.audit},
          // the local refinement on the proxy (0 m: none)
          {"refine", {{"m", o.refine.metres}, {"errors", o.refine.errors}}},
          // the size of its wrist errors (--verify-error, --verify-error-deg)
          {"refine_error", {{"m", o.refine.error_metres}, {"deg", o.refine.error_degrees}}},
          // plans whose open hand at the first waypoint holds the cloud deeper are pruned
          {"start_penetration_m", eo.infer.reachability.start_penetration},
          {"reachable_search", eo.infer.reachability.during_search},
          // the contact models' position bandwidth (m)
          {"contact_sigma_position_m", w.models.options.contact.sigma_position},
          // the query densities' kernel cut-off, in σ_p
          {"query_cutoff_sigmas", eo.infer.query.cutoff_sigmas},
          // the plans executed were an earlier run's (--replay), not inferred here
          {"replay", o.replay.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.replay)},
          {"lift", rate_json(eval::lift_rate(records))},
          {"strict", rate_json(eval::strict_rate(records))},
          // the randomised judge (sim/judge.hpp; null with --no-judge): its ranges and rates
          {"judge", o.no_judge ? nlohmann::json(nullptr) : judge_json(eo.judge_ranges, records)},
          // a diagnostic, not a verdict: lifted, then held within the limits over the hold, re-seating
          // during the lift allowed (sim/trial.hpp)
          {"held", rate_json(eval::held_rate(records))},
          {"paper", {{"successes", 12}, {"trials", 15}, {"rate", 0.8}}}};
}

/// The ablations on the same placements: OUT/ablation_<variant>.csv each, OUT/ablations.csv
/// beside the full run's rates; returns summary.json's "ablations".
nlohmann::json run_ablations(const ReproduceOptions& o, const Workload& w, const std::vector<eval::TrialRecord>& full) {
  struct Variant {
    std::string name;
    learn::GraspModels models;
    eval::EvaluationOptions options;
  };
  eval::EvaluationOptions eo = w.evaluation;
  eo.choice.audit_top = 0;  // the audit is the main run's
  std::vector<Variant> variants;
  variants.push_back({"single_trajectory", eval::single_trajectory(w.models), eo});
  variants.push_back({"single_example", eval::single_example(w.models), eo});
  eval::EvaluationOptions no_collision = eo;
  no_collision.infer.use_collision_expert = false;
  variants.push_back({"no_collision_expert", w.models, no_collision});
  eval::EvaluationOptions random = eo;
  random.planner = eval::Planner::kRandom;
  random.choice.refine_offset_m = 0.0;  // the random baseline plans nothing to refine
  variants.push_back({"random_grasp", w.models, random});
  // the paper's own method: the best grasp executed with the recorded motor signal, no
  // verification, no refinement; the baseline the full method is paired with
  eval::EvaluationOptions paper = eo;
  paper.choice.verify_top = 0;
  paper.choice.refine_offset_m = 0.0;
  paper.motor_profile = formats::MotorProfile::kRecorded;
  variants.push_back({"paper_method", w.models, paper});
  CsvWriter csv("variant,lift_successes,strict_successes,trials,lift_rate,lift_low,lift_high,strict_rate,"
                "judged_lift_successes,judged_strict_successes");
  const bool judged = w.evaluation.judge;
  auto row = [&csv, judged](const std::string& name, const std::vector<eval::TrialRecord>& rec) {
    const eval::Rate l = eval::lift_rate(rec), s = eval::strict_rate(rec);
    csv.text(name).integer(l.successes).integer(s.successes).integer(l.trials);
    csv.number(l.rate, "%.4f").number(l.low, "%.4f").number(l.high, "%.4f").number(s.rate, "%.4f");
    csv.integer_if(judged, eval::judged_lift_rate(rec).successes).integer_if(judged, eval::judged_strict_rate(rec).successes);
    csv.end_row();
  };
  row("full", full);
  nlohmann::json ablations = nlohmann::json::object();
  for (const Variant& v : variants) {
    std::cerr << "basin reproduce: ablation " << v.name << "\n";
    const auto rec = eval::evaluate(v.models, w.hand, w.objects, v.options, progress,
                                    scene_writer(o, w.hand, o.out + "/scenes/" + v.name));
    write_file_atomic(o.out + "/ablation_" + v.name + ".csv", eval::records_csv(rec));
    const eval::Rate l = eval::lift_rate(rec), s = eval::strict_rate(rec);
    row(v.name, rec);
    ablations[v.name] = {{"lift", l.successes}, {"strict", s.successes}, {"trials", l.trials}};
    if (judged) {
      ablations[v.name]["judged_lift"] = eval::judged_lift_rate(rec).successes;
      ablations[v.name]["judged_strict"] = eval::judged_strict_rate(rec).successes;
    }
    std::printf("ablation %-20s lift %s %s, strict %s%s\n", v.name.c_str(), percent(l).c_str(), interval(l).c_str(),
                percent(s).c_str(), judged ? ("; randomised judge: " + lift_and_strict(rec, true, false)).c_str() : "");
  }
  write_file_atomic(o.out + "/ablations.csv", csv.str());
  return ablations;
}

/// The rates; the last line is the headline, under the randomised judge unless --no-judge.
void print_rates(const ReproduceOptions& o, const std::vector<eval::TrialRecord>& records, double wall) {
  const eval::Rate held = eval::held_rate(records);
  std::printf("wall time %.1f s; wrote %s/reproduce.csv and %s/summary.json\n", wall, o.out.c_str(), o.out.c_str());
  std::printf("held (diagnostic: lifted and held, re-seating during the lift allowed): %s %s\n", percent(held).c_str(),
              interval(held).c_str());
  std::printf("nominal judge (95%% Wilson): %s\n", lift_and_strict(records, false, true).c_str());
  if (!o.no_judge) std::printf("randomised judge (95%% Wilson): %s\n", lift_and_strict(records, true, true).c_str());
  std::printf("success: %s under the %s judge  (paper: 12/15 (80%%))\n", lift_and_strict(records, !o.no_judge, false).c_str(),
              o.no_judge ? "nominal" : "randomised");
}

void run_reproduce(const ReproduceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Workload w = prepare(o);
  std::filesystem::create_directories(o.out);
  if (!o.plans_out.empty()) std::filesystem::create_directories(o.plans_out);
  const std::vector<eval::TrialRecord> records =
      eval::evaluate(w.models, w.hand, w.objects, w.evaluation, progress, scene_writer(o, w.hand, o.out + "/scenes"));
  write_file_atomic(o.out + "/reproduce.csv", eval::records_csv(records));
  if (o.audit > 0) write_file_atomic(o.out + "/audit.csv", eval::audit_csv(records));
  print_trials(records);
  nlohmann::json summary = summary_json(o, w, records);
  if (o.ablations) summary["ablations"] = run_ablations(o, w, records);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary["wall_s"] = wall;
  write_file_atomic(o.out + "/summary.json", summary.dump(2) + "\n");
  print_rates(o, records, wall);
}

}  // namespace

void add_reproduce_command(CLI::App& app) {
  auto opts = std::make_shared<ReproduceOptions>();
  CLI::App* sub = app.add_subcommand("reproduce", "the paper's experiment end to end on the shipped data");
  add_options(sub, opts.get());
  sub->callback([opts] { run_reproduce(*opts); });
}

}  // namespace basin::cli
