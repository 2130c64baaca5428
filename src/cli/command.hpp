// src/cli/command.hpp — how the `basin` command's subcommands plug in.
//
// Each subcommand lives in its own file (cmd_<name>.cpp) and exposes one function that
// adds a CLI11 subcommand to the app and sets its callback. The CLI stays thin: parse,
// call the library, report. Exit codes: 0 success, 2 bad usage, 1 failure, with a
// one-line reason on stderr naming the file or value.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "basin/infer/pipeline.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/trial.hpp"
#include "basin/sim/world.hpp"

namespace basin::choice {
struct ChoiceOptions;
}
namespace basin::eval {
struct EvaluationOptions;
struct Rate;
struct TrialRecord;
}

namespace basin::cli {

/// Bad usage (a value out of range, an unknown name): exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A subcommand that exists in the design but is not built yet: exit 1.
class NotBuilt : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Adds a subcommand that explains it is not built yet and exits non-zero.
void add_planned_command(CLI::App& app, const std::string& name, const std::string& summary);

/// "a,b,,c" → {"a", "b", "c"}.
std::vector<std::string> split_list(const std::string& list);

/// Object names from a comma-separated list of names and set names, in order: the
/// catalogue's sets (train, test, extra, dev, validation, all) and `real`, the real scanned
/// meshes shipped in data/objects/real (real_object_names). An unknown name throws
/// std::invalid_argument listing the valid ones; a list naming no object throws UsageError.
std::vector<std::string> catalogue_selection(const std::string& list);

/// The real scanned objects shipped in data/objects/real: their names (the meshes' file
/// stems, sorted), whether a name is one, and its mesh file.
std::vector<std::string> real_object_names();
bool is_real_object_name(const std::string& name);
std::string real_object_mesh(const std::string& name);

/// The models file of a --models argument: the path itself if it ends in .json, else
/// PATH/models.json (basin learn's output folder).
std::string models_file(const std::string& path);

/// A --motor value (formats::motor_profile_from_string); an unknown one throws UsageError naming it.
formats::MotorProfile motor_profile_option(const std::string& name);

/// "sa, crs2, ..." (opt::search_method_names(), for help texts).
std::string optimizer_names();
/// --optimizer NAME and --budget N (likelihood evaluations per grasp type, 0: the annealing's).
void add_optimizer_options(CLI::App* sub, std::string* optimizer, std::int64_t* budget);
/// An --optimizer name opt::search_method_from_name does not know, or a negative --budget,
/// throws UsageError naming it (the optimiser's with the known names).
void check_optimizer_options(const std::string& optimizer, std::int64_t budget);

/// Adds --selection (across-types | per-type, default across-types: the paper's) to `sub`:
/// whether the selection steps rank all grasp types' candidates together or each type's
/// alone (infer::InferOptions::select_across_types). selection_across_types throws
/// UsageError naming an unknown value.
inline constexpr const char* kDefaultSelection = "across-types";
/// The verification step's K for evaluate and reproduce (basin's method, decided on the dev
/// set: docs/decisions.md); 0 is the paper's "execute the best grasp".
/// The library's choice::ChoiceOptions::verify_top and `basin infer` default to 0.
inline constexpr int kDefaultVerifyTop = 5;
/// The local refinement's offset for evaluate and reproduce (basin's method, decided on fresh
/// dev seeds by a rule written before the runs: docs/decisions.md); 0 turns it off. The library's
/// choice::ChoiceOptions::refine_offset_m defaults to 0.
inline constexpr double kDefaultRefineMetres = 0.02;
void add_selection_option(CLI::App* sub, std::string* selection);
bool selection_across_types(const std::string& selection);

/// The simulated hand's pad friction: the hand–object Coulomb μ (sim::WorldOptions::friction,
/// as --friction; < 0, the default: the object's Object::friction) and the soft-pad rolling
/// and spinning friction (pad_rolling_friction, pad_spinning_friction, as --pad-rolling /
/// --pad-spinning, metres; 0 0: rigid point contacts).
/// Also the grip: the tendon tension's cap λ_max (max_tendon_tension, as --tendon-max, N·m),
/// the motor's torque limit, which sets how hard the closed hand squeezes; the tendon's
/// stiffness k_t (tendon_stiffness, as --tendon-stiffness, N·m/rad: at the cap the tendon is
/// stretched λ_max/k_t, which it gives back when a blocked finger is freed) and the joints'
/// viscous damping b (joint_damping, as --joint-damping, N·m·s/rad); and the squeeze
/// (sim::TrialOptions::squeeze_duration, as --squeeze, s; 0: none): after closing, the motor
/// drives on until the tendon pulls at its cap.
struct PadFriction {
  double friction = sim::WorldOptions{}.friction;
  double rolling = sim::WorldOptions{}.pad_rolling_friction;
  double spinning = sim::WorldOptions{}.pad_spinning_friction;
  double tendon_max = sim::WorldOptions{}.max_tendon_tension;
  double tendon_stiffness = sim::WorldOptions{}.tendon_stiffness;
  double joint_damping = sim::WorldOptions{}.joint_damping;
  double squeeze = sim::TrialOptions{}.squeeze_duration;
  /// The simulated objects' walls: rings of flat boxes about this wide, m (the catalogue's and
  /// the proxy's; objects::CatalogueOptions, objects::ProxyOptions::wall_box_width).
  double wall_box_width = objects::CatalogueOptions{}.wall_box_width;
};
void add_pad_options(CLI::App* sub, PadFriction* pad);
/// Copies the pad friction and the tendon cap into `trial->world` and the squeeze into
/// `trial`; a non-finite value, a negative pad length or squeeze, a given --friction that is
/// not > 0 or a --tendon-max, --tendon-stiffness or --joint-damping that is not > 0 throws
/// UsageError naming it.
void apply_pad_options(const PadFriction& pad, sim::TrialOptions* trial);
/// The catalogue's options --wall-box-width gives (UsageError naming a value out of
/// [objects::kMinWallBoxWidth, objects::kMaxWallBoxWidth]).
objects::CatalogueOptions catalogue_options(const PadFriction& pad);

/// Adds the reachability flags to `sub`, bound to `reachability`: --start-penetration (m, ≥ 0,
/// inf: not checked; start_penetration, the deepest the cloud may reach into the open hand
/// where a plan starts) and --reachable-search (during_search: refuse annealing steps whose
/// plan would be unreachable; off by default, a deviation). check_reachability_options
/// throws UsageError naming a bad value.
void add_reachability_options(CLI::App* sub, infer::ReachabilityOptions* reachability);
void check_reachability_options(const infer::ReachabilityOptions& reachability);

/// Inference options for a CLI workload: seeds per type, K_Q, annealing steps, threads
/// (0: one per grasp type; the query densities use the same count, or 2) and the collision
/// α; the default selection steps beyond `steps` are dropped so short runs stay valid.
/// Not validated (callers set more fields first).
infer::InferOptions workload_options(int seeds, int query_kernels, int steps, int threads, double collision_alpha);

/// Adds the flags of how a user mesh is read (objects::MeshImport), bound to `import`:
/// --scale, --up, --density and --mass, each described as applying with `mesh_flag`
/// ("--mesh" or "--meshes").
void add_mesh_import_options(CLI::App* sub, objects::MeshImport* import, const std::string& mesh_flag);
/// UsageError "<command>: --up applies to --mesh only" when one of those flags is set to other
/// than its default without a mesh (a flag at its default, as a written configuration holds
/// every flag, changes nothing); UsageError naming the flag for a bad value.
void check_mesh_import_options(const objects::MeshImport& import, bool mesh_given, const std::string& command,
                               const std::string& mesh_flag);

/// An error of execution for execute, evaluate and reproduce (eval::EvaluationOptions::wrist_error_*):
/// --wrist-error (m), --wrist-error-deg and --wrist-error-seed. check_wrist_error_options
/// throws UsageError naming a value that is not finite and >= 0; apply_wrist_error_options
/// checks them and copies them into `evaluation` (degrees to radians).
struct WristErrorOptions {
  double metres = 0.0;
  double degrees = 0.0;
  std::uint64_t seed = 1;
};
void add_wrist_error_options(CLI::App* sub, WristErrorOptions* error);
void check_wrist_error_options(const WristErrorOptions& error);
void apply_wrist_error_options(const WristErrorOptions& error, eval::EvaluationOptions* evaluation);

/// --no-judge for evaluate and reproduce: the randomised judge's trial off
/// (eval::EvaluationOptions::judge), the nominal verdicts only.
void add_judge_option(CLI::App* sub, bool* no_judge);
/// A rate as "12/15 (80%)", and its 95 % Wilson interval as "[55%, 93%]".
std::string percent(const eval::Rate& rate);
std::string interval(const eval::Rate& rate);
/// "lift 12/15 (80%), strict 11/15 (73%)": the rates of `records` under the randomised judge
/// (`judged`) or the nominal one, with their 95 % Wilson intervals if `intervals`.
std::string lift_and_strict(const std::vector<eval::TrialRecord>& records, bool judged, bool intervals);

/// The verification step (choice::ChoiceOptions::verify_top) for evaluate, reproduce and
/// infer: --verify K tries the first K ranked grasps on a proxy body guessed from the cloud and
/// executes (infer: writes first) the first that lifts it (0: the paper's best grasp).
/// apply_verify_options throws UsageError naming a bad value, else copies it into `options`.
struct VerifyOptions {
  int top = 0;
};
void add_verify_options(CLI::App* sub, VerifyOptions* verify);
void apply_verify_options(const VerifyOptions& verify, choice::ChoiceOptions* options);

/// The local refinement on the proxy (choice::ChoiceOptions::refine_offset_m and refine;
/// on by default, kDefaultRefineMetres) for evaluate and reproduce: --refine M tries the plan about
/// to be executed and six copies moved by +-M metres along its final wrist frame's axes on the
/// proxy, each also under --refine-errors E wrist errors of --verify-error metres and
/// --verify-error-deg degrees (choice::ProxyCheck), and executes the one that lifts it most
/// often. apply_refine_options throws UsageError naming a bad value, else copies them in.
struct RefineOptions {
  double metres = kDefaultRefineMetres;
  int errors = 2;
  double error_metres = 0.003;
  double error_degrees = 2.0;
};
void add_refine_options(CLI::App* sub, RefineOptions* refine);
void apply_refine_options(const RefineOptions& refine, choice::ChoiceOptions* options);

/// A mesh's own import settings: the file FILE.json beside the mesh FILE (scans/mug.stl →
/// scans/mug.stl.json), a JSON object with any of "scale", "up", "density", "mass_kg"
/// (objects::MeshImport's fields). Its fields replace `defaults` (the command's flags), so a
/// folder of meshes in different units or of known masses runs with one command. No such file:
/// `defaults`. Throws basin::FileError naming the sidecar for bad JSON, an unknown key, a value
/// of the wrong kind, or a value MeshImport::validate refuses.
std::string mesh_import_sidecar_path(const std::string& mesh_path);
/// `from_sidecar` (if given) says whether a sidecar was read.
objects::MeshImport mesh_import_with_sidecar(const std::string& mesh_path, const objects::MeshImport& defaults,
                                             bool* from_sidecar = nullptr);

/// A user's mesh file as an Object (objects::object_from_mesh, with the import of
/// mesh_import_with_sidecar: the flags, replaced by the mesh's sidecar where it has one, which
/// is then announced), announced on stderr as
/// "<command>: <path>: X x Y x Z m, M kg (<material>)" so that a wrong unit, up axis or mass
/// shows before a run; a mesh that would topple from its rest pose gets a warning naming --up.
objects::Object load_user_mesh(const std::string& path, const objects::MeshImport& import, const std::string& command);
/// A name of catalogue_selection's as an object: a catalogue object made with the walls'
/// box width of `pad`, or a real scanned mesh loaded with its side-car (load_user_mesh).
objects::Object named_object(const std::string& name, const PadFriction& pad, const std::string& command);

/// The .obj, .stl and .ply files directly in `folder`, sorted by path. Throws basin::FileError
/// if `folder` is not a folder or holds no such file.
std::vector<std::string> mesh_files_in(const std::string& folder);

}  // namespace basin::cli
