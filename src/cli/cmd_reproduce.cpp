// basin reproduce — the paper's experiment end to end on the shipped data (the main job).
//
//   basin reproduce [--out results/reproduce] [--placements N] [--seed S] [--optimizer sa] [--budget N]
//                   [--objects NAMES|test] [--ablations] [--seeds-per-type N]
//                   [--sigma-position M] [--cutoff N] [--plans-out DIR] [--replay DIR]
//                   [--selection across-types|per-type] [--tendon-stiffness K] [--joint-damping B]
//                   [--reachable-search] [--squeeze S] [--types a,b]
//                   [--wrist-error M --wrist-error-deg D --wrist-error-seed K] [--verify K]
//                   [--audit K] [--refine M --refine-errors E]
//
// 1. learn from the shipped demonstration set (data/demos: 9 grasps, 3 types, 2 objects);
// 2. for each novel test object (default: the first 15 of the catalogue's test set, as the
//    paper's 15; `--objects test` for all of them) and placement: one view, inference with
//    the paper's annealing, then (basin's verification step; --verify 0 for the paper's
//    "execute the best grasp") the first of the best 5 grasps that lifts a proxy
//    body guessed from the view executed in simulation (eval/experiment.hpp, choice/choice.hpp);
// 3. prints a table (object, grasp type, likelihood, lift, strict, coverage) and, last,
//    `success: N/15 (P%)` beside the paper's 12/15 (80 %); writes OUT/reproduce.csv and
//    OUT/summary.json; with --ablations also the ablations (single trajectory per example,
//    one example per type, no collision expert, random grasps) to OUT/ablations.csv;
// 4. unless --no-scenes, one scene per trial (eval::scene_json: the cloud, the predicted and
//    the simulated hand, the object, the verdict) to OUT/scenes/<object>__p<k>.json, the
//    ablations' to OUT/scenes/<variant>/; paper/scripts/render-grasps draws them.
// 5. --plans-out DIR keeps each trial's plan (eval::PlanRecord); --replay DIR executes those
//    plans again instead of inferring (the same objects, placements and seed), e.g. under
//    other trial options (--pad-*, --friction, --tendon-max, --squeeze, --motor), without inference,
//    or with an error of execution (--wrist-error, --wrist-error-deg; --wrist-error-seed for
//    another draw of the same size): how sensitive each verdict is to its plan.
// 6. --audit K (a diagnostic that changes no verdict): each trial's first K ranked grasps are
//    also tried once, lift test only, on the proxy and on the object itself, one row each in
//    OUT/audit.csv (eval::audit_csv); paper/scripts/audit-rules scores choice rules on it.
//    --refine M (M = 0.02 m by default; 0: off): the plan about to be
//    executed and six copies moved by +-M along its final wrist frame's axes are tried on the
//    proxy (also under --refine-errors wrist errors each) and the one that lifts it most often
//    is executed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "basin/choice/options.hpp"
#include "basin/core/io.hpp"
#include "basin/eval/baselines.hpp"
#include "basin/eval/experiment.hpp"
#include "basin/eval/records.hpp"
#include "basin/eval/scene.hpp"
#include "basin/eval/statistics.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/learn/learner.hpp"
#include "basin/objects/object.hpp"
#include "basin/optimizers/population_search.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {

namespace {

std::string percent(const eval::Rate& r) {
  char b[64];
  std::snprintf(b, sizeof b, "%d/%d (%.0f%%)", r.successes, r.trials, 100.0 * r.rate);
  return b;
}

std::string interval(const eval::Rate& r) {
  char b[64];
  std::snprintf(b, sizeof b, "[%.0f%%, %.0f%%]", 100.0 * r.low, 100.0 * r.high);
  return b;
}

/// summary.json's form of a rate: successes, trials, rate and the 95 % Wilson interval.
nlohmann::json rate_json(const eval::Rate& r) {
  return {{"successes", r.successes}, {"trials", r.trials}, {"rate", r.rate}, {"wilson95", {r.low, r.high}}};
}

}  // namespace

void add_reproduce_command(CLI::App& app) {
  struct Options {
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
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("reproduce", "the paper's experiment end to end on the shipped data");
  sub->add_option("--out", opt->out,
                  "folder for reproduce.csv, summary.json, ablations.csv (the shipped results are paper/results: "
                  "regenerate them with --out paper/results)")
      ->capture_default_str();
  sub->add_option("--demos", opt->demos, "demonstration set folder (default: the shipped data/demos)");
  sub->add_option("--objects", opt->objects, "comma-separated object names or sets (train, test, extra, dev, validation, all); "
                                             "default: the paper's 15, the first 15 test objects; validation: the "
                                             "others (train, extra, the rest of test), for deciding on changes");
  sub->add_option("--placements", opt->placements, "poses and views per object (> 1: rates with 95% Wilson intervals)")
      ->capture_default_str();
  sub->add_option("--jobs", opt->jobs, "placements run at once, each with its own threads (the results do not depend on it)")
      ->capture_default_str();
  sub->add_option("--seed", opt->seed, "seed of every random choice")->capture_default_str();
  sub->add_option("--seeds-per-type", opt->seeds_per_type, "initial candidates per grasp type")->capture_default_str();
  add_reachability_options(sub, &opt->reachability);
  add_optimizer_options(sub, &opt->optimizer, &opt->budget);
  add_selection_option(sub, &opt->selection);
  sub->add_option("--types", opt->types,
                  "grasp types to search, comma separated (default: every type of the models; one type searches it "
                  "alone, e.g. to measure each type's success on the same placements)")
      ->delimiter(',');
  sub->add_option("--motor", opt->motor,
                  "how the motor signal is executed: after-arrival (hold the hand open until the wrist arrives, then close; basin's default) or recorded (the warped demonstration's signal, as in the paper)")
      ->capture_default_str();
  add_pad_options(sub, &opt->pad);
  add_wrist_error_options(sub, &opt->wrist_error);
  add_verify_options(sub, &opt->verify);
  add_refine_options(sub, &opt->refine);
  sub->add_option("--sigma-position", opt->learn.contact.sigma_position,
                  "contact-model (and query-density) position bandwidth sigma_p of the models learned, m (Eq. 16)")
      ->capture_default_str();
  sub->add_option("--cutoff", opt->cutoff, "query-density kernel cut-off, in sigma_p (as infer --cutoff)")
      ->capture_default_str();
  sub->add_option("--plans-out", opt->plans_out, "keep each trial's plan in this folder (for --replay)");
  sub->add_option("--replay", opt->replay,
                  "execute the plans an earlier run kept (--plans-out) instead of inferring: same objects, "
                  "placements and seed; other trial options allowed");
  sub->add_option("--audit", opt->audit,
                  "diagnostic (changes no verdict): also try each trial's first K ranked grasps, lift test only, on "
                  "the proxy and on the object itself; OUT/audit.csv")
      ->capture_default_str();
  sub->add_flag("--ablations", opt->ablations, "also run the ablations (about 4x the time)");
  sub->add_flag("--no-scenes", opt->no_scenes, "do not write OUT/scenes/*.json (pictures of the trials)");
  sub->callback([opt] {
    const auto t0 = std::chrono::steady_clock::now();
    if (opt->placements < 1) throw UsageError("--placements must be >= 1, got " + std::to_string(opt->placements));
    if (opt->jobs < 1) throw UsageError("--jobs must be >= 1, got " + std::to_string(opt->jobs));
    check_optimizer_options(opt->optimizer, opt->budget);
    const bool across_types = selection_across_types(opt->selection);  // an unknown value exits here
    check_reachability_options(opt->reachability);  // before the models are learned
    check_wrist_error_options(opt->wrist_error);  // before the models are learned
    {
      choice::ChoiceOptions check;  // --verify's and --refine's values, before the models are learned
      apply_verify_options(opt->verify, &check);
      apply_refine_options(opt->refine, &check);
    }
    try {
      opt->learn.contact.validate();
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--sigma-position: ") + e.what());
    }
    {
      infer::QueryOptions query;
      query.cutoff_sigmas = opt->cutoff;
      try {
        query.validate();
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--cutoff: ") + e.what());
      }
    }
    if (!opt->replay.empty() && opt->ablations)
      throw UsageError("--replay executes the main run's kept plans; the ablations plan their own (drop --ablations)");
    if (!opt->replay.empty() && !opt->plans_out.empty())
      throw UsageError("--replay and --plans-out together: a replay keeps no plans (they are in " + opt->replay + ")");
    if (opt->audit < 0) throw UsageError("--audit must be >= 0, got " + std::to_string(opt->audit));
    if (opt->audit > 0 && !opt->replay.empty())
      throw UsageError("--audit with --replay: a replay keeps only the executed plan, not the ranked grasps to audit");
    if (!opt->replay.empty() && !std::filesystem::is_directory(opt->replay))
      throw UsageError("--replay: '" + opt->replay + "' is not a folder");
    const sim::MotorProfile motor = motor_profile_option(opt->motor);
    sim::TrialOptions trial;
    apply_pad_options(opt->pad, &trial);
    const sim::WorldOptions& world = trial.world;

    std::vector<std::string> names;
    if (opt->objects.empty()) {
      names = objects::paper_test_names();
    } else {
      names = catalogue_selection(opt->objects);  // names and set names (test, extra, ...)
    }
    std::vector<objects::Object> objs;
    for (const std::string& n : names) objs.push_back(objects::make_object(n, catalogue_options(opt->pad)));  // unknown name → exit 2
    const std::string demos = opt->demos.empty() ? data_path("demos") : opt->demos;
    const hand::HandModel hand = hand::HandModel::softhand();
    std::cerr << "basin reproduce: learning from " << demos << "\n";
    const learn::GraspModels models = learn::learn_models(demos, hand, opt->learn);
    for (const std::string& t : opt->types)
      if (!models.type(t)) {
        std::string have;
        for (const learn::TypeModel& m : models.types) have += (have.empty() ? "" : ", ") + m.name;
        throw UsageError("--types: the models learned from " + demos + " have no grasp type '" + t + "' (they have " +
                         have + ")");
      }

    eval::EvaluationOptions eo;
    eo.placements = opt->placements;
    eo.jobs = opt->jobs;
    eo.seed = opt->seed;
    eo.infer.seeds = opt->seeds_per_type;
    eo.infer.reachability = opt->reachability;
    eo.infer.optimizer = opt->optimizer;
    eo.infer.budget = opt->budget;
    eo.infer.select_across_types = across_types;
    eo.infer.types = opt->types;
    eo.infer.query.cutoff_sigmas = opt->cutoff;
    eo.plans_out = opt->plans_out;
    eo.replay_plans = opt->replay;
    eo.motor_profile = motor;
    eo.trial = trial;
    apply_wrist_error_options(opt->wrist_error, &eo);
    apply_verify_options(opt->verify, &eo.choice);
    eo.choice.proxy.wall_box_width = opt->pad.wall_box_width;  // the proxy's walls are the objects'
    apply_refine_options(opt->refine, &eo.choice);
    eo.choice.audit_top = opt->audit;
    eo.validate();
    std::filesystem::create_directories(opt->out);
    if (!opt->plans_out.empty()) std::filesystem::create_directories(opt->plans_out);
    auto progress = [](const std::string& line) { std::cerr << "basin reproduce: " << line << "\n"; };
    // One scene file per trial, written as the trial ends.
    auto scenes_to = [&](const std::string& dir) -> eval::TrialObserver {
      if (opt->no_scenes) return {};
      std::filesystem::create_directories(dir);
      const std::uint64_t seed = opt->seed;
      return [dir, seed, &hand](const eval::TrialRecord& r, const eval::TrialDetail& d) {
        write_file_atomic(dir + "/" + eval::scene_file_name(r.object, r.placement),
                          eval::scene_json(eval::make_scene(hand, r, d, seed), hand));
      };
    };

    const std::vector<eval::TrialRecord> records =
        eval::evaluate(models, hand, objs, eo, progress, scenes_to(opt->out + "/scenes"));
    write_file_atomic(opt->out + "/reproduce.csv", eval::records_csv(records));
    if (opt->audit > 0) write_file_atomic(opt->out + "/audit.csv", eval::audit_csv(records));

    std::printf("%-14s %-4s %-7s %10s %5s %7s %9s %5s\n", "object", "pl.", "type", "likelihood", "lift", "strict", "coverage",
                "held");
    for (const eval::TrialRecord& r : records)
      std::printf("%-14s %-4d %-7s %10.2f %5s %7s %9.3f %5s\n", r.object.c_str(), r.placement,
                  r.grasp_type.empty() ? "-" : r.grasp_type.c_str(), r.likelihood, r.success_lift ? "yes" : "no",
                  r.success_strict ? "yes" : "no", r.coverage, r.held ? "yes" : "no");
    const eval::Rate lift = eval::lift_rate(records), strict = eval::strict_rate(records);
    const eval::Rate held = eval::held_rate(records);

    nlohmann::json summary{{"objects", names},
                           {"placements", opt->placements},
                           {"jobs", opt->jobs},
                           {"seed", opt->seed},
                           {"optimizer", opt->optimizer},
                           {"budget", opt->budget},
                           {"selection", opt->selection},
                           // the grasp types searched (every type of the models unless --types)
                           {"types", opt->types.empty() ? nlohmann::json("all") : nlohmann::json(opt->types)},
                           {"motor", opt->motor},
                           {"ablations", opt->ablations},
                           // the hand-object μ: --friction, or "object" (each object's own, 1.0 in the catalogue)
                           {"friction", world.friction >= 0.0 ? nlohmann::json(world.friction) : nlohmann::json("object")},
                           {"pad_rolling_m", world.pad_rolling_friction},
                           {"pad_spinning_m", world.pad_spinning_friction},
                           {"tendon_max_nm", world.max_tendon_tension},
                           {"tendon_stiffness_nm_per_rad", world.tendon_stiffness},
                           {"joint_damping_nms_per_rad", world.joint_damping},
                           // the squeeze's ramp after closing (0: none)
                           {"squeeze_s", trial.squeeze_duration},
                           // the walls' box width, objects' and proxy's (m)
                           {"wall_box_width_m", opt->pad.wall_box_width},
                           // an error of execution (0 and 0: the plans as planned)
                           {"wrist_error", {{"m", opt->wrist_error.metres}, {"deg", opt->wrist_error.degrees},
                                            {"seed", opt->wrist_error.seed}}},
                           // the verification step's K (0: the paper's best grasp)
                           {"verify_top", opt->verify.top},
                           // the candidate audit's K (a diagnostic; 0: none, OUT/audit.csv otherwise)
                           {"audit_top", opt->audit},
                           // the local refinement on the proxy (0 m: none)
                           {"refine", {{"m", opt->refine.metres}, {"errors", opt->refine.errors}}},
                           // the size of its wrist errors (--verify-error, --verify-error-deg)
                           {"refine_error", {{"m", opt->refine.error_metres}, {"deg", opt->refine.error_degrees}}},
                           // plans whose open hand at the first waypoint holds the cloud deeper are pruned
                           {"start_penetration_m", eo.infer.reachability.start_penetration},
                           {"reachable_search", eo.infer.reachability.during_search},
                           // the contact models' position bandwidth (m)
                           {"contact_sigma_position_m", models.options.contact.sigma_position},
                           // the query densities' kernel cut-off, in σ_p
                           {"query_cutoff_sigmas", eo.infer.query.cutoff_sigmas},
                           // the plans executed were an earlier run's (--replay), not inferred here
                           {"replay", opt->replay.empty() ? nlohmann::json(nullptr) : nlohmann::json(opt->replay)},
                           {"lift", rate_json(lift)},
                           {"strict", rate_json(strict)},
                           // a diagnostic, not a verdict: lifted, then held within the limits over the hold, re-seating
                           // during the lift allowed (sim/trial.hpp)
                           {"held", rate_json(held)},
                           {"paper", {{"successes", 12}, {"trials", 15}, {"rate", 0.8}}}};

    if (opt->ablations) {
      struct Variant {
        std::string name;
        learn::GraspModels models;
        eval::EvaluationOptions options;
      };
      std::vector<Variant> variants;
      eo.choice.audit_top = 0;  // the audit is the main run's
      variants.push_back({"single_trajectory", eval::single_trajectory(models), eo});
      variants.push_back({"single_example", eval::single_example(models), eo});
      eval::EvaluationOptions no_collision = eo;
      no_collision.infer.use_collision_expert = false;
      variants.push_back({"no_collision_expert", models, no_collision});
      eval::EvaluationOptions random = eo;
      random.planner = eval::Planner::kRandom;
      random.choice.refine_offset_m = 0.0;  // the random baseline plans nothing to refine
      variants.push_back({"random_grasp", models, random});
      std::string csv = "variant,lift_successes,strict_successes,trials,lift_rate,lift_low,lift_high,strict_rate\n";
      char row[256];
      std::snprintf(row, sizeof row, "full,%d,%d,%d,%.4f,%.4f,%.4f,%.4f\n", lift.successes, strict.successes, lift.trials,
                    lift.rate, lift.low, lift.high, strict.rate);
      csv += row;
      nlohmann::json ab = nlohmann::json::object();
      for (const Variant& v : variants) {
        std::cerr << "basin reproduce: ablation " << v.name << "\n";
        const auto rec = eval::evaluate(v.models, hand, objs, v.options, progress, scenes_to(opt->out + "/scenes/" + v.name));
        write_file_atomic(opt->out + "/ablation_" + v.name + ".csv", eval::records_csv(rec));
        const eval::Rate l = eval::lift_rate(rec), s = eval::strict_rate(rec);
        std::snprintf(row, sizeof row, "%s,%d,%d,%d,%.4f,%.4f,%.4f,%.4f\n", v.name.c_str(), l.successes, s.successes,
                      l.trials, l.rate, l.low, l.high, s.rate);
        csv += row;
        ab[v.name] = {{"lift", l.successes}, {"strict", s.successes}, {"trials", l.trials}};
        std::printf("ablation %-20s lift %s %s, strict %s\n", v.name.c_str(), percent(l).c_str(), interval(l).c_str(),
                    percent(s).c_str());
      }
      write_file_atomic(opt->out + "/ablations.csv", csv);
      summary["ablations"] = ab;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    summary["wall_s"] = wall;
    write_file_atomic(opt->out + "/summary.json", summary.dump(2) + "\n");
    std::printf("wall time %.1f s; wrote %s/reproduce.csv and %s/summary.json\n", wall, opt->out.c_str(), opt->out.c_str());
    std::printf("held (diagnostic: lifted and held, re-seating during the lift allowed): %s %s\n", percent(held).c_str(),
                interval(held).c_str());
    std::printf("strict (disturbance test): %s %s\n", percent(strict).c_str(), interval(strict).c_str());
    std::printf("success: %s %s  (paper: 12/15 (80%%))\n", percent(lift).c_str(),
                opt->placements > 1 ? ("95% Wilson " + interval(lift)).c_str() : "");
  });
}

}  // namespace basin::cli
