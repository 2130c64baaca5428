// `basin infer` — learned models + one cloud of a novel object → ranked grasps (JSON).
//
//   basin infer --models DIR --cloud FILE [--seed S] [--trace FILE.csv] [--top K]
//               [--seeds-per-type N] [--query-kernels K] [--steps N] [--threads N] [--types a,b]
//               [--objective eq21|eq22|eq24] [--cutoff N] [--collision-alpha A]
//               [--optimizer sa|crs2|isres|esch|direct|mlsl|ceres|sa+ceres|multistart-ceres] [--budget N]
//               [--selection across-types|per-type] [--reachable-search] [--verify K]
//               [--quiet] --out grasps.json
//
// Runs the inference pipeline of infer/pipeline.hpp (paper Sec. VI) with the shipped
// SoftHand: object model, query densities (Alg. 1), seeds, the paper's simulated annealing
// with selection at steps 1 and 50 (or another optimiser inside the same population
// strategy, --optimizer, as `basin bench` and `basin reproduce` run them), ranking by the
// normalised likelihood (Eq. 24), reachability pruning. The output is a grasp plan (sim/grasp_plan.hpp) that
// `basin execute` plays, best grasp first, with each grasp's type, example, likelihood,
// terms, wrist pose, configuration and joint names. The cloud's frame is the world frame
// with the table top at z = 0 (as `basin sense` writes clouds). --trace writes one row per
// annealing step and grasp type. --verify K (past the paper) tries the first K grasps, lift
// test only, on a proxy body guessed from the cloud (objects/proxy.hpp) and writes the first
// that lifts it first (the others keep their order); `basin execute` then plays it by
// default. Progress goes to stderr; the same seed gives the same file.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "basin/choice/options.hpp"
#include "basin/choice/proxy_choice.hpp"
#include "basin/cloud/mesh.hpp"
#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/core/rng.hpp"
#include "basin/formats/grasp_plan.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/learn/grasp_model.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {
namespace {

struct InferCliOptions {
  std::string models;
  std::string cloud;
  std::string collision_cloud;
  std::uint64_t seed = 1;
  std::string trace;
  std::string out;
  int top = 10;
  int seeds_per_type = infer::InferOptions{}.seeds;
  int query_kernels = 10000;
  int steps = 500;
  double collision_alpha = 100.0;
  int threads = 0;
  double cutoff = infer::QueryOptions{}.cutoff_sigmas;
  std::vector<std::string> types;
  std::string objective = "eq21";
  bool quiet = false;
  std::string motor = "after-arrival";
  infer::ReachabilityOptions reachability;  // --start-penetration, --reachable-search
  std::string optimizer = "sa";
  std::int64_t budget = 0;
  std::string selection = kDefaultSelection;
  VerifyOptions verify{0};  // infer writes the planner's ranking unless asked
};

/// The inference's options and the verification's (--verify), every flag checked before any
/// file is read (UsageError or std::invalid_argument naming it: exit 2).
infer::InferOptions inference_options(const InferCliOptions& o, choice::ChoiceOptions* choosing) {
  infer::InferOptions options = workload_options(o.seeds_per_type, o.query_kernels, o.steps, o.threads, o.collision_alpha);
  options.top = o.top;
  options.query.cutoff_sigmas = o.cutoff;
  options.types = o.types;
  options.likelihood.objective = infer::objective_from_string(o.objective);
  check_optimizer_options(o.optimizer, o.budget);
  options.optimizer = o.optimizer;
  options.budget = o.budget;
  options.select_across_types = selection_across_types(o.selection);
  check_reachability_options(o.reachability);
  options.reachability = o.reachability;
  apply_verify_options(o.verify, choosing);
  choosing->validate();
  options.validate();
  return options;
}

/// --verify: the first K grasps of `plan` tried on a proxy body guessed from the cloud; the
/// first that lifts it moves to the front, the others keep their order.
choice::ProxyChoice verify_first(const InferCliOptions& o, const cloud::PointCloud& cloud, const hand::HandModel& hand,
                                 const choice::ChoiceOptions& choosing, formats::GraspPlan* plan) {
  objects::Object proxy;
  try {
    proxy = objects::proxy_from_cloud(cloud, choosing.proxy);
  } catch (const std::invalid_argument& e) {
    throw FileError(o.cloud, std::string("--verify: no proxy body can be made of this cloud: ") + e.what());
  }
  if (!o.quiet)
    std::fprintf(stderr, "infer: verifying the first %d grasps on a proxy body (%.3f kg, %.3f m tall)\n", o.verify.top,
                 proxy.mass_kg, proxy.bounds_max.z());
  // each grasp as `basin execute` will read it back (the file's quaternions renormalised)
  const formats::GraspPlan as_read = formats::parse_grasp_plan(formats::grasp_plan_to_json(*plan), o.out);
  const choice::ProxyChoice verified = choice::choose_on_proxy(
      hand, proxy, as_read.grasps, static_cast<std::size_t>(choosing.verify_top), sim::TrialOptions{});
  if (verified.index && *verified.index > 0) {
    const auto first = plan->grasps.begin();
    const auto chosen = first + static_cast<std::ptrdiff_t>(*verified.index);
    std::rotate(first, chosen, chosen + 1);
  }
  return verified;
}

void print_ranking(const InferCliOptions& o, const infer::InferResult& result) {
  std::printf("wrote %s: %zu grasps (%d ranked, %d unreachable pruned) in %.2f s\n", o.out.c_str(),
              result.grasps.size(), result.ranked, result.unreachable, result.total_s);
  std::printf("%-4s %-8s %-8s %12s %10s %10s %10s\n", "rank", "type", "example", "likelihood", "config", "query",
              "collision");
  for (std::size_t i = 0; i < result.grasps.size(); ++i) {
    const infer::RankedGrasp& g = result.grasps[i];
    std::printf("%-4zu %-8s %-8d %12.4f %10.4f %10.4f %10.4f\n", i, g.type.c_str(), g.example_id, g.likelihood(),
                g.terms.config, g.terms.query, g.terms.collision);
  }
}

void run_infer(const InferCliOptions& o) {
  if (file_extension(o.out) != ".json") throw UsageError("--out must end in .json, got '" + o.out + "'");
  if (!o.trace.empty() && file_extension(o.trace) != ".csv") throw UsageError("--trace must end in .csv, got '" + o.trace + "'");
  const formats::MotorProfile motor = motor_profile_option(o.motor);
  choice::ChoiceOptions choosing;  // the verification only (--verify)
  infer::InferOptions options = inference_options(o, &choosing);
  const learn::GraspModels models = learn::load_models(models_file(o.models));
  const cloud::PointCloud cloud = cloud::load_cloud(o.cloud);
  cloud::PointCloud collision_cloud;
  if (!o.collision_cloud.empty()) {
    collision_cloud = cloud::load_cloud(o.collision_cloud);
    options.collision_cloud = &collision_cloud;
  }
  const hand::HandModel hand = hand::HandModel::softhand();
  Rng rng(o.seed);
  const infer::Progress progress = [&o](const std::string& line) {
    if (!o.quiet) std::fprintf(stderr, "%s\n", line.c_str());
  };
  const infer::InferResult result = infer::infer(models, cloud, hand, options, rng, progress);
  formats::GraspPlan plan = infer::to_grasp_plan(result, hand, "", motor);
  const bool verifies = choosing.verifies() && !plan.grasps.empty();
  const choice::ProxyChoice verified = verifies ? verify_first(o, cloud, hand, choosing, &plan) : choice::ProxyChoice{};
  write_file_atomic(o.out, formats::grasp_plan_to_json(plan));
  if (!o.trace.empty()) {
    std::ostringstream csv;
    infer::write_trace_csv(csv, result);
    write_file_atomic(o.trace, csv.str());
  }
  print_ranking(o, result);
  if (verifies && verified.index)
    std::printf("verified: rank %zu lifted the proxy body (%d tried); it is the plan's first grasp\n", *verified.index,
                verified.tried);
  else if (verifies)
    std::printf("verified: none of the first %d lifted the proxy body (%d tried); the plan keeps the ranking\n",
                std::min(o.verify.top, static_cast<int>(plan.grasps.size())), verified.tried);
  if (!o.trace.empty()) std::printf("wrote %s\n", o.trace.c_str());
  std::fflush(stdout);
}

}  // namespace

void add_infer_command(CLI::App& app) {
  auto opts = std::make_shared<InferCliOptions>();
  CLI::App* sub = app.add_subcommand("infer", "models + cloud -> ranked grasps (JSON grasp plan), optional trace CSV");
  sub->footer(
      "The paper's inference (Sec. VI): query densities of every contact model on the object's cloud,\n"
      "seeds per grasp type, simulated annealing (500 steps, T 1 -> 0.1, selection of the best 10 % of\n"
      "all types' candidates at steps 1 and 50 by the normalised likelihood with the collision expert;\n"
      "--selection per-type keeps 10 % of each type), ranking across types by Eq. 24, reachability\n"
      "pruning (table plane z = 0). The output is a grasp plan for `basin execute`.\n"
      "Examples:\n"
      "  basin infer --models models --cloud mug.pcd --out grasps.json\n"
      "  basin infer --models models --cloud mug.pcd --seed 3 --top 5 --trace trace.csv --out grasps.json");
  sub->add_option("--models", opts->models, "folder holding models.json (or the file itself)")->required();
  sub->add_option("--cloud", opts->cloud, "the object's cloud (.pcd or .ply), world frame, table at z = 0")->required();
  sub->add_option("--seed", opts->seed, "seed of every random choice")->capture_default_str();
  sub->add_option("--top", opts->top, "grasps to write, best first")->capture_default_str();
  add_verify_options(sub, &opts->verify);
  sub->add_option("--seeds-per-type", opts->seeds_per_type, "initial candidates per grasp type")->capture_default_str();
  sub->add_option("--query-kernels", opts->query_kernels, "kernels per query density (K_Q)")->capture_default_str();
  sub->add_option("--steps", opts->steps, "annealing steps")->capture_default_str();
  sub->add_option("--motor", opts->motor,
                  "how the motor signal is executed: after-arrival (hold the hand open until the wrist arrives, then close; basin's default) or recorded (the warped demonstration's signal, as in the paper)")
      ->capture_default_str();
  sub->add_option("--collision-cloud", opts->collision_cloud,
                  "score the collision expert against this cloud (.pcd or .ply, same frame) instead of --cloud");
  sub->add_option("--collision-alpha", opts->collision_alpha, "collision expert: cost exp(alpha * depth) - 1, alpha in 1/m")
      ->capture_default_str();
  add_reachability_options(sub, &opts->reachability);
  add_optimizer_options(sub, &opts->optimizer, &opts->budget);
  add_selection_option(sub, &opts->selection);
  sub->add_option("--threads", opts->threads, "threads, 0: one per grasp type (the result does not depend on it)")
      ->capture_default_str();
  sub->add_option("--cutoff", opts->cutoff, "query-density kernel cut-off, in sigma_p")->capture_default_str();
  sub->add_option("--types", opts->types, "grasp types to search (default: all)")->delimiter(',');
  sub->add_option("--objective", opts->objective, "annealing objective: eq21 (paper), eq22, eq24")->capture_default_str();
  sub->add_option("--trace", opts->trace, "write the annealing trace (.csv)");
  sub->add_flag("--quiet", opts->quiet, "no progress on stderr");
  sub->add_option("--out", opts->out, "output grasp plan (.json)")->required();
  sub->callback([opts] { run_infer(*opts); });
}

}  // namespace basin::cli
