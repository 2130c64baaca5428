// proxy_factorial — why does the proxy's verdict differ from the object's?
//
// A measurement, not a benchmark of speed: each plan a `basin reproduce --plans-out DIR` run
// kept is executed again, lift test only (no disturbances, the hold run to its end), on the
// placed object and on bodies that differ from it in one respect at a time:
//   O       the placed object (what the trial judged);
//   P       the verification's proxy, from the trial's one view (objects::proxy_from_cloud);
//   Pc      P with its wall's collision shapes on 1.5 mm chords (ProxyOptions::wall_chord_tolerance);
//   F       the proxy of a full view: the trial's cloud and five more default-camera views at
//           azimuths +60, +120, ... +300 degrees (noise streams Rng(1001) ... Rng(1005));
//   Fc      F on 1.5 mm chords;
//   FOd     F with the object's mass, centre of mass and inertia (its dynamics);
//   FhOd    FOd with its handle boxes (handle_voxel cubes) replaced by the object's own handle
//           pieces (its capsules and the cylinders off its axis, in F's frame);
//   FcOd    Fc with the object's dynamics;  FchOd  FcOd with the object's handle pieces;
//   Ox05, Oy05, Ox2, Oy2   the object moved 0.5 mm or 2 mm along world x or y (how often a
//           verdict flips under a millimetre-sized difference that is no representation at all);
//   Of25, Of50   the object with its wall's boxes (objects::wall_shapes: rings of flat boxes,
//           one ring per chord of its midline) turned about its axis by a quarter or a half of
//           their ring's pitch: the same object polygonised in another phase (how much of a
//           verdict is where the fingers meet the facets' corners).
// So: P against F is what one view cannot see; F against FOd the mass prior; FOd against FhOd
// the handle's boxes; F against Fc (FOd against FcOd) the wall's banded rings; and O against
// its shifted copies the floor any proxy, however exact, is held to.
//
// Usage:
//   build/bin/proxy_factorial --plans RUN/plans --seed S [--objects a,b] [--bodies O,P,...]
//                             [--wall-box-width W] --out factorial.csv
// (--bodies: only these bodies, in the order above; default all. --wall-box-width: the object
// built with its walls' rings of boxes about W metres wide (objects::CatalogueOptions; the
// catalogue's default, 0.0075) and the proxies' walls too
// (ProxyOptions::wall_box_width): a run's plans executed on walls of another pitch.)
// Writes one CSV row per plan and body: object,placement,seed,grasp_type,body,mass_kg,
// success_lift,held,seat_displacement_m,seat_rotation_deg,displacement_m,rotation_deg,
// contacts,shapes,wall_box_width_m (contacts: at the equilibrium, summed over links; shapes: the body's
// collision shapes; numbers as reproduce.csv writes them, empty where undefined). Plans without a grasp are skipped. Progress on stderr; the CSV written
// atomically. Errors (a missing folder, a bad plan file, a seed that does not match): one line
// on stderr, exit 1. The summary tables: paper/scripts/proxy-factorial CSV...
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "basin/cloud/sensor.hpp"
#include "basin/core/csv.hpp"
#include "basin/core/io.hpp"
#include "basin/core/rng.hpp"
#include "basin/eval/experiment.hpp"
#include "basin/eval/records.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/objects/proxy.hpp"
#include "basin/sim/trial.hpp"

namespace {

using namespace basin;

// `to` with the mass, centre of mass and inertia of `from` (both placed in the world).
objects::Object with_dynamics(objects::Object to, const objects::Object& from) {
  to.centre_of_mass = to.table_T_object.inverse() * (from.table_T_object * from.centre_of_mass);
  const Eigen::Matrix3d r = (to.table_T_object.rotation.inverse() * from.table_T_object.rotation).toRotationMatrix();
  to.inertia = r * from.inertia * r.transpose();
  to.mass_kg = from.mass_kg;
  return to;
}

// `to` (a proxy) without its handle boxes, with the handle pieces of `from` (a catalogue
// object: its capsules and the cylinders off its axis) in `to`'s frame.
objects::Object with_handles(objects::Object to, const objects::Object& from, double voxel) {
  std::vector<objects::Shape> kept;
  for (const objects::Shape& s : to.shapes) {
    const bool box = s.kind == objects::Shape::Kind::Box && (s.size.array() - voxel).abs().maxCoeff() < 1e-9;
    if (!box) kept.push_back(s);
  }
  const Pose to_T_from = to.table_T_object.inverse() * from.table_T_object;
  for (const objects::Shape& s : from.shapes) {
    const bool on_axis = s.object_T_shape.position.head<2>().norm() < 1e-9;
    if (s.kind == objects::Shape::Kind::Capsule || (s.kind == objects::Shape::Kind::Cylinder && !on_axis)) {
      objects::Shape t = s;
      t.object_T_shape = to_T_from * s.object_T_shape;
      kept.push_back(t);
    }
  }
  to.shapes = kept;
  return to;
}

// The object's wall boxes (boxes as thick as its wall, off its axis) turned about its z axis by
// `fraction` of their ring's pitch 2 pi / n, n the boxes of the same size, height and radius.
objects::Object facets_turned(objects::Object o, double fraction) {
  auto wall_box = [&](const objects::Shape& s) {
    return s.kind == objects::Shape::Kind::Box && std::abs(s.size.z() - o.wall_thickness_m) < 1e-9 &&
           s.object_T_shape.position.head<2>().norm() > 1e-6;
  };
  auto ring = [](const objects::Shape& s) {
    const Eigen::Vector3d& c = s.object_T_shape.position;
    return std::make_tuple(std::lround(s.size.x() * 1e6), std::lround(s.size.y() * 1e6), std::lround(c.z() * 1e6),
                           std::lround(c.head<2>().norm() * 1e6));
  };
  std::map<std::tuple<long, long, long, long>, int> boxes;
  for (const objects::Shape& s : o.shapes)
    if (wall_box(s)) ++boxes[ring(s)];
  for (objects::Shape& s : o.shapes) {
    if (!wall_box(s)) continue;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(fraction * 2.0 * M_PI / boxes[ring(s)], Eigen::Vector3d::UnitZ()));
    s.object_T_shape = Pose(q * s.object_T_shape.position, q * s.object_T_shape.rotation);
  }
  return o;
}

objects::Object shifted(objects::Object o, double dx, double dy) {
  o.table_T_object.position += Eigen::Vector3d(dx, dy, 0.0);
  return o;
}

constexpr const char* kUsage =
    "proxy_factorial --plans DIR --seed S [--objects a,b] [--bodies O,P,...] [--wall-box-width W] --out FILE.csv";

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "proxy_factorial: %s\nusage: %s\n", why.c_str(), kUsage);
  std::exit(1);
}

// What the bodies of one plan are made from; the proxies are built when a body first needs them
// (so --bodies O,Of50 senses no extra view and fits no proxy).
struct Plan {
  const objects::Object& placed;
  const cloud::PointCloud& cloud;  // the trial's one view
  const objects::ProxyOptions& proxy;
  const objects::ProxyOptions& chords;
  std::optional<cloud::PointCloud> full_cloud;
  std::optional<objects::Object> f, fc;

  // The trial's cloud and five more default-camera views at +60, ..., +300 degrees of azimuth.
  const cloud::PointCloud& full() {
    if (!full_cloud) {
      full_cloud = cloud;
      for (int k = 1; k < 6; ++k) {
        cloud::CameraParams camera;
        camera.azimuth_deg += 60.0 * k;
        Rng rng(1000 + static_cast<std::uint64_t>(k));
        const cloud::SensedCloud s = cloud::sense(objects::world_mesh(placed), objects::camera_looking_at(placed, camera), rng);
        full_cloud->points.insert(full_cloud->points.end(), s.cloud.points.begin(), s.cloud.points.end());
        if (!full_cloud->normals.empty())
          full_cloud->normals.insert(full_cloud->normals.end(), s.cloud.normals.begin(), s.cloud.normals.end());
      }
    }
    return *full_cloud;
  }
  const objects::Object& F() {
    if (!f) f = objects::proxy_from_cloud(full(), proxy);
    return *f;
  }
  const objects::Object& Fc() {
    if (!fc) fc = objects::proxy_from_cloud(full(), chords);
    return *fc;
  }
};

// The bodies in the header's order (the CSV's order).
struct Body {
  const char* name;
  objects::Object (*make)(Plan&);
};
const std::vector<Body>& bodies() {
  static const std::vector<Body> table = {
      {"O", [](Plan& p) { return p.placed; }},
      {"P", [](Plan& p) { return objects::proxy_from_cloud(p.cloud, p.proxy); }},
      {"Pc", [](Plan& p) { return objects::proxy_from_cloud(p.cloud, p.chords); }},
      {"F", [](Plan& p) { return p.F(); }},
      {"Fc", [](Plan& p) { return p.Fc(); }},
      {"FOd", [](Plan& p) { return with_dynamics(p.F(), p.placed); }},
      {"FhOd", [](Plan& p) { return with_dynamics(with_handles(p.F(), p.placed, p.proxy.handle_voxel), p.placed); }},
      {"FcOd", [](Plan& p) { return with_dynamics(p.Fc(), p.placed); }},
      {"FchOd", [](Plan& p) { return with_dynamics(with_handles(p.Fc(), p.placed, p.proxy.handle_voxel), p.placed); }},
      {"Ox05", [](Plan& p) { return shifted(p.placed, 0.0005, 0); }},
      {"Oy05", [](Plan& p) { return shifted(p.placed, 0, 0.0005); }},
      {"Ox2", [](Plan& p) { return shifted(p.placed, 0.002, 0); }},
      {"Oy2", [](Plan& p) { return shifted(p.placed, 0, 0.002); }},
      {"Of25", [](Plan& p) { return facets_turned(p.placed, 0.25); }},
      {"Of50", [](Plan& p) { return facets_turned(p.placed, 0.5); }}};
  return table;
}

}  // namespace

int main(int argc, char** argv) {
  std::string plans, out, only, only_bodies;
  std::uint64_t seed = 0;
  bool have_seed = false;
  objects::CatalogueOptions catalogue;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::printf("%s\n"
                  "  each kept plan of a reproduce run, lift test only, on the object and on proxies that differ\n"
                  "  from it in one respect at a time (see the header of benchmarks/proxy_factorial.cpp)\n", kUsage);
      return 0;
    }
    if (i + 1 >= argc) usage(a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--plans") plans = v;
    else if (a == "--out") out = v;
    else if (a == "--objects") only = v;
    else if (a == "--bodies") only_bodies = v;
    else if (a == "--wall-box-width") {
      char* end = nullptr;
      catalogue.wall_box_width = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(catalogue.wall_box_width >= objects::kMinWallBoxWidth &&
                                         catalogue.wall_box_width <= objects::kMaxWallBoxWidth))
        usage("--wall-box-width must be a number in [" + std::to_string(objects::kMinWallBoxWidth) + ", " +
              std::to_string(objects::kMaxWallBoxWidth) + "] (m), got '" + v + "'");
    }
    else if (a == "--seed") {
      char* end = nullptr;
      seed = std::strtoull(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || v[0] == '-') usage("--seed must be a non-negative integer, got '" + v + "'");
      have_seed = true;
    } else {
      usage("unknown option " + a);
    }
  }
  if (plans.empty() || out.empty() || !have_seed) usage("--plans, --seed and --out are required");
  try {
    auto names = [](const std::string& list) {
      std::set<std::string> out;
      std::stringstream ss(list);
      for (std::string name; std::getline(ss, name, ',');)
        if (!name.empty()) out.insert(name);
      return out;
    };
    const std::set<std::string> wanted = names(only), bodies_wanted = names(only_bodies);
    for (const std::string& b : bodies_wanted)
      if (std::none_of(bodies().begin(), bodies().end(), [&](const Body& body) { return b == body.name; }))
        throw std::runtime_error("--bodies: unknown body '" + b + "'");
    if (!std::filesystem::is_directory(plans)) throw std::runtime_error(plans + ": not a folder");
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(plans))
      if (e.path().extension() == ".json") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw std::runtime_error(plans + ": no plan files (*.json)");

    const hand::HandModel hand = hand::HandModel::softhand();
    eval::EvaluationOptions opt;
    opt.seed = seed;
    opt.replay_plans = plans;
    opt.trial.disturbances = false;
    sim::TrialOptions trial = opt.trial;
    trial.record_interval = 0;
    trial.stop_on_failure = false;  // the hold runs to its end: its maxima are comparable
    opt.trial.last_phase = sim::TrialPhase::kSettle;  // run_placement senses and reads the plan; its own trial judges nothing here
    opt.choice.proxy.wall_box_width = catalogue.wall_box_width;
    objects::ProxyOptions chords = opt.choice.proxy;
    chords.wall_chord_tolerance = 0.0015;

    CsvWriter csv("object,placement,seed,grasp_type,body,mass_kg,success_lift,held,seat_displacement_m,seat_rotation_deg,"
                  "displacement_m,rotation_deg,contacts,shapes,wall_box_width_m");
    std::size_t done = 0;
    for (const std::string& file : files) {
      const eval::PlanRecord kept = eval::parse_plan_record(read_file(file), file);
      if (!wanted.empty() && !wanted.count(kept.object)) continue;
      if (kept.seed != seed)
        throw std::runtime_error(file + ": seed " + std::to_string(kept.seed) + ", not --seed " + std::to_string(seed));
      if (!kept.grasp) continue;
      const objects::Object object = objects::make_object(kept.object, catalogue);
      eval::TrialDetail detail;
      const eval::TrialRecord rec = eval::run_placement({}, hand, object, kept.placement, opt, {}, &detail);
      Plan plan{detail.placed, detail.cloud, opt.choice.proxy, chords, {}, {}, {}};
      for (const Body& b : bodies()) {
        if (!bodies_wanted.empty() && !bodies_wanted.count(b.name)) continue;
        const std::string tag = b.name;
        const objects::Object body = b.make(plan);
        const sim::TrialResult r = sim::run_trial(hand, body, detail.grasp, trial);
        int contacts = 0;
        for (int n : r.equilibrium.contacts_per_link) contacts += n;
        csv.text(kept.object).integer(kept.placement).integer(seed).text(rec.grasp_type).text(tag).number(body.mass_kg);
        csv.flag(r.success_lift).flag(r.held).number(r.seat_displacement_m).number(r.seat_rotation_deg);
        csv.number(r.displacement_m).number(r.rotation_deg).integer(contacts).integer(body.shapes.size());
        csv.number(catalogue.wall_box_width).end_row();
      }
      std::fprintf(stderr, "proxy_factorial: %s p%d (%zu)\n", kept.object.c_str(), kept.placement, ++done);
    }
    write_file_atomic(out, csv.str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "proxy_factorial: %s\n", e.what());
    return 1;
  }
  return 0;
}
