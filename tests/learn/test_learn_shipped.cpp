// Learning from the shipped demonstration set (data/demos), and bad demonstration input.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/formats/demo_set.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/learn/learner.hpp"

namespace basin::learn {
namespace {

namespace fs = std::filesystem;
const std::string kDemos = std::string(BASIN_DATA_DIR) + "/demos";

const hand::HandModel& softhand() {
  static const hand::HandModel h = hand::HandModel::load(std::string(BASIN_DATA_DIR) + "/hands/softhand.urdf",
                                                         std::string(BASIN_DATA_DIR) + "/hands/softhand.synergy.json");
  return h;
}

const GraspModels& shipped() {
  static const GraspModels m = learn_models(kDemos, softhand());
  return m;
}

std::set<std::string> links_of(const ExampleModel& e) {
  std::set<std::string> s;
  for (const ContactModel& c : e.contact_models) s.insert(c.link_name);
  return s;
}

int count_suffix(const std::set<std::string>& links, const std::string& suffix) {
  return static_cast<int>(std::count_if(links.begin(), links.end(), [&](const std::string& l) {
    return l.size() >= suffix.size() && l.compare(l.size() - suffix.size(), suffix.size(), suffix) == 0;
  }));
}

TEST(LearnShipped, ThreeTypesOfThreeExamplesWithContactModelsAndBundles) {
  const GraspModels& m = shipped();
  ASSERT_EQ(m.types.size(), 3u);
  for (const char* name : {"rim", "pinch", "handle"}) {
    const TypeModel* t = m.type(name);
    ASSERT_NE(t, nullptr) << name;
    EXPECT_EQ(t->examples.size(), 3u) << name;
    for (const ExampleModel& e : t->examples) {
      EXPECT_GE(e.contact_models.size(), 1u) << name << " " << e.index;
      EXPECT_GE(e.trajectories.size(), 10u) << name << " " << e.index;
      for (const ContactModel& c : e.contact_models) EXPECT_GE(c.feature_count, m.options.contact.min_features);
      for (const ReachTrajectory& r : e.trajectories) {
        EXPECT_EQ(r.size(), static_cast<std::size_t>(m.options.waypoints));
        // Trajectories end at the equilibrium: the last relative wrist pose is the identity.
        EXPECT_LT(r.final_T_wrist.back().position.norm(), 1e-4);
      }
    }
    EXPECT_NO_THROW(t->configuration_model());
  }
}

TEST(LearnShipped, LinksArePlausibleForEachGraspType) {
  const GraspModels& m = shipped();
  for (const ExampleModel& e : m.type("rim")->examples) {
    const auto links = links_of(e);
    // A rim grasp: fingertips over the rim (at least three distal phalanges) and the thumb.
    EXPECT_GE(count_suffix(links, "_distal"), 3) << "rim " << e.index;
    EXPECT_TRUE(links.count("thumb_distal")) << "rim " << e.index;
  }
  for (const ExampleModel& e : m.type("pinch")->examples) {
    const auto links = links_of(e);
    EXPECT_GE(count_suffix(links, "_distal"), 3) << "pinch " << e.index;
  }
  for (const ExampleModel& e : m.type("handle")->examples) {
    const auto links = links_of(e);
    // A handle wrapped by the fingers: the palm and proximal phalanges touch it.
    EXPECT_TRUE(links.count("palm")) << "handle " << e.index;
    EXPECT_GE(count_suffix(links, "_proximal"), 2) << "handle " << e.index;
  }
}

TEST(LearnShipped, LearningIsDeterministicAndRoundTripsThroughTheModelFile) {
  const fs::path dir = fs::temp_directory_path() / "basin_test_learn_shipped";
  fs::create_directories(dir);
  save_models((dir / "a.json").string(), shipped());
  save_models((dir / "b.json").string(), learn_models(kDemos, softhand()));
  EXPECT_EQ(read_file((dir / "a.json").string()), read_file((dir / "b.json").string()));
  const GraspModels back = load_models((dir / "a.json").string());
  save_models((dir / "c.json").string(), back);
  EXPECT_EQ(read_file((dir / "a.json").string()), read_file((dir / "c.json").string()));
}

TEST(LearnShipped, RefusesMismatchedHandsAndMissingClouds) {
  formats::DemoSet set = formats::load_demo_set(kDemos + "/demos.json");
  formats::DemoSet renamed = set;
  renamed.joint_names[3] = "toe_joint";
  EXPECT_THROW(learn_models(renamed, kDemos, softhand()), std::invalid_argument);
  formats::DemoSet shorter = set;
  shorter.joint_names.pop_back();
  EXPECT_THROW(learn_models(shorter, kDemos, softhand()), std::invalid_argument);
  // Clouds are looked up beside demos.json: another folder has none.
  const fs::path empty = fs::temp_directory_path() / "basin_test_learn_nocloud";
  fs::create_directories(empty);
  EXPECT_THROW(learn_models(set, empty.string(), softhand()), FileError);
  formats::DemoSet no_examples = set;
  no_examples.examples.clear();
  EXPECT_THROW(learn_models(no_examples, kDemos, softhand()), std::invalid_argument);
  EXPECT_THROW(learn_models(empty.string(), softhand()), FileError);  // no demos.json
}

}  // namespace
}  // namespace basin::learn
