// `basin demonstrate` — regenerate the demonstration set in simulation.
//
//   basin demonstrate [--seed S] [--trajectories N] [--max-tries M] [--jobs J] [--re-aim K] [--friction MU] [--pad-rolling M --pad-spinning M]
//                    [--wall-box-width W] --out DIR
//
// Runs the scripted teacher (sim/teacher.hpp): 3 grasp types × 3 examples on the training
// objects, each with a bundle of reach-to-grasp trajectories, and writes DIR/demos.json
// (sim/demo_set.hpp) and the training objects' clouds (DIR/<object>_view<k>.pcd). Progress
// goes to stderr; stdout gets a table (type, example, trajectories kept / tried).
// Deterministic: the same seed gives the same files.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "basin/cloud/mesh.hpp"
#include "basin/core/error.hpp"
#include "basin/core/rng.hpp"
#include "basin/formats/demo_set.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/teacher.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {
namespace {

struct DemonstrateOptions {
  std::uint64_t seed = 1;
  int trajectories = 10;
  int max_tries = 24;
  int jobs = 2;
  int re_aims = 0;
  PadFriction pad;
  std::string out;
};

void run_demonstrate(const DemonstrateOptions& o) {
  if (o.trajectories < 1) throw UsageError("--trajectories must be >= 1");
  if (o.max_tries < 0) throw UsageError("--max-tries must be >= 0");
  if (o.jobs < 1) throw UsageError("--jobs must be >= 1, got " + std::to_string(o.jobs));
  if (o.re_aims < 0) throw UsageError("--re-aim must be >= 0, got " + std::to_string(o.re_aims));
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec || !std::filesystem::is_directory(o.out)) throw FileError(o.out, "cannot create the output folder");
  const hand::HandModel hand = hand::HandModel::softhand();
  sim::TeacherOptions options;
  options.trajectories = o.trajectories;
  options.max_tries = o.max_tries;
  options.threads = o.jobs;
  options.re_aims = o.re_aims;
  apply_pad_options(o.pad, &options.trial);
  options.catalogue = catalogue_options(o.pad);
  options.validate();
  const sim::Progress progress = [](const std::string& line) {
    std::fprintf(stderr, "demonstrate: %s\n", line.c_str());
    std::fflush(stderr);
  };
  formats::DemoSet set = sim::demonstrate_all(hand, options, o.seed, progress);
  // The generator line records the flags that change the set (--jobs does not).
  char flags[200];
  std::snprintf(flags, sizeof flags, " --trajectories %d --max-tries %d --pad-rolling %g --pad-spinning %g --wall-box-width %g",
                o.trajectories, o.max_tries, o.pad.rolling, o.pad.spinning, o.pad.wall_box_width);
  set.generator += flags;
  // A flag whose value was given (≠ its default) goes on the line too.
  auto add_if_given = [&](const char* flag, double value, bool given) {
    if (!given) return;
    std::snprintf(flags, sizeof flags, " %s %g", flag, value);
    set.generator += flags;
  };
  const sim::WorldOptions defaults;
  add_if_given("--re-aim", o.re_aims, o.re_aims != 0);
  add_if_given("--friction", o.pad.friction, o.pad.friction > 0.0);  // the objects' own μ otherwise
  add_if_given("--tendon-max", o.pad.tendon_max, o.pad.tendon_max != defaults.max_tendon_tension);
  add_if_given("--tendon-stiffness", o.pad.tendon_stiffness, o.pad.tendon_stiffness != defaults.tendon_stiffness);
  add_if_given("--joint-damping", o.pad.joint_damping, o.pad.joint_damping != defaults.joint_damping);
  // The training objects' clouds, one PCD per view.
  const Rng root(o.seed);
  std::map<std::string, bool> done;
  std::uint64_t stream = 1000;
  for (const formats::DemoExample& e : set.examples) {
    if (done[e.object]) continue;
    done[e.object] = true;
    const objects::Object object = objects::make_object(e.object, options.catalogue);
    formats::DemoCloud entry;
    entry.object = e.object;
    entry.voxel_m = options.cloud_voxel;
    for (int k = 0; k < options.cloud_views; ++k) {
      Rng rng = root.split(stream++);
      const cloud::PointCloud view = sim::training_cloud_view(object, k, options.cloud_views, options.cloud_voxel, rng);
      const std::string file = e.object + "_view" + std::to_string(k) + ".pcd";
      cloud::save_cloud((std::filesystem::path(o.out) / file).string(), view);
      entry.files.push_back(file);
      progress("cloud " + file + ": " + std::to_string(view.points.size()) + " points");
    }
    set.clouds.push_back(entry);
  }
  const std::string path = (std::filesystem::path(o.out) / "demos.json").string();
  formats::save_demo_set(path, set);
  std::printf("%-8s %-8s %s\n", "type", "example", "kept/tried");
  int failed = 0;
  for (const formats::DemoExample& e : set.examples) {
    std::printf("%-8s %-8d %zu/%d%s\n", e.type.c_str(), e.index, e.bundle.size(), e.tried,
                e.bundle.empty() ? "  (no target variant holds)" : "");
    failed += e.bundle.empty() ? 1 : 0;
  }
  std::printf("wrote %s\n", path.c_str());
  std::fflush(stdout);
  if (failed > 0) throw std::runtime_error("demonstrate: " + std::to_string(failed) + " example(s) could not be demonstrated");
}

}  // namespace

void add_demonstrate_command(CLI::App& app) {
  auto opts = std::make_shared<DemonstrateOptions>();
  CLI::App* sub = app.add_subcommand("demonstrate", "regenerate the demonstration set in simulation");
  sub->footer(
      "The scripted teacher grasps the training objects (rim and pinch on the colander, handle on the\n"
      "saucepan), three examples per type, each with a bundle of reach-to-grasp trajectories from\n"
      "perturbed start poses; only trajectories whose trial holds and whose equilibrium matches the\n"
      "example's are kept. Writes DIR/demos.json and DIR/<object>_view<k>.pcd. Deterministic per seed.\n"
      "The contact model (--pad-rolling/--pad-spinning, default: the simulator's soft pads; --friction\n"
      "if given, default: the objects' own) is appended to the set's generator line. The shipped\n"
      "data/demos was made with rigid contacts at mu 0.5: see its README and docs/decisions.md.\n"
      "Example:\n"
      "  basin demonstrate --seed 1 --out demos");
  sub->add_option("--seed", opts->seed, "seed of the start-pose perturbations and the camera noise")->capture_default_str();
  sub->add_option("--trajectories", opts->trajectories, "trajectories to keep per example")->capture_default_str();
  sub->add_option("--max-tries", opts->max_tries, "perturbed reaches simulated at most per example")->capture_default_str();
  sub->add_option("--jobs", opts->jobs, "examples simulated at once (the result does not depend on it)")
      ->capture_default_str();
  sub->add_option("--re-aim", opts->re_aims,
                  "times each example's target is moved to the equilibrium relation its reach produced and "
                  "demonstrated again, so that the hand arrives where the grasp ends (taken only if it holds and "
                  "the object moves less while closing; 0: the shipped set)")
      ->capture_default_str();
  add_pad_options(sub, &opts->pad);
  sub->add_option("--out", opts->out, "output folder")->required();
  sub->callback([opts] { run_demonstrate(*opts); });
}

}  // namespace basin::cli
