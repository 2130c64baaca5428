// The object catalogue: two training objects (the paper's colander and saucepan), eighteen
// novel test objects (open vessels), twelve extra ones (wide shallow open objects and
// sealed bodies) and fourteen dev ones (open vessels of the test set's kinds, for deciding on
// changes; object.hpp explains the sets and the open/sealed rule), built
// procedurally from revolved wall profiles, swept tubes and boxes (mesh_builder.hpp). A
// revolved wall whose midline ends on the axis (a closed top) is a sealed body: Assembly
// keeps its thin wall for the mass and only its outer skin for the mesh.
//
// Every recipe states its real-world size, its modelled wall thickness and the density
// model. Frames: z up, bottom on z = 0, axis of revolution = z, main handle along +x.
// Walls are revolved with 40–72 angular segments, handles are 8–12-sided tubes; every
// object stays under 6000 triangles. Simulator shapes: see Assembly (catalogue_parts.h).
//
// The recipes and what they are built with are in catalogue_parts.h (catalogue_parts.cpp,
// catalogue_objects.cpp, catalogue_deep.cpp); this file holds the registry and make_object.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "basin/objects/object.hpp"
#include "catalogue_parts.h"

namespace basin::objects {
namespace {

using Recipe = Object (*)();
struct Entry {
  const char* name;
  const char* set;
  Recipe make;
};
const std::vector<Entry>& recipes() {
  static const std::vector<Entry> table = {
      {"colander", "train", detail::colander},          {"saucepan", "train", detail::saucepan},
      // test: open vessels whose default view sees < 30 % of their surface
      {"mug_round", "test", detail::mug_round},         {"mug_tapered", "test", detail::mug_tapered},
      {"cup", "test", detail::cup},                     {"jar", "test", detail::jar},
      {"vase", "test", detail::vase},                   {"jug", "test", detail::jug},
      {"watering_can", "test", detail::watering_can},   {"stock_pot", "test", detail::stock_pot},
      {"bucket", "test", detail::bucket},               {"coffee_tin", "test", detail::coffee_tin},
      {"flower_pot", "test", detail::flower_pot},       {"pitcher", "test", detail::pitcher},
      {"waste_bin", "test", detail::waste_bin},         {"beer_stein", "test", detail::beer_stein},
      {"measuring_jug", "test", detail::measuring_jug}, {"ice_bucket", "test", detail::ice_bucket},
      {"crock", "test", detail::crock},                 {"carafe", "test", detail::carafe},
      // extra: wide shallow open objects and sealed bodies (object.hpp)
      {"bowl_small", "extra", detail::bowl_small},      {"bowl_large", "extra", detail::bowl_large},
      {"plate", "extra", detail::plate},                {"frying_pan", "extra", detail::frying_pan},
      {"basket", "extra", detail::basket},              {"teapot", "extra", detail::teapot},
      {"kettle", "extra", detail::kettle},              {"paint_tin", "extra", detail::paint_tin},
      {"jerrycan", "extra", detail::jerrycan},          {"bottle", "extra", detail::bottle},
      {"can", "extra", detail::can},                    {"box", "extra", detail::box},
      // dev: open vessels of the test set's kinds, for deciding on changes
      {"tea_mug", "dev", detail::tea_mug},              {"conical_mug", "dev", detail::conical_mug},
      {"tankard", "dev", detail::tankard},              {"milk_jug", "dev", detail::milk_jug},
      {"sauce_pot", "dev", detail::sauce_pot},          {"wine_cooler", "dev", detail::wine_cooler},
      {"pail", "dev", detail::pail},                    {"tumbler", "dev", detail::tumbler},
      {"storage_jar", "dev", detail::storage_jar},      {"planter", "dev", detail::planter},
      {"paper_bin", "dev", detail::paper_bin},          {"bud_vase", "dev", detail::bud_vase},
      {"biscuit_tin", "dev", detail::biscuit_tin},      {"pasta_pot", "dev", detail::pasta_pot}};
  return table;
}

}  // namespace

const std::vector<std::string>& catalogue_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Entry& e : recipes()) out.emplace_back(e.name);
    return out;
  }();
  return names;
}

std::vector<std::string> catalogue_names(const std::string& set) {
  std::vector<std::string> out;
  for (const Entry& e : recipes())
    if (set == e.set) out.emplace_back(e.name);
  return out;
}

std::vector<std::string> paper_test_names() {
  std::vector<std::string> out = catalogue_names("test");
  if (out.size() > kPaperTestObjects) out.resize(kPaperTestObjects);
  return out;
}

std::vector<std::string> validation_names() {
  std::vector<std::string> out = catalogue_names("train");
  for (const std::string& n : catalogue_names("extra")) out.push_back(n);
  const std::vector<std::string> test = catalogue_names("test");
  for (std::size_t i = kPaperTestObjects; i < test.size(); ++i) out.push_back(test[i]);
  return out;
}

bool is_catalogue_name(const std::string& name) {
  const auto& names = catalogue_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

Object make_object(const std::string& name, const CatalogueOptions& options) {
  const double w = options.wall_box_width;
  check_wall_box_width(w, "make_object");
  for (const Entry& e : recipes()) {
    if (name != e.name) continue;
    struct Restore {
      double saved = detail::t_wall_box_width;
      ~Restore() { detail::t_wall_box_width = saved; }
    } restore;
    detail::t_wall_box_width = w;
    Object o = e.make();
    o.set = e.set;
    return o;
  }
  std::string valid;
  for (const auto& n : catalogue_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown object '" + name + "'; valid names: " + valid);
}

}  // namespace basin::objects

