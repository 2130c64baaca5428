#include "commands.hpp"

#include "command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "basin/choice/options.hpp"
#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/formats/json_io.h"
#include "basin/eval/experiment.hpp"
#include "basin/eval/statistics.hpp"
#include "basin/objects/object.hpp"
#include "basin/optimizers/population_search.hpp"

namespace basin::cli {

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<std::string> catalogue_selection(const std::string& list) {
  std::vector<std::string> names;
  for (const std::string& n : split_list(list)) {
    if (n == "all") {
      for (const std::string& c : objects::catalogue_names()) names.push_back(c);
    } else if (n == "train" || n == "test" || n == "extra" || n == "dev") {
      for (const std::string& c : objects::catalogue_names(n)) names.push_back(c);
    } else if (n == "validation") {
      for (const std::string& c : objects::validation_names()) names.push_back(c);
    } else if (n == "real") {
      for (const std::string& c : real_object_names()) names.push_back(c);
    } else if (objects::is_catalogue_name(n) || is_real_object_name(n)) {
      names.push_back(n);
    } else {
      try {
        objects::make_object(n);  // throws std::invalid_argument naming the valid names
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string(e.what()) +
                                    "; sets: train, test, extra, dev, validation, all, real; the real scanned "
                                    "objects: basin objects --list --set real");
      }
    }
  }
  if (names.empty()) throw UsageError("the object list '" + list + "' names no object");
  return names;
}

std::vector<std::string> real_object_names() {
  std::vector<std::string> names;
  for (const std::string& path : mesh_files_in(data_path("objects/real")))  // sorted
    if (file_extension(path) == ".ply") names.push_back(std::filesystem::path(path).stem().string());
  return names;
}

bool is_real_object_name(const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos || name.find('.') != std::string::npos) return false;
  std::error_code ec;
  return std::filesystem::is_regular_file(real_object_mesh(name), ec);
}

std::string real_object_mesh(const std::string& name) { return data_path("objects/real/" + name + ".ply"); }

formats::MotorProfile motor_profile_option(const std::string& name) {
  try {
    return formats::motor_profile_from_string(name);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--motor: ") + e.what());
  }
}

std::string optimizer_names() {
  std::string list;
  for (const std::string& k : opt::search_method_names()) list += (list.empty() ? "" : ", ") + k;
  return list;
}

void add_optimizer_options(CLI::App* sub, std::string* optimizer, std::int64_t* budget) {
  sub->add_option("--optimizer", *optimizer,
                  "optimiser inside the population strategy: " + optimizer_names() + " (sa: the paper's annealing)")
      ->capture_default_str();
  sub->add_option("--budget", *budget, "likelihood evaluations per grasp type (0: what the annealing spends)")
      ->capture_default_str();
}

void check_optimizer_options(const std::string& optimizer, std::int64_t budget) {
  try {
    opt::search_method_from_name(optimizer);  // the library's list of names is the one authority
  } catch (const std::invalid_argument&) {
    throw UsageError("--optimizer: unknown optimiser '" + optimizer + "' (known: " + optimizer_names() + ")");
  }
  if (budget < 0) throw UsageError("--budget must be >= 0 (0: what the annealing spends), got " + std::to_string(budget));
}

void add_selection_option(CLI::App* sub, std::string* selection) {
  sub->add_option("--selection", *selection,
                  "how the selection steps rank candidates: across-types (all grasp types ranked together by Eq. 24, "
                  "as the paper's Sec. VI.E) or per-type (each type keeps its own best 10%)")
      ->capture_default_str();
}

bool selection_across_types(const std::string& selection) {
  if (selection == "per-type") return false;
  if (selection == "across-types") return true;
  throw UsageError("--selection: unknown value '" + selection + "' (known: per-type, across-types)");
}

void add_pad_options(CLI::App* sub, PadFriction* pad) {
  sub->add_option("--friction", pad->friction,
                  "hand-object Coulomb friction coefficient (default: the object's, 1.0 for the SoftHand's pads)");
  sub->add_option("--pad-rolling", pad->rolling,
                  "soft-pad rolling friction of hand-object contacts, m (moment per newton of normal force; 0 with "
                  "--pad-spinning 0: rigid point contacts)")
      ->capture_default_str();
  sub->add_option("--pad-spinning", pad->spinning, "soft-pad spinning (torsional) friction of hand-object contacts, m")
      ->capture_default_str();
  sub->add_option("--tendon-max", pad->tendon_max,
                  "the tendon tension's cap (the motor's torque limit), N m: how hard the closed hand squeezes")
      ->capture_default_str();
  sub->add_option("--tendon-stiffness", pad->tendon_stiffness,
                  "the tendon's stiffness k_t, N m/rad (at the cap it is stretched tendon-max/k_t, given back when a "
                  "blocked finger is freed; keep 0.001 s x (1 + 16 k_t) / joint-damping < 2 for a stable step)")
      ->capture_default_str();
  sub->add_option("--joint-damping", pad->joint_damping, "the hand joints' viscous damping b, N m s/rad")
      ->capture_default_str();
  sub->add_option("--wall-box-width", pad->wall_box_width,
                  "the simulated objects' walls (the catalogue's and the verification proxy's) are rings of flat "
                  "boxes about this wide, m (the meshes and clouds stay round)")
      ->capture_default_str();
  sub->add_option("--squeeze", pad->squeeze,
                  "seconds over which, once the hand has closed, the motor drives on until the tendon pulls at "
                  "tendon-max (a position-controlled motor closing on an object ends at its current limit); 0: no squeeze")
      ->capture_default_str();
}

namespace {
// A flag's value that must be finite and >= 0 (UsageError naming the flag and the value).
void require_finite_non_negative(double v, const char* flag) {
  if (!std::isfinite(v) || v < 0.0) throw UsageError(std::string(flag) + " must be finite and >= 0, got " + std::to_string(v));
}
}  // namespace

void apply_pad_options(const PadFriction& pad, sim::TrialOptions* trial) {
  sim::WorldOptions* world = &trial->world;
  const auto check = require_finite_non_negative;
  // --friction at its default (-1) means the object's own; any other value must be a μ > 0.
  if (pad.friction != sim::WorldOptions{}.friction && !(std::isfinite(pad.friction) && pad.friction > 0.0))
    throw UsageError("--friction must be finite and > 0 (omit it for the object's own), got " +
                     std::to_string(pad.friction));
  world->friction = pad.friction;
  check(pad.rolling, "--pad-rolling");
  check(pad.spinning, "--pad-spinning");
  world->pad_rolling_friction = pad.rolling;
  world->pad_spinning_friction = pad.spinning;
  auto positive = [](double v, const char* flag) {
    if (!(std::isfinite(v) && v > 0.0)) throw UsageError(std::string(flag) + " must be finite and > 0, got " + std::to_string(v));
    return v;
  };
  world->max_tendon_tension = positive(pad.tendon_max, "--tendon-max");
  world->tendon_stiffness = positive(pad.tendon_stiffness, "--tendon-stiffness");
  world->joint_damping = positive(pad.joint_damping, "--joint-damping");
  check(pad.squeeze, "--squeeze");
  trial->squeeze_duration = pad.squeeze;
  catalogue_options(pad);  // --wall-box-width checked with the rest
}

objects::CatalogueOptions catalogue_options(const PadFriction& pad) {
  if (!(pad.wall_box_width >= objects::kMinWallBoxWidth && pad.wall_box_width <= objects::kMaxWallBoxWidth)) {
    char range[64];
    std::snprintf(range, sizeof range, "[%g, %g]", objects::kMinWallBoxWidth, objects::kMaxWallBoxWidth);
    throw UsageError(std::string("--wall-box-width must be in ") + range + " m, got " + std::to_string(pad.wall_box_width));
  }
  objects::CatalogueOptions catalogue;
  catalogue.wall_box_width = pad.wall_box_width;
  return catalogue;
}

void add_reachability_options(CLI::App* sub, infer::ReachabilityOptions* reachability) {
  sub->add_option("--start-penetration", reachability->start_penetration,
                  "the deepest (m) the cloud may reach into the open hand where a plan starts (its first waypoint); "
                  "deeper starts are pruned (a deviation from the paper; inf: not checked, as in the paper)")
      ->capture_default_str();
  sub->add_flag("--reachable-search", reachability->during_search,
                "refuse every annealing step whose plan would be unreachable (table, workspace, start in collision), "
                "so that survivors stay reachable (a deviation from the paper, off by default)");
}

void check_reachability_options(const infer::ReachabilityOptions& reachability) {
  if (!(reachability.start_penetration >= 0.0))
    throw UsageError("--start-penetration must be >= 0 (may be inf), got " + std::to_string(reachability.start_penetration));
}

std::string models_file(const std::string& path) {
  if (path.size() >= 5 && path.substr(path.size() - 5) == ".json") return path;
  return path + "/models.json";
}

infer::InferOptions workload_options(int seeds, int query_kernels, int steps, int threads, double collision_alpha) {
  infer::InferOptions options;
  options.seeds = seeds;
  options.query.kernels = query_kernels;
  options.query.threads = threads > 0 ? threads : 2;
  options.steps = steps;
  options.threads = threads;
  options.likelihood.collision_alpha = collision_alpha;
  std::vector<int> selection;
  for (int s : options.selection_steps)
    if (s <= options.steps) selection.push_back(s);
  options.selection_steps = selection;
  return options;
}

void add_mesh_import_options(CLI::App* sub, objects::MeshImport* import, const std::string& mesh_flag) {
  const std::string with = "with " + mesh_flag + ": ";
  sub->add_option("--scale", import->scale, with + "multiply lengths by this (basin reads metres: 0.001 for millimetres)")
      ->capture_default_str();
  sub->add_option("--up", import->up, with + "the mesh's axis that points up: +z, -z, +y, -y, +x, -x (+y: glTF, Blender's OBJ export)")
      ->capture_default_str();
  sub->add_option("--density", import->density,
                  with + "kg/m^3: a closed mesh is a solid of it, an open one a 2 mm shell")
      ->capture_default_str();
  sub->add_option("--mass", import->mass_kg,
                  with + "the object's mass in kg (the density then follows); 0: from --density. A mesh's own FILE.json "
                         "beside it (e.g. mug.stl.json: {\"scale\": 0.001, \"up\": \"+y\", \"mass_kg\": 0.3}) replaces "
                         "these four flags for that mesh")
      ->capture_default_str();
}

void check_mesh_import_options(const objects::MeshImport& import, bool mesh_given, const std::string& command,
                               const std::string& mesh_flag) {
  const objects::MeshImport defaults;
  const std::pair<const char*, bool> set[] = {{"--scale", !(import.scale == defaults.scale)},
                                              {"--up", import.up != defaults.up},
                                              {"--density", !(import.density == defaults.density)},
                                              {"--mass", !(import.mass_kg == defaults.mass_kg)}};
  for (const auto& [flag, changed] : set)
    if (!mesh_given && changed) throw UsageError(command + ": " + flag + " applies to " + mesh_flag + " only");
  try {
    import.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

void add_wrist_error_options(CLI::App* sub, WristErrorOptions* error) {
  sub->add_option("--wrist-error", error->metres,
                  "an error of execution: every plan's wrist trajectory shifted by this many metres (and turned by "
                  "--wrist-error-deg about its final position) in a random direction; 0: as planned")
      ->capture_default_str();
  sub->add_option("--wrist-error-deg", error->degrees, "the error's turn, degrees")->capture_default_str();
  sub->add_option("--wrist-error-seed", error->seed,
                  "which draw of the error's directions (sensing and inference do not depend on it)")
      ->capture_default_str();
}

void add_judge_option(CLI::App* sub, bool* no_judge) {
  sub->add_flag("--no-judge", *no_judge,
                "without the randomised judge: each plan is executed once, under the nominal physics, instead of "
                "once more under physics and a wrist error drawn for the trial (docs/trial-protocol.md); the judged "
                "columns stay empty");
}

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

std::string lift_and_strict(const std::vector<eval::TrialRecord>& records, bool judged, bool intervals) {
  const eval::Rate lift = judged ? eval::judged_lift_rate(records) : eval::lift_rate(records);
  const eval::Rate strict = judged ? eval::judged_strict_rate(records) : eval::strict_rate(records);
  auto text = [intervals](const char* what, const eval::Rate& r) {
    return std::string(what) + " " + percent(r) + (intervals ? " " + interval(r) : "");
  };
  return text("lift", lift) + ", " + text("strict", strict);
}

void add_verify_options(CLI::App* sub, VerifyOptions* verify) {
  sub->add_option("--verify", verify->top,
                  "past the paper: try the first K ranked grasps (lift test only) on a proxy body guessed from the "
                  "cloud (a body of revolution, objects/proxy.hpp) and execute the first that lifts it (infer: write "
                  "it first); 0: the best grasp, as the paper does. The default is 0 for infer, which writes the "
                  "planner's ranking, and " + std::to_string(kDefaultVerifyTop) +
                      " for evaluate and reproduce, basin's method (docs/decisions.md)")
      ->capture_default_str();
}

void apply_verify_options(const VerifyOptions& verify, choice::ChoiceOptions* options) {
  if (verify.top < 0) throw UsageError("--verify must be >= 0, got " + std::to_string(verify.top));
  options->verify_top = verify.top;
}

void add_refine_options(CLI::App* sub, RefineOptions* refine) {
  sub->add_option("--refine", refine->metres,
                  "try the plan about to be executed and six copies moved by this many metres along its "
                  "final wrist frame's axes on the proxy (each also under --refine-errors wrist errors of "
                  "--verify-error, --verify-error-deg) and execute the one that lifts it most often; 0: off")
      ->capture_default_str();
  sub->add_option("--refine-errors", refine->errors, "with --refine: wrist errors per plan tried")->capture_default_str();
  sub->add_option("--verify-error", refine->error_metres, "the size of the refinement's wrist errors, metres")
      ->capture_default_str();
  sub->add_option("--verify-error-deg", refine->error_degrees, "the turn of the refinement's wrist errors, degrees")
      ->capture_default_str();
}

void apply_refine_options(const RefineOptions& refine, choice::ChoiceOptions* options) {
  require_finite_non_negative(refine.metres, "--refine");
  if (refine.errors < 0) throw UsageError("--refine-errors must be >= 0, got " + std::to_string(refine.errors));
  require_finite_non_negative(refine.error_metres, "--verify-error");
  require_finite_non_negative(refine.error_degrees, "--verify-error-deg");
  options->refine_offset_m = refine.metres;
  options->refine.errors = refine.errors;
  options->refine.error_m = refine.error_metres;
  options->refine.error_rad = refine.error_degrees * M_PI / 180.0;
}

void check_wrist_error_options(const WristErrorOptions& error) {
  require_finite_non_negative(error.metres, "--wrist-error");
  require_finite_non_negative(error.degrees, "--wrist-error-deg");
}

void apply_wrist_error_options(const WristErrorOptions& error, eval::EvaluationOptions* evaluation) {
  check_wrist_error_options(error);
  evaluation->wrist_error_m = error.metres;
  evaluation->wrist_error_rad = error.degrees * M_PI / 180.0;
  evaluation->wrist_error_seed = error.seed;
}

std::string mesh_import_sidecar_path(const std::string& mesh_path) { return mesh_path + ".json"; }

objects::MeshImport mesh_import_with_sidecar(const std::string& mesh_path, const objects::MeshImport& defaults,
                                             bool* from_sidecar) {
  const std::string path = mesh_import_sidecar_path(mesh_path);
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  if (from_sidecar) *from_sidecar = exists;
  if (!exists) return defaults;
  const formats::JsonReader in(path);
  const nlohmann::json j = in.parse(read_file(path));
  if (!j.is_object()) in.fail("", "must be a JSON object such as {\"scale\": 0.001, \"up\": \"+y\"}");
  objects::MeshImport import = defaults;
  for (const auto& [key, value] : j.items()) {
    if (key == "scale") {
      import.scale = in.number(value, key);
    } else if (key == "density") {
      import.density = in.number(value, key);
    } else if (key == "mass_kg") {
      import.mass_kg = in.number(value, key);
    } else if (key == "up") {
      import.up = in.text(value, key);
    } else {
      in.fail("", "unknown key \"" + key + "\" (known: scale, up, density, mass_kg)");
    }
  }
  try {
    import.validate();
  } catch (const std::invalid_argument& e) {
    throw FileError(path, e.what());
  }
  return import;
}

objects::Object load_user_mesh(const std::string& path, const objects::MeshImport& flags, const std::string& command) {
  bool from_sidecar = false;
  const objects::MeshImport import = mesh_import_with_sidecar(path, flags, &from_sidecar);
  if (from_sidecar) {
    char mass[64];
    if (import.mass_kg > 0)
      std::snprintf(mass, sizeof mass, "mass %g kg", import.mass_kg);
    else
      std::snprintf(mass, sizeof mass, "density %g kg/m^3", import.density);
    std::fprintf(stderr, "%s: %s: import from %s: scale %g, up %s, %s\n", command.c_str(), path.c_str(),
                 mesh_import_sidecar_path(path).c_str(), import.scale, import.up.c_str(), mass);
  }
  objects::Object object = objects::object_from_mesh(path, import);
  const Eigen::Vector3d d = object.dimensions();
  std::fprintf(stderr, "%s: %s: %.3f x %.3f x %.3f m, %.3f kg (%s)\n", command.c_str(), path.c_str(), d.x(), d.y(), d.z(),
               object.mass_kg, object.material.c_str());
  if (objects::support_margin(object) < 0)
    std::fprintf(stderr,
                 "%s: warning: %s would topple from its rest pose (its centre of mass is outside what it stands on): "
                 "is --up %s the mesh's up axis?\n",
                 command.c_str(), object.name.c_str(), import.up.c_str());
  return object;
}

objects::Object named_object(const std::string& name, const PadFriction& pad, const std::string& command) {
  if (!objects::is_catalogue_name(name) && is_real_object_name(name))
    return load_user_mesh(real_object_mesh(name), objects::MeshImport{}, command);
  return objects::make_object(name, catalogue_options(pad));
}

std::vector<std::string> mesh_files_in(const std::string& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) throw FileError(folder, "not a folder");
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string ext = file_extension(entry.path().string());
    if (entry.is_regular_file() && (ext == ".obj" || ext == ".stl" || ext == ".ply")) paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) throw FileError(folder, "holds no .obj, .stl or .ply mesh");
  return paths;
}

void register_commands(CLI::App& app) {
#ifdef BASIN_HAVE_CMD_OBJECTS
  add_objects_command(app);
#else
  add_planned_command(app, "objects", "list the object catalogue; export an object's mesh");
#endif
#ifdef BASIN_HAVE_CMD_SENSE
  add_sense_command(app);
#else
  add_planned_command(app, "sense", "render one partial depth view of an object into a cloud");
#endif
#ifdef BASIN_HAVE_CMD_FEATURES
  add_features_command(app);
#else
  add_planned_command(app, "features", "surface features of a cloud to CSV");
#endif
#ifdef BASIN_HAVE_CMD_HAND
  add_hand_command(app);
#else
  add_planned_command(app, "hand", "summary of the hand description; link poses at a motor position");
#endif
#ifdef BASIN_HAVE_CMD_DEMONSTRATE
  add_demonstrate_command(app);
#else
  add_planned_command(app, "demonstrate", "regenerate the demonstration set in simulation");
#endif
#ifdef BASIN_HAVE_CMD_LEARN
  add_learn_command(app);
#else
  add_planned_command(app, "learn", "demonstration set -> model files");
#endif
#ifdef BASIN_HAVE_CMD_MODELS
  add_models_command(app);
#else
  add_planned_command(app, "models", "show learned model files");
#endif
#ifdef BASIN_HAVE_CMD_INFER
  add_infer_command(app);
#else
  add_planned_command(app, "infer", "models + cloud -> ranked grasps (JSON)");
#endif
#ifdef BASIN_HAVE_CMD_EXECUTE
  add_execute_command(app);
#else
  add_planned_command(app, "execute", "simulate one grasp on an object -> verdict (JSON)");
#endif
#ifdef BASIN_HAVE_CMD_EVALUATE
  add_evaluate_command(app);
#else
  add_planned_command(app, "evaluate", "sense -> infer -> execute over objects -> success table");
#endif
#ifdef BASIN_HAVE_CMD_BENCH
  add_bench_command(app);
#else
  add_planned_command(app, "bench", "optimisers x objects x seeds on equal budgets");
#endif
#ifdef BASIN_HAVE_CMD_REPRODUCE
  add_reproduce_command(app);
#else
  add_planned_command(app, "reproduce", "the paper's experiment end to end on the shipped data");
#endif
}

}  // namespace basin::cli
