// basin learn — demonstration set → model files (paper Sec. IV).
//
//   basin learn --demos data/demos --out models/   [--hand H.urdf --synergy H.json]
//       [--contact-cutoff M] [--lambda L] [--min-features N] [--sigma-config RAD] [--waypoints N]
//
// Reads DIR/demos.json and the training clouds beside it, learns contact models (Eq. 14–16),
// configuration models (Eq. 17) and reach-to-grasp bundles, writes OUT/models.json atomically
// and prints a table per grasp type.
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "basin/core/io.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/learn/learner.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {

void add_learn_command(CLI::App& app) {
  struct Options {
    std::string demos, out, urdf, synergy;
    learn::LearnOptions learn;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("learn", "demonstration set -> model files (contact, configuration, reach-to-grasp)");
  sub->add_option("--demos", opt->demos, "folder with demos.json and the training clouds")->required();
  sub->add_option("--out", opt->out, "folder to write models.json into (created if missing)")->required();
  sub->add_option("--hand", opt->urdf, "hand URDF (default: the shipped SoftHand)");
  sub->add_option("--synergy", opt->synergy, "hand synergy file (with --hand)");
  sub->add_option("--contact-cutoff", opt->learn.contact.cutoff_m, "contact cut-off delta, m (Eq. 14)")->capture_default_str();
  sub->add_option("--lambda", opt->learn.contact.lambda, "contact weight lambda, 1/m^2 (0: 3/delta^2)")->capture_default_str();
  sub->add_option("--sigma-position", opt->learn.contact.sigma_position,
                  "contact-model (and query-density) position bandwidth sigma_p, m (Eq. 16)")
      ->capture_default_str();
  sub->add_option("--kappa", opt->learn.contact.kappa, "contact-model orientation concentration sigma_q (Eq. 16)")
      ->capture_default_str();
  sub->add_option("--min-features", opt->learn.contact.min_features, "fewest features for a contact model")->capture_default_str();
  sub->add_option("--sigma-config", opt->learn.configuration.sigma, "configuration-model bandwidth, rad (Eq. 17)")->capture_default_str();
  sub->add_option("--waypoints", opt->learn.waypoints, "waypoints per resampled trajectory")->capture_default_str();
  sub->add_option("--feature-radius", opt->learn.feature_radius, "surface-feature neighbourhood, m")->capture_default_str();
  sub->callback([opt] {
    if (opt->urdf.empty() != opt->synergy.empty()) throw UsageError("--hand and --synergy go together");
    const hand::HandModel hand = opt->urdf.empty() ? hand::HandModel::softhand() : hand::HandModel::load(opt->urdf, opt->synergy);
    std::cerr << "basin learn: learning from " << opt->demos << "/demos.json\n";
    const learn::GraspModels models = learn::learn_models(opt->demos, hand, opt->learn);
    std::filesystem::create_directories(opt->out);
    learn::save_models(opt->out + "/models.json", models);
    std::cout << learn::models_table(models);
    std::cout << "wrote " << opt->out << "/models.json\n";
  });
}

}  // namespace basin::cli
