// `basin execute` — simulate one grasp of a plan on an object → verdict (JSON).
//
//   basin execute --grasp PLAN.json [--index K] --object NAME | --mesh FILE [--scale S]
//                 [--record FILE.csv] [--no-disturbances] [--full-phases] [--time-step S] [--friction MU]
//                 [--wrist-error M --wrist-error-deg D --wrist-error-seed K] --out TRIAL.json
//
// Runs the grasp trial of sim/trial.hpp (approach, close, settle, lift 0.2 m, hold 2 s,
// six disturbances of the object's weight; the hold and each disturbance end early once hand
// and object are at rest and no verdict can change, unless --full-phases) with the shipped
// SoftHand, and writes the
// verdict: success_lift, success_strict, displacement_m, rotation_deg, the held diagnostic
// (held, seat_displacement_m, seat_rotation_deg), reason, the equilibrium state and
// timings. --wrist-error moves the grasp's whole wrist trajectory rigidly by exactly M metres
// and turns it by exactly D degrees about its final position, in directions drawn from
// Rng(K) (formats::random_wrist_error; the error is written as "wrist_error"). --record writes
// the recorded trajectory (every 10 ms) as CSV. --time-step runs the simulator at another
// fixed step than its 1 ms (below the joints' stability bound, sim/world.hpp), a lever
// measured against the nominal trial in docs/performance-trial.md. The last line
// printed is "success_lift: true|false  success_strict: true|false".
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/core/rng.hpp"
#include "basin/formats/grasp_plan.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/trial.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {
namespace {

struct ExecuteOptions {
  std::string grasp;
  int index = 0;
  std::string object;
  std::string mesh;
  objects::MeshImport import;
  std::string record;
  std::string out;
  bool no_disturbances = false;
  bool full_phases = false;
  PadFriction pad;
  WristErrorOptions wrist_error;
  double record_interval = 0.01;
  double time_step = 0.001;
};

void run_execute(const ExecuteOptions& o, const CLI::App& sub) {
  if (o.object.empty() == o.mesh.empty()) throw UsageError("execute: give exactly one of --object NAME or --mesh FILE");
  check_mesh_import_options(o.import, !o.mesh.empty(), "execute", "--mesh");
  check_wrist_error_options(o.wrist_error);
  if (file_extension(o.out) != ".json") throw UsageError("--out must end in .json, got '" + o.out + "'");
  if (!o.record.empty() && file_extension(o.record) != ".csv") throw UsageError("--record must end in .csv, got '" + o.record + "'");
  sim::TrialOptions options;
  options.disturbances = !o.no_disturbances;
  options.rest.enabled = !o.full_phases;
  apply_pad_options(o.pad, &options);
  const hand::HandModel hand = hand::HandModel::softhand();
  if (sub.count("--time-step") > 0) {
    const double bound = sim::max_stable_time_step(hand, options.world);
    if (!std::isfinite(o.time_step) || o.time_step <= 0.0 || o.time_step >= bound)
      throw UsageError("--time-step must be > 0 and below the joints' stability bound " + std::to_string(bound) + " s, got " +
                       std::to_string(o.time_step));
    options.world.time_step = o.time_step;
    options.world.allow_large_step = o.time_step > 0.001;
  }
  options.record_interval = o.record.empty() ? 0.0 : o.record_interval;
  options.validate();
  const formats::GraspPlan plan = formats::load_grasp_plan(o.grasp);
  if (plan.grasps.empty()) throw FileError(o.grasp, "the plan holds no grasp");
  if (o.index < 0 || o.index >= static_cast<int>(plan.grasps.size()))
    throw UsageError("--index " + std::to_string(o.index) + " is out of range: the plan holds " +
                     std::to_string(plan.grasps.size()) + " grasp(s)");
  // The error of execution, from its own stream Rng(--wrist-error-seed); of size 0 the plan is
  // executed exactly as given (not passed through with_wrist_error, which would round).
  Rng error_rng(o.wrist_error.seed);
  const formats::WristError error =
      formats::random_wrist_error(o.wrist_error.metres, o.wrist_error.degrees * M_PI / 180.0, error_rng);
  const bool moved = o.wrist_error.metres > 0 || o.wrist_error.degrees > 0;
  const formats::Grasp& planned = plan.grasps[static_cast<std::size_t>(o.index)];
  const formats::Grasp grasp = moved ? formats::with_wrist_error(planned, error) : planned;
  const objects::Object object = o.object.empty() ? load_user_mesh(o.mesh, o.import, "execute") : named_object(o.object, o.pad, "execute");
  std::fprintf(stderr, "execute: grasp %d (%s) of %s on %s...\n", o.index, grasp.type.c_str(), o.grasp.c_str(), object.name.c_str());
  if (moved)
    std::fprintf(stderr, "execute: the wrist trajectory moved by %.2f mm and turned by %.3f deg (--wrist-error-seed %llu)\n",
                 1000.0 * error.shift.norm(), error.rotation.norm() * 180.0 / M_PI,
                 static_cast<unsigned long long>(o.wrist_error.seed));
  const sim::TrialResult result = sim::run_trial(hand, object, grasp, options);
  nlohmann::json verdict = nlohmann::json::parse(sim::trial_to_json(result, hand, object.name, grasp.type, o.index));
  verdict["wrist_error"] = {{"m", o.wrist_error.metres},
                            {"deg", o.wrist_error.degrees},
                            {"seed", o.wrist_error.seed},
                            {"shift_m", {error.shift.x(), error.shift.y(), error.shift.z()}},
                            {"rotation_rad", {error.rotation.x(), error.rotation.y(), error.rotation.z()}}};
  write_file_atomic(o.out, verdict.dump(2) + "\n");
  if (!o.record.empty()) sim::write_trial_csv(o.record, result, hand);
  std::printf("wrote %s: %s after %.2f s simulated (%ld steps) in %.2f s\n", o.out.c_str(),
              result.reason.empty() ? "all tests passed" : result.reason.c_str(), result.simulated_time_s, result.steps,
              result.wall_time_s);
  if (!o.record.empty()) std::printf("wrote %s: %zu samples\n", o.record.c_str(), result.trajectory.size());
  if (std::isfinite(result.seat_displacement_m))
    std::printf("held (diagnostic, re-seating during the lift allowed): %s; the lift re-seated the object by %.1f cm, %.1f deg\n",
                result.held ? "true" : "false", 100.0 * result.seat_displacement_m, result.seat_rotation_deg);
  std::printf("success_lift: %s  success_strict: %s\n", result.success_lift ? "true" : "false",
              result.success_strict ? "true" : "false");
  std::fflush(stdout);
}

}  // namespace

void add_execute_command(CLI::App& app) {
  auto opts = std::make_shared<ExecuteOptions>();
  CLI::App* sub = app.add_subcommand("execute", "simulate one grasp on an object -> verdict (JSON)");
  sub->footer(
      "The object rests on the table at its rest pose; the SoftHand follows the grasp's wrist trajectory\n"
      "and motor signal, closes fully, settles, lifts 0.2 m, holds 2 s, and (unless --no-disturbances)\n"
      "resists forces equal to the object's weight along +-x, +-y, +-z for 2 s each. success_lift: the\n"
      "object moved < 5 cm and turned < 15 deg relative to the palm during the hold; success_strict:\n"
      "likewise under every disturbance (both from the object's pose in the hand at the equilibrium, on the\n"
      "table). held, a diagnostic: the object came up with the hand and moved < 5 cm, turned < 15 deg over\n"
      "the hold from its pose in the hand when the hold began (re-seating during the lift allowed: was it\n"
      "lifted and held?). The grasp plan format is documented in sim/grasp_plan.hpp.\n"
      "Examples:\n"
      "  basin execute --grasp plan.json --object saucepan --out trial.json\n"
      "  basin execute --grasp plan.json --index 2 --mesh scan.stl --scale 0.001 --record run.csv --out trial.json");
  sub->add_option("--grasp", opts->grasp, "grasp plan (JSON, format_version 1)")->required();
  sub->add_option("--index", opts->index, "which grasp of the plan (0-based)")->capture_default_str();
  sub->add_option("--object", opts->object, "object name: the catalogue's or a real scanned mesh's (see basin objects --list)");
  sub->add_option("--mesh", opts->mesh, "a mesh file (OBJ, STL, PLY), metres after --scale, up along --up (default +z)");
  add_mesh_import_options(sub, &opts->import, "--mesh");
  add_pad_options(sub, &opts->pad);
  add_wrist_error_options(sub, &opts->wrist_error);
  sub->add_flag("--no-disturbances", opts->no_disturbances, "stop after the hold (lift test only)");
  sub->add_flag("--full-phases", opts->full_phases,
                "run the hold and every disturbance for its full 2 s (no rest rule: by default a phase ends once hand and "
                "object are at rest and no verdict can change, sim/trial.hpp)");
  sub->add_option("--time-step", opts->time_step,
                  "the simulator's fixed time step (s), below the joints' stability bound (sim/world.hpp; 2.36 ms for the "
                  "SoftHand); a lever measured in docs/performance-trial.md, not the nominal trial")
      ->capture_default_str();
  sub->add_option("--record", opts->record, "write the trajectory (every 10 ms) as CSV");
  sub->add_option("--record-interval", opts->record_interval, "seconds between recorded samples")->capture_default_str();
  sub->add_option("--out", opts->out, "output verdict (.json)")->required();
  sub->callback([opts, sub] { run_execute(*opts, *sub); });
}

}  // namespace basin::cli
