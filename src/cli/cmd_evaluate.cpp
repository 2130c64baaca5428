// `basin evaluate` — sense → infer → execute over a set of objects → success table (CSV).
//
//   basin evaluate --models DIR (--objects NAMES | --meshes DIR [--scale S]) [--placements N]
//                  [--seed S] [--seeds-per-type N] [--query-kernels K] [--steps N] [--threads N] [--collision-alpha A]
//                  [--selection across-types|per-type] [--reachable-search] [--no-disturbances] [--verify K]
//                  [--refine M --refine-errors E] [--scenes DIR] --out results.csv
//
// For each object and placement p = 0..N−1 the experiment of eval/experiment.hpp: the object
// placed on the table (p = 0 at its rest pose, p ≥ 1 turned by a random azimuth and shifted by
// up to ±2 cm), seen once by the default camera, grasps inferred from that one cloud, and
// (basin's verification step, --verify 5 by default; 0: the paper's best grasp) the first of
// the best K that lifts a proxy body guessed from the cloud executed with the trial protocol of
// sim/trial.hpp (lift, hold, six disturbances unless --no-disturbances). The same loop serves
// `basin reproduce`.
// --objects takes object names, comma separated, or a set name: train, test, extra, dev, validation, all,
// real (the real scanned meshes of data/objects/real, each with its mass side-car).
// --meshes takes every .obj, .stl and .ply file of a folder (sorted by name).
// --scenes DIR writes one scene per trial, DIR/<object>__p<k>.json (eval::scene_json: the
// cloud, the predicted and the simulated hand, the object, the verdict) for
// paper/scripts/render-grasps.
//
// Columns: eval::records_csv (object, placement, azimuth_deg, shift_x_m, shift_y_m, coverage,
// cloud_points, grasps, grasp_type, example, likelihood, success_lift, success_strict (1/0),
// displacement_m, rotation_deg, reason, infer_s, trial_s, held, seat_displacement_m,
// seat_rotation_deg, rank, proxy_tried, proxy_lifted, verify_s, refined, refine_tried, and the
// randomised judge's judged_lift ... judge_draw, docs/trial-protocol.md; --no-judge leaves them
// empty). Both judges' success rates are printed last. Same seed → the same table (wall times
// aside).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "basin/cloud/sensor.hpp"
#include "basin/eval/experiment.hpp"
#include "basin/eval/records.hpp"
#include "basin/eval/scene.hpp"
#include "basin/eval/statistics.hpp"
#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/core/rng.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/learn/grasp_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/trial.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {
namespace {

struct EvaluateOptions {
  std::string models;
  std::string objects;
  std::string meshes;
  objects::MeshImport import;
  int placements = 1;
  std::uint64_t seed = 1;
  std::string motor = "after-arrival";
  int seeds_per_type = infer::InferOptions{}.seeds;
  int query_kernels = 10000;
  int steps = 500;
  double collision_alpha = 100.0;
  infer::ReachabilityOptions reachability;  // --start-penetration, --reachable-search
  int threads = 0;
  int jobs = 2;
  bool no_disturbances = false;
  PadFriction pad;
  WristErrorOptions wrist_error;
  bool no_judge = false;
  VerifyOptions verify{kDefaultVerifyTop};
  RefineOptions refine;
  std::string selection = kDefaultSelection;
  std::string scenes;
  std::string out;
};

void run_evaluate(const EvaluateOptions& o) {
  if (o.objects.empty() == o.meshes.empty()) throw UsageError("evaluate: give exactly one of --objects NAMES or --meshes DIR");
  check_mesh_import_options(o.import, !o.meshes.empty(), "evaluate", "--meshes");
  if (file_extension(o.out) != ".csv") throw UsageError("--out must end in .csv, got '" + o.out + "'");
  if (o.placements < 1) throw UsageError("--placements must be >= 1");
  if (o.jobs < 1) throw UsageError("--jobs must be >= 1, got " + std::to_string(o.jobs));

  // The objects, by name or from mesh files (read lazily, one at a time).
  std::vector<std::string> names, paths;
  if (!o.objects.empty()) {
    names = catalogue_selection(o.objects);
  } else {
    paths = mesh_files_in(o.meshes);
    names = paths;
  }

  infer::InferOptions options = workload_options(o.seeds_per_type, o.query_kernels, o.steps, o.threads, o.collision_alpha);
  options.select_across_types = selection_across_types(o.selection);
  check_reachability_options(o.reachability);
  options.reachability = o.reachability;
  options.validate();
  eval::EvaluationOptions eo;
  eo.infer = options;
  eo.trial.disturbances = !o.no_disturbances;
  apply_pad_options(o.pad, &eo.trial);
  eo.placements = o.placements;
  eo.jobs = o.jobs;
  eo.seed = o.seed;
  eo.motor_profile = motor_profile_option(o.motor);
  apply_wrist_error_options(o.wrist_error, &eo);
  eo.judge = !o.no_judge;
  apply_verify_options(o.verify, &eo.choice);
  eo.choice.proxy.wall_box_width = o.pad.wall_box_width;  // the proxy's walls are the objects'
  apply_refine_options(o.refine, &eo.choice);
  eo.validate();

  const learn::GraspModels models = learn::load_models(models_file(o.models));
  const hand::HandModel hand = hand::HandModel::softhand();
  infer::check_models_match_hand(models, hand);

  std::vector<objects::Object> objs;
  for (const std::string& name : names)
    objs.push_back(paths.empty() ? named_object(name, o.pad, "evaluate") : load_user_mesh(name, o.import, "evaluate"));
  eval::TrialObserver observer;
  if (!o.scenes.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.scenes, ec);
    if (ec || !std::filesystem::is_directory(o.scenes)) throw FileError(o.scenes, "cannot create the folder");
    observer = [&](const eval::TrialRecord& r, const eval::TrialDetail& d) {
      write_file_atomic(o.scenes + "/" + eval::scene_file_name(r.object, r.placement),
                        eval::scene_json(eval::make_scene(hand, r, d, o.seed), hand));
    };
  }
  const std::vector<eval::TrialRecord> records = eval::evaluate(
      models, hand, objs, eo, [](const std::string& line) { std::fprintf(stderr, "evaluate: %s\n", line.c_str()); }, observer);
  write_file_atomic(o.out, eval::records_csv(records));
  std::printf("wrote %s: %zu trials\n", o.out.c_str(), records.size());
  std::printf("nominal judge (95%% Wilson): %s\n", lift_and_strict(records, false, true).c_str());
  if (eo.judge) std::printf("randomised judge (95%% Wilson): %s\n", lift_and_strict(records, true, true).c_str());
  const eval::Rate held = eval::held_rate(records);
  std::printf("held (a diagnostic, not a verdict: lifted, then held over the hold from its pose in the hand there): "
              "%d/%d (%.1f %%)\n",
              held.successes, held.trials, 100.0 * held.rate);
  std::fflush(stdout);
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto opts = std::make_shared<EvaluateOptions>();
  CLI::App* sub = app.add_subcommand("evaluate", "sense -> infer -> execute over a set of objects -> success table (CSV)");
  sub->footer(
      "Each object is placed on the table (placement 0 at its rest pose, further placements turned by a\n"
      "random azimuth and shifted by up to 2 cm), seen once by the default camera, and grasped by the\n"
      "method `basin reproduce` runs, at the same defaults: inference, the verification (--verify) and the\n"
      "refinement (--refine) on a proxy body, then the trial of `basin execute`, under the nominal physics\n"
      "and under the randomised judge (--no-judge: the first only). The last lines printed give the rates.\n"
      "Examples:\n"
      "  basin evaluate --models models --objects test --out results.csv\n"
      "  basin evaluate --models models --objects mug_round,jug --placements 3 --seed 2 --out results.csv\n"
      "  basin evaluate --models models --meshes scans/ --scale 0.001 --out results.csv");
  sub->add_option("--models", opts->models, "folder holding models.json (or the file itself)")->required();
  sub->add_option("--objects", opts->objects, "object names, comma separated (the catalogue's, or the real scanned meshes' of data/objects/real), or train | test | extra | dev | validation | all | real");
  sub->add_option("--meshes", opts->meshes, "a folder of meshes (.obj, .stl, .ply), metres after --scale, up along --up (default +z)");
  add_mesh_import_options(sub, &opts->import, "--meshes");
  sub->add_option("--placements", opts->placements, "placements per object")->capture_default_str();
  sub->add_option("--jobs", opts->jobs, "placements run at once (the results do not depend on it)")->capture_default_str();
  sub->add_option("--seed", opts->seed, "seed of placements, sensing noise and inference")->capture_default_str();
  sub->add_option("--motor", opts->motor,
                  "how the motor signal is executed: after-arrival (hold the hand open until the wrist arrives, then close; basin's default) or recorded (the warped demonstration's signal, as in the paper)")
      ->capture_default_str();
  sub->add_option("--seeds-per-type", opts->seeds_per_type, "initial candidates per grasp type")->capture_default_str();
  sub->add_option("--query-kernels", opts->query_kernels, "kernels per query density (K_Q)")->capture_default_str();
  sub->add_option("--steps", opts->steps, "annealing steps")->capture_default_str();
  sub->add_option("--collision-alpha", opts->collision_alpha, "collision expert: cost exp(alpha * depth) - 1, alpha in 1/m")
      ->capture_default_str();
  add_reachability_options(sub, &opts->reachability);
  add_selection_option(sub, &opts->selection);
  sub->add_option("--threads", opts->threads, "inference threads, 0: one per grasp type")->capture_default_str();
  sub->add_flag("--no-disturbances", opts->no_disturbances, "lift test only");
  add_pad_options(sub, &opts->pad);
  add_wrist_error_options(sub, &opts->wrist_error);
  add_judge_option(sub, &opts->no_judge);
  add_verify_options(sub, &opts->verify);
  add_refine_options(sub, &opts->refine);
  sub->add_option("--scenes", opts->scenes, "folder for one scene per trial (<object>__p<k>.json), for render-grasps");
  sub->add_option("--out", opts->out, "output table (.csv)")->required();
  sub->callback([opts] { run_evaluate(*opts); });
}

}  // namespace basin::cli
